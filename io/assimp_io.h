#pragma once
// Skeletal animation in and out through Assimp 5.2 (FBX, glTF 2, Collada, and BVH for comparison).
// Only this header's .cpp files include Assimp.

#include "io/clip.h"
#include "io/error.h"
#include "io/file_io.h"

#include <cstdint>
#include <filesystem>
#include <string>

namespace ms::io {

struct AssimpImportOptions {
    // Frame rate of the clip made from the (sparse, uneven) animation keys; 0 takes the file's own
    // rate (mTicksPerSecond, 30 when the file gives none).
    double fps = 0.0;
    int animationIndex = 0; // which aiAnimation to take
    // Assimp runs in a child process held to these limits (0: from the file's size, 60 s of CPU + 1 s per
    // MB, 4 GiB + 16x the file of memory): a crash, a hang or a runaway allocation inside Assimp is
    // then an error about the file instead of the end of the program.
    double timeLimitSeconds = 0.0;
    std::uint64_t memoryLimitBytes = 0;
};

// The largest file importWithAssimp hands to Assimp (1 GiB): Assimp reads it whole and builds its
// scene beside it. The clip made from it is capped at kMaxClipTransforms like every clip.
inline constexpr std::uintmax_t kMaxAssimpFileBytes = std::uintmax_t(1) << 30;

// Imports the skeleton (the animated nodes and their ancestors, with Assimp's FBX pivot helper
// nodes collapsed into their joint) and samples its animation on a fixed frame grid. A file with no
// skeleton or no animation gets a clear message.
Result<Clip> importWithAssimp(const std::filesystem::path& file, const AssimpImportOptions& options = {});

// Exports a clip as an animated node hierarchy with Assimp. formatId is an Assimp exporter id:
// "gltf2", "glb2" (exact, with a skin over the joints so that other tools see an armature) or
// "fbx"/"fbxa" (ASCII FBX, which Assimp reads back but Blender refuses; writeClip writes .fbx as
// binary FBX with io/fbx_writer.h instead).
Status exportWithAssimp(const Clip& clip, const std::filesystem::path& file, const std::string& formatId,
    WriteMode mode = WriteMode::Replace);

} // namespace ms::io
