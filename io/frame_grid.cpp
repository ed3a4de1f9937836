#include "io/frame_grid.h"

#include <algorithm>
#include <cmath>

namespace ms::io {

std::optional<KeyGrid> inferFrameGrid(std::vector<double> times)
{
    times.erase(std::remove_if(times.begin(), times.end(), [](double t) { return !std::isfinite(t); }), times.end());
    std::sort(times.begin(), times.end());
    std::vector<double> distinct;
    for (double t : times)
        if (distinct.empty() || t - distinct.back() > 1e-5) // float times of one frame differ by ~1e-6 s
            distinct.push_back(t);
    if (distinct.size() < 2)
        return std::nullopt;
    // Float times carry an absolute error (3.8e-6 s at 37 s), so the step from one pair of neighbours is
    // off by up to 1e-3 of itself, and extrapolated over thousands of frames that misses the grid. The
    // step is refined instead as the keys are walked in order: each key's frame index follows from the
    // step so far (it is at most a few frames past the previous key), and the step is then re-measured
    // over the whole distance to it, whose error shrinks as the distance grows.
    double step = distinct.back() - distinct.front();
    for (std::size_t i = 1; i < distinct.size(); ++i)
        step = std::min(step, distinct[i] - distinct[i - 1]);
    const double t0 = distinct.front();
    double steps = 0;
    for (std::size_t i = 1; i < distinct.size(); ++i) {
        const double k = (distinct[i] - t0) / step;
        const double whole = std::round(k);
        if (!(whole >= 1) || whole > 1e7 || std::abs(k - whole) > kKeyGridTolerance)
            return std::nullopt;
        step = (distinct[i] - t0) / whole;
        steps = whole;
    }
    const double span = distinct.back() - t0;
    if (!(span > 0) || !std::isfinite(steps / span))
        return std::nullopt;
    // A whole rate (24, 30 ...) only when the last key is where that rate puts it to within the float
    // precision of the times (a few units in the last place of a 32-bit float): float times make 24 come
    // out 23.99999 and 120 over 37 s 120.000004. A wider tolerance turned a BVH's Frame Time 0.008333
    // (120.0048 fps) into 120, and the frame count computed from that rate lost the last frame.
    const double floatUlp = std::ldexp(std::max(std::abs(t0), std::abs(distinct.back())), -23);
    const double whole = std::round(steps / span);
    if (whole > 0 && std::abs(span - steps / whole) <= 4 * floatUlp)
        return KeyGrid { whole, int(steps) };
    return KeyGrid { steps / span, int(steps) };
}

} // namespace ms::io
