#pragma once
// The one place the studio turns a file into a clip, so the main window and the --screenshot mode
// load (and fail) the same way.

#include "io/clip.h"
#include "io/error.h"

#include <QString>

#include <memory>

namespace ms::widgets {

// Reads any supported clip file (io::readClip). The Error's display string names file:line:col.
Result<std::shared_ptr<const io::Clip>> loadClipFile(const QString& path);

// "01_01.bvh: CMU units, 2751 frames at 120 fps" style summary for lists and status messages.
QString clipSummary(const io::Clip& clip, const QString& unitName);

} // namespace ms::widgets
