#pragma once
// Limits shared by the command line, the studio, project files and the clip readers and writers,
// written once so that a value one of them writes is accepted by the others (a seed shown in a
// result's name can be typed back, a clip that is written can be read).

namespace ms::limits {

// Seeds are non-negative and fit a Qt spin box (int). Sample k of a run uses seed + k, so the
// first seed of a run of n samples may be at most kMaxSeed - (n - 1).
inline constexpr long long kMaxSeed = 2147483647LL; // 2^31 - 1

// The shortest frame time of a clip, seconds: 10,000 frames per second is beyond any capture system
// (high-speed ones record 2,000), and a BVH's "Frame Time: 1e-300" made the rate 1e300. (The longest,
// 1 s, is io::kMaxFrameTime.)
inline constexpr double kMinFrameTime = 1e-4;

// The largest magnitude of any offset, position or angle a clip may hold (file units, degrees): 1e8 is
// 1,000 km in centimetres or 280,000 turns, which no motion holds. A 32-bit float (the stylizer's
// networks, glTF) keeps only 8 units of precision there and overflows at 3.4e38: a root at 1e39 came
// out of the stylizer as nan. Readers refuse such values and writers never write them
// (io::clipValueProblem in io/clip_values.h).
inline constexpr double kMaxClipValue = 1e8;

} // namespace ms::limits
