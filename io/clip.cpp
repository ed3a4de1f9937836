#include "io/clip.h"
#include "io/clip_values.h"
#include "io/limits.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace ms::io {

namespace {
constexpr std::string_view kChannelNames[]
    = { "Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation" };

bool equalsIgnoreCase(std::string_view a, std::string_view b)
{
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
        return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
    });
}
} // namespace

std::string_view toString(Channel channel)
{
    return kChannelNames[int(channel)];
}

std::optional<Channel> channelFromName(std::string_view name)
{
    for (int i = 0; i < 6; ++i)
        if (equalsIgnoreCase(name, kChannelNames[i]))
            return Channel(i);
    return std::nullopt;
}

int Skeleton::channelCount() const
{
    int n = 0;
    for (const Joint& j : joints)
        n += int(j.channels.size());
    return n;
}

int Skeleton::jointCountWithoutEndSites() const
{
    return int(std::count_if(joints.begin(), joints.end(), [](const Joint& j) { return !j.isEndSite; }));
}

std::vector<int> Skeleton::roots() const
{
    std::vector<int> out;
    for (int i = 0; i < size(); ++i)
        if (joints[i].parent < 0)
            out.push_back(i);
    return out;
}

int Skeleton::find(std::string_view name) const
{
    for (int i = 0; i < size(); ++i)
        if (joints[i].name == name)
            return i;
    return -1;
}

std::vector<int> Skeleton::channelOffsets() const
{
    std::vector<int> out(joints.size());
    int n = 0;
    for (std::size_t i = 0; i < joints.size(); ++i) {
        out[i] = n;
        n += int(joints[i].channels.size());
    }
    return out;
}

std::optional<RotationOrder> Skeleton::rotationOrder(int joint) const
{
    Axis axes[3];
    int n = 0;
    for (Channel c : joints[joint].channels) {
        if (isPosition(c))
            continue;
        if (n == 3)
            return std::nullopt;
        axes[n++] = axisOf(c);
    }
    if (n != 3)
        return std::nullopt;
    return rotationOrderFromAxes(axes[0], axes[1], axes[2]);
}

std::string Skeleton::validate() const
{
    for (int i = 0; i < size(); ++i) {
        const Joint& j = joints[i];
        if (j.parent >= i)
            return "joint '" + j.name + "' comes before its parent";
        if (j.parent >= 0 && joints[j.parent].isEndSite)
            return "end site '" + joints[j.parent].name + "' has a child";
        if (j.isEndSite && !j.channels.empty())
            return "end site '" + j.name + "' has channels";
        if (j.channels.size() > 6)
            return "joint '" + j.name + "' has more than 6 channels";
    }
    return {};
}

void Clip::resetTransforms(int frames)
{
    frameCount = frames;
    const std::size_t n = std::size_t(frames) * skeleton.size();
    translations.resize(n);
    rotations.assign(n, Eigen::Quaterniond::Identity());
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < skeleton.size(); ++j)
            translation(f, j) = skeleton.joints[j].offset;
}

namespace {
// q * (cos, sin * axis): the product with a single-axis rotation written out (a third of the work of
// a general quaternion product; this runs for every channel of every frame a reader reads).
inline void multiplyByAxisRotation(double& w, double& x, double& y, double& z, Axis axis, double c, double s)
{
    const double w0 = w, x0 = x, y0 = y, z0 = z;
    switch (axis) {
    case Axis::X:
        w = w0 * c - x0 * s;
        x = x0 * c + w0 * s;
        y = y0 * c + z0 * s;
        z = z0 * c - y0 * s;
        break;
    case Axis::Y:
        w = w0 * c - y0 * s;
        x = x0 * c - z0 * s;
        y = y0 * c + w0 * s;
        z = z0 * c + x0 * s;
        break;
    case Axis::Z:
        w = w0 * c - z0 * s;
        x = x0 * c + y0 * s;
        y = y0 * c - x0 * s;
        z = z0 * c + w0 * s;
        break;
    }
}
} // namespace

void applyChannelRow(Clip& clip, int frame, const double* row)
{
    const Skeleton& sk = clip.skeleton;
    for (int j = 0; j < sk.size(); ++j) {
        const Joint& joint = sk.joints[j];
        Eigen::Vector3d t = joint.offset;
        double w = 1, x = 0, y = 0, z = 0;
        for (Channel c : joint.channels) {
            const double v = *row++;
            if (isPosition(c)) {
                t[int(axisOf(c))] = v;
            } else {
                const double half = 0.5 * degToRad(v);
                multiplyByAxisRotation(w, x, y, z, axisOf(c), std::cos(half), std::sin(half));
            }
        }
        clip.translation(frame, j) = t;
        clip.rotation(frame, j) = quatFromWxyz(w, x, y, z);
    }
}

void channelRowFromTransforms(const Clip& clip, int frame, const double* previousRow, double* row)
{
    const Skeleton& sk = clip.skeleton;
    for (int j = 0; j < sk.size(); ++j) {
        const Joint& joint = sk.joints[j];
        const Eigen::Vector3d& t = clip.translation(frame, j);
        const Eigen::Quaterniond& q = clip.rotation(frame, j);

        // Rotation channels in listed order; a joint with an incomplete order gets the angles of the
        // full order that starts with its axes (lossy for the missing axis, which such files cannot hold).
        Axis listed[3] = { Axis::X, Axis::Y, Axis::Z };
        int rotIndex[3] = { -1, -1, -1 };
        int nRot = 0;
        for (int k = 0; k < int(joint.channels.size()); ++k) {
            const Channel c = joint.channels[k];
            if (isPosition(c)) {
                row[k] = t[int(axisOf(c))];
            } else if (nRot < 3) {
                listed[nRot] = axisOf(c);
                rotIndex[nRot++] = k;
            } else {
                row[k] = 0.0;
            }
        }
        if (nRot > 0) {
            // Complete the order with the unused axes.
            bool used[3] = { false, false, false };
            for (int r = 0; r < nRot; ++r)
                used[int(listed[r])] = true;
            int fill = nRot;
            for (int a = 0; a < 3 && fill < 3; ++a)
                if (!used[a])
                    listed[fill++] = Axis(a);
            const auto order = rotationOrderFromAxes(listed[0], listed[1], listed[2]);
            Eigen::Vector3d angles;
            if (!order) {
                angles.setZero(); // repeated axes (proper Euler): cannot be derived, written as zero
            } else if (previousRow) {
                Eigen::Vector3d prev(0, 0, 0);
                for (int r = 0; r < nRot; ++r)
                    prev[r] = degToRad(previousRow[rotIndex[r]]);
                angles = quaternionToEulerNear(q, *order, prev);
            } else {
                angles = quaternionToEuler(q, *order);
            }
            for (int r = 0; r < nRot; ++r)
                row[rotIndex[r]] = radToDeg(angles[r]);
        }
        row += joint.channels.size();
        if (previousRow)
            previousRow += joint.channels.size();
    }
}

ChannelMatrix channelMatrix(const Clip& clip)
{
    const int cols = clip.skeleton.channelCount();
    if (clip.sourceChannels.rows() == clip.frameCount && clip.sourceChannels.cols() == cols)
        return clip.sourceChannels;
    ChannelMatrix out(clip.frameCount, cols);
    for (int f = 0; f < clip.frameCount; ++f)
        channelRowFromTransforms(clip, f, f > 0 ? out.row(f - 1).data() : nullptr, out.row(f).data());
    return out;
}

std::string clipValueProblem(const Clip& clip)
{
    const Skeleton& sk = clip.skeleton;
    const auto invalid = [](double v) { return !(std::abs(v) <= limits::kMaxClipValue); }; // nan fails too
    const auto shown = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        return std::string(buf);
    };
    const auto where = [&](int joint, Eigen::Index frame) {
        const std::string& name = sk.joints[std::size_t(joint)].name;
        return "joint '" + (name.empty() ? "#" + std::to_string(joint) : name) + "'"
            + (frame >= 0 ? ", frame " + std::to_string(frame + 1) : std::string());
    };
    const std::string limit = " (not finite or beyond +-1e8, which no motion holds)";
    for (int j = 0; j < sk.size(); ++j)
        for (int k = 0; k < 3; ++k)
            if (invalid(sk.joints[std::size_t(j)].offset[k]))
                return where(j, -1) + ": offset " + shown(sk.joints[std::size_t(j)].offset[k]) + limit;
    const std::size_t J = std::size_t(std::max(1, sk.size()));
    for (std::size_t i = 0; i < clip.translations.size(); ++i)
        for (int k = 0; k < 3; ++k)
            if (invalid(clip.translations[i][k]))
                return where(int(i % J), Eigen::Index(i / J)) + ": position " + shown(clip.translations[i][k]) + limit;
    for (std::size_t i = 0; i < clip.rotations.size(); ++i)
        if (!clip.rotations[i].coeffs().allFinite() || clip.rotations[i].norm() < 1e-12)
            return where(int(i % J), Eigen::Index(i / J)) + ": the rotation is not a finite, non-zero quaternion";
    if (clip.sourceChannels.size() > 0) {
        const std::vector<int> first = sk.channelOffsets();
        for (Eigen::Index f = 0; f < clip.sourceChannels.rows(); ++f)
            for (Eigen::Index c = 0; c < clip.sourceChannels.cols(); ++c) {
                if (!invalid(clip.sourceChannels(f, c)))
                    continue;
                int joint = 0;
                while (joint + 1 < sk.size() && first[std::size_t(joint + 1)] <= c)
                    ++joint;
                return where(joint, f) + ": channel value " + shown(clip.sourceChannels(f, c)) + limit;
            }
    }
    return {};
}

} // namespace ms::io
