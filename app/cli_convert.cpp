// motionstyle convert IN OUT [--fps N] [--mirror] [--force]

#include "cli.h"

#include "io/clip_file.h"
#include "io/file_io.h"
#include "io/kinematics.h"

#include <cstdio>
#include <filesystem>
#include <string>

namespace ms::cli {

namespace {
constexpr const char* kHelp
    = "usage: motionstyle convert IN OUT [--fps N] [--mirror] [--force]\n"
      "\n"
      "Reads IN (BVH, FBX, glTF, Collada) and writes OUT; the format follows OUT's extension:\n"
      ".bvh (exact: an unedited BVH is written back channel for channel; an edited clip gets 3 or 6\n"
      "channels a joint), .gltf/.glb (exact timing, with a skin), .fbx (binary FBX with LimbNode bones).\n"
      "Blender opens all three as an armature.\n"
      "\n"
      "  --fps N    resample to N frames per second (slerp) over the same duration; refused when the\n"
      "             result would have more than 10 million joint transforms (frames x joints)\n"
      "  --mirror   swap left and right (joints paired by name: Left/Right, _L/_R, ...)\n"
      "  --force    overwrite OUT when it exists (without it, an existing OUT is an error, also when\n"
      "             another program creates it while this one works); OUT is never IN\n";
} // namespace

int runConvert(const std::vector<std::string>& argv)
{
    const Arguments args(argv, { "--mirror", "--force", "--help" }, { "--fps" });
    if (args.has("--help")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle convert --help')", kUsage);
    if (args.positionals().size() != 2)
        return fail("convert takes IN and OUT (see 'motionstyle convert --help')", kUsage);
    if (args.values("--fps").size() > 1)
        return fail("--fps is given twice (see 'motionstyle convert --help')", kUsage);
    double fps = 0;
    if (args.has("--fps") && !parsePositive(args.value("--fps"), fps))
        return fail("--fps needs a positive number, got '" + args.value("--fps") + "'", kUsage);

    const std::string in = args.positionals()[0], out = args.positionals()[1];
    if (io::formatFromPath(out) == io::ClipFormat::Other || io::formatFromPath(out) == io::ClipFormat::Collada)
        return fail(out + ": cannot write this format; use .bvh, .gltf, .glb or .fbx", kUsage);
    std::error_code ec;
    if (std::filesystem::equivalent(in, out, ec)) // also through another spelling or a link
        return fail(out + " is the input; write the result to another file", kUsage);
    const bool force = args.has("--force");
    if (!force && io::nameExists(out))
        return fail(out + " exists; pass --force to overwrite it");
    Result<io::Clip> loaded = io::readClip(in);
    if (!loaded)
        return fail(toDisplayString(loaded.error()));
    io::Clip clip = std::move(*loaded);
    for (const std::string& warning : clip.warnings)
        std::fprintf(stderr, "motionstyle: warning: %s: %s\n", in.c_str(), warning.c_str());
    if (fps > 0) {
        Result<io::Clip> resampled = io::resampleWithinLimits(clip, fps);
        if (!resampled)
            return fail(toDisplayString(resampled.error()));
        clip = std::move(*resampled);
    }
    if (args.has("--mirror"))
        clip = io::mirror(clip);
    io::removeLeftoverTemporaries(out); // what a killed run of this command left
    if (const Status written = io::writeClip(clip, out, force ? io::WriteMode::Replace : io::WriteMode::CreateNew);
        !written)
        return fail(toDisplayString(written.error()));
    return kOk;
}

} // namespace ms::cli
