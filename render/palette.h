#pragma once
// Clip colours: BVHView's palette, shared by the viewport, the clip list and (later) the timeline.

#include <QColor>

namespace ms::render {

// Orange, teal, pink, lime, violet, maroon, then repeating with a lighter tint.
QColor clipColour(int index);

} // namespace ms::render
