#pragma once
// What the studio derives from a whole clip once, when it is loaded: the root's path on the floor,
// where the feet touch the floor (the shared rule of io/foot_contact.h, in the clip's own units and
// frame rate) and the space the motion covers. Plain C++ (no VTK, no Qt), testable without a display.

#include "io/foot_contact.h"
#include "render/skeleton_geometry.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace ms::render {

struct ClipAnalysis {
    std::vector<Eigen::Vector3d> rootPath; // centre joint per frame, metres (y as in the scene)
    io::FootContacts contacts; // per foot joint and per side, per frame
    Eigen::AlignedBox3d motionBounds; // every drawn joint over the whole clip, metres
    const std::vector<bool>& leftContact() const { return contacts.left; }
    const std::vector<bool>& rightContact() const { return contacts.right; }
};

// One forward-kinematics pass over every frame, plus the contact rule's own pass.
ClipAnalysis analyseClip(const SkeletonGeometry& geometry);

// Yaw (radians, about +Y) of the world rotation `q`: the twist part of its swing-twist split.
double yawOf(const Eigen::Quaterniond& q);

// In-place view: moves `positions` so the centre joint sits at x = z = 0 and rotates them about Y by
// -yaw (the centre joint's world yaw), so the root's translation on the floor and its turning are removed.
void makeInPlace(std::vector<Eigen::Vector3d>& positions, int centreJoint, double yaw);

} // namespace ms::render
