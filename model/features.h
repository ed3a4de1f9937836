#pragma once
// Pose features of the latent-space stylizer (GenMoStyle's 260-D representation), Eigen only, no torch.
//
// The model skeleton is the 21-joint body of the Bandai-Namco rig in the paper's slot order
// (section 8.3): Hips, left leg (4), right leg (4), Spine, Chest, Neck, Head, left arm from the
// clavicle (4), right arm (4). The ground-level joint_Root is folded into the root trajectory by
// taking world transforms from forward kinematics. Positions are centimetres, Y up, 30 fps.
//
// Per feature row t (0 .. F-2 for an F-frame clip), D = 12J + 8 = 260 channels:
//   [omega, v_x, v_z, h, ric (3J), rot6d (6J), vel (3J), contact L ankle, L toe, R ankle, R toe]
// Both recovery bugs of the official code are fixed (section 1.7): omega is the wrapped yaw
// difference (no sign flip at the +-180 degree wrap), and the root position is integrated with the
// heading of the frame each velocity was expressed in (no off-by-one).
// Computation is in double (the official code is float32); that is a deliberate, harmless deviation.

#include "io/clip.h"
#include "io/error.h"
#include "io/foot_contact.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace ms::model {

inline constexpr int kJoints = 21;
inline constexpr int kFeatureDim = 12 * kJoints + 8; // 260
inline constexpr int kAeChannels = kFeatureDim - 4; // 256: everything but the contacts
inline constexpr int kGmrInChannels = 1 + (kAeChannels - 3); // 254: omega + [3, 256)
inline constexpr double kModelFps = 30.0;
// Bumped whenever the feature definition changes (feature caches and model files record it).
inline constexpr int kFeatureVersion = 1;

// Channel ranges [start, end) of the feature groups, section 1.3.
struct FeatureLayout {
    static constexpr int omega = 0;
    static constexpr int vel2 = 1; // v_x, v_z
    static constexpr int height = 3;
    static constexpr int ric = 4; // 3J
    static constexpr int rot = 4 + 3 * kJoints; // 6J
    static constexpr int vel = 4 + 9 * kJoints; // 3J
    static constexpr int contacts = 4 + 12 * kJoints; // 4
};

// The seven normalisation groups of section 1.6, as [start, end).
std::vector<std::array<int, 2>> featureGroups();

// Foot contacts use the shared rule (io/foot_contact.h): 16.4 cm ankle, 10.9 cm toe, 1.50 cm^2 per
// frame^2 at 30 fps (the official values scaled by s = 5.47 cm per CMU unit, section 8.4).
using ContactThresholds = io::FootContactRule;

struct ModelSkeleton {
    std::array<std::string, kJoints> names; // joint names in the source rig
    std::array<int, kJoints> parents; // paper parent array
    std::array<Eigen::Vector3d, kJoints> offsets; // rest offset from the parent, cm (root: 0)
    static constexpr std::array<int, 4> kFacing { 5, 1, 18, 14 }; // r_hip, l_hip, r_shoulder, l_shoulder
    static constexpr std::array<int, 4> kFeet { 3, 4, 7, 8 }; // l ankle, l toe, r ankle, r toe
    // Left/right partner of each slot: (1-4 <-> 5-8), (13-16 <-> 17-20).
    static std::array<int, kJoints> mirrorPartner();
};

// The Bandai-Namco names in slot order with the rig's standard offsets.
ModelSkeleton bandaiSkeleton();

// Where the decoded motion sat in the source file: features always start at the XZ origin facing +Z.
struct Placement {
    double floorY = 0; // subtracted from every y
    Eigen::Vector2d startXZ { 0, 0 }; // root x, z of frame 0 after the floor step, subtracted
    double startYaw = 0; // theta_0: the heading rotation rotY(theta_0) applied to the clip
};

struct PoseFeatures {
    int frames = 0; // F: source frames; rows() == F - 1
    Eigen::Matrix<float, Eigen::Dynamic, kFeatureDim, Eigen::RowMajor> rows;
    Placement placement;
    ModelSkeleton skeleton;
};

// Global joint positions (cm) and rotations per frame, in the model skeleton's slots.
struct JointTrack {
    int frames = 0;
    std::vector<Eigen::Vector3d> positions; // frame * kJoints + j
    std::vector<Eigen::Quaterniond> rotations; // frame * kJoints + j (may be empty)
    const Eigen::Vector3d& position(int f, int j) const { return positions[std::size_t(f) * kJoints + j]; }
};

// Maps a clip's joints onto the model skeleton by name (Bandai-Namco names); an Unsupported error
// names the first missing joint. The result's offsets are the clip's own.
Result<ModelSkeleton> matchSkeleton(const io::Skeleton& skeleton);

// World positions and rotations of the model joints, every frame (joint_Root folded in by FK).
// The clip is resampled to 30 fps first when it has another rate.
Result<JointTrack> modelJointTrack(const io::Clip& clip);

// The feature rows of a clip (at least 2 frames).
Result<PoseFeatures> computeFeatures(const io::Clip& clip, const ContactThresholds& thresholds = {});
// Same, from a joint track already in model slots (positions and rotations required).
Result<PoseFeatures> computeFeatures(
    const JointTrack& track, const ModelSkeleton& skeleton, const ContactThresholds& thresholds = {});

// Joint positions recovered from features rows (ric + integrated root): F = rows + 1 frames in the
// feature frame (start at the origin facing +Z, floor at 0). The last frame comes from vel.
// `rows` is rows x kFeatureDim, row-major, float.
JointTrack recoverPositions(const float* rows, int rowCount);
// The root trajectory only (frames = rows + 1) and the heading angle theta_t per frame.
void recoverRoot(const float* rows, int rowCount, std::vector<Eigen::Vector3d>& root, std::vector<double>& theta);

// Moves a track from the feature frame back to the source file's frame.
void applyPlacement(JointTrack& track, const Placement& placement);

// The model skeleton as a clip skeleton: the slots in order, the root with position and every joint
// with ZXY rotation channels (the Bandai-Namco order), no end sites.
io::Skeleton toIoSkeleton(const ModelSkeleton& skeleton);

// A clip on the model skeleton (21 joints + end sites none) from features: local rotations from the
// 6D global rotations, root translation from the recovered trajectory, placement applied.
io::Clip featuresToClip(const PoseFeatures& features);

// Feature-space mirror x -> -x with left and right swapped (section 8.4). In place, rows x 260.
void mirrorFeatures(float* rows, int rowCount);

// 6D (first two matrix columns) <-> rotation matrix by Gram-Schmidt.
Eigen::Matrix3d matrixFrom6d(const float* six);
void sixDFromMatrix(const Eigen::Matrix3d& m, float* six);

} // namespace ms::model
