#pragma once
// Foot-skate clean-up for generated motion on the model skeleton, and the skating measure.
//
// Clean-up: per foot, contact runs come from the model's predicted contact channels AND the
// features' position rule (height and speed thresholds); runs shorter than 3 frames are dropped and
// gaps shorter than 3 frames filled. Each run locks the ankle at its position on the run's first
// frame (the run's mean height), blended in and out over 5 frames with a smoothstep, and an
// analytic two-bone IK (hip, knee, ankle) reaches the target; the ankle keeps its world orientation
// so the sole stays as it was. Eigen only.

#include "model/features.h"

#include "io/clip.h"

#include <array>
#include <vector>

namespace ms::model {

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
void cleanUpFeet(io::Clip& clip, const FootContacts& contacts, const LegChains& legs = kModelLegs);

// Mean horizontal speed (cm/s) of the ankle and toe joints over the frames where the features'
// contact rule says they touch the ground; 0 when they never do. `clip` on the model skeleton
// (matched by name), any frame rate.
Result<double> footSkating(const io::Clip& clip, const ContactThresholds& thresholds = {});

} // namespace ms::model
