#include "render/palette.h"

#include <array>

namespace ms::render {

QColor clipColour(int index)
{
    // Opened clips: orange, teal, pink, green, violet, maroon (BVHView's and raylib's hues, darkened
    // for the floor). Results: blue, brown, olive, magenta, cyan, indigo, ochre, slate.
    static const std::array<QColor, kPaletteSize> palette { QColor(178, 82, 0), QColor(24, 116, 138),
        QColor(192, 38, 128), QColor(0, 122, 36), QColor(128, 60, 190), QColor(170, 30, 50), QColor(40, 90, 200),
        QColor(140, 85, 30), QColor(104, 108, 0), QColor(165, 40, 165), QColor(0, 114, 114), QColor(80, 50, 150),
        QColor(140, 96, 0), QColor(70, 80, 95) };
    index %= kPaletteSize;
    if (index < 0)
        index += kPaletteSize;
    return palette[std::size_t(index)];
}

} // namespace ms::render
