#include "render/motion_analysis.h"

#include "io/kinematics.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace ms::render {

namespace {

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

} // namespace

double yawOf(const Eigen::Quaterniond& q)
{
    // Twist about Y: (w, 0, y, 0) normalised; its angle is 2 atan2(y, w).
    if (std::abs(q.w()) < 1e-12 && std::abs(q.y()) < 1e-12)
        return 0.0;
    return 2.0 * std::atan2(q.y(), q.w());
}

void makeInPlace(std::vector<Eigen::Vector3d>& positions, int centreJoint, double yaw)
{
    if (centreJoint < 0 || std::size_t(centreJoint) >= positions.size())
        return;
    const Eigen::Vector3d root = positions[std::size_t(centreJoint)];
    const double c = std::cos(-yaw), s = std::sin(-yaw);
    for (Eigen::Vector3d& p : positions) {
        const double x = p.x() - root.x(), z = p.z() - root.z();
        // Rotation about +Y by -yaw.
        p.x() = c * x + s * z;
        p.z() = -s * x + c * z;
    }
}

ClipAnalysis analyseClip(const SkeletonGeometry& geometry)
{
    ClipAnalysis out;
    const io::Clip& clip = geometry.clip();
    const int frames = clip.frameCount;
    if (frames <= 0)
        return out;

    // Foot joints among the drawn ones: names with foot/ankle (ankle) or toe (toe), on a known side.
    const std::vector<int>& drawn = geometry.drawnJoints();
    for (std::size_t i = 0; i < drawn.size(); ++i) {
        const BodySide side = geometry.jointSides()[i];
        if (side == BodySide::Centre)
            continue;
        const std::string name = lower(clip.skeleton.joints[std::size_t(drawn[i])].name);
        const bool toe = name.find("toe") != std::string::npos;
        const bool ankle = !toe && (name.find("foot") != std::string::npos || name.find("ankle") != std::string::npos);
        if (!toe && !ankle)
            continue;
        FootTrack t;
        t.joint = drawn[i];
        t.side = side;
        t.toe = toe;
        t.contact.assign(std::size_t(frames), false);
        out.feet.push_back(std::move(t));
    }

    std::vector<std::vector<Eigen::Vector3d>> footPos(
        out.feet.size(), std::vector<Eigen::Vector3d>(std::size_t(frames)));
    out.rootPath.resize(std::size_t(frames));
    std::vector<Eigen::Vector3d> positions;
    io::GlobalPose scratch;
    const int centre = geometry.centreJoint();
    for (int f = 0; f < frames; ++f) {
        geometry.jointPositions(f, positions, scratch);
        if (std::size_t(centre) < positions.size())
            out.rootPath[std::size_t(f)] = positions[std::size_t(centre)];
        for (std::size_t k = 0; k < out.feet.size(); ++k)
            footPos[k][std::size_t(f)] = positions[std::size_t(out.feet[k].joint)];
    }

    out.leftContact.assign(std::size_t(frames), false);
    out.rightContact.assign(std::size_t(frames), false);
    const double dt = clip.frameTime > 0 ? clip.frameTime : 1.0 / 30.0;
    for (std::size_t k = 0; k < out.feet.size(); ++k) {
        FootTrack& t = out.feet[k];
        const double maxHeight = t.toe ? kToeContactHeight : kAnkleContactHeight;
        for (int f = 0; f < frames; ++f) {
            const int a = std::max(0, f - 1), b = std::min(frames - 1, f + 1);
            const double speed
                = b > a ? (footPos[k][std::size_t(b)] - footPos[k][std::size_t(a)]).norm() / ((b - a) * dt) : 0.0;
            const bool c = footPos[k][std::size_t(f)].y() < maxHeight && speed < kContactSpeed;
            t.contact[std::size_t(f)] = c;
            if (c)
                (t.side == BodySide::Left ? out.leftContact : out.rightContact)[std::size_t(f)] = true;
        }
    }
    return out;
}

} // namespace ms::render
