#include "model/features.h"

#include "io/kinematics.h"
#include "io/rotation.h"

#include <algorithm>
#include <cmath>

namespace ms::model {

namespace {

constexpr std::array<int, kJoints> kParents { -1, 0, 1, 2, 3, 0, 5, 6, 7, 0, 9, 10, 11, 10, 13, 14, 15, 10, 17, 18,
    19 };
const std::array<const char*, kJoints> kBandaiNames { "Hips", "UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L",
    "UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R", "Spine", "Chest", "Neck", "Head", "Shoulder_L", "UpperArm_L",
    "LowerArm_L", "Hand_L", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R" };

Eigen::Quaterniond rotY(double angle)
{
    return io::axisRotation(io::Axis::Y, angle);
}

double wrapPi(double a)
{
    a = std::remainder(a, 2.0 * io::kPi); // [-pi, pi]
    return a <= -io::kPi ? a + 2.0 * io::kPi : a;
}

// Gaussian smoothing with sigma 10 and radius 40 (scipy gaussian_filter1d, truncate 4, mode nearest).
std::vector<double> gaussianSmooth(const std::vector<double>& x)
{
    constexpr int kRadius = 40;
    constexpr double kSigma = 10.0;
    std::array<double, 2 * kRadius + 1> w {};
    double sum = 0;
    for (int k = -kRadius; k <= kRadius; ++k)
        sum += w[std::size_t(k + kRadius)] = std::exp(-0.5 * k * k / (kSigma * kSigma));
    for (double& v : w)
        v /= sum;
    const int n = int(x.size());
    std::vector<double> out(x.size(), 0.0);
    for (int i = 0; i < n; ++i) {
        double acc = 0;
        for (int k = -kRadius; k <= kRadius; ++k)
            acc += w[std::size_t(k + kRadius)] * x[std::size_t(std::clamp(i + k, 0, n - 1))];
        out[std::size_t(i)] = acc;
    }
    return out;
}

} // namespace

std::vector<std::array<int, 2>> featureGroups()
{
    using L = FeatureLayout;
    return { { 0, 1 }, { 1, 3 }, { 3, 4 }, { L::ric, L::rot }, { L::rot, L::vel }, { L::vel, L::contacts },
        { L::contacts, kFeatureDim } };
}

std::array<int, kJoints> ModelSkeleton::mirrorPartner()
{
    std::array<int, kJoints> p {};
    for (int j = 0; j < kJoints; ++j)
        p[std::size_t(j)] = j;
    for (int k = 0; k < 4; ++k) {
        p[std::size_t(1 + k)] = 5 + k;
        p[std::size_t(5 + k)] = 1 + k;
        p[std::size_t(13 + k)] = 17 + k;
        p[std::size_t(17 + k)] = 13 + k;
    }
    return p;
}

ModelSkeleton bandaiSkeleton()
{
    ModelSkeleton s;
    const std::array<Eigen::Vector3d, kJoints> offsets { Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(-2.19, -6.47, 0),
        Eigen::Vector3d(39.08, 0, 0), Eigen::Vector3d(40.99, 0, 0), Eigen::Vector3d(11.75, 0, 0),
        Eigen::Vector3d(-2.19, 6.47, 0), Eigen::Vector3d(-39.08, 0, 0), Eigen::Vector3d(-40.99, 0, 0),
        Eigen::Vector3d(-11.75, 0, 0), Eigen::Vector3d(15.74, 0, 0), Eigen::Vector3d(8.98, -0.41, 0),
        Eigen::Vector3d(16.38, 0, 0), Eigen::Vector3d(6.46, 0, 0), Eigen::Vector3d(12.99, -0.24, 4.98),
        Eigen::Vector3d(5.35, 0, 0), Eigen::Vector3d(24.33, 0, 0), Eigen::Vector3d(22.29, 0, 0),
        Eigen::Vector3d(12.99, -0.24, -4.98), Eigen::Vector3d(-5.35, 0, 0), Eigen::Vector3d(-24.33, 0, 0),
        Eigen::Vector3d(-22.29, 0, 0) };
    for (int j = 0; j < kJoints; ++j) {
        s.names[std::size_t(j)] = kBandaiNames[std::size_t(j)];
        s.parents[std::size_t(j)] = kParents[std::size_t(j)];
        s.offsets[std::size_t(j)] = offsets[std::size_t(j)];
    }
    return s;
}

Result<ModelSkeleton> matchSkeleton(const io::Skeleton& skeleton)
{
    ModelSkeleton s = bandaiSkeleton();
    for (int j = 0; j < kJoints; ++j) {
        const int idx = skeleton.find(s.names[std::size_t(j)]);
        if (idx < 0 || skeleton.joints[std::size_t(idx)].isEndSite)
            return makeError(Error::Kind::Unsupported,
                "the skeleton has no joint '" + s.names[std::size_t(j)]
                    + "' (the model expects the Bandai-Namco 21-joint body)");
        if (j > 0)
            s.offsets[std::size_t(j)] = skeleton.joints[std::size_t(idx)].offset;
    }
    return s;
}

Result<JointTrack> modelJointTrack(const io::Clip& clip)
{
    Result<ModelSkeleton> sk = matchSkeleton(clip.skeleton);
    if (!sk)
        return sk.error();
    const io::Clip* src = &clip;
    io::Clip resampled;
    if (std::abs(clip.fps() - kModelFps) > 1e-3) {
        Result<io::Clip> r = io::resampleWithinLimits(clip, kModelFps); // a 1 fps clip grows 30x
        if (!r)
            return r.error();
        resampled = std::move(*r);
        src = &resampled;
    }
    std::array<int, kJoints> idx {};
    for (int j = 0; j < kJoints; ++j)
        idx[std::size_t(j)] = src->skeleton.find(sk->names[std::size_t(j)]);
    JointTrack t;
    t.frames = src->frameCount;
    t.positions.resize(std::size_t(t.frames) * kJoints);
    t.rotations.resize(std::size_t(t.frames) * kJoints);
    io::GlobalPose pose;
    for (int f = 0; f < t.frames; ++f) {
        io::forwardKinematics(*src, f, pose);
        for (int j = 0; j < kJoints; ++j) {
            t.positions[std::size_t(f) * kJoints + j] = pose.positions[std::size_t(idx[std::size_t(j)])];
            t.rotations[std::size_t(f) * kJoints + j] = pose.rotations[std::size_t(idx[std::size_t(j)])];
        }
    }
    return t;
}

Result<PoseFeatures> computeFeatures(const io::Clip& clip, const ContactThresholds& thresholds)
{
    Result<ModelSkeleton> sk = matchSkeleton(clip.skeleton);
    if (!sk)
        return sk.error();
    Result<JointTrack> track = modelJointTrack(clip);
    if (!track)
        return track.error();
    return computeFeatures(*track, *sk, thresholds);
}

Result<PoseFeatures> computeFeatures(
    const JointTrack& input, const ModelSkeleton& skeleton, const ContactThresholds& thresholds)
{
    const int F = input.frames;
    if (F < 2)
        return makeError(
            Error::Kind::Unsupported, "a clip needs at least 2 frames for features, it has " + std::to_string(F));
    if (input.rotations.size() != input.positions.size())
        return makeError(Error::Kind::Unsupported, "the joint track has no rotations");
    std::vector<Eigen::Vector3d> P = input.positions;
    std::vector<Eigen::Quaterniond> G = input.rotations;
    auto at = [](int f, int j) { return std::size_t(f) * kJoints + std::size_t(j); };

    PoseFeatures out;
    out.skeleton = skeleton;
    out.frames = F;
    Placement& pl = out.placement;
    // Floor, then the XZ origin at frame 0.
    double floorY = P[0].y();
    for (const Eigen::Vector3d& p : P)
        floorY = std::min(floorY, p.y());
    pl.floorY = floorY;
    pl.startXZ = { P[at(0, 0)].x(), P[at(0, 0)].z() };
    for (Eigen::Vector3d& p : P)
        p -= Eigen::Vector3d(pl.startXZ.x(), floorY, pl.startXZ.y());

    // Heading: across vector of hips and shoulders, forward = across x up, Gaussian-smoothed.
    const auto& fj = ModelSkeleton::kFacing; // r_hip, l_hip, r_sh, l_sh
    std::vector<double> fx(static_cast<std::size_t>(F)), fz(static_cast<std::size_t>(F));
    for (int f = 0; f < F; ++f) {
        Eigen::Vector3d a = (P[at(f, fj[3])] - P[at(f, fj[2])]) + (P[at(f, fj[1])] - P[at(f, fj[0])]);
        a.y() = 0;
        const double n = a.norm();
        if (n > 1e-9)
            a /= n;
        fx[std::size_t(f)] = -a.z();
        fz[std::size_t(f)] = a.x();
    }
    fx = gaussianSmooth(fx);
    fz = gaussianSmooth(fz);
    std::vector<double> theta(static_cast<std::size_t>(F));
    for (int f = 0; f < F; ++f) {
        const double x = fx[std::size_t(f)], z = fz[std::size_t(f)];
        // Degenerate (zero) forward: keep the previous heading, or face +Z at the start.
        const double phi = (x * x + z * z > 1e-18) ? std::atan2(x, z) : (f > 0 ? -theta[std::size_t(f - 1)] : 0.0);
        theta[std::size_t(f)] = -phi;
    }
    // First-frame alignment: rotate everything by R_0 so that frame 0 faces +Z.
    pl.startYaw = theta[0];
    const Eigen::Quaterniond R0 = rotY(theta[0]);
    for (Eigen::Vector3d& p : P)
        p = R0 * p;
    for (Eigen::Quaterniond& q : G)
        q = R0 * q;
    for (double& t : theta)
        t = wrapPi(t - pl.startYaw);

    // ric for every frame (needed at t+1 for vel).
    std::vector<Eigen::Vector3d> ric(P.size());
    for (int f = 0; f < F; ++f) {
        const Eigen::Quaterniond R = rotY(theta[std::size_t(f)]);
        const Eigen::Vector3d root(P[at(f, 0)].x(), 0, P[at(f, 0)].z());
        for (int j = 0; j < kJoints; ++j)
            ric[at(f, j)] = R * (P[at(f, j)] - root);
    }

    using L = FeatureLayout;
    out.rows.resize(F - 1, kFeatureDim);
    for (int t = 0; t + 1 < F; ++t) {
        float* row = out.rows.row(t).data();
        const Eigen::Quaterniond R = rotY(theta[std::size_t(t)]);
        row[L::omega] = float(wrapPi(theta[std::size_t(t + 1)] - theta[std::size_t(t)]));
        const Eigen::Vector3d v = R * (P[at(t + 1, 0)] - P[at(t, 0)]);
        row[L::vel2] = float(v.x());
        row[L::vel2 + 1] = float(v.z());
        row[L::height] = float(P[at(t, 0)].y());
        for (int j = 0; j < kJoints; ++j) {
            const Eigen::Vector3d& r = ric[at(t, j)];
            const Eigen::Vector3d d = ric[at(t + 1, j)] - r;
            for (int c = 0; c < 3; ++c) {
                row[L::ric + 3 * j + c] = float(r[c]);
                row[L::vel + 3 * j + c] = float(d[c]);
            }
            sixDFromMatrix((R * G[at(t, j)]).toRotationMatrix(), row + L::rot + 6 * j);
        }
        for (int k = 0; k < 4; ++k) {
            const int j = ModelSkeleton::kFeet[std::size_t(k)];
            const io::FootJoint kind = (k % 2 == 0) ? io::FootJoint::Ankle : io::FootJoint::Toe;
            row[L::contacts + k] = io::footInContact(P[at(t, j)], P[at(t + 1, j)], kind, thresholds) ? 1.0f : 0.0f;
        }
    }
    return out;
}

void recoverRoot(const float* rows, int rowCount, std::vector<Eigen::Vector3d>& root, std::vector<double>& theta)
{
    using L = FeatureLayout;
    const int F = rowCount + 1;
    root.assign(std::size_t(F), Eigen::Vector3d::Zero());
    theta.assign(std::size_t(F), 0.0);
    for (int t = 0; t < rowCount; ++t) {
        const float* row = rows + std::size_t(t) * kFeatureDim;
        // Corrected integration: v_t is expressed in the heading of frame t.
        const Eigen::Vector3d v(row[L::vel2], 0, row[L::vel2 + 1]);
        root[std::size_t(t + 1)] = root[std::size_t(t)] + rotY(-theta[std::size_t(t)]) * v;
        theta[std::size_t(t + 1)] = theta[std::size_t(t)] + row[L::omega];
        root[std::size_t(t)].y() = row[L::height];
    }
    if (rowCount > 0) {
        const float* last = rows + std::size_t(rowCount - 1) * kFeatureDim;
        root[std::size_t(F - 1)].y() = double(last[L::height]) + last[L::vel + 1];
    }
}

JointTrack recoverPositions(const float* rows, int rowCount)
{
    using L = FeatureLayout;
    std::vector<Eigen::Vector3d> root;
    std::vector<double> theta;
    recoverRoot(rows, rowCount, root, theta);
    JointTrack t;
    t.frames = rowCount + 1;
    t.positions.resize(std::size_t(t.frames) * kJoints);
    for (int f = 0; f < t.frames; ++f) {
        const bool last = f == rowCount;
        const float* row = rows + std::size_t(last ? f - 1 : f) * kFeatureDim;
        const Eigen::Quaterniond Rinv = rotY(-theta[std::size_t(f)]);
        const Eigen::Vector3d base(root[std::size_t(f)].x(), 0, root[std::size_t(f)].z());
        for (int j = 0; j < kJoints; ++j) {
            Eigen::Vector3d r(row[L::ric + 3 * j], row[L::ric + 3 * j + 1], row[L::ric + 3 * j + 2]);
            if (last)
                r += Eigen::Vector3d(row[L::vel + 3 * j], row[L::vel + 3 * j + 1], row[L::vel + 3 * j + 2]);
            t.positions[std::size_t(f) * kJoints + j] = Rinv * r + base;
        }
    }
    return t;
}

void applyPlacement(JointTrack& track, const Placement& pl)
{
    const Eigen::Quaterniond Rinv = rotY(-pl.startYaw);
    const Eigen::Vector3d shift(pl.startXZ.x(), pl.floorY, pl.startXZ.y());
    for (Eigen::Vector3d& p : track.positions)
        p = Rinv * p + shift;
    for (Eigen::Quaterniond& q : track.rotations)
        q = Rinv * q;
}

Eigen::Matrix3d matrixFrom6d(const float* six)
{
    const Eigen::Vector3d c1(six[0], six[1], six[2]);
    const Eigen::Vector3d c2(six[3], six[4], six[5]);
    const Eigen::Vector3d x = c1.normalized();
    const Eigen::Vector3d z = x.cross(c2).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d m;
    m.col(0) = x;
    m.col(1) = y;
    m.col(2) = z;
    return m;
}

void sixDFromMatrix(const Eigen::Matrix3d& m, float* six)
{
    for (int r = 0; r < 3; ++r) {
        six[r] = float(m(r, 0));
        six[3 + r] = float(m(r, 1));
    }
}

io::Skeleton toIoSkeleton(const ModelSkeleton& skeleton)
{
    io::Skeleton out;
    for (int j = 0; j < kJoints; ++j) {
        io::Joint joint;
        joint.name = skeleton.names[std::size_t(j)];
        joint.parent = skeleton.parents[std::size_t(j)];
        joint.offset = skeleton.offsets[std::size_t(j)];
        if (j == 0)
            joint.channels = { io::Channel::Xposition, io::Channel::Yposition, io::Channel::Zposition };
        joint.channels.insert(
            joint.channels.end(), { io::Channel::Zrotation, io::Channel::Xrotation, io::Channel::Yrotation });
        out.joints.push_back(joint);
    }
    return out;
}

io::Clip featuresToClip(const PoseFeatures& features)
{
    using L = FeatureLayout;
    const int rowCount = int(features.rows.rows());
    const float* rows = features.rows.data();
    const JointTrack pos = recoverPositions(rows, rowCount);
    std::vector<Eigen::Vector3d> root;
    std::vector<double> theta;
    recoverRoot(rows, rowCount, root, theta);

    io::Clip clip;
    clip.frameTime = 1.0 / kModelFps;
    clip.sourceFormat = "features";
    clip.skeleton = toIoSkeleton(features.skeleton);
    const int F = pos.frames;
    clip.resetTransforms(F);
    const Eigen::Quaterniond place = rotY(-features.placement.startYaw);
    const Eigen::Vector3d shift(
        features.placement.startXZ.x(), features.placement.floorY, features.placement.startXZ.y());
    std::array<Eigen::Quaterniond, kJoints> global;
    for (int f = 0; f < F; ++f) {
        // The last frame has no rotation row: it reuses the previous row's heading-free rotations.
        const float* row = rows + std::size_t(std::min(f, rowCount - 1)) * kFeatureDim;
        const Eigen::Quaterniond heading = place * rotY(-theta[std::size_t(f)]);
        for (int j = 0; j < kJoints; ++j) {
            global[std::size_t(j)] = (heading * Eigen::Quaterniond(matrixFrom6d(row + L::rot + 6 * j))).normalized();
            const int p = features.skeleton.parents[std::size_t(j)];
            clip.rotation(f, j) = p < 0 ? global[std::size_t(j)]
                                        : (global[std::size_t(p)].conjugate() * global[std::size_t(j)]).normalized();
        }
        clip.translation(f, 0) = place * pos.position(f, 0) + shift;
    }
    return clip;
}

void mirrorFeatures(float* rows, int rowCount)
{
    using L = FeatureLayout;
    const std::array<int, kJoints> partner = ModelSkeleton::mirrorPartner();
    // Column signs of M' = S M L_j for the two stored columns (section 8.4).
    auto columnSigns = [](int j) -> std::array<float, 2> {
        if (j == 0)
            return { 1.f, -1.f }; // Hips: L = diag(1, -1, 1)
        if (j >= 9 && j <= 12)
            return { 1.f, 1.f }; // Spine, Chest, Neck, Head: L = diag(1, 1, -1)
        return { -1.f, -1.f }; // limbs: L = -I
    };
    std::array<float, kFeatureDim> src {};
    for (int t = 0; t < rowCount; ++t) {
        float* row = rows + std::size_t(t) * kFeatureDim;
        std::copy(row, row + kFeatureDim, src.begin());
        row[L::omega] = -src[L::omega];
        row[L::vel2] = -src[L::vel2];
        for (int j = 0; j < kJoints; ++j) {
            const int s = partner[std::size_t(j)];
            for (int base : { int(L::ric), int(L::vel) }) {
                row[base + 3 * j] = -src[std::size_t(base + 3 * s)];
                row[base + 3 * j + 1] = src[std::size_t(base + 3 * s + 1)];
                row[base + 3 * j + 2] = src[std::size_t(base + 3 * s + 2)];
            }
            const std::array<float, 2> sign = columnSigns(s);
            for (int c = 0; c < 2; ++c) {
                const float* in = src.data() + L::rot + 6 * s + 3 * c;
                float* o = row + L::rot + 6 * j + 3 * c;
                o[0] = -sign[std::size_t(c)] * in[0]; // S = diag(-1, 1, 1) on the left
                o[1] = sign[std::size_t(c)] * in[1];
                o[2] = sign[std::size_t(c)] * in[2];
            }
        }
        row[L::contacts + 0] = src[L::contacts + 2];
        row[L::contacts + 1] = src[L::contacts + 3];
        row[L::contacts + 2] = src[L::contacts + 0];
        row[L::contacts + 3] = src[L::contacts + 1];
    }
}

} // namespace ms::model
