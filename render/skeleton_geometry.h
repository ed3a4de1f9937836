#pragma once
// The drawable form of a clip: which links are drawn as bones, how thick, and how file units map to
// the metre, Y-up scene. Plain C++ (no VTK, no GL), so it is testable without a display.

#include "io/clip.h"
#include "io/kinematics.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace ms::render {

// Largest bone radius in metres (BVHView's default capsule radius).
inline constexpr double kMaxBoneRadius = 0.04;
// Height a clip of unknown unit is scaled to, metres.
inline constexpr double kNormalisedHeight = 1.75;

// How a clip is placed in the scene.
struct DisplayScale {
    io::LengthUnit unit = io::LengthUnit::Unknown; // declared by the file, else guessed from the height
    double metresPerUnit = 1.0; // includes the normalisation to 1.75 m for Unknown
    double floorOffset = 0.0; // metres added to y (only for clips far off the floor)
    double standingHeight = 0.0; // frame 0, metres
};

// Which side of the body a joint or bone belongs to, from its name (or its parent's).
enum class BodySide : unsigned char { Centre, Left, Right };

// A drawn link between a joint and its parent.
struct Bone {
    int parent = -1;
    int child = -1;
    double radius = kMaxBoneRadius; // metres
    BodySide side = BodySide::Centre;
};

class SkeletonGeometry
{
public:
    // Analyses the clip once: unit guess, floor offset, the links worth drawing. `clip` must not be null.
    explicit SkeletonGeometry(std::shared_ptr<const io::Clip> clip);

    const io::Clip& clip() const { return *m_clip; }
    const DisplayScale& scale() const { return m_scale; }
    int frameCount() const { return m_clip->frameCount; }

    // Links drawn as bones: no zero-length links, no link from a static reference root (Bandai-Namco's
    // joint_Root) to the hips, nothing longer than 1.5x the standing height.
    const std::vector<Bone>& bones() const { return m_bones; }
    // Joints that touch a drawn bone, and the sphere radius of each (metres).
    const std::vector<int>& drawnJoints() const { return m_drawnJoints; }
    const std::vector<double>& jointRadii() const { return m_jointRadii; }
    const std::vector<BodySide>& jointSides() const { return m_jointSides; }

    // World positions of every joint in metres at `frame` (clamped into the clip). Empty for a clip
    // without frames. Reuses `scratch` to avoid allocations per frame.
    void jointPositions(int frame, std::vector<Eigen::Vector3d>& out, io::GlobalPose& scratch) const;

    // Unit vector from the character's right side to its left side, horizontal, from the mirrored joint
    // pairs at the given positions; +X when the skeleton has no recognisable sides.
    Eigen::Vector3d leftAxis(const std::vector<Eigen::Vector3d>& positions) const;
    // The joint the camera follows (the first root with drawn bones below it, usually the hips).
    int centreJoint() const { return m_centreJoint; }

private:
    std::shared_ptr<const io::Clip> m_clip;
    DisplayScale m_scale;
    std::vector<Bone> m_bones;
    std::vector<int> m_drawnJoints;
    std::vector<double> m_jointRadii;
    std::vector<BodySide> m_jointSides;
    std::vector<std::pair<int, int>> m_sidePairs; // (left, right)
    int m_centreJoint = 0;
};

} // namespace ms::render
