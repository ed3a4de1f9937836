#pragma once
// What the studio derives from a whole clip once: the root's path on the floor and where the feet are
// in contact with it. Plain C++ (no VTK, no Qt), testable without a display.
//
// Foot contact (reference-field.md C6, GenMoStyle's rule converted to metres after the unit guess):
// a foot joint is in contact at a frame when
//   - its height above the floor (y, metres, after SkeletonGeometry's scale and floor offset) is below
//     kAnkleContactHeight (0.17 m, GenMoStyle's 3.0 CMU units) for an ankle/foot joint or
//     kToeContactHeight (0.11 m, 2.0 CMU units) for a toe joint, and
//   - its speed is below kContactSpeed (0.38 m/s: GenMoStyle's squared per-frame displacement of 0.05
//     CMU units^2 at 30 fps), measured by central differences so it does not depend on the clip's fps.
// A side (left or right foot) is in contact when its ankle or its toe is.

#include "render/skeleton_geometry.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ms::render {

inline constexpr double kAnkleContactHeight = 0.17; // metres
inline constexpr double kToeContactHeight = 0.11; // metres
inline constexpr double kContactSpeed = 0.38; // metres per second

struct FootTrack {
    int joint = -1; // joint index in the skeleton
    BodySide side = BodySide::Left;
    bool toe = false; // toe joint (else ankle/foot)
    std::vector<bool> contact; // per frame
};

struct ClipAnalysis {
    std::vector<Eigen::Vector3d> rootPath; // centre joint per frame, metres (y as in the clip)
    std::vector<FootTrack> feet; // ankle and toe joints of both sides found by name
    std::vector<bool> leftContact; // per frame: any left foot joint in contact
    std::vector<bool> rightContact; // per frame: any right foot joint in contact
};

// One forward-kinematics pass over every frame.
ClipAnalysis analyseClip(const SkeletonGeometry& geometry);

// Yaw (radians, about +Y) of the world rotation `q`: the twist part of its swing-twist split.
double yawOf(const Eigen::Quaterniond& q);

// In-place view: moves `positions` so the centre joint sits at x = z = 0 and rotates them about Y by
// -yaw (the centre joint's world yaw), so the root's translation on the floor and its turning are removed.
void makeInPlace(std::vector<Eigen::Vector3d>& positions, int centreJoint, double yaw);

} // namespace ms::render
