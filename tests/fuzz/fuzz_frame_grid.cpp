// fuzz_frame_grid: libFuzzer target for the frame grid found from key times (io/frame_grid.h), which
// decides how many frames and what rate a glTF, Collada, ASE or X clip is read with.
//
// The first byte picks the check:
//   even: the other bytes are 32-bit float key times, as a glTF file holds them. A grid that is found
//         must have a finite positive rate and a whole number of steps, and at rates a clip may have
//         (10,000 fps at most) every finite key must sit within 0.1 frame of it: the walk holds each
//         key within kKeyGridTolerance of the step known when it is reached, and keys closer than
//         1e-5 s count as one.
//   odd:  bytes 1-4 are a frame time (a float, used when it is from 0.0001 to 1 s) and bytes 5-6 a frame
//         count (2 to 65,537), and the keys are frame * frame time rounded to floats, as our exporter
//         writes them. The grid must give back every frame (steps = count - 1) and the rate within 1e-6
//         of it (a BVH's 0.008333 s, 120.0048 fps, once came back as 120 and lost its last frame).
// A violation is a __builtin_trap(), which libFuzzer reports as a crash and saves the input.

#include "io/frame_grid.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

namespace {

[[noreturn]] void fail(const char* what, double a, double b)
{
    std::fprintf(stderr, "fuzz_frame_grid: %s (%.17g, %.17g)\n", what, a, b);
    __builtin_trap();
}

void checkArbitraryTimes(const std::uint8_t* data, std::size_t size)
{
    std::vector<double> times;
    for (std::size_t i = 0; i + 4 <= size; i += 4) {
        float t;
        std::memcpy(&t, data + i, 4);
        times.push_back(double(t));
    }
    const auto grid = ms::io::inferFrameGrid(times);
    if (!grid)
        return;
    if (!(grid->fps > 0) || !std::isfinite(grid->fps) || grid->steps < 1)
        fail("grid without a valid rate or span", grid->fps, grid->steps);
    if (grid->fps > 1e4)
        return; // the import refuses such a rate
    double first = INFINITY;
    for (double t : times)
        if (std::isfinite(t))
            first = std::fmin(first, t);
    for (double t : times) {
        if (!std::isfinite(t))
            continue;
        const double frame = (t - first) * grid->fps;
        if (std::fabs(frame - std::round(frame)) > 0.1 || std::round(frame) > grid->steps + 1)
            fail("a key is off the grid", t, frame);
    }
}

void checkSampledGrid(const std::uint8_t* data, std::size_t size)
{
    if (size < 7)
        return;
    float frameTimeF;
    std::memcpy(&frameTimeF, data + 1, 4);
    const double frameTime = double(frameTimeF);
    if (!(frameTime >= 1e-4 && frameTime <= 1.0))
        return;
    const int frames = 2 + (int(data[5]) | int(data[6]) << 8);
    std::vector<double> times(static_cast<std::size_t>(frames));
    for (int f = 0; f < frames; ++f)
        times[std::size_t(f)] = double(float(f * frameTime));
    const auto grid = ms::io::inferFrameGrid(times);
    if (!grid)
        fail("no grid for keys sampled on one", frameTime, frames);
    if (grid->steps != frames - 1)
        fail("frames lost or added", frames, grid->steps + 1);
    if (std::fabs(grid->fps * frameTime - 1) > 1e-6)
        fail("the rate is not the frame time's", 1 / frameTime, grid->fps);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size == 0)
        return 0;
    if (data[0] % 2 == 0)
        checkArbitraryTimes(data + 1, size - 1);
    else
        checkSampledGrid(data, size);
    return 0;
}
