#include "io/clip_file.h"

#include "io/assimp_io.h"
#include "io/bvh.h"
#include "io/fbx_writer.h"

#include <algorithm>
#include <cctype>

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

Result<Clip> readClip(const std::filesystem::path& file)
{
    if (file.empty())
        return makeError(Error::Kind::Usage, "the file name is empty");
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

std::vector<std::string> writableExtensions()
{
    return { ".bvh", ".gltf", ".glb", ".fbx" };
}

Status writeClip(const Clip& clip, const std::filesystem::path& file)
{
    switch (formatFromPath(file)) {
    case ClipFormat::Bvh: return writeBvh(clip, file);
    case ClipFormat::Gltf: return exportWithAssimp(clip, file, "gltf2");
    case ClipFormat::Glb: return exportWithAssimp(clip, file, "glb2");
    case ClipFormat::Fbx: return writeFbx(clip, file);
    case ClipFormat::Collada:
    case ClipFormat::Other: break;
    }
    return makeError(Error::Kind::Unsupported,
        "cannot write '" + file.extension().string() + "': skeletal animation is written as .bvh, .gltf, .glb or .fbx",
        file);
}

} // namespace ms::io
