#pragma once
// Format-independent entry points: pick the reader or writer from the file name.

#include "io/clip.h"
#include "io/error.h"
#include "io/file_io.h"

#include <filesystem>
#include <string>
#include <vector>

namespace ms::io {

enum class ClipFormat { Bvh, Fbx, Gltf, Glb, Collada, Other };

// From the extension, case-insensitive: .bvh, .fbx, .gltf, .glb, .dae; Other for the rest.
ClipFormat formatFromPath(const std::filesystem::path& file);
std::string_view toString(ClipFormat format);

// Reads BVH with our reader, and the other formats of readableExtensions() through Assimp (with the
// limits of importWithAssimp). Any other extension is refused without being opened.
Result<Clip> readClip(const std::filesystem::path& file);

// The extensions readClip accepts (lower case): .bvh, then those handed to Assimp.
std::vector<std::string> readableExtensions();

// Writes BVH with our writer, glTF/GLB through Assimp's exporter (with a skin), FBX as binary FBX
// with our writer (io/fbx_writer.h). Other formats are refused
// with a message listing the ones that carry skeletal animation.
// `mode` says what happens where the name exists (io/file_io.h).
Status writeClip(const Clip& clip, const std::filesystem::path& file, WriteMode mode = WriteMode::Replace);

// The extensions writeClip accepts, for help texts and file dialogs.
std::vector<std::string> writableExtensions();

} // namespace ms::io
