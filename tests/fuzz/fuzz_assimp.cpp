// fuzz_assimp: libFuzzer target for the glTF/FBX import path (Assimp's reader, then clipFromScene).
//
// The first byte picks the reader (FBX, glTF, GLB, in turn); the rest is the file. Collada is left out:
// Assimp 5.2's Collada reader spends minutes on some 14 KB inputs (docs/benchmarks.md), which stops
// every run at its first timeout. Every clip
// that comes out must be consistent: a valid skeleton, frames x joints within kMaxClipTransforms, a
// positive finite frame time, and finite unit quaternions and translations in every frame. A
// violation is a __builtin_trap(), which libFuzzer reports as a crash and saves the input.
// Assimp itself is the system library (not instrumented for coverage), so the fuzzer is guided by
// our side of the import; AddressSanitizer still sees every allocation and access Assimp makes.

#include "io/assimp_scene.h"
#include "io/clip.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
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
    static const char* const kExtensions[] = { "fbx", "gltf", "glb" };
    const std::string extension = kExtensions[data[0] % 3];
    const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
    const auto clip = ms::io::detail::importFromMemory(bytes, extension);
    if (!clip)
        return 0;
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
