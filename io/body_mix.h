#pragma once
// Body-part mixing: the upper body of one clip on the lower body of another, both on one skeleton.
// The hips (root translation and rotation) and the legs come from `lower`, the neck, head and arms
// from `upper`, and the spine chain between them turns from the one to the other joint by joint.

#include "io/clip.h"
#include "io/error.h"
#include "io/joint_map.h"

#include <vector>

namespace ms::io {

// Per joint (end sites included), how much of `upper` it takes: 0 for the hips, the legs and
// whatever sits above the hips (a reference root); 1 for the neck, the head, the arms and every other
// joint hanging off the torso; k / (n + 1) for the k-th of the n spine joints from the hips to the
// neck (1-based from the hips). An unmapped joint takes its nearest mapped ancestor's side. An
// Unsupported error when the map has no hips, no neck or head, or nothing between the hips and
// the neck (no spine to blend along).
Result<std::vector<double>> bodyMixWeights(const Skeleton& skeleton, const JointMap& map);

// Empty when `a` and `b` are the same skeleton (joint names, parents and end sites), else the
// sentence naming the first difference.
std::string compareSkeletons(const Skeleton& a, const Skeleton& b);

// The mixed clip: rotations slerped from `lower`'s to `upper`'s by each joint's weight (copied
// exactly at 0 and 1), translations likewise interpolated. Both clips must share the skeleton,
// the frame count and the frame time; the result has `lower`'s skeleton, rate and source.
// Clears sourceChannels.
Result<Clip> mixBodyParts(const Clip& upper, const Clip& lower, const JointMap& map);
// The same with the map detected on `lower`'s skeleton.
Result<Clip> mixBodyParts(const Clip& upper, const Clip& lower);

} // namespace ms::io
