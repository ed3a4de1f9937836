// fuzz_assimp: libFuzzer target for our glTF/FBX/Collada import path, exactly as the program takes it:
// importFromMemory runs Assimp's reader in a child process under a time and memory limit
// (io/assimp_contained.cpp), decodes what the child sends back and builds the clip here.
//
// The first byte picks the reader (FBX, glTF, GLB, Collada, in turn); the rest is the file. A crash,
// hang or runaway allocation inside Assimp is then an error message, as it is for the studio and the
// command line; a finding is a fault of ours: in the decoding, in clipFromScene, or an inconsistent
// clip. Every clip that comes out must have a valid skeleton, frames x joints within kMaxClipTransforms,
// a positive finite frame time, and finite unit quaternions and translations in every frame; a
// violation is a __builtin_trap(), which libFuzzer reports as a crash and saves the input.
// Assimp itself is the system library (not instrumented for coverage) and runs in the child, so the
// fuzzer is guided by our side of the import. Set MS_FUZZ_CONTAINED_DIR to a folder to keep the inputs
// that Assimp crashed on or hung on (contained, so not findings), e.g. for regression tests.

#include "io/assimp_scene.h"
#include "io/clip.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>

namespace {

[[noreturn]] void fail(const char* what)
{
    std::fprintf(stderr, "fuzz_assimp: inconsistent clip: %s\n", what);
    __builtin_trap();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size < 1)
        return 0;
    static const char* const kExtensions[] = { "fbx", "gltf", "glb", "dae" };
    const std::string extension = kExtensions[data[0] % 4];
    const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
    ms::io::AssimpImportOptions options;
    options.timeLimitSeconds = 1; // wall clock 3 s, under the run's -timeout
    options.memoryLimitBytes = std::uint64_t(1) << 30; // under -rss_limit_mb / -malloc_limit_mb
    const auto clip = ms::io::detail::importFromMemory(bytes, extension, options);
    if (!clip) {
        const std::string& why = clip.error().message;
        static const char* const keep = std::getenv("MS_FUZZ_CONTAINED_DIR");
        if (keep
            && (why.find("Assimp crashed") != std::string::npos || why.find("Assimp took") != std::string::npos
                || why.find("Assimp used more") != std::string::npos
                || why.find("inside the library") != std::string::npos)) {
            const std::string name = std::string(keep) + "/contained-"
                + std::to_string(
                    std::hash<std::string_view> {}(std::string_view(reinterpret_cast<const char*>(data), size)))
                + "." + extension;
            std::ofstream(name, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
            std::ofstream(name + ".txt") << why << "\n";
        }
        return 0;
    }
    const ms::io::Clip& c = *clip;
    if (!c.skeleton.validate().empty())
        fail("invalid skeleton");
    if (c.skeleton.size() < 1)
        fail("no joints");
    if (std::int64_t(c.frameCount) * c.skeleton.size() > ms::io::kMaxClipTransforms)
        fail("over the clip cap");
    if (!(c.frameTime > 0) || !std::isfinite(c.frameTime))
        fail("frame time");
    if (c.translations.size() != std::size_t(c.frameCount) * std::size_t(c.skeleton.size())
        || c.rotations.size() != c.translations.size())
        fail("transform count");
    for (std::size_t i = 0; i < c.rotations.size(); ++i) {
        if (!c.translations[i].allFinite())
            fail("non-finite translation");
        if (!c.rotations[i].coeffs().allFinite() || std::abs(c.rotations[i].norm() - 1.0) > 1e-6)
            fail("rotation not a unit quaternion");
    }
    return 0;
}
