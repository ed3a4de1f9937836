#include "render/motion_analysis.h"

#include "io/kinematics.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace ms::render {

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
    out.rootPath.resize(std::size_t(frames));
    std::vector<Eigen::Vector3d> positions;
    io::GlobalPose scratch;
    const std::size_t centre = std::size_t(geometry.centreJoint());
    for (int f = 0; f < frames; ++f) {
        geometry.jointPositions(f, positions, scratch);
        if (centre < positions.size())
            out.rootPath[std::size_t(f)] = positions[centre];
        for (int j : geometry.drawnJoints())
            out.motionBounds.extend(positions[std::size_t(j)]);
    }
    out.contacts = io::footContacts(clip, 100.0 * geometry.scale().metresPerUnit);
    return out;
}

} // namespace ms::render
