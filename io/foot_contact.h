#pragma once
// The one foot-contact rule, shared by the stylizer's pose features (model/features) and the studio's
// contact markers (render/, widgets/).
//
// A foot joint (ankle or toe) touches the floor at a frame when
//   - its height above the floor is below 16.4 cm for an ankle, 10.9 cm for a toe, and
//   - its squared displacement to the next frame, in cm per 1/30 s, is below 1.50 cm^2 (a forward
//     difference; about 0.37 m/s).
// These are GenMoStyle's thresholds (3.0 and 2.0 CMU units, 0.05 CMU units^2 per frame at 30 fps)
// scaled by 5.47 cm per CMU unit; the shipped networks were trained on contacts defined so. Clips in
// other units or at other rates are converted to these units first (footContacts()), so that a
// 30 fps clip in centimetres gives exactly the values of footInContact().

#include "io/body_side.h"
#include "io/clip.h"

#include <Eigen/Core>

#include <vector>

namespace ms::io {

enum class FootJoint { Ankle, Toe };

struct FootContactRule {
    double speedSquared = 1.50; // cm^2 per (1/30 s)^2
    double ankleHeight = 16.4; // cm above the floor
    double toeHeight = 10.9; // cm above the floor
};

// The frame rate the speed threshold is stated at.
inline constexpr double kFootContactFps = 30.0;

// The rule at one frame, in its own units: positions in cm with the floor at y = 0, `next` one
// 1/30 s frame later.
inline bool footInContact(
    const Eigen::Vector3d& here, const Eigen::Vector3d& next, FootJoint joint, const FootContactRule& rule = {})
{
    const double maxHeight = joint == FootJoint::Ankle ? rule.ankleHeight : rule.toeHeight;
    return (next - here).squaredNorm() < rule.speedSquared && here.y() < maxHeight;
}

// A foot joint found by name and its contact flags, one per frame.
struct FootTrack {
    int joint = -1;
    NameSide side = NameSide::Left;
    FootJoint kind = FootJoint::Ankle;
    std::vector<bool> contact;
};

struct FootContacts {
    std::vector<FootTrack> feet; // ankles (foot, ankle) and toes of both sides, by name
    std::vector<bool> left, right; // per frame: any joint of that side in contact
};

// The ankle and toe joints of a skeleton: joints (not end sites) whose name marks a side and says
// toe (a toe) or foot/ankle (an ankle).
std::vector<FootTrack> findFeet(const Skeleton& skeleton);

// The rule over a whole clip. `cmPerUnit` converts the file's lengths to centimetres; the floor is the
// lowest joint over the clip; the speed at the last frame is that of the frame before it.
FootContacts footContacts(const Clip& clip, double cmPerUnit, const FootContactRule& rule = {});

// How far planted feet slide: the mean horizontal speed (cm/s) of the foot joints over the frames
// where the rule says they touch the floor; 0 when they never do.
double footSkating(const Clip& clip, double cmPerUnit, const FootContactRule& rule = {});

} // namespace ms::io
