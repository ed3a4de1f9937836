#pragma once
// A generated clip on the Bandai-Namco skeleton, for benchmarks and tests that must run without
// data files: joint_Root above the 21 body joints, smooth pseudo-random joint motion, a walk that
// turns (through world -Z, the heading wrap, at the default start) and, when rootMoves, a moving
// joint_Root as in dataset-1. 30 fps, centimetres.

#include "io/clip.h"

namespace ms::model {

io::Clip syntheticBandaiClip(int frames, double turnPerFrame = 0.01, bool rootMoves = false, unsigned seed = 7);

} // namespace ms::model
