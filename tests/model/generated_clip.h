#pragma once
// A generated Bandai-like clip for the model tests (no data files needed).

#include "model/features.h"
#include "model/synthetic_clip.h"

#include "io/clip.h"

namespace {

using namespace ms;
using namespace ms::model;

// See model/synthetic_clip.h.
inline io::Clip generatedClip(int frames, double turnPerFrame, bool rootMoves, unsigned seed = 7)
{
    return syntheticBandaiClip(frames, turnPerFrame, rootMoves, seed);
}

} // namespace
