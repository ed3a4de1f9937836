#pragma once
// Clip colours, shared by the viewport, the clip list and the timeline (which clip takes which:
// render/colour_index.h). Every colour is dark enough to read on the light floor: a contrast of at
// least 3:1 against the floor's darkest tone.

#include "render/colour_index.h"

#include <QColor>

namespace ms::render {

// Palette entry `index` (taken modulo kPaletteSize).
QColor clipColour(int index);

} // namespace ms::render
