// Measures of a stylized clip against its content: see model/motion_measures.h.

#include "model/motion_measures.h"

#include "io/kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ms::model {

HandPeaks handPeakHeights(const JointTrack& track)
{
    HandPeaks peaks;
    if (track.frames == 0)
        return peaks;
    double floor = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : track.positions)
        floor = std::min(floor, p.y());
    double left = -std::numeric_limits<double>::infinity(), right = left;
    for (int f = 0; f < track.frames; ++f) {
        left = std::max(left, track.position(f, kLeftHandSlot).y());
        right = std::max(right, track.position(f, kRightHandSlot).y());
    }
    peaks.left = left - floor;
    peaks.right = right - floor;
    return peaks;
}

GroundPath hipsGroundPath(const io::Clip& clip)
{
    GroundPath path;
    if (clip.frameCount <= 0 || clip.skeleton.size() == 0)
        return path;
    std::vector<int> children(std::size_t(clip.skeleton.size()), 0);
    for (const io::Joint& j : clip.skeleton.joints)
        if (j.parent >= 0 && !j.isEndSite)
            ++children[std::size_t(j.parent)];
    int hips = 0;
    for (int j = 0; j < clip.skeleton.size(); ++j)
        if (children[std::size_t(j)] >= 2) {
            hips = j;
            break;
        }
    const double scale = io::clipUnit(clip, io::standingHeight(clip)).metresPerUnit;
    path.fps = clip.frameTime > 0 ? 1.0 / clip.frameTime : kModelFps;
    path.xz.reserve(std::size_t(clip.frameCount));
    io::GlobalPose pose;
    for (int f = 0; f < clip.frameCount; ++f) {
        io::forwardKinematics(clip, f, pose);
        const Eigen::Vector3d& p = pose.positions[std::size_t(hips)];
        path.xz.emplace_back(p.x() * scale, p.z() * scale);
    }
    return path;
}

std::vector<std::optional<double>> travelHeadings(const GroundPath& path, double minSpeed)
{
    std::vector<std::optional<double>> out;
    if (path.fps <= 0)
        return out;
    for (int s = 0;; ++s) {
        const std::size_t a = std::size_t(std::lround(s * path.fps)), b = std::size_t(std::lround((s + 1) * path.fps));
        if (b >= path.xz.size())
            break;
        const Eigen::Vector2d d = path.xz[b] - path.xz[a];
        if (d.norm() < minSpeed)
            out.push_back(std::nullopt);
        else
            out.push_back(std::atan2(d.x(), d.y()));
    }
    return out;
}

HeadingDeviation maxHeadingDeviation(const GroundPath& content, const GroundPath& result, double minSpeed)
{
    const std::vector<std::optional<double>> want = travelHeadings(content, minSpeed);
    // The result's heading wherever it moves at all: a slow but well-aimed result keeps the path.
    const std::vector<std::optional<double>> got = travelHeadings(result, 1e-9);
    HeadingDeviation out;
    for (std::size_t s = 0; s < want.size() && s < got.size(); ++s) {
        if (!want[s])
            continue;
        double deg = 180;
        if (got[s]) {
            const double d = std::remainder(*got[s] - *want[s], 2 * M_PI);
            deg = std::abs(d) * 180 / M_PI;
        }
        ++out.seconds;
        if (deg > out.maxDegrees || out.worstSecond < 0) {
            out.maxDegrees = deg;
            out.worstSecond = int(s);
        }
    }
    return out;
}

double pathLength(const GroundPath& path)
{
    double sum = 0;
    for (std::size_t i = 1; i < path.xz.size(); ++i)
        sum += (path.xz[i] - path.xz[i - 1]).norm();
    return sum;
}

std::optional<double> pathLengthRatio(const GroundPath& content, const GroundPath& result)
{
    const double c = pathLength(content);
    if (c < 0.01)
        return std::nullopt;
    return pathLength(result) / c;
}

} // namespace ms::model
