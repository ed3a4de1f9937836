#pragma once
// The one check of a clip's values against the limits of io/limits.h, shared by the readers (which
// refuse such a clip) and every writer (which never writes one).

#include "io/clip.h"

#include <string>

namespace ms::io {

// The first value of the clip (offset, translation, rotation, source channel) that is not finite or
// is beyond limits::kMaxClipValue, as "joint 'Hips', frame 42: ..." (frames 1-based); empty when every
// value is valid.
std::string clipValueProblem(const Clip& clip);

} // namespace ms::io
