#pragma once
// Skeletons written out in the tests: joints by name with their parent's name, and left/right pairs
// from one pattern, for the joint map and retargeting suites.

#include "io/clip.h"

#include <QTest>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace ms::test {

// Placeholders in a pair's name and parent name, replaced by the side's spelling:
//   %  Left / Right     ^  L / R     ~  left / right     ?  l / r
inline std::string sideName(std::string pattern, bool left)
{
    std::string out;
    for (char c : pattern) {
        switch (c) {
        case '%': out += left ? "Left" : "Right"; break;
        case '^': out += left ? "L" : "R"; break;
        case '~': out += left ? "left" : "right"; break;
        case '?': out += left ? "l" : "r"; break;
        default: out += c;
        }
    }
    return out;
}

class SkeletonBuilder
{
public:
    // `mirrorAxis`: the axis a right joint's offset is the left one's reflection across (0 = X).
    explicit SkeletonBuilder(int mirrorAxis = 0)
        : m_axis(mirrorAxis)
    { }

    // A joint below `parent` (empty for a root); the root gets position channels.
    SkeletonBuilder& add(const std::string& name, const std::string& parent, const Eigen::Vector3d& offset)
    {
        io::Joint j;
        j.name = name;
        j.parent = parent.empty() ? -1 : m_sk.find(parent);
        if (!parent.empty() && j.parent < 0)
            qFatal("SkeletonBuilder: no parent '%s' for '%s'", parent.c_str(), name.c_str());
        j.offset = offset;
        if (j.parent < 0)
            j.channels = { io::Channel::Xposition, io::Channel::Yposition, io::Channel::Zposition };
        for (io::Channel c : { io::Channel::Zrotation, io::Channel::Xrotation, io::Channel::Yrotation })
            j.channels.push_back(c);
        m_sk.joints.push_back(j);
        return *this;
    }
    // The same on both sides: `leftOffset` on the left, reflected on the right.
    SkeletonBuilder& pair(const std::string& name, const std::string& parent, const Eigen::Vector3d& leftOffset)
    {
        for (bool left : { true, false }) {
            Eigen::Vector3d o = leftOffset;
            if (!left)
                o[m_axis] = -o[m_axis];
            add(sideName(name, left), sideName(parent, left), o);
        }
        return *this;
    }
    // A BVH end site below `parent`.
    SkeletonBuilder& end(const std::string& parent, const Eigen::Vector3d& offset)
    {
        io::Joint j;
        j.parent = m_sk.find(parent);
        j.offset = offset;
        j.isEndSite = true;
        m_sk.joints.push_back(j);
        return *this;
    }
    SkeletonBuilder& pairEnd(const std::string& parent, const Eigen::Vector3d& leftOffset)
    {
        for (bool left : { true, false }) {
            Eigen::Vector3d o = leftOffset;
            if (!left)
                o[m_axis] = -o[m_axis];
            end(sideName(parent, left), o);
        }
        return *this;
    }
    io::Skeleton skeleton() const { return m_sk; }

private:
    io::Skeleton m_sk;
    int m_axis = 0;
};

// The 31-joint CMU skeleton of the cgspeed / Holden BVH conversions (CMU units, T-pose, facing +Z,
// the character's left on +X); without the hands (and the fingers below them) when asked.
inline io::Skeleton cmuSkeleton(bool withHands = true)
{
    SkeletonBuilder b;
    b.add("Hips", "", { 0, 17.0, 0 });
    b.pair("^HipJoint", "Hips", { 0.5, -0.3, 0.2 });
    b.pair("%UpLeg", "^HipJoint", { 0.86, -1.5, 0.64 });
    b.pair("%Leg", "%UpLeg", { 2.45, -6.73, 0 });
    b.pair("%Foot", "%Leg", { 2.56, -7.04, 0 });
    b.pair("%ToeBase", "%Foot", { 0.16, -0.43, 2.32 });
    b.pairEnd("%ToeBase", { 0, 0, 1.19 });
    b.add("LowerBack", "Hips", { 0, 0.3, -0.1 });
    b.add("Spine", "LowerBack", { 0.03, 2.04, -0.19 });
    b.add("Spine1", "Spine", { 0.06, 2.05, -0.04 });
    b.add("Neck", "Spine1", { 0, 0.2, 0 });
    b.add("Neck1", "Neck", { -0.05, 1.75, 0.17 });
    b.add("Head", "Neck1", { 0.10, 1.76, -0.12 });
    b.end("Head", { 0.04, 1.77, -0.06 });
    b.pair("%Shoulder", "Spine1", { 0.3, 0.2, 0 });
    b.pair("%Arm", "%Shoulder", { 3.36, 1.2, -0.31 });
    b.pair("%ForeArm", "%Arm", { 4.98, 0, 0 });
    if (withHands) {
        b.pair("%Hand", "%ForeArm", { 3.48, 0, 0 });
        b.pair("%FingerBase", "%Hand", { 0.2, 0, 0 });
        b.pair("^Fingers", "%FingerBase", { 0.72, 0, 0 });
        b.pairEnd("^Fingers", { 0.58, 0, 0 });
        b.pair("^Thumb", "%Hand", { 0.2, 0, 0.2 });
        b.pairEnd("^Thumb", { 0.5, 0, 0.5 });
    } else {
        b.pairEnd("%ForeArm", { 3.48, 0, 0 });
    }
    return b.skeleton();
}

// Mixamo's rig (cm, T-pose) with `prefix` ("mixamorig:", "mixamorig1:" or none) before every name,
// the fingers (four joints each) and the HeadTop_End / LeftToe_End leaf joints.
inline io::Skeleton mixamoSkeleton(const std::string& p)
{
    SkeletonBuilder b;
    b.add(p + "Hips", "", { 0, 100, 0 });
    b.add(p + "Spine", p + "Hips", { 0, 9, 1 });
    b.add(p + "Spine1", p + "Spine", { 0, 11, 0 });
    b.add(p + "Spine2", p + "Spine1", { 0, 12, 0 });
    b.add(p + "Neck", p + "Spine2", { 0, 14, -1 });
    b.add(p + "Head", p + "Neck", { 0, 9, 2 });
    b.add(p + "HeadTop_End", p + "Head", { 0, 18, 1 });
    b.pair(p + "%Shoulder", p + "Spine2", { 6, 11, 0 });
    b.pair(p + "%Arm", p + "%Shoulder", { 12, 0, 0 });
    b.pair(p + "%ForeArm", p + "%Arm", { 27, 0, 0 });
    b.pair(p + "%Hand", p + "%ForeArm", { 27, 0, 0 });
    const char* fingers[] = { "Thumb", "Index", "Middle", "Ring", "Pinky" };
    for (int k = 0; k < 5; ++k) {
        std::string parent = p + "%Hand";
        for (int n = 1; n <= 4; ++n) {
            const std::string name = p + "%Hand" + fingers[k] + std::to_string(n);
            b.pair(name, parent, n == 1 ? Eigen::Vector3d(k == 0 ? 3 : 9, -1, 3 - 1.5 * k) : Eigen::Vector3d(3, 0, 0));
            parent = name;
        }
    }
    b.pair(p + "%UpLeg", p + "Hips", { 9, -6, 0 });
    b.pair(p + "%Leg", p + "%UpLeg", { 0, -43, 0 });
    b.pair(p + "%Foot", p + "%Leg", { 0, -42, 0 });
    b.pair(p + "%ToeBase", p + "%Foot", { 0, -7, 12 });
    b.pair(p + "%Toe_End", p + "%ToeBase", { 0, 0, 8 });
    return b.skeleton();
}

// A smooth synthetic motion on `skeleton`: every joint (end sites aside) turns about its own axis by
// a few sines, the joints with position channels (the root) move forward by `rootStep` a frame with a
// bob; `rest` (per joint, may be empty) is the local
// rotation the motion is applied to.
inline io::Clip animate(const io::Skeleton& skeleton, int frames, double frameTime, double rootStep,
    const std::vector<Eigen::Quaterniond>& rest = {}, double amplitude = 0.5)
{
    io::Clip clip;
    clip.skeleton = skeleton;
    clip.frameTime = frameTime;
    clip.resetTransforms(frames);
    for (int f = 0; f < frames; ++f) {
        const double t = f * frameTime;
        for (int j = 0; j < skeleton.size(); ++j) {
            if (skeleton.joints[std::size_t(j)].isEndSite)
                continue;
            const Eigen::Vector3d axis
                = Eigen::Vector3d(std::sin(1.7 * j + 0.3), std::cos(0.9 * j + 1.1), std::sin(2.3 * j + 2.0))
                      .normalized();
            const double angle = amplitude * (std::sin(2.1 * t + 0.7 * j) + 0.4 * std::sin(5.3 * t + 1.3 * j));
            const Eigen::Quaterniond base = rest.empty() ? Eigen::Quaterniond::Identity() : rest[std::size_t(j)];
            clip.rotation(f, j) = (base * Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis))).normalized();
            const auto& channels = skeleton.joints[std::size_t(j)].channels;
            if (std::find(channels.begin(), channels.end(), io::Channel::Xposition) != channels.end())
                clip.translation(f, j) = skeleton.joints[std::size_t(j)].offset
                    + Eigen::Vector3d(
                        0.3 * rootStep * std::sin(1.3 * t), rootStep * 0.2 * std::sin(4.0 * t), rootStep * f);
        }
    }
    return clip;
}

} // namespace ms::test
