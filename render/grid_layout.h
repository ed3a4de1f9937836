#pragma once
// Where the viewports of a grid sit in the view: a pure function of the view's size and the number
// of viewports. Qt Core only (QRect), testable without a display.

#include <QPoint>
#include <QRect>
#include <QSize>

#include <vector>

namespace ms::render {

// Pixels between neighbouring viewports.
inline constexpr int kCellGap = 2;

// The most viewports a grid has: a content clip beside nine samples, a mix and a favourite.
inline constexpr int kMaxCells = 12;

// Columns x rows for 1..12 viewports: 1x1, 2x1, 3x1, 2x2, 3x2, 3x2, 3x3, 3x3, 3x3, then 4x3.
QSize gridShape(int cells);

// Rectangle of viewport `cell` (0 = top left, row by row) in a view of `size`, top-left origin; the
// gaps between viewports are left out. Empty for a cell outside the grid.
QRect cellRect(QSize size, int cells, int cell);

// The viewport under `pos` (-1 in a gap or outside).
int cellAt(QSize size, int cells, QPoint pos);

// The strips between viewports and the unused places of the last row, to be filled with the gap
// colour.
std::vector<QRect> gapRects(QSize size, int cells);

} // namespace ms::render
