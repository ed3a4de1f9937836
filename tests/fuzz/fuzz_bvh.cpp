// fuzz_bvh: libFuzzer target for the BVH reader and the reader/writer round trip.
//
// Every input goes through ms::io::parseBvh. What parses must be within the clip limits (io/clip.h:
// values, frame time). Then the clip is written with formatBvh
// (shortest round-trip doubles) and parsed again; the second parse must succeed and give the same
// skeleton layout, frame count and channel values (relative difference <= 1e-9, in practice exact).
// A violation is a __builtin_trap(), which libFuzzer reports as a crash and saves the input.
// Build: CC=clang CXX=clang++ cmake -DMS_BUILD_FUZZERS=ON -DMS_SANITIZER=address,undefined ...
// (see docs/benchmarks.md).

#include "io/bvh.h"
#include "io/clip_values.h"
#include "io/limits.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace {

bool nearlyEqual(double a, double b)
{
    if (a == b)
        return true;
    const double scale = std::fmax(std::fabs(a), std::fabs(b));
    return std::fabs(a - b) <= 1e-9 * scale;
}

[[noreturn]] void fail(const char* what)
{
    std::fprintf(stderr, "fuzz_bvh: round trip broken: %s\n", what);
    __builtin_trap();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const auto first = ms::io::parseBvh(text, "fuzz.bvh");
    if (!first)
        return 0;
    const ms::io::Clip& a = *first;
    // What the reader accepts is within the clip limits (io/limits.h): every value finite and within
    // kMaxClipValue, the frame time from kMinFrameTime to io::kMaxFrameTime.
    if (const std::string problem = ms::io::clipValueProblem(a); !problem.empty()) {
        std::fprintf(stderr, "fuzz_bvh: %s\n", problem.c_str());
        fail("a value past the clip limits was read");
    }
    if (!(a.frameTime >= ms::limits::kMinFrameTime && a.frameTime <= ms::io::kMaxFrameTime))
        fail("a frame time past the clip limits was read");

    // The exact layout (no channels added for Blender's importer): the round trip checks the writer.
    ms::io::BvhWriteOptions exact;
    exact.threeOrSixChannels = false;
    const std::string written = ms::io::formatBvh(a, exact);
    const auto second = ms::io::parseBvh(written, "fuzz-rewritten.bvh");
    if (!second) {
        std::fprintf(stderr, "fuzz_bvh: re-parse error: %s\n", ms::toDisplayString(second.error()).c_str());
        fail("formatBvh output does not parse");
    }
    const ms::io::Clip& b = *second;

    if (a.frameCount != b.frameCount)
        fail("frame count differs");
    if (a.skeleton.size() != b.skeleton.size())
        fail("joint count differs");
    for (int j = 0; j < a.skeleton.size(); ++j) {
        const ms::io::Joint& ja = a.skeleton.joints[std::size_t(j)];
        const ms::io::Joint& jb = b.skeleton.joints[std::size_t(j)];
        if (ja.parent != jb.parent || ja.isEndSite != jb.isEndSite || ja.channels != jb.channels)
            fail("joint layout differs");
        for (int k = 0; k < 3; ++k)
            if (!nearlyEqual(ja.offset[k], jb.offset[k]))
                fail("OFFSET value differs");
    }
    if (!nearlyEqual(a.frameTime, b.frameTime))
        fail("Frame Time differs");
    if (a.sourceChannels.rows() != b.sourceChannels.rows() || a.sourceChannels.cols() != b.sourceChannels.cols())
        fail("channel matrix shape differs");
    for (Eigen::Index r = 0; r < a.sourceChannels.rows(); ++r)
        for (Eigen::Index c = 0; c < a.sourceChannels.cols(); ++c)
            if (!nearlyEqual(a.sourceChannels(r, c), b.sourceChannels(r, c)))
                fail("channel value differs");
    return 0;
}
