#include "io/clip_file.h"

#include "io/assimp_io.h"
#include "io/bvh.h"

#include <algorithm>
#include <cctype>

namespace ms::io {

ClipFormat formatFromPath(const std::filesystem::path& file)
{
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".bvh") return ClipFormat::Bvh;
    if (ext == ".fbx") return ClipFormat::Fbx;
    if (ext == ".gltf") return ClipFormat::Gltf;
    if (ext == ".glb") return ClipFormat::Glb;
    if (ext == ".dae") return ClipFormat::Collada;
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

Result<Clip> readClip(const std::filesystem::path& file)
{
    if (formatFromPath(file) == ClipFormat::Bvh)
        return readBvh(file);
    return importWithAssimp(file);
}

std::vector<std::string> writableExtensions() { return {".bvh", ".gltf", ".glb", ".fbx"}; }

Status writeClip(const Clip& clip, const std::filesystem::path& file)
{
    switch (formatFromPath(file)) {
    case ClipFormat::Bvh: return writeBvh(clip, file);
    case ClipFormat::Gltf: return exportWithAssimp(clip, file, "gltf2");
    case ClipFormat::Glb: return exportWithAssimp(clip, file, "glb2");
    case ClipFormat::Fbx: return exportWithAssimp(clip, file, "fbx");
    case ClipFormat::Collada:
    case ClipFormat::Other: break;
    }
    return makeError(Error::Kind::Unsupported,
                     "cannot write '" + file.extension().string() +
                         "': skeletal animation is written as .bvh, .gltf, .glb or .fbx",
                     file);
}

} // namespace ms::io
