#pragma once
// Measures of what a stylized clip kept of its content, torch-free: how high each hand reaches (the
// laterality of one-hand actions) and where the body travels (the heading of travel every second and
// the length of the path). The quality tests compare a result with its content through these.

#include "model/features.h"

#include "io/clip.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace ms::model {

// Model slots of the hands (model/features.h's order).
inline constexpr int kLeftHandSlot = 16;
inline constexpr int kRightHandSlot = 20;

// The highest point each hand reaches over a clip, above the clip's floor (the lowest point of any
// joint over the whole clip, as the feature pipeline places the floor). Units of the track (cm).
struct HandPeaks {
    double left = 0, right = 0;
};
HandPeaks handPeakHeights(const JointTrack& track);

// The horizontal (x, z) path of a clip's hips in metres, one point a frame: the first joint with two or
// more children (the hips on every humanoid rig: legs and spine branch there), by forward kinematics,
// scaled by the clip's unit (io::clipUnit). Empty for a clip without frames.
struct GroundPath {
    std::vector<Eigen::Vector2d> xz; // metres
    double fps = 0;
};
GroundPath hipsGroundPath(const io::Clip& clip);

// Heading of travel (radians, atan2(dx, dz): 0 along +z, pi/2 along +x) over each whole second of the
// path: from the first frame of the second to the first frame of the next. nullopt for a second in
// which the hips travel less than `minSpeed` metres (standing: no direction to keep).
inline constexpr double kMinTravelSpeed = 0.2; // m/s
std::vector<std::optional<double>> travelHeadings(const GroundPath& path, double minSpeed = kMinTravelSpeed);

// The largest difference (degrees, 0-180) between the heading of `result` and that of `content`, over
// the seconds in which the content travels (a second the result does not travel at all counts as 180).
// `seconds`: how many seconds were compared (0: the content never travels; maxDegrees is 0 then).
struct HeadingDeviation {
    double maxDegrees = 0;
    int worstSecond = -1;
    int seconds = 0;
};
HeadingDeviation maxHeadingDeviation(
    const GroundPath& content, const GroundPath& result, double minSpeed = kMinTravelSpeed);

// Length of the path (metres): the sum of the frame-to-frame distances.
double pathLength(const GroundPath& path);
// pathLength(result) / pathLength(content); nullopt when the content does not travel (under 1 cm).
std::optional<double> pathLengthRatio(const GroundPath& content, const GroundPath& result);

} // namespace ms::model
