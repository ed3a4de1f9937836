#include "io/kinematics.h"

#include "io/body_side.h"
#include "io/limits.h"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace ms::io {

void forwardKinematics(const Clip& clip, int frame, GlobalPose& out)
{
    const Skeleton& sk = clip.skeleton;
    out.rotations.resize(sk.joints.size());
    out.positions.resize(sk.joints.size());
    for (int j = 0; j < sk.size(); ++j) {
        const int p = sk.joints[j].parent;
        assert(p < j && "parents come before children (Skeleton::validate)");
        const Eigen::Quaterniond& q = clip.rotation(frame, j);
        const Eigen::Vector3d& t = clip.translation(frame, j);
        if (p < 0) {
            out.rotations[j] = q;
            out.positions[j] = t;
        } else {
            out.rotations[j] = out.rotations[p] * q;
            out.positions[j] = out.positions[p] + out.rotations[p] * t;
        }
    }
}

GlobalPose forwardKinematics(const Clip& clip, int frame)
{
    GlobalPose pose;
    forwardKinematics(clip, frame, pose);
    return pose;
}

double resampledFrameCount(const Clip& clip, double fps)
{
    if (clip.frameCount == 0)
        return 0;
    // Frames that fit in the duration (2752 frames at 120 fps -> 688 at 30), with a tolerance of 5% of a
    // new frame: a Frame Time written to 6 or 7 digits (0.0333333) makes 273 frames at 30 fps come out
    // 543.9995 frames of 60 fps long instead of 544, and the last source frame must not be lost for that.
    // A last frame up to 5% of a frame past the end holds the last source frame.
    return std::floor(clip.duration() * fps + 0.05) + 1;
}

Result<Clip> resampleWithinLimits(const Clip& clip, double fps)
{
    if (!(fps > 0) || !std::isfinite(fps))
        return makeError(
            Error::Kind::Usage, "the frame rate to resample to must be positive, got " + std::to_string(fps));
    const double frames = resampledFrameCount(clip, fps);
    const double transforms = frames * std::max(1, clip.skeleton.size());
    if (!std::isfinite(transforms) || transforms > double(kMaxClipTransforms)) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
            "resampling to %.6g fps makes %.4g frames x %d joints, more than a clip may hold (%lld)", fps, frames,
            clip.skeleton.size(), static_cast<long long>(kMaxClipTransforms));
        return makeError(Error::Kind::Unsupported, buf, clip.sourcePath);
    }
    if (fps > 1.0 / limits::kMinFrameTime) {
        char buf[120];
        std::snprintf(buf, sizeof buf, "resampling to %.6g fps is over the 10,000 fps a clip may have", fps);
        return makeError(Error::Kind::Unsupported, buf, clip.sourcePath);
    }
    return resample(clip, fps);
}

Clip resample(const Clip& clip, double fps)
{
    return resampleToFrames(clip, fps, clip.frameCount == 0 ? 0 : int(resampledFrameCount(clip, fps)));
}

Clip resampleToFrames(const Clip& clip, double fps, int frames)
{
    Clip out;
    out.skeleton = clip.skeleton;
    out.sourcePath = clip.sourcePath;
    out.sourceFormat = clip.sourceFormat;
    out.declaredMetresPerUnit = clip.declaredMetresPerUnit;
    out.warnings = clip.warnings;
    out.frameTime = 1.0 / fps;
    if (clip.frameCount == 0 || frames <= 0) {
        out.resetTransforms(0);
        return out;
    }
    out.resetTransforms(frames);
    const int J = clip.skeleton.size();
    for (int f = 0; f < frames; ++f) {
        const double src = std::min(f * out.frameTime / clip.frameTime, double(clip.frameCount - 1));
        const int a = int(std::floor(src));
        const int b = std::min(a + 1, clip.frameCount - 1);
        const double t = src - a;
        for (int j = 0; j < J; ++j) {
            out.translation(f, j) = (1.0 - t) * clip.translation(a, j) + t * clip.translation(b, j);
            out.rotation(f, j) = slerpShortest(clip.rotation(a, j), clip.rotation(b, j), t);
        }
    }
    return out;
}

std::vector<int> mirrorPairs(const Skeleton& skeleton)
{
    std::vector<int> pairs(skeleton.joints.size());
    for (int j = 0; j < skeleton.size(); ++j) {
        pairs[j] = j;
        const Joint& joint = skeleton.joints[j];
        std::string partner = swapSideName(joint.name);
        if (joint.isEndSite && partner.empty() && joint.parent >= 0) {
            // Unnamed end sites pair through their parents.
            const int parentPartner = pairs[joint.parent];
            for (int k = 0; k < skeleton.size(); ++k)
                if (skeleton.joints[k].isEndSite && skeleton.joints[k].parent == parentPartner
                    && parentPartner != joint.parent)
                    pairs[j] = k;
            continue;
        }
        if (partner.empty())
            continue;
        const int k = skeleton.find(partner);
        if (k >= 0)
            pairs[j] = k;
    }
    // Keep only symmetric pairs.
    for (int j = 0; j < skeleton.size(); ++j)
        if (pairs[pairs[j]] != j)
            pairs[j] = j;
    return pairs;
}

Axis mirrorAxis(const Skeleton& skeleton)
{
    const std::vector<int> pairs = mirrorPairs(skeleton);
    double error[3] = { 0, 0, 0 };
    bool any = false;
    for (int j = 0; j < skeleton.size(); ++j) {
        if (pairs[j] == j)
            continue;
        any = true;
        const Eigen::Vector3d& a = skeleton.joints[j].offset;
        const Eigen::Vector3d& b = skeleton.joints[pairs[j]].offset;
        for (int axis = 0; axis < 3; ++axis) {
            Eigen::Vector3d reflected = a;
            reflected[axis] = -reflected[axis];
            error[axis] += (reflected - b).norm();
        }
    }
    if (!any)
        return Axis::X;
    return Axis(std::min_element(error, error + 3) - error);
}

Clip mirror(const Clip& clip)
{
    Clip out = clip;
    out.sourceChannels.resize(0, 0);
    const std::vector<int> pairs = mirrorPairs(clip.skeleton);
    const int k = int(mirrorAxis(clip.skeleton));
    const int J = clip.skeleton.size();
    // Conjugating a rotation by the reflection S keeps the quaternion's component along the mirror
    // axis and negates the other two; translations are simply reflected.
    for (int f = 0; f < clip.frameCount; ++f) {
        for (int j = 0; j < J; ++j) {
            const int src = pairs[j];
            Eigen::Vector3d t = clip.translation(f, src);
            t[k] = -t[k];
            const Eigen::Quaterniond& q = clip.rotation(f, src);
            Eigen::Vector3d v(-q.x(), -q.y(), -q.z());
            v[k] = -v[k];
            out.translation(f, j) = t;
            out.rotation(f, j) = quatFromWxyz(q.w(), v.x(), v.y(), v.z());
        }
    }
    // The skeleton is mirrored with the motion, so the result is exact whatever the rig's local
    // axes; for a symmetric rig (CMU) the offsets come out unchanged.
    for (int j = 0; j < J; ++j) {
        Eigen::Vector3d offset = clip.skeleton.joints[pairs[j]].offset;
        offset[k] = -offset[k];
        out.skeleton.joints[j].offset = offset;
    }
    return out;
}

std::string_view toString(LengthUnit unit)
{
    switch (unit) {
    case LengthUnit::Metre: return "m";
    case LengthUnit::Centimetre: return "cm";
    case LengthUnit::Inch: return "inch";
    case LengthUnit::CmuUnit: return "CMU units";
    case LengthUnit::Unknown: return "unknown";
    }
    return "unknown";
}

double metresPerUnit(LengthUnit unit)
{
    switch (unit) {
    case LengthUnit::Metre: return 1.0;
    case LengthUnit::Centimetre: return 0.01;
    case LengthUnit::Inch: return 0.0254;
    case LengthUnit::CmuUnit: return 0.0254 / 0.45; // the ASF length unit: 1/0.45 inch
    case LengthUnit::Unknown: return 1.0;
    }
    return 1.0;
}

double standingHeight(const Clip& clip)
{
    // The tallest vertical extent over (up to 256 evenly spaced) frames: robust to clips that start
    // crouched or mid-stride, and unaffected by jumps because each frame is measured on its own.
    double tallest = 0.0;
    const int samples = std::min(clip.frameCount, 256);
    GlobalPose pose;
    for (int s = 0; s < samples; ++s) {
        const int frame = samples > 1 ? int(std::lround(double(s) * (clip.frameCount - 1) / (samples - 1))) : 0;
        forwardKinematics(clip, frame, pose);
        double lo = INFINITY, hi = -INFINITY;
        for (const Eigen::Vector3d& p : pose.positions) {
            lo = std::min(lo, p.y());
            hi = std::max(hi, p.y());
        }
        if (!pose.positions.empty())
            tallest = std::max(tallest, hi - lo);
    }
    return tallest;
}

double skeletonHeight(const Skeleton& sk)
{
    const int n = sk.size();
    if (n == 0)
        return 0.0;
    std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j)
        if (sk.joints[j].parent >= 0)
            children[std::size_t(sk.joints[j].parent)].push_back(j);
    // Longest chain of offsets from j (its own offset included) down to a leaf; children come after
    // their parents, so one backward pass fills it.
    std::vector<double> below(static_cast<std::size_t>(n), 0.0);
    for (int j = n - 1; j >= 0; --j) {
        double longest = 0.0;
        for (int c : children[std::size_t(j)])
            longest = std::max(longest, below[std::size_t(c)]);
        below[std::size_t(j)] = sk.joints[j].offset.norm() + longest;
    }
    const std::vector<int> partner = mirrorPairs(sk);
    const auto pairedAmong = [&](int c, const std::vector<int>& siblings) {
        const int p = partner[std::size_t(c)];
        return p != c && std::find(siblings.begin(), siblings.end(), p) != siblings.end();
    };
    const std::vector<int> roots = sk.roots();
    if (roots.empty())
        return 0.0;
    int branch = roots.front();
    while (children[std::size_t(branch)].size() == 1)
        branch = children[std::size_t(branch)].front();
    const std::vector<int>& kids = children[std::size_t(branch)];
    double leg = 0.0;
    int spine = -1;
    for (int c : kids) {
        if (pairedAmong(c, kids))
            leg = std::max(leg, below[std::size_t(c)]);
        else if (spine < 0 || below[std::size_t(c)] > below[std::size_t(spine)])
            spine = c;
    }
    if (leg <= 0.0)
        return 0.0;
    double up = 0.0;
    for (int j = spine; j >= 0;) {
        up += sk.joints[j].offset.norm();
        const std::vector<int>& next = children[std::size_t(j)];
        int follow = -1;
        for (int c : next)
            if (!pairedAmong(c, next) && (follow < 0 || below[std::size_t(c)] > below[std::size_t(follow)]))
                follow = c;
        j = follow;
    }
    return leg + up;
}

LengthUnit guessUnit(double h)
{
    if (h >= 1.2 && h <= 2.2)
        return LengthUnit::Metre;
    if (h >= 120 && h <= 220)
        return LengthUnit::Centimetre;
    if (h >= 47 && h <= 87)
        return LengthUnit::Inch;
    if (h >= 20 && h <= 40)
        return LengthUnit::CmuUnit;
    return LengthUnit::Unknown;
}

ClipUnit clipUnit(const Clip& clip, double height)
{
    ClipUnit out;
    const double declared = clip.declaredMetresPerUnit;
    if (declared > 0 && std::isfinite(declared)) {
        out.declared = true;
        out.metresPerUnit = declared;
        for (LengthUnit u : { LengthUnit::Metre, LengthUnit::Centimetre, LengthUnit::Inch, LengthUnit::CmuUnit })
            if (std::abs(declared - metresPerUnit(u)) <= 1e-4 * metresPerUnit(u)) // FBX writes 6 digits
                out.unit = u;
        return out;
    }
    out.unit = guessUnit(height);
    out.metresPerUnit = metresPerUnit(out.unit);
    return out;
}

} // namespace ms::io
