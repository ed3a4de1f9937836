#pragma once
// Operations on whole clips: forward kinematics, resampling, mirroring, height and unit guesses.

#include "io/clip.h"
#include "io/error.h"

#include <string>
#include <vector>

namespace ms::io {

struct GlobalPose {
    std::vector<Eigen::Quaterniond> rotations; // per joint, world frame
    std::vector<Eigen::Vector3d> positions; // per joint, world frame, file units
};

// World rotations and positions of every joint (end sites included) at one frame, in one loop
// over the parent-before-child order.
void forwardKinematics(const Clip& clip, int frame, GlobalPose& out);
GlobalPose forwardKinematics(const Clip& clip, int frame);

// The clip resampled to `fps` frames per second over the same duration: slerp for rotations, lerp
// for translations. Clears sourceChannels. fps must be > 0 and the result within kMaxClipTransforms
// (resampleWithinLimits checks both). The last frame is kept when the duration is a whole number of
// new frames up to 5% of a frame, which a rounded Frame Time (0.0333333) needs.
Clip resample(const Clip& clip, double fps);

// The clip sampled at `fps` for exactly `frames` frames from its start, holding its last pose past its
// end: a round trip through another rate comes back with the frame count it started with.
Clip resampleToFrames(const Clip& clip, double fps, int frames);

// How many frames resample(clip, fps) makes, as a double (it may be far beyond int), without
// allocating anything.
double resampledFrameCount(const Clip& clip, double fps);

// resample() when fps is positive and finite and the result has at most kMaxClipTransforms local
// transforms; otherwise an Error saying how many frames that would be.
Result<Clip> resampleWithinLimits(const Clip& clip, double fps);

// Left/right partner of each joint by name (Left/Right, L/R, _l/_r, .L/.R ...); itself when none.
std::vector<int> mirrorPairs(const Skeleton& skeleton);

// The reflection axis that best maps the skeleton's left rest offsets onto its right ones (X for
// CMU), found from the pairs; X when there are no pairs.
Axis mirrorAxis(const Skeleton& skeleton);

// The clip mirrored left to right across mirrorAxis(): joint j takes its partner's rotations,
// translations and rest offset, reflected. World positions come out exactly reflected for any rig;
// a symmetric rig keeps its offsets. Clears sourceChannels.
Clip mirror(const Clip& clip);

enum class LengthUnit { Metre, Centimetre, Inch, CmuUnit, Unknown };
std::string_view toString(LengthUnit unit);
double metresPerUnit(LengthUnit unit); // 1 for Unknown

// Standing height: the largest per-frame max y - min y over all joints (Y up), file units. It
// depends on the motion (a crouching clip reads shorter); skeletonHeight() does not.
double standingHeight(const Clip& clip);

// The height of the skeleton itself, file units: leg length plus spine-to-head length, from the rest
// offsets alone, so every clip of one skeleton gets the same figure. At the first joint with several
// children (the hips), the legs are the children that pair up by name (Left/Right, L/R ...; see
// mirrorPairs) and the leg length is the longest chain of offsets below one of them; the spine is the
// child without a partner, followed down through unpaired children (past the paired shoulders) to
// its end. 0 when the skeleton has no such pair of legs.
double skeletonHeight(const Skeleton& skeleton);

// Unit from the standing height of a human: 1.2-2.2 m, 120-220 cm, 47-87 in, 20-40 CMU units.
LengthUnit guessUnit(double standingHeight);

// The unit of a clip's lengths: the one its file declares (Clip::declaredMetresPerUnit, e.g. an FBX
// UnitScaleFactor) when there is one, whatever the height; otherwise guessed from `height` (file units).
// A declared unit that is none of LengthUnit's keeps unit == Unknown with its metresPerUnit.
struct ClipUnit {
    LengthUnit unit = LengthUnit::Unknown;
    double metresPerUnit = 1.0; // 1 when unknown
    bool declared = false;
};
ClipUnit clipUnit(const Clip& clip, double height);

} // namespace ms::io
