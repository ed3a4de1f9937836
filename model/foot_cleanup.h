#pragma once
// Foot-skate clean-up for generated motion on the model skeleton, and the skating measure.
//
// Clean-up, first with the whole body and then with the legs. Per foot, contact runs come from the model's predicted
// contact channels AND the features' position rule (height and speed thresholds); runs shorter than 3 frames are
// dropped and gaps shorter than 3 frames filled. The root first carries the body so that a planted foot does not slide
// (its horizontal step each frame is taken back by moving the root; both feet's steps averaged in double support) and
// no foot sinks below the floor: that changes no joint angle, so the pose, and with it the style, stays as generated.
// What is left (the two feet of a double support disagreeing) goes to the legs: each run locks the ankle at its
// position on the run's first frame (the run's mean height), blended in and out over 5 frames with a smoothstep, and an
// analytic two-bone IK (hip, knee, ankle) reaches the target; the ankle keeps its world orientation
// so the sole stays as it was. Eigen only.

#include "model/features.h"

#include "io/clip.h"

#include <array>
#include <vector>

namespace ms::model {

// How far a style may change a content's pace: a result travels at 0.6 to 1.6 times the content's
// speed along the content's own path. Dataset-2's slowest style walks at about 0.6 of the normal
// walk's pace (elderly, 65-74 against 112 cm/s) and its fastest at about 1.3 (active, 136-144).
inline constexpr std::array<double, 2> kPaceRange { 0.6, 1.6 };

// Per frame, per foot (left, right): is the foot planted.
struct FootContacts {
    std::vector<std::array<bool, 2>> planted;
};

// Contacts of a clip on the model skeleton from predicted contact probabilities (frames x 4:
// L ankle, L toe, R ankle, R toe; may be empty: position rule only) and the position rule.
FootContacts plantedFeet(
    const io::Clip& clip, const std::vector<std::array<float, 4>>& predicted, const ContactThresholds& thresholds = {});

// Contacts of a clip at any frame rate, by the position rule alone (io/foot_contact.h, the ankles
// found by name), with the same short-run filter: for clips that are not at the model's 30 fps.
FootContacts plantedByRule(const io::Clip& clip, double cmPerUnit);

// The hip (upper leg), knee and ankle joint of each leg, left then right. Joints between them (twist
// bones) are carried along.
using LegChains = std::array<std::array<int, 3>, 2>;
inline constexpr LegChains kModelLegs { { { 1, 2, 3 }, { 5, 6, 7 } } }; // the model skeleton's slots

// Locks planted feet in place, in place on `clip`: a clip on the model skeleton, or on any rig whose
// legs are given (a stylized result brought back onto the user's skeleton).
// contentSteps: the content's horizontal root step at each frame (clip units; frame f's step leads
// from f - 1 to f), which bounds how much the clean-up may change a travelling body's pace; without
// it a travelling body keeps its pace and only a standing one is held by its feet.
void cleanUpFeet(io::Clip& clip, const FootContacts& contacts, const LegChains& legs = kModelLegs,
    const std::vector<double>* contentSteps = nullptr);

// The two parts of cleanUpFeet. anchorRootToFeet moves the root only (horizontally against planted
// feet's slide, upwards where a foot sinks below the planted feet's floor, smoothed over 5 frames);
// lockPlantedAnkles then holds each planted ankle with the legs' IK.
void anchorRootToFeet(io::Clip& clip, const FootContacts& contacts, const LegChains& legs = kModelLegs,
    const std::vector<double>* contentSteps = nullptr);
void lockPlantedAnkles(io::Clip& clip, const FootContacts& contacts, const LegChains& legs = kModelLegs);

// Mean horizontal speed (cm/s) of the ankle and toe joints over the frames where the features'
// contact rule says they touch the ground; 0 when they never do. `clip` on the model skeleton
// (matched by name), any frame rate.
Result<double> footSkating(const io::Clip& clip, const ContactThresholds& thresholds = {});

} // namespace ms::model
