// The generated Bandai-Namco clip of model/synthetic_clip.h.

#include "model/synthetic_clip.h"

#include "model/features.h"

#include "io/rotation.h"

#include <array>
#include <random>
#include <vector>

namespace ms::model {

namespace {
const std::vector<io::Channel> kSix { io::Channel::Xposition, io::Channel::Yposition, io::Channel::Zposition,
    io::Channel::Zrotation, io::Channel::Xrotation, io::Channel::Yrotation };

} // namespace

io::Clip syntheticBandaiClip(int frames, double turnPerFrame, bool rootMoves, unsigned seed)
{
    io::Clip clip;
    const ModelSkeleton ms = bandaiSkeleton();
    io::Joint root;
    root.name = "joint_Root";
    root.channels = kSix;
    clip.skeleton.joints.push_back(root);
    for (int j = 0; j < kJoints; ++j) {
        io::Joint joint;
        joint.name = ms.names[std::size_t(j)];
        joint.parent = ms.parents[std::size_t(j)] + 1;
        joint.offset = ms.offsets[std::size_t(j)];
        joint.channels = kSix;
        clip.skeleton.joints.push_back(joint);
    }
    io::Joint end;
    end.name = "Toes_L_end";
    end.parent = 5;
    end.offset = { 5, 0, 0 };
    end.isEndSite = true;
    clip.skeleton.joints.push_back(end);
    clip.frameTime = 1.0 / 30.0;
    clip.resetTransforms(frames);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<std::array<double, 6>> phase(std::size_t(kJoints) + 1);
    for (auto& p : phase)
        for (double& x : p)
            x = u(rng) * 3;
    double yaw = 2.6; // starts near world -Z facing, so the turn crosses +-180 degrees
    Eigen::Vector3d pos(40, 93, -30);
    for (int f = 0; f < frames; ++f) {
        yaw += turnPerFrame;
        const Eigen::Vector3d fwd(std::sin(yaw), 0, std::cos(yaw));
        pos += 2.5 * fwd;
        // Bandai's Hips local frame: the spine runs along local +x; stand it up along +Y.
        const Eigen::Quaterniond up = io::axisRotation(io::Axis::Z, io::kPi / 2);
        clip.translation(f, 1) = pos + Eigen::Vector3d(0, 2 * std::sin(0.4 * f), 0);
        clip.rotation(f, 1) = io::axisRotation(io::Axis::Y, yaw) * up
            * io::axisRotation(io::Axis::X, 0.1 * std::sin(0.2 * f + phase[1][0]));
        for (int j = 1; j < kJoints; ++j) {
            const auto& p = phase[std::size_t(j) + 1];
            clip.rotation(f, j + 1)
                = io::eulerToQuaternion(Eigen::Vector3d(0.4 * std::sin(0.15 * f + p[0]),
                                            0.3 * std::sin(0.11 * f + p[1]), 0.5 * std::sin(0.13 * f + p[2])),
                    io::RotationOrder::Zxy);
        }
        if (rootMoves)
            clip.translation(f, 0) = Eigen::Vector3d(0, 0, 3.0 * f);
    }
    return clip;
}

} // namespace ms::model
