#include "render/grid_layout.h"

#include <algorithm>

namespace ms::render {

QSize gridShape(int cells)
{
    static constexpr int kCols[kMaxCells + 1] = { 1, 1, 2, 3, 2, 3, 3, 3, 3, 3, 4, 4, 4 };
    cells = std::clamp(cells, 1, kMaxCells);
    const int cols = kCols[cells];
    return QSize(cols, (cells + cols - 1) / cols);
}

namespace {

// The rectangle of place `cell` of the shape, which may be an unused place of the last row.
QRect placeRect(QSize size, int cells, int cell)
{
    const QSize shape = gridShape(cells);
    const int w = size.width(), h = size.height();
    const int col = cell % shape.width(), row = cell / shape.width();
    const int x0 = col * w / shape.width(), x1 = (col + 1) * w / shape.width();
    const int y0 = row * h / shape.height(), y1 = (row + 1) * h / shape.height();
    const int g = cells > 1 ? kCellGap / 2 : 0;
    return QRect(QPoint(x0 + (col > 0 ? g : 0), y0 + (row > 0 ? g : 0)),
        QPoint(x1 - 1 - (col + 1 < shape.width() ? g : 0), y1 - 1 - (row + 1 < shape.height() ? g : 0)));
}

} // namespace

QRect cellRect(QSize size, int cells, int cell)
{
    cells = std::clamp(cells, 1, kMaxCells);
    if (cell < 0 || cell >= cells)
        return {};
    return placeRect(size, cells, cell);
}

int cellAt(QSize size, int cells, QPoint pos)
{
    cells = std::clamp(cells, 1, kMaxCells);
    for (int i = 0; i < cells; ++i)
        if (cellRect(size, cells, i).contains(pos))
            return i;
    return -1;
}

std::vector<QRect> gapRects(QSize size, int cells)
{
    std::vector<QRect> out;
    cells = std::clamp(cells, 1, kMaxCells);
    if (cells < 2)
        return out;
    const QSize shape = gridShape(cells);
    const int w = size.width(), h = size.height();
    for (int c = 1; c < shape.width(); ++c)
        out.emplace_back(c * w / shape.width() - kCellGap / 2, 0, kCellGap, h);
    for (int r = 1; r < shape.height(); ++r)
        out.emplace_back(0, r * h / shape.height() - kCellGap / 2, w, kCellGap);
    for (int i = cells; i < shape.width() * shape.height(); ++i)
        out.push_back(placeRect(size, cells, i));
    return out;
}

} // namespace ms::render
