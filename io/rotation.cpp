#include "io/rotation.h"

#include <algorithm>
#include <cmath>

namespace ms::io {

std::array<Axis, 3> axesOf(RotationOrder order)
{
    switch (order) {
    case RotationOrder::Xyz: return { Axis::X, Axis::Y, Axis::Z };
    case RotationOrder::Xzy: return { Axis::X, Axis::Z, Axis::Y };
    case RotationOrder::Yxz: return { Axis::Y, Axis::X, Axis::Z };
    case RotationOrder::Yzx: return { Axis::Y, Axis::Z, Axis::X };
    case RotationOrder::Zxy: return { Axis::Z, Axis::X, Axis::Y };
    case RotationOrder::Zyx: return { Axis::Z, Axis::Y, Axis::X };
    }
    return { Axis::X, Axis::Y, Axis::Z };
}

std::string_view toString(RotationOrder order)
{
    switch (order) {
    case RotationOrder::Xyz: return "XYZ";
    case RotationOrder::Xzy: return "XZY";
    case RotationOrder::Yxz: return "YXZ";
    case RotationOrder::Yzx: return "YZX";
    case RotationOrder::Zxy: return "ZXY";
    case RotationOrder::Zyx: return "ZYX";
    }
    return "?";
}

std::string_view toString(Axis axis)
{
    return std::string_view("XYZ").substr(std::size_t(axis), 1);
}

std::optional<RotationOrder> rotationOrderFromAxes(Axis a1, Axis a2, Axis a3)
{
    for (RotationOrder order : kAllRotationOrders) {
        const auto axes = axesOf(order);
        if (axes[0] == a1 && axes[1] == a2 && axes[2] == a3)
            return order;
    }
    return std::nullopt;
}

Eigen::Quaterniond axisRotation(Axis axis, double angle)
{
    const double s = std::sin(0.5 * angle);
    const double c = std::cos(0.5 * angle);
    switch (axis) {
    case Axis::X: return quatFromWxyz(c, s, 0, 0);
    case Axis::Y: return quatFromWxyz(c, 0, s, 0);
    case Axis::Z: return quatFromWxyz(c, 0, 0, s);
    }
    return Eigen::Quaterniond::Identity();
}

Eigen::Quaterniond eulerToQuaternion(const Eigen::Vector3d& angles, RotationOrder order)
{
    const auto axes = axesOf(order);
    return axisRotation(axes[0], angles[0]) * axisRotation(axes[1], angles[1]) * axisRotation(axes[2], angles[2]);
}

Eigen::Vector3d quaternionToEuler(const Eigen::Quaterniond& q, RotationOrder order)
{
    // For R = Ri(a) Rj(b) Rk(c): R(i,k) = s*sin(b), where s is +1 for cyclic (i,j,k) and -1 otherwise;
    // a and c follow from the row i and column k entries (derivation in tests/io/tst_rotation.cpp).
    const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
    const auto axes = axesOf(order);
    const int i = int(axes[0]), j = int(axes[1]), k = int(axes[2]);
    const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
    const double sinB = std::clamp(s * r(i, k), -1.0, 1.0);
    double a = 0, b = std::asin(sinB), c = 0;
    if (std::abs(sinB) < 1.0 - 1e-12) {
        a = std::atan2(-s * r(j, k), r(k, k));
        c = std::atan2(-s * r(i, j), r(i, i));
    } else {
        // Gimbal lock: only a + c (or a - c) is defined. Put it all in a: Ri(a) = R * Rk(0)^-1 * Rj(b)^-1.
        const Eigen::Matrix3d ri = r * axisRotation(axes[1], b).conjugate().toRotationMatrix();
        const int j2 = (i + 1) % 3, k2 = (i + 2) % 3;
        a = std::atan2(ri(k2, j2), ri(j2, j2));
    }
    return { a, b, c };
}

namespace {
double wrapNear(double angle, double target)
{
    return angle + 2.0 * kPi * std::round((target - angle) / (2.0 * kPi));
}
} // namespace

Eigen::Vector3d quaternionToEulerNear(const Eigen::Quaterniond& q, RotationOrder order, const Eigen::Vector3d& previous)
{
    const Eigen::Vector3d e = quaternionToEuler(q, order);
    // Every three-axis order has a second solution (a + pi, pi - b, c + pi).
    Eigen::Vector3d candidates[2] = { e, { e[0] + kPi, kPi - e[1], e[2] + kPi } };
    Eigen::Vector3d best;
    double bestDistance = INFINITY;
    for (Eigen::Vector3d& cand : candidates) {
        for (int axis = 0; axis < 3; ++axis)
            cand[axis] = wrapNear(cand[axis], previous[axis]);
        const double distance = (cand - previous).squaredNorm();
        if (distance < bestDistance) {
            bestDistance = distance;
            best = cand;
        }
    }
    // Nearest the previous frame's angles, but never past +-360 degrees: unbounded unwrapping drifted to
    // 1,303 degrees on imported clips. A joint that keeps turning steps back by a whole turn at +-360 (the
    // same rotation) and goes on from there.
    for (int axis = 0; axis < 3; ++axis) {
        if (best[axis] > 2.0 * kPi)
            best[axis] -= 2.0 * kPi;
        else if (best[axis] < -2.0 * kPi)
            best[axis] += 2.0 * kPi;
    }
    return best;
}

Eigen::Quaterniond slerpShortest(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t)
{
    // Eigen's slerp already takes the shorter arc; kept as a named helper so the choice is explicit.
    return a.slerp(t, b);
}

} // namespace ms::io
