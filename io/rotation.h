#pragma once
// Rotation helpers on Eigen. Angles are radians here; degrees appear only at the file edge.
//
// Convention (BVH, column vectors): a rotation listed as axes a1 a2 a3 is R = R(a1) * R(a2) * R(a3),
// i.e. intrinsic rotations in listed order. Quaternions are Eigen::Quaterniond; because Eigen's
// constructor is w-first but its storage is x,y,z,w, code outside this file builds and reads them
// only through quatFromWxyz()/quatToWxyz() so the order is always spelled out.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string_view>

namespace ms::io {

enum class Axis : unsigned char { X = 0, Y = 1, Z = 2 };

// A three-axis rotation order, first axis applied outermost: Zxy means R = Rz * Rx * Ry.
enum class RotationOrder : unsigned char { Xyz, Xzy, Yxz, Yzx, Zxy, Zyx };

inline constexpr std::array<RotationOrder, 6> kAllRotationOrders { RotationOrder::Xyz, RotationOrder::Xzy,
    RotationOrder::Yxz, RotationOrder::Yzx, RotationOrder::Zxy, RotationOrder::Zyx };

// The three axes of an order, in listed order.
std::array<Axis, 3> axesOf(RotationOrder order);
// "ZXY" etc.
std::string_view toString(RotationOrder order);
// "X", "Y" or "Z".
std::string_view toString(Axis axis);
// The order whose axes are a1 a2 a3; nullopt when they repeat.
std::optional<RotationOrder> rotationOrderFromAxes(Axis a1, Axis a2, Axis a3);

inline Eigen::Quaterniond quatFromWxyz(double w, double x, double y, double z)
{
    return { w, x, y, z };
}
inline std::array<double, 4> quatToWxyz(const Eigen::Quaterniond& q)
{
    return { q.w(), q.x(), q.y(), q.z() };
}

// Rotation of `angle` radians about one coordinate axis.
Eigen::Quaterniond axisRotation(Axis axis, double angle);

// R(a1) * R(a2) * R(a3) for angles (radians) given in the order's listed order.
Eigen::Quaterniond eulerToQuaternion(const Eigen::Vector3d& angles, RotationOrder order);

// Inverse of eulerToQuaternion: angles in listed order, first and third in (-pi, pi], middle in
// [-pi/2, pi/2]. At gimbal lock the third angle is 0.
Eigen::Vector3d quaternionToEuler(const Eigen::Quaterniond& q, RotationOrder order);

// Same, but of the two equivalent solutions (and their 2*pi wraps) returns the one nearest to
// `previous`, so a sequence of frames converts without flips; each angle stays within +-360 degrees
// (2 pi), so a joint that keeps turning jumps by 360 degrees there instead of growing without bound.
Eigen::Vector3d quaternionToEulerNear(
    const Eigen::Quaterniond& q, RotationOrder order, const Eigen::Vector3d& previous);

// Shortest-path spherical interpolation (hemisphere-corrected), t in [0, 1].
Eigen::Quaterniond slerpShortest(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t);

constexpr double kPi = 3.14159265358979323846;
constexpr double degToRad(double d)
{
    return d * (kPi / 180.0);
}
constexpr double radToDeg(double r)
{
    return r * (180.0 / kPi);
}

} // namespace ms::io
