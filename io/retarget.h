#pragma once
// Motion from one humanoid skeleton onto another, through the body slots of io/joint_map.h.
//
// Each rig has a reference pose: its rest pose when that is a human pose (CMU and Mixamo rest in a
// T-pose), else a frame of its own motion (Bandai-Namco's rest pose is a straight line). The target's
// reference is first turned bone by bone until every bone points where the source's does, so a T-pose
// rig and an A-pose rig meet in one pose. Then every frame, each slot's world rotation is the
// source's change from its reference applied to the target's reference:
//     W_target(f) = W_source(f) * W_source_ref^-1 * W_target_ref
// which carries bone directions and the twist about them; the hips' world position is the source's
// scaled by the ratio of leg lengths (which also converts units). Joints without a slot (fingers,
// extra spine joints, props) keep their own animation when the caller passes it, else their reference
// pose. Backward undoes forward exactly for every slot both rigs have.

#include "io/clip.h"
#include "io/error.h"
#include "io/joint_map.h"

#include <string>
#include <vector>

namespace ms::io {

struct RetargetRig {
    Skeleton skeleton;
    JointMap map;
    std::vector<Eigen::Quaterniond> referenceRotations; // local, per joint
    std::vector<Eigen::Vector3d> referenceTranslations; // local, per joint
    std::string reference; // "rest pose" or "frame N", for messages
};

// Empty when the rest pose (zero rotations, offsets as translations) is a usable human pose: legs
// below the hips and apart, head above them, arms not along the spine; else what is wrong with it.
std::string restPoseProblem(const Skeleton& skeleton, const JointMap& map);

// The rig of a clip's skeleton with `map`: the rest pose as reference when usable, else frame
// `referenceFrame` (0 unless given), which must exist.
Result<RetargetRig> makeRig(const Clip& clip, const JointMap& map, int referenceFrame = -1);
// The same with the map detected by detectJointMap (its error names the missing slots).
Result<RetargetRig> makeRig(const Clip& clip);

// Total length of both legs (hip to knee to ankle) in the reference pose, file units.
double legLength(const RetargetRig& rig);

class Retargeter
{
public:
    // Aligns `to`'s reference pose with `from`'s. The slots `from` lacks keep `to`'s reference.
    Retargeter(const RetargetRig& from, const RetargetRig& to);
    // For two rigs of one family whose slot joints share their axes (the model skeleton and a
    // Bandai-Namco file): world rotations pass unchanged and the root is not scaled.
    static Retargeter sameAxes(const RetargetRig& from, const RetargetRig& to);

    // A clip on from's skeleton moved onto to's: same frame count and rate, root scaled by scale().
    // `toBase` (to's skeleton, at least as many frames) animates the joints without a slot in `from`.
    Clip forward(const Clip& clip, const Clip* toBase = nullptr) const;
    // A clip on to's skeleton moved back onto from's; `fromBase` animates the joints without a slot
    // in `to` (the user's original clip, for fingers and props).
    Clip backward(const Clip& clip, const Clip* fromBase = nullptr) const;

    double scale() const { return m_scale; } // to's leg length / from's
    const RetargetRig& from() const { return m_from; }
    const RetargetRig& to() const { return m_to; } // with the aligned reference pose

    Retargeter() = default; // no rigs: assign one before use

private:
    RetargetRig m_from, m_to;
    double m_scale = 1.0;
    // World rotation of each slot in each reference pose (identity for unmapped slots).
    std::vector<Eigen::Quaterniond> m_fromRef, m_toRef;
};

} // namespace ms::io
