#include "io/retarget.h"

#include "io/kinematics.h"

#include <algorithm>
#include <cmath>

namespace ms::io {

namespace {

using Quat = Eigen::Quaterniond;
using Vec = Eigen::Vector3d;

struct WorldPose {
    std::vector<Quat> rotations;
    std::vector<Vec> positions;
};

WorldPose worldPose(const Skeleton& sk, const std::vector<Quat>& local, const std::vector<Vec>& translation)
{
    WorldPose w;
    w.rotations.resize(std::size_t(sk.size()));
    w.positions.resize(std::size_t(sk.size()));
    for (int j = 0; j < sk.size(); ++j) {
        const int p = sk.joints[std::size_t(j)].parent;
        const Quat pr = p >= 0 ? w.rotations[std::size_t(p)] : Quat::Identity();
        const Vec pp = p >= 0 ? w.positions[std::size_t(p)] : Vec::Zero();
        w.rotations[std::size_t(j)] = (pr * local[std::size_t(j)]).normalized();
        w.positions[std::size_t(j)] = pp + pr * translation[std::size_t(j)];
    }
    return w;
}

WorldPose referencePose(const RetargetRig& rig)
{
    return worldPose(rig.skeleton, rig.referenceRotations, rig.referenceTranslations);
}

Vec slotPosition(const RetargetRig& rig, const WorldPose& pose, BodySlot slot)
{
    return pose.positions[std::size_t(rig.map[slot])];
}

double legLengthOf(const RetargetRig& rig, const WorldPose& pose)
{
    double total = 0;
    for (auto [upper, lower, foot] :
        { std::array { BodySlot::LeftUpperLeg, BodySlot::LeftLowerLeg, BodySlot::LeftFoot },
            std::array { BodySlot::RightUpperLeg, BodySlot::RightLowerLeg, BodySlot::RightFoot } })
        total += (slotPosition(rig, pose, lower) - slotPosition(rig, pose, upper)).norm()
            + (slotPosition(rig, pose, foot) - slotPosition(rig, pose, lower)).norm();
    return total;
}

// The rotation taking the frame of (primary, secondary) onto that of (primary', secondary'); with a
// degenerate secondary, the shortest rotation taking primary onto primary'.
Quat alignFrames(const Vec& primary, const Vec& secondary, const Vec& primaryTo, const Vec& secondaryTo)
{
    const auto frame = [](const Vec& a, const Vec& b, Eigen::Matrix3d& m) {
        const Vec e1 = a.normalized();
        const Vec side = b - b.dot(e1) * e1;
        if (side.norm() < 1e-6 * std::max(1.0, b.norm()))
            return false;
        const Vec e2 = side.normalized();
        m.col(0) = e1;
        m.col(1) = e2;
        m.col(2) = e1.cross(e2);
        return true;
    };
    Eigen::Matrix3d from, to;
    if (frame(primary, secondary, from) && frame(primaryTo, secondaryTo, to))
        return Quat(Eigen::Matrix3d(to * from.transpose())).normalized();
    return Quat::FromTwoVectors(primary, primaryTo);
}

// The slot whose joint gives `slot`'s bone direction in both rigs: the next one down the chain that
// both have, at a distance from it in both.
std::optional<BodySlot> directionSlot(
    BodySlot slot, const RetargetRig& a, const WorldPose& pa, const RetargetRig& b, const WorldPose& pb)
{
    const double tiny = 1e-4 * std::max({ legLengthOf(a, pa), 1e-9 });
    const double tinyB = 1e-4 * std::max({ legLengthOf(b, pb), 1e-9 });
    for (std::optional<BodySlot> next = nextSlot(slot); next; next = nextSlot(*next)) {
        if (a.map[*next] < 0 || b.map[*next] < 0)
            continue;
        if ((slotPosition(a, pa, *next) - slotPosition(a, pa, slot)).norm() > tiny
            && (slotPosition(b, pb, *next) - slotPosition(b, pb, slot)).norm() > tinyB)
            return next;
    }
    return std::nullopt;
}

// Turns `target`'s reference pose, parents first, until each slot's bone points like `source`'s.
// The hips and the chest also match the line across the body (hip to hip, shoulder to shoulder), so
// the body faces the same way and its twist is that of the source.
void alignReference(RetargetRig& target, const RetargetRig& source)
{
    const WorldPose src = referencePose(source);
    const int chestSlotJoint = target.map[BodySlot::Chest] >= 0 && source.map[BodySlot::Chest] >= 0
        ? target.map[BodySlot::Chest]
        : target.map[BodySlot::Spine];
    for (int j = 0; j < target.skeleton.size(); ++j) {
        const std::optional<BodySlot> slot = target.map.slotOf(j);
        if (!slot || source.map[*slot] < 0)
            continue;
        const WorldPose tgt = referencePose(target);
        const std::optional<BodySlot> next = directionSlot(*slot, target, tgt, source, src);
        if (!next)
            continue;
        const Vec dirT = slotPosition(target, tgt, *next) - slotPosition(target, tgt, *slot);
        const Vec dirS = slotPosition(source, src, *next) - slotPosition(source, src, *slot);
        Vec acrossT = Vec::Zero(), acrossS = Vec::Zero();
        const auto across = [&](BodySlot left, BodySlot right) {
            acrossT = slotPosition(target, tgt, left) - slotPosition(target, tgt, right);
            acrossS = slotPosition(source, src, left) - slotPosition(source, src, right);
        };
        if (*slot == BodySlot::Hips)
            across(BodySlot::LeftUpperLeg, BodySlot::RightUpperLeg);
        else if (j == chestSlotJoint)
            across(BodySlot::LeftUpperArm, BodySlot::RightUpperArm);
        const Quat turn = alignFrames(dirT, acrossT, dirS, acrossS);
        const int p = target.skeleton.joints[std::size_t(j)].parent;
        const Quat parentWorld = p >= 0 ? tgt.rotations[std::size_t(p)] : Quat::Identity();
        target.referenceRotations[std::size_t(j)]
            = (parentWorld.conjugate() * turn * tgt.rotations[std::size_t(j)]).normalized();
    }
}

std::vector<Quat> slotWorldRotations(const RetargetRig& rig)
{
    const WorldPose pose = referencePose(rig);
    std::vector<Quat> out(kBodySlotCount, Quat::Identity());
    for (int s = 0; s < kBodySlotCount; ++s)
        if (rig.map.joints[std::size_t(s)] >= 0)
            out[std::size_t(s)] = pose.rotations[std::size_t(rig.map.joints[std::size_t(s)])];
    return out;
}

// The motion of `clip` (on `from`'s skeleton) on `to`'s skeleton; see the header for the rule.
Clip transfer(const Clip& clip, const RetargetRig& from, const std::vector<Quat>& fromRef, const RetargetRig& to,
    const std::vector<Quat>& toRef, double scale, const Clip* base)
{
    const Skeleton& sk = to.skeleton;
    const int J = sk.size();
    Clip out;
    out.skeleton = sk;
    out.frameTime = clip.frameTime;
    out.resetTransforms(clip.frameCount);
    if (base && (base->skeleton.size() != J || base->frameCount < clip.frameCount))
        base = nullptr;

    std::vector<int> slotOf(std::size_t(J), -1), sourceJoint(std::size_t(J), -1);
    std::vector<Quat> change(std::size_t(J), Quat::Identity()); // W_from_ref^-1 * W_to_ref per joint
    for (int s = 0; s < kBodySlotCount; ++s) {
        const int j = to.map.joints[std::size_t(s)];
        if (j < 0 || from.map.joints[std::size_t(s)] < 0)
            continue;
        slotOf[std::size_t(j)] = s;
        sourceJoint[std::size_t(j)] = from.map.joints[std::size_t(s)];
        change[std::size_t(j)] = fromRef[std::size_t(s)].conjugate() * toRef[std::size_t(s)];
    }
    const int hips = to.map[BodySlot::Hips];
    const int sourceHips = from.map[BodySlot::Hips];

    GlobalPose source;
    std::vector<Quat> world(static_cast<std::size_t>(J));
    std::vector<Vec> position(static_cast<std::size_t>(J));
    for (int f = 0; f < clip.frameCount; ++f) {
        forwardKinematics(clip, f, source);
        for (int j = 0; j < J; ++j) {
            const int p = sk.joints[std::size_t(j)].parent;
            const Quat parentWorld = p >= 0 ? world[std::size_t(p)] : Quat::Identity();
            const Vec parentPosition = p >= 0 ? position[std::size_t(p)] : Vec::Zero();
            Vec translation = base ? base->translation(f, j) : to.referenceTranslations[std::size_t(j)];
            Quat local = base ? base->rotation(f, j) : to.referenceRotations[std::size_t(j)];
            if (sourceJoint[std::size_t(j)] >= 0) {
                const Quat w = source.rotations[std::size_t(sourceJoint[std::size_t(j)])] * change[std::size_t(j)];
                local = parentWorld.conjugate() * w;
            }
            if (j == hips)
                translation
                    = parentWorld.conjugate() * (scale * source.positions[std::size_t(sourceHips)] - parentPosition);
            local.normalize();
            world[std::size_t(j)] = (parentWorld * local).normalized();
            position[std::size_t(j)] = parentPosition + parentWorld * translation;
            out.rotation(f, j) = local;
            out.translation(f, j) = translation;
        }
    }
    return out;
}

} // namespace

std::string restPoseProblem(const Skeleton& skeleton, const JointMap& map)
{
    RetargetRig rig;
    rig.skeleton = skeleton;
    rig.map = map;
    rig.referenceRotations.assign(std::size_t(skeleton.size()), Quat::Identity());
    for (const Joint& j : skeleton.joints)
        rig.referenceTranslations.push_back(j.offset);
    const WorldPose pose = referencePose(rig);
    const double legs = legLengthOf(rig, pose) / 2;
    if (!(legs > 0))
        return "its legs have no length";
    const Vec hips = slotPosition(rig, pose, BodySlot::Hips);
    for (BodySlot foot : { BodySlot::LeftFoot, BodySlot::RightFoot })
        if (slotPosition(rig, pose, foot).y() > hips.y() - 0.5 * legs)
            return "its feet are not below its hips";
    if ((slotPosition(rig, pose, BodySlot::LeftUpperLeg) - slotPosition(rig, pose, BodySlot::RightUpperLeg)).norm()
        < 0.05 * legs)
        return "its legs start at one point";
    if (slotPosition(rig, pose, BodySlot::Head).y() < hips.y() + 0.3 * legs)
        return "its head is not above its hips";
    const Vec up = (slotPosition(rig, pose, BodySlot::Head) - hips).normalized();
    for (auto [upper, hand] : { std::pair { BodySlot::LeftUpperArm, BodySlot::LeftHand },
             std::pair { BodySlot::RightUpperArm, BodySlot::RightHand } }) {
        const Vec arm = slotPosition(rig, pose, hand) - slotPosition(rig, pose, upper);
        if (arm.norm() < 1e-9 || std::abs(arm.normalized().dot(up)) > std::cos(30.0 * 3.14159265358979 / 180.0))
            return "its arms lie along its spine";
    }
    return {};
}

Result<RetargetRig> makeRig(const Clip& clip, const JointMap& map, int referenceFrame)
{
    if (const std::string verdict = checkJointMap(map, clip.skeleton); !verdict.empty())
        return makeError(Error::Kind::Unsupported, "the joint map does not fit the skeleton: " + verdict);
    RetargetRig rig;
    rig.skeleton = clip.skeleton;
    rig.map = map;
    const std::string problem = restPoseProblem(clip.skeleton, map);
    if (referenceFrame < 0 && problem.empty()) {
        rig.reference = "rest pose";
        rig.referenceRotations.assign(std::size_t(clip.skeleton.size()), Quat::Identity());
        for (const Joint& j : clip.skeleton.joints)
            rig.referenceTranslations.push_back(j.offset);
        return rig;
    }
    const int frame = std::max(referenceFrame, 0);
    if (frame >= clip.frameCount)
        return makeError(Error::Kind::Unsupported,
            "the rest pose cannot serve as the reference pose (" + (problem.empty() ? "not chosen" : problem)
                + ") and the clip has no frame " + std::to_string(frame) + " to use instead");
    rig.reference = "frame " + std::to_string(frame);
    for (int j = 0; j < clip.skeleton.size(); ++j) {
        rig.referenceRotations.push_back(clip.rotation(frame, j));
        rig.referenceTranslations.push_back(clip.translation(frame, j));
    }
    return rig;
}

Result<RetargetRig> makeRig(const Clip& clip)
{
    Result<JointMap> map = detectJointMap(clip.skeleton);
    if (!map)
        return map.error();
    return makeRig(clip, *map);
}

double legLength(const RetargetRig& rig)
{
    return legLengthOf(rig, referencePose(rig));
}

Retargeter::Retargeter(const RetargetRig& from, const RetargetRig& to)
    : m_from(from)
    , m_to(to)
{
    alignReference(m_to, m_from);
    const double fromLegs = legLength(m_from);
    m_scale = fromLegs > 0 ? legLength(m_to) / fromLegs : 1.0;
    m_fromRef = slotWorldRotations(m_from);
    m_toRef = slotWorldRotations(m_to);
}

Retargeter Retargeter::sameAxes(const RetargetRig& from, const RetargetRig& to)
{
    Retargeter r;
    r.m_from = from;
    r.m_to = to;
    r.m_fromRef.assign(kBodySlotCount, Quat::Identity());
    r.m_toRef = r.m_fromRef;
    return r;
}

Clip Retargeter::forward(const Clip& clip, const Clip* toBase) const
{
    return transfer(clip, m_from, m_fromRef, m_to, m_toRef, m_scale, toBase);
}

Clip Retargeter::backward(const Clip& clip, const Clip* fromBase) const
{
    return transfer(clip, m_to, m_toRef, m_from, m_fromRef, 1.0 / m_scale, fromBase);
}

} // namespace ms::io
