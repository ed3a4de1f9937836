#include "render/palette.h"

#include <array>

namespace ms::render {

QColor clipColour(int index)
{
    // raylib's ORANGE, BVHView's teal, raylib's PINK, LIME, VIOLET and MAROON.
    static const std::array<QColor, 6> palette { QColor(255, 161, 0), QColor(38, 134, 157), QColor(255, 109, 194),
        QColor(0, 158, 47), QColor(135, 60, 190), QColor(190, 33, 55) };
    if (index < 0)
        index = 0;
    const QColor base = palette[std::size_t(index) % palette.size()];
    const int round = index / int(palette.size());
    return round == 0 ? base : base.lighter(100 + 25 * std::min(round, 3));
}

} // namespace ms::render
