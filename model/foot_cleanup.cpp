// Foot-skate clean-up (contact-locked ankles, analytic two-bone IK) and the skating measure.

#include "model/foot_cleanup.h"

#include "io/foot_contact.h"
#include "io/kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ms::model {

namespace {

constexpr int kMinRun = 3; // contact runs shorter than this are dropped, gaps shorter are filled
constexpr int kBlend = 5; // frames to blend a lock in and out
constexpr double kContactProbability = 0.5;
// A body travels where its root moves faster than this many leg lengths per second (about 10 cm/s
// for an adult's 85 cm leg); below half of it, it stands, and a planted foot holds it entirely.
constexpr double kMovingLegsPerSecond = 0.12;

void debounce(std::vector<bool>& on)
{
    const int n = int(on.size());
    auto runs = [&](bool value, auto&& apply) {
        for (int i = 0; i < n;) {
            if (on[std::size_t(i)] != value) {
                ++i;
                continue;
            }
            int j = i;
            while (j < n && on[std::size_t(j)] == value)
                ++j;
            apply(i, j);
            i = j;
        }
    };
    // Fill short gaps between contacts, then drop short contacts.
    runs(false, [&](int a, int b) {
        if (a > 0 && b < n && b - a < kMinRun)
            std::fill(on.begin() + a, on.begin() + b, true);
    });
    runs(true, [&](int a, int b) {
        if (b - a < kMinRun)
            std::fill(on.begin() + a, on.begin() + b, false);
    });
}

double smoothstep(double s)
{
    s = std::clamp(s, 0.0, 1.0);
    return s * s * (3 - 2 * s);
}

Eigen::Quaterniond rotationBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to)
{
    if (from.norm() < 1e-9 || to.norm() < 1e-9)
        return Eigen::Quaterniond::Identity();
    return Eigen::Quaterniond::FromTwoVectors(from, to);
}

} // namespace

FootContacts plantedFeet(
    const io::Clip& clip, const std::vector<std::array<float, 4>>& predicted, const ContactThresholds& thresholds)
{
    FootContacts out;
    out.planted.assign(std::size_t(std::max(0, clip.frameCount)), { false, false });
    Result<PoseFeatures> f = computeFeatures(clip, thresholds);
    if (!f || f->frames != clip.frameCount)
        return out;
    using L = FeatureLayout;
    for (int foot = 0; foot < 2; ++foot) {
        std::vector<bool> on(out.planted.size(), false);
        for (int t = 0; t < clip.frameCount; ++t) {
            const int row = std::min(t, int(f->rows.rows()) - 1); // the last frame repeats the last row
            const bool byPosition = f->rows(row, L::contacts + 2 * foot) > 0.5f;
            const bool byModel = predicted.empty()
                || (t < int(predicted.size())
                    && predicted[std::size_t(t)][std::size_t(2 * foot)] > kContactProbability);
            on[std::size_t(t)] = byPosition && byModel;
        }
        debounce(on);
        for (std::size_t t = 0; t < on.size(); ++t)
            out.planted[t][std::size_t(foot)] = on[t];
    }
    return out;
}

FootContacts plantedByRule(const io::Clip& clip, double cmPerUnit)
{
    FootContacts out;
    out.planted.assign(std::size_t(std::max(0, clip.frameCount)), { false, false });
    const io::FootContacts rule = io::footContacts(clip, cmPerUnit);
    for (int foot = 0; foot < 2; ++foot) {
        std::vector<bool> on(out.planted.size(), false);
        for (const io::FootTrack& t : rule.feet)
            if (t.kind == io::FootJoint::Ankle && (t.side == io::NameSide::Left) == (foot == 0))
                for (std::size_t f = 0; f < on.size(); ++f)
                    on[f] = on[f] || t.contact[f];
        debounce(on);
        for (std::size_t f = 0; f < on.size(); ++f)
            out.planted[f][std::size_t(foot)] = on[f];
    }
    return out;
}

namespace {

// Per frame, how firmly a foot is held: 1 inside its contact runs, a smoothstep over kBlend frames
// on either side, 0 elsewhere; and the first frame of the run that holds it most (-1: none).
struct PlantHold {
    std::vector<double> weight;
    std::vector<int> runStart;
};

PlantHold plantHold(const FootContacts& contacts, int foot)
{
    const int F = int(contacts.planted.size());
    PlantHold h { std::vector<double>(std::size_t(F), 0.0), std::vector<int>(std::size_t(F), -1) };
    for (int a = 0; a < F;) {
        if (!contacts.planted[std::size_t(a)][std::size_t(foot)]) {
            ++a;
            continue;
        }
        int b = a;
        while (b < F && contacts.planted[std::size_t(b)][std::size_t(foot)])
            ++b;
        for (int t = std::max(0, a - kBlend); t < std::min(F, b + kBlend); ++t) {
            double w = 1.0;
            if (t < a)
                w = smoothstep(1.0 - double(a - t) / double(kBlend + 1));
            else if (t >= b)
                w = smoothstep(1.0 - double(t - b + 1) / double(kBlend + 1));
            if (w > h.weight[std::size_t(t)]) {
                h.weight[std::size_t(t)] = w;
                h.runStart[std::size_t(t)] = a;
            }
        }
        a = b;
    }
    return h;
}

bool legsFit(const io::Clip& clip, const LegChains& legs)
{
    for (const auto& leg : legs)
        for (int j : leg)
            if (j < 0 || j >= clip.skeleton.size())
                return false;
    return true;
}

bool isBelow(const io::Skeleton& skeleton, int joint, int ancestor)
{
    for (int j = joint; j >= 0; j = skeleton.joints[std::size_t(j)].parent)
        if (j == ancestor)
            return true;
    return false;
}

} // namespace

void anchorRootToFeet(
    io::Clip& clip, const FootContacts& contacts, const LegChains& legs, const std::vector<double>* contentSteps)
{
    const int F = clip.frameCount;
    if (!legsFit(clip, legs) || int(contacts.planted.size()) != F || F < 2)
        return;
    const int root = 0; // joints are stored parents first
    const std::array<std::vector<double>, 2> weight { plantHold(contacts, 0).weight, plantHold(contacts, 1).weight };
    io::GlobalPose pose;
    std::vector<std::array<Eigen::Vector3d, 2>> ankles(static_cast<std::size_t>(F));
    double lowest = std::numeric_limits<double>::infinity();
    std::vector<double> footLow(static_cast<std::size_t>(F));
    for (int f = 0; f < F; ++f) {
        io::forwardKinematics(clip, f, pose);
        double low = std::numeric_limits<double>::infinity();
        for (int foot = 0; foot < 2; ++foot) {
            ankles[std::size_t(f)][std::size_t(foot)] = pose.positions[std::size_t(legs[std::size_t(foot)][2])];
            for (int j = 0; j < clip.skeleton.size(); ++j) // the ankle and everything below it (toes)
                if (isBelow(clip.skeleton, j, legs[std::size_t(foot)][2]))
                    low = std::min(low, pose.positions[std::size_t(j)].y());
        }
        footLow[std::size_t(f)] = low;
        lowest = std::min(lowest, low);
    }
    // Sideways: a planted foot's horizontal step is taken back by moving the whole body; in double
    // support the two feet's steps are averaged. Translating the root changes no joint angle. While
    // the body travels, only the part along its own step is taken, and that step stays within
    // kPaceRange of the content's step (or at its own length without the content's): the path's
    // direction stays the generated one, its length the content's within the paces the styles of the
    // data travel at, and a foot's sideways slide is left to the IK.
    std::vector<Eigen::Vector3d> steps(std::size_t(F), Eigen::Vector3d::Zero());
    for (int f = 1; f < F; ++f) {
        steps[std::size_t(f)] = clip.translation(f, root) - clip.translation(f - 1, root);
        steps[std::size_t(f)].y() = 0;
    }
    double legLength = 0; // thigh and shin, the mean of both legs, in the clip's units
    for (const auto& leg : legs)
        legLength += 0.5
            * (clip.skeleton.joints[std::size_t(leg[1])].offset.norm()
                + clip.skeleton.joints[std::size_t(leg[2])].offset.norm());
    const double movingStep = kMovingLegsPerSecond * legLength * clip.frameTime;
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    for (int f = 1; f < F; ++f) {
        Eigen::Vector3d slide = Eigen::Vector3d::Zero();
        double held = 0;
        for (int foot = 0; foot < 2; ++foot) {
            const double w
                = std::min(weight[std::size_t(foot)][std::size_t(f)], weight[std::size_t(foot)][std::size_t(f - 1)]);
            Eigen::Vector3d d
                = ankles[std::size_t(f)][std::size_t(foot)] - ankles[std::size_t(f - 1)][std::size_t(foot)];
            d.y() = 0;
            slide += w * d;
            held += w;
        }
        if (held > 0) {
            const Eigen::Vector3d correction = -slide / std::max(1.0, held);
            const Eigen::Vector3d& step = steps[std::size_t(f)];
            const double length = step.norm();
            // Travelling when the body or the content it follows travels: a result slower than its
            // content (an elderly walk) must not be turned off the content's path by a sideways
            // correction where its own steps are short.
            const double contentStep
                = contentSteps && std::size_t(f) < contentSteps->size() ? (*contentSteps)[std::size_t(f)] : 0.0;
            const double moving = movingStep > 0 ? smoothstep(2 * std::max(length, contentStep) / movingStep - 1) : 0.0;
            Eigen::Vector3d along = correction;
            if (length > 0) {
                const Eigen::Vector3d u = step / length;
                // Without the content's steps the travelling body keeps its own pace.
                double lo = length, hi = length;
                if (contentSteps && std::size_t(f) < contentSteps->size()) {
                    lo = std::min(length, kPaceRange[0] * (*contentSteps)[std::size_t(f)]);
                    hi = std::max(length, kPaceRange[1] * (*contentSteps)[std::size_t(f)]);
                }
                const double pace = std::clamp(length + correction.dot(u), lo, hi);
                along = (pace - length) * u;
            }
            shift += moving * along + (1 - moving) * correction;
        }
        clip.translation(f, root) += shift;
    }
    // Down: no foot below the floor the clip stands on (its planted feet's level); the lift is
    // smoothed so that it never pops.
    double floor = std::numeric_limits<double>::infinity();
    for (int f = 0; f < F; ++f)
        for (int foot = 0; foot < 2; ++foot)
            if (contacts.planted[std::size_t(f)][std::size_t(foot)])
                floor = std::min(floor, footLow[std::size_t(f)]);
    if (!std::isfinite(floor))
        floor = lowest;
    floor = std::max(floor, 0.0);
    std::vector<double> lift(std::size_t(F), 0.0);
    for (int f = 0; f < F; ++f)
        lift[std::size_t(f)] = std::max(0.0, floor - footLow[std::size_t(f)]);
    std::vector<double> smooth(std::size_t(F), 0.0);
    for (int f = 0; f < F; ++f) { // the largest lift within kBlend frames, then a moving average
        double m = 0;
        for (int k = std::max(0, f - kBlend); k <= std::min(F - 1, f + kBlend); ++k)
            m = std::max(m, lift[std::size_t(k)]);
        smooth[std::size_t(f)] = m;
    }
    for (int f = 0; f < F; ++f) {
        double sum = 0;
        int n = 0;
        for (int k = std::max(0, f - kBlend); k <= std::min(F - 1, f + kBlend); ++k, ++n)
            sum += smooth[std::size_t(k)];
        clip.translation(f, root).y() += std::max(lift[std::size_t(f)], sum / n);
    }
}

void cleanUpFeet(
    io::Clip& clip, const FootContacts& contacts, const LegChains& legs, const std::vector<double>* contentSteps)
{
    if (!legsFit(clip, legs) || int(contacts.planted.size()) != clip.frameCount || clip.frameCount < 2)
        return;
    anchorRootToFeet(clip, contacts, legs, contentSteps);
    lockPlantedAnkles(clip, contacts, legs);
}

void lockPlantedAnkles(io::Clip& clip, const FootContacts& contacts, const LegChains& legs)
{
    const int F = clip.frameCount;
    if (!legsFit(clip, legs) || int(contacts.planted.size()) != F || F < 2)
        return;
    std::vector<io::GlobalPose> poses(static_cast<std::size_t>(F));
    for (int f = 0; f < F; ++f)
        io::forwardKinematics(clip, f, poses[std::size_t(f)]);

    for (int foot = 0; foot < 2; ++foot) {
        // The toe follows the foot: the ankle keeps its world orientation below.
        const auto [hip, knee, ankle] = legs[std::size_t(foot)];
        const int kneeParent = clip.skeleton.joints[std::size_t(knee)].parent;
        const int ankleParent = clip.skeleton.joints[std::size_t(ankle)].parent;
        // Each run locks the ankle where it was on the run's first frame, at the run's mean height.
        const PlantHold hold = plantHold(contacts, foot);
        const std::vector<double>& weight = hold.weight;
        std::vector<Eigen::Vector3d> target(static_cast<std::size_t>(F));
        for (int f = 0; f < F; ++f) {
            const int a = hold.runStart[std::size_t(f)];
            if (a < 0)
                continue;
            if (f > 0 && hold.runStart[std::size_t(f - 1)] == a) {
                target[std::size_t(f)] = target[std::size_t(f - 1)];
                continue;
            }
            int b = a;
            double meanY = 0;
            while (b < F && contacts.planted[std::size_t(b)][std::size_t(foot)])
                meanY += poses[std::size_t(b++)].positions[std::size_t(ankle)].y();
            target[std::size_t(f)] = poses[std::size_t(a)].positions[std::size_t(ankle)];
            target[std::size_t(f)].y() = meanY / double(b - a);
        }

        for (int f = 0; f < F; ++f) {
            const double w = weight[std::size_t(f)];
            if (w <= 0)
                continue;
            io::GlobalPose& g = poses[std::size_t(f)];
            const Eigen::Vector3d A = g.positions[std::size_t(hip)], B = g.positions[std::size_t(knee)];
            const Eigen::Vector3d C = g.positions[std::size_t(ankle)];
            const Eigen::Vector3d T = C + w * (target[std::size_t(f)] - C);
            const double a = (B - A).norm(), b = (C - B).norm();
            if (a < 1e-6 || b < 1e-6)
                continue;
            const double c = std::clamp((T - A).norm(), std::abs(a - b) + 1e-4, a + b - 1e-4);
            // Knee: set the inner angle by the law of cosines, about the leg plane's normal.
            Eigen::Vector3d axis = (A - B).cross(C - B);
            if (axis.norm() < 1e-6) // straight leg: bend about the hip's own x axis
                axis = g.rotations[std::size_t(hip)] * Eigen::Vector3d::UnitX();
            axis.normalize();
            const double beta0 = std::acos(std::clamp((A - B).normalized().dot((C - B).normalized()), -1.0, 1.0));
            const double beta1 = std::acos(std::clamp((a * a + b * b - c * c) / (2 * a * b), -1.0, 1.0));
            const Eigen::Quaterniond kneeTurn(Eigen::AngleAxisd(beta1 - beta0, axis));
            const Eigen::Vector3d C1 = B + kneeTurn * (C - B);
            // Hip: swing the whole leg so that the ankle reaches the target.
            const Eigen::Quaterniond swing = rotationBetween(C1 - A, T - A);

            const int hipParent = clip.skeleton.joints[std::size_t(hip)].parent;
            const Eigen::Quaterniond parentG
                = hipParent < 0 ? Eigen::Quaterniond::Identity() : g.rotations[std::size_t(hipParent)];
            const Eigen::Quaterniond hipG = (swing * g.rotations[std::size_t(hip)]).normalized();
            const Eigen::Quaterniond kneeG = (swing * kneeTurn * g.rotations[std::size_t(knee)]).normalized();
            const Eigen::Quaterniond ankleG = g.rotations[std::size_t(ankle)]; // the sole keeps its orientation
            // The knee's and the ankle's parents (the hip and the knee, or twist bones below them) turned
            // with the hip's swing and the knee's turn.
            const Eigen::Quaterniond kneeParentG = (swing * g.rotations[std::size_t(kneeParent)]).normalized();
            const Eigen::Quaterniond ankleParentG
                = (swing * kneeTurn * g.rotations[std::size_t(ankleParent)]).normalized();
            clip.rotation(f, hip) = (parentG.conjugate() * hipG).normalized();
            clip.rotation(f, knee) = (kneeParentG.conjugate() * kneeG).normalized();
            clip.rotation(f, ankle) = (ankleParentG.conjugate() * ankleG).normalized();
        }
    }
}

Result<double> footSkating(const io::Clip& clip, const ContactThresholds& thresholds)
{
    Result<JointTrack> track = modelJointTrack(clip);
    if (!track)
        return track.error();
    Result<ModelSkeleton> skeleton = matchSkeleton(clip.skeleton);
    if (!skeleton)
        return skeleton.error();
    Result<PoseFeatures> f = computeFeatures(*track, *skeleton, thresholds); // the track's FK, not a second pass
    if (!f)
        return f.error();
    using L = FeatureLayout;
    double sum = 0;
    long long count = 0;
    for (int t = 0; t < int(f->rows.rows()) && t + 1 < track->frames; ++t)
        for (int k = 0; k < 4; ++k) {
            if (f->rows(t, L::contacts + k) < 0.5f)
                continue;
            const int j = ModelSkeleton::kFeet[std::size_t(k)];
            const Eigen::Vector3d d = track->position(t + 1, j) - track->position(t, j);
            sum += std::hypot(d.x(), d.z()) * kModelFps;
            ++count;
        }
    return count ? sum / double(count) : 0.0;
}

} // namespace ms::model
