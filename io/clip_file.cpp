#include "io/clip_file.h"

#include "io/assimp_io.h"
#include "io/bvh.h"
#include "io/fbx_writer.h"
#include "io/kinematics.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace ms::io {

ClipFormat formatFromPath(const std::filesystem::path& file)
{
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".bvh")
        return ClipFormat::Bvh;
    if (ext == ".fbx")
        return ClipFormat::Fbx;
    if (ext == ".gltf")
        return ClipFormat::Gltf;
    if (ext == ".glb")
        return ClipFormat::Glb;
    if (ext == ".dae")
        return ClipFormat::Collada;
    return ClipFormat::Other;
}

std::string_view toString(ClipFormat format)
{
    switch (format) {
    case ClipFormat::Bvh: return "BVH";
    case ClipFormat::Fbx: return "FBX";
    case ClipFormat::Gltf: return "glTF";
    case ClipFormat::Glb: return "GLB";
    case ClipFormat::Collada: return "Collada";
    case ClipFormat::Other: return "other";
    }
    return "other";
}

std::vector<std::string> readableExtensions()
{
    return { ".bvh", ".fbx", ".gltf", ".glb", ".dae", ".x", ".ase", ".smd", ".md5mesh" };
}

namespace {

// No body moves faster than about 7 of its heights a second (a sprint); 20 a second between two frames is
// a cut, a teleport or a broken frame, which stylizing or retargeting would smear over the frames around.
constexpr double kMaxRootHeightsPerSecond = 20;

// A warning for the largest jump of a root between two frames beyond kMaxRootHeightsPerSecond.
void warnAboutRootJumps(Clip& clip)
{
    const double skeletal = skeletonHeight(clip.skeleton);
    const double height = skeletal > 0 ? skeletal : standingHeight(clip);
    if (!(height > 0) || clip.frameCount < 2)
        return;
    const double limit = kMaxRootHeightsPerSecond * height * clip.frameTime; // file units per frame
    double worst = 0;
    int worstFrame = -1, jumps = 0;
    for (int j : clip.skeleton.roots()) {
        if (clip.skeleton.joints[std::size_t(j)].isEndSite)
            continue;
        for (int f = 1; f < clip.frameCount; ++f) {
            const double step = (clip.translation(f, j) - clip.translation(f - 1, j)).norm();
            if (step <= limit)
                continue;
            ++jumps;
            if (step > worst) {
                worst = step;
                worstFrame = f;
            }
        }
    }
    if (jumps == 0)
        return;
    const ClipUnit unit = clipUnit(clip, height);
    char distance[96];
    if (unit.declared || unit.unit != LengthUnit::Unknown)
        std::snprintf(distance, sizeof distance, "%.3g m", worst * unit.metresPerUnit);
    else
        std::snprintf(distance, sizeof distance, "%.4g file units (%.3g body heights)", worst, worst / height);
    clip.warnings.push_back("the root jumps " + std::string(distance) + " between frames " + std::to_string(worstFrame)
        + " and " + std::to_string(worstFrame + 1) + ", faster than any body moves"
        + (jumps > 1 ? " (" + std::to_string(jumps) + " such jumps)" : std::string()));
}

Result<Clip> readByFormat(const std::filesystem::path& file)
{
    if (formatFromPath(file) == ClipFormat::Bvh)
        return readBvh(file);
    // Only formats that can hold a skeleton and its animation go to Assimp: its readers of mesh-only
    // formats trust counts in the file (OFF: 309 bytes asked for 15.9 GB), and nothing they read could
    // become a clip anyway.
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    const std::vector<std::string> readable = readableExtensions();
    if (std::find(readable.begin(), readable.end(), ext) == readable.end()) {
        std::string list;
        for (const std::string& e : readable)
            list += (list.empty() ? "" : ", ") + e;
        return makeError(Error::Kind::Unsupported,
            (ext.empty() ? std::string("a file without an extension") : "'" + ext + "' files")
                + " cannot hold skeletal animation; motion is read from " + list,
            file);
    }
    return importWithAssimp(file);
}

} // namespace

Result<Clip> readClip(const std::filesystem::path& file)
{
    if (file.empty())
        return makeError(Error::Kind::Usage, "the file name is empty");
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        return makeError(Error::Kind::Io, "is a folder, not a clip file", file);
    Result<Clip> clip = readByFormat(file);
    if (clip)
        warnAboutRootJumps(*clip);
    return clip;
}

std::vector<std::string> writableExtensions()
{
    return { ".bvh", ".gltf", ".glb", ".fbx" };
}

Status writeClip(const Clip& clip, const std::filesystem::path& file, WriteMode mode)
{
    switch (formatFromPath(file)) {
    case ClipFormat::Bvh: return writeBvh(clip, file, {}, mode);
    case ClipFormat::Gltf: return exportWithAssimp(clip, file, "gltf2", mode);
    case ClipFormat::Glb: return exportWithAssimp(clip, file, "glb2", mode);
    case ClipFormat::Fbx: return writeFbx(clip, file, mode);
    case ClipFormat::Collada:
    case ClipFormat::Other: break;
    }
    return makeError(Error::Kind::Unsupported,
        "cannot write '" + file.extension().string() + "': skeletal animation is written as .bvh, .gltf, .glb or .fbx",
        file);
}

} // namespace ms::io
