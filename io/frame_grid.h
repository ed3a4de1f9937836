#pragma once
// The frame grid of an animation whose file holds only key times (glTF and Collada have no frame rate;
// ASE and X files count 4,800 ticks a second): the rate the keys were sampled at and how many frames
// they span. Float key times blur the grid, and a rate rounded to a whole number (120 for a BVH's
// 0.008333 s, which is 120.0048 fps) loses the last frame of the span, so both are found together.

#include <optional>
#include <vector>

namespace ms::io {

// How far, in frames, a key may sit from the grid and still be on it.
inline constexpr double kKeyGridTolerance = 0.05;

struct KeyGrid {
    double fps = 0; // frames per second, > 0
    int steps = 0; // frames from the first key to the last (the clip has steps + 1 frames)
};

// The grid all the key times (seconds, any order, repeats allowed) sit on; nullopt when they are not on
// a regular grid, fewer than two distinct times are given, or the span passes 10 million frames.
std::optional<KeyGrid> inferFrameGrid(std::vector<double> times);

} // namespace ms::io
