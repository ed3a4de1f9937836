#pragma once
// The editable, file-faithful motion model: a Skeleton plus per-frame local transforms.
//
// Units are those of the source file (BVH: whatever its author used, often cm); nothing is scaled on
// read, so a read/write round trip is exact. guessUnit() tells how to scale to metres for display.

#include "io/rotation.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ms::io {

enum class Channel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

std::string_view toString(Channel channel);
std::optional<Channel> channelFromName(std::string_view name); // case-insensitive
inline bool isPosition(Channel c)
{
    return c <= Channel::Zposition;
}
inline Axis axisOf(Channel c)
{
    return Axis(int(c) % 3);
}

struct Joint {
    std::string name;
    int parent = -1; // index into Skeleton::joints; -1 for a root
    Eigen::Vector3d offset { 0, 0, 0 }; // rest translation from the parent, file units
    std::vector<Channel> channels; // as listed in the file (any order, 0..6 of them)
    bool isEndSite = false; // BVH "End Site": no channels, never has children
};

struct Skeleton {
    // Parents come before children (checked by validate()); end sites are kept as flagged joints.
    std::vector<Joint> joints;

    int size() const { return int(joints.size()); }
    int channelCount() const;
    int jointCountWithoutEndSites() const;
    std::vector<int> roots() const;
    int find(std::string_view name) const; // -1 when absent; end sites included
    // Column of each joint's first channel in a frame (prefix sums of channel counts).
    std::vector<int> channelOffsets() const;
    // The rotation order of a joint with three distinct rotation channels; nullopt otherwise.
    std::optional<RotationOrder> rotationOrder(int joint) const;
    // Empty string when consistent, otherwise a sentence saying what is wrong.
    std::string validate() const;
};

// The most local transforms (frames x joints, end sites included) one clip may hold: 10 million, e.g.
// 100,000 frames (14 min at 120 fps) of 100 joints, 560 MB of transforms. Every reader and every
// operation that builds a clip (resampling included) refuses to go past it.
inline constexpr std::int64_t kMaxClipTransforms = 10'000'000;

// The longest frame time a clip may have: under one frame per second nothing is motion capture, and a
// longer value is usually milliseconds written as seconds.
inline constexpr double kMaxFrameTime = 1.0;

// Frames x channels, row-major so that one frame is contiguous as in the file.
using ChannelMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Clip {
    Skeleton skeleton;
    double frameTime = 1.0 / 30.0; // seconds per frame, > 0
    int frameCount = 0;

    // Local transforms, frame-major: index f * skeleton.size() + j. A joint's translation is its
    // position channels where present (they replace the OFFSET, per BVH), else its offset.
    std::vector<Eigen::Vector3d> translations;
    std::vector<Eigen::Quaterniond> rotations;

    // The channel values exactly as read (frames x skeleton.channelCount(), degrees for rotations),
    // so that writing back is exact. Empty when the clip came from elsewhere or was edited; the
    // BVH writer then derives channels from the transforms. Functions that edit transforms clear it.
    ChannelMatrix sourceChannels;

    std::filesystem::path sourcePath; // where it was read from, if anywhere
    std::string sourceFormat; // "BVH", "FBX", "glTF", ...
    // Metres per file unit when the file declares its unit (FBX GlobalSettings UnitScaleFactor, which
    // counts centimetres: 1 = cm, 100 = m, 2.54 = inch); 0 when it does not (BVH, glTF as written by
    // most tools). clipUnit() in io/kinematics.h prefers it to a guess from the height.
    double declaredMetresPerUnit = 0.0;
    std::vector<std::string> warnings; // what the reader had to repair or assume

    double fps() const { return frameTime > 0 ? 1.0 / frameTime : 0.0; }
    double duration() const { return frameCount > 1 ? (frameCount - 1) * frameTime : 0.0; }
    Eigen::Vector3d& translation(int frame, int joint)
    {
        return translations[std::size_t(frame) * skeleton.size() + joint];
    }
    const Eigen::Vector3d& translation(int frame, int joint) const
    {
        return translations[std::size_t(frame) * skeleton.size() + joint];
    }
    Eigen::Quaterniond& rotation(int frame, int joint)
    {
        return rotations[std::size_t(frame) * skeleton.size() + joint];
    }
    const Eigen::Quaterniond& rotation(int frame, int joint) const
    {
        return rotations[std::size_t(frame) * skeleton.size() + joint];
    }

    // Allocates identity transforms (offsets as translations) for frameCount frames.
    void resetTransforms(int frames);
};

// Fills `clip` transforms from one row of channel values (degrees), honouring each joint's order.
void applyChannelRow(Clip& clip, int frame, const double* row);

// The channel values of one frame derived from its transforms, in the skeleton's layout. Rotations
// take the Euler solution nearest `previousRow` when given (avoids flips across frames).
void channelRowFromTransforms(const Clip& clip, int frame, const double* previousRow, double* row);

// The whole channel matrix: sourceChannels when present, else derived frame by frame.
ChannelMatrix channelMatrix(const Clip& clip);

} // namespace ms::io
