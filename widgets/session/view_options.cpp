#include "widgets/session/view_options.h"

#include <algorithm>

namespace ms::session {

void ViewOptions::setGridSize(int cells)
{
    cells = std::clamp(cells, 1, kMaxCells);
    if (cells == m_grid)
        return;
    m_grid = cells;
    emit gridSizeChanged(cells);
    emit changed();
}

} // namespace ms::session
