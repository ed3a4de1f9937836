#pragma once
// BVH reading and writing. The reader handles the cases seen in real files: per-joint channel order, 0-6
// channels on any joint in any order, named or unnamed End Sites, several ROOTs (all read), names
// with spaces/':'/'.', any line ends, a UTF-8 BOM, keywords in any case, locale-free numbers.

#include "io/clip.h"
#include "io/error.h"
#include "io/file_io.h"

#include <filesystem>
#include <string>
#include <string_view>

namespace ms::io {

struct BvhReadOptions {
    // Used when the file says "Frame Time: 0" (or negative); a warning is recorded.
    double fallbackFrameTime = 1.0 / 30.0;
    // Hierarchy nesting deeper than this is refused (no real skeleton comes close).
    int maxDepth = 256;
};

// Reads a BVH file. On failure the Error names the file, line and column of the first problem and
// what was expected there. Frames beyond the declared count are kept with a warning; fewer frames
// than declared is an error (a truncated file).
Result<Clip> readBvh(const std::filesystem::path& file, const BvhReadOptions& options = {});

// Same, from text in memory; sourceName only appears in error messages.
Result<Clip> parseBvh(
    std::string_view text, const std::filesystem::path& sourceName, const BvhReadOptions& options = {});

struct BvhWriteOptions {
    // Digits after the decimal point; -1 writes the shortest text that reads back to the same double.
    int decimals = -1;
    // For a clip without its source channels only: give every joint 3 rotation channels, or 6 with
    // Xposition Yposition Zposition first when it has any position channel (see formatBvh). Off keeps
    // each joint's own layout, whatever its channel count.
    bool threeOrSixChannels = true;
};

// BVH text for any clip. A clip that still has its channels as read is written with them, channel for
// channel (exact round trip, whatever its layout: 0 to 6 channels a joint). A clip without them
// (edited, resampled, stylized, imported from FBX/glTF) gets channels derived from its transforms,
// and by default every joint then has 3 rotation channels, or 6 when it has position channels: Blender
// 3.4's BVH importer fails on a joint with 0, 1 or 2 rotation channels or a repeated axis (it reads
// all three and looks their order up among the six permutations), so what we make for other tools is
// written so that they read it. A joint's own rotation order is kept when it has one; missing axes
// follow its own, in X, Y, Z order (ZXY, BVH's usual order, for a joint without rotation channels).
// The pose is the same either way. LF line ends, tab indentation.
std::string formatBvh(const Clip& clip, const BvhWriteOptions& options = {});

// Writes formatBvh() to a file (through a temporary file renamed into place, so a failed write
// never leaves half a file behind).
Status writeBvh(const Clip& clip, const std::filesystem::path& file, const BvhWriteOptions& options = {},
    WriteMode mode = WriteMode::Replace);

} // namespace ms::io
