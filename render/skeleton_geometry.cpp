#include "render/skeleton_geometry.h"

#include "io/body_side.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace ms::render {

namespace {

using io::NameSide;
using io::sideOfName;

// Joint spheres are a little thicker than the bones so that joints read as joints.
constexpr double kJointScale = 1.06;
// Radius of the sphere drawn for a head joint without a drawn bone above it (metres).
constexpr double kHeadRadius = 0.085;
// Clips whose lowest point is further than this from y = 0 are moved onto the floor (metres).
constexpr double kFloorTolerance = 0.10;
// Forward kinematics over at most this many frames when analysing a clip.
constexpr int kMaxAnalysedFrames = 1200;

} // namespace

SkeletonGeometry::SkeletonGeometry(std::shared_ptr<const io::Clip> clip)
    : m_clip(std::move(clip))
{
    const io::Clip& c = *m_clip;
    const io::Skeleton& sk = c.skeleton;
    const int J = sk.size();
    if (c.frameCount <= 0 || J == 0)
        return;

    // The unit the file declares (an FBX UnitScaleFactor), else one guessed from the standing height;
    // an unrecognised height without a declared unit is normalised to a human's.
    const double height = io::standingHeight(c);
    const io::ClipUnit unit = io::clipUnit(c, height);
    m_scale.unit = unit.unit;
    m_scale.metresPerUnit = unit.metresPerUnit;
    if (!unit.declared && m_scale.unit == io::LengthUnit::Unknown && height > 1e-9)
        m_scale.metresPerUnit = kNormalisedHeight / height;
    const double s = m_scale.metresPerUnit;
    m_scale.standingHeight = height * s;

    std::vector<int> childCount(std::size_t(J), 0);
    for (const io::Joint& joint : sk.joints)
        if (joint.parent >= 0)
            ++childCount[std::size_t(joint.parent)];

    // Link lengths and the lowest point over a sample of frames.
    const int step = std::max(1, c.frameCount / kMaxAnalysedFrames);
    std::vector<double> maxLength(std::size_t(J), 0.0);
    double lowest = INFINITY;
    io::GlobalPose pose;
    for (int f = 0; f < c.frameCount; f += step) {
        io::forwardKinematics(c, f, pose);
        for (int j = 0; j < J; ++j) {
            lowest = std::min(lowest, pose.positions[std::size_t(j)].y() * s);
            const int p = sk.joints[std::size_t(j)].parent;
            if (p >= 0) {
                const double len = (pose.positions[std::size_t(j)] - pose.positions[std::size_t(p)]).norm() * s;
                maxLength[std::size_t(j)] = std::max(maxLength[std::size_t(j)], len);
            }
        }
    }
    if (std::isfinite(lowest) && std::abs(lowest) > kFloorTolerance)
        m_scale.floorOffset = -lowest;

    // A joint whose local transform never changes, and one whose translation moves (a free "second root").
    auto isStatic = [&](int j) {
        for (int f = 1; f < c.frameCount; ++f) {
            if ((c.translation(f, j) - c.translation(0, j)).norm() * s > 1e-5
                || c.rotation(f, j).angularDistance(c.rotation(0, j)) > 1e-5)
                return false;
        }
        return true;
    };
    auto hasMovingTranslation = [&](int j) {
        for (int f = 1; f < c.frameCount; ++f)
            if ((c.translation(f, j) - c.translation(0, j)).norm() * s > 0.05 * m_scale.standingHeight)
                return true;
        return false;
    };

    // Sides for tinting: a joint without a side marker (an end site, a finger) takes its parent's.
    std::vector<BodySide> side(std::size_t(J), BodySide::Centre);
    for (int j = 0; j < J; ++j) {
        const NameSide named = sideOfName(sk.joints[std::size_t(j)].name);
        const int p = sk.joints[std::size_t(j)].parent;
        side[std::size_t(j)] = named == NameSide::Left ? BodySide::Left
            : named == NameSide::Right                 ? BodySide::Right
            : p >= 0                                   ? side[std::size_t(p)]
                                                       : BodySide::Centre;
    }

    // Joints joined by zero-length links always coincide (CMU's Hips, LHipJoint, RHipJoint, LowerBack):
    // they share one sphere, placed at the first of them.
    std::vector<int> rep(static_cast<std::size_t>(J));
    for (int j = 0; j < J; ++j) {
        const int p = sk.joints[std::size_t(j)].parent;
        rep[std::size_t(j)] = p >= 0 && maxLength[std::size_t(j)] < 1e-3 ? rep[std::size_t(p)] : j;
    }

    io::forwardKinematics(c, 0, pose);
    std::vector<double> jointRadius(std::size_t(J), 0.0);
    for (int j = 0; j < J; ++j) {
        const int p = sk.joints[std::size_t(j)].parent;
        if (p < 0)
            continue;
        const double restLength = (pose.positions[std::size_t(j)] - pose.positions[std::size_t(p)]).norm() * s;
        if (maxLength[std::size_t(j)] < 1e-3)
            continue; // zero-length link (CMU's LHipJoint, LowerBack, thumbs ...)
        const bool referenceLink = sk.joints[std::size_t(p)].parent < 0 && childCount[std::size_t(p)] == 1
            && childCount[std::size_t(j)] > 0 && (isStatic(p) || hasMovingTranslation(j));
        if (referenceLink) {
            m_centreJoint = j; // the hips below a reference root
            continue;
        }
        if (restLength > 1.5 * m_scale.standingHeight && m_scale.standingHeight > 0)
            continue; // nothing in a human is longer than the human
        const double radius = std::min(kMaxBoneRadius, 0.5 * std::max(restLength, maxLength[std::size_t(j)]));
        m_bones.push_back({ p, j, radius, side[std::size_t(j)] });
        double& childRadius = jointRadius[std::size_t(rep[std::size_t(j)])];
        double& parentRadius = jointRadius[std::size_t(rep[std::size_t(p)])];
        childRadius = std::max(childRadius, radius);
        parentRadius = std::max(parentRadius, radius);
    }
    // A head joint that ends its chain (Bandai-Namco's head end site has zero length) gets a head-sized
    // sphere, so the figure does not look headless.
    std::vector<bool> hasDrawnChild(std::size_t(J), false);
    for (const Bone& bone : m_bones)
        hasDrawnChild[std::size_t(rep[std::size_t(bone.parent)])] = true;
    for (int j = 0; j < J; ++j) {
        std::string low = sk.joints[std::size_t(j)].name;
        std::transform(low.begin(), low.end(), low.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
        if (jointRadius[std::size_t(j)] > 0 && !hasDrawnChild[std::size_t(j)] && low.find("head") != std::string::npos)
            jointRadius[std::size_t(j)] = kHeadRadius / kJointScale;
    }
    for (int j = 0; j < J; ++j) {
        if (jointRadius[std::size_t(j)] > 0) {
            m_drawnJoints.push_back(j);
            m_jointRadii.push_back(jointRadius[std::size_t(j)] * kJointScale);
            m_jointSides.push_back(side[std::size_t(j)]);
        }
    }

    const std::vector<int> pairs = io::mirrorPairs(sk);
    for (int j = 0; j < J; ++j) {
        const int k = pairs[std::size_t(j)];
        const NameSide sj = sideOfName(sk.joints[std::size_t(j)].name),
                       sk2 = sideOfName(sk.joints[std::size_t(k)].name);
        if (k > j && sj != sk2) {
            const bool jLeft = sj == NameSide::Left || sk2 == NameSide::Right;
            m_sidePairs.emplace_back(jLeft ? j : k, jLeft ? k : j);
        }
    }
}

void SkeletonGeometry::jointPositions(int frame, std::vector<Eigen::Vector3d>& out, io::GlobalPose& scratch) const
{
    const io::Clip& c = *m_clip;
    if (c.frameCount <= 0) {
        out.clear();
        return;
    }
    io::forwardKinematics(c, std::clamp(frame, 0, c.frameCount - 1), scratch);
    out.resize(scratch.positions.size());
    const Eigen::Vector3d lift(0.0, m_scale.floorOffset, 0.0);
    for (std::size_t j = 0; j < out.size(); ++j)
        out[j] = scratch.positions[j] * m_scale.metresPerUnit + lift;
}

Eigen::Vector3d SkeletonGeometry::leftAxis(const std::vector<Eigen::Vector3d>& positions) const
{
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& [left, right] : m_sidePairs)
        if (std::size_t(std::max(left, right)) < positions.size())
            sum += positions[std::size_t(left)] - positions[std::size_t(right)];
    sum.y() = 0.0;
    if (sum.norm() < 1e-6)
        return Eigen::Vector3d::UnitX();
    return sum.normalized();
}

} // namespace ms::render
