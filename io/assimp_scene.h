#pragma once
// Internal: the Assimp import minus the file reading, so tests can feed hand-built scenes (e.g. FBX pivot
// helper chains with animated parts, which no sample file has). Not part of the public io API.

#include "io/assimp_io.h"

#include <filesystem>
#include <string>
#include <string_view>

struct aiScene;

namespace ms::io::detail {

// Marker Assimp puts in the names of FBX pivot helper nodes: "<joint>_$AssimpFbx$_<Part>".
inline constexpr const char* kFbxHelperTag = "_$AssimpFbx$_";

// The clip of one animation of an imported scene. formatName becomes Clip::sourceFormat and decides how
// ticks are read: "glTF" and "Collada" count milliseconds (the frame rate is then inferred from the key
// spacing), "BVH (Assimp)" ignores the importer's synthetic mesh, any other takes mTicksPerSecond as the
// frame rate. `file` only appears in messages and Clip::sourcePath.
Result<Clip> clipFromScene(const aiScene& scene, const AssimpImportOptions& options, const std::filesystem::path& file,
    const std::string& formatName);

// The import of importWithAssimp from bytes in memory (for the fuzzer): `extension` ("fbx", "gltf",
// "glb", ...) picks Assimp's reader. A .gltf that names external buffers cannot find them here.
Result<Clip> importFromMemory(
    std::string_view bytes, const std::string& extension, const AssimpImportOptions& options = {});

} // namespace ms::io::detail
