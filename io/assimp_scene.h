#pragma once
// Internal: the Assimp import minus the file reading, so tests can feed hand-built scenes (e.g. FBX pivot
// helper chains with animated parts, which no sample file has). Not part of the public io API.

#include "io/assimp_io.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

struct aiScene;
namespace Assimp {
class Importer;
}

namespace ms::io::detail {

// Marker Assimp puts in the names of FBX pivot helper nodes: "<joint>_$AssimpFbx$_<Part>".
inline constexpr const char* kFbxHelperTag = "_$AssimpFbx$_";

// Node metadata (FBX: a property of the Model; glTF: the node's extras) in which our exporter records a
// joint's BVH channel list ("Xposition Yposition Zposition Zrotation Xrotation Yrotation"), so that an
// import of a file we wrote gives the joints back their channel order.
inline constexpr const char* kChannelOrderKey = "motionstyleChannels";

// What one contained import may cost: CPU seconds (the wall clock gets 2x + 1 s) and address space on
// top of what the process already has.
struct ContainmentLimits {
    double seconds = 60.0;
    std::uint64_t memoryBytes = std::uint64_t(4) << 30;
};
// The limits for a file of this size: 60 s + 1 s per MB, 4 GiB + 16x the file.
ContainmentLimits defaultLimits(std::uint64_t fileBytes);

// Runs `read` (an Assimp read on the importer it is given; on failure it returns nullptr and sets the
// reason) in a forked child process under the limits. What comes back is the part of the scene
// clipFromScene uses, encoded; a crash, a hang or running out of memory in the child is an Error
// saying so. `animationIndex` is the animation whose keys are sent (the others only by name).
Result<std::string> runContained(const std::function<const aiScene*(Assimp::Importer&, std::string&)>& read,
    int animationIndex, const ContainmentLimits& limits);

// The scene runContained sent, rebuilt for clipFromScene; an Error when the child said why it failed,
// or when the bytes are damaged (never trusted: every count is checked against the bytes left).
Result<std::unique_ptr<aiScene>> decodeScene(const std::string& bytes);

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
