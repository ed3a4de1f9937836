#include "io/foot_contact.h"

#include "io/kinematics.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace ms::io {

std::vector<FootTrack> findFeet(const Skeleton& skeleton)
{
    std::vector<FootTrack> feet;
    for (int j = 0; j < skeleton.size(); ++j) {
        const Joint& joint = skeleton.joints[std::size_t(j)];
        if (joint.isEndSite)
            continue;
        const NameSide side = sideOfName(joint.name);
        if (side == NameSide::None)
            continue;
        std::string low = joint.name;
        std::transform(low.begin(), low.end(), low.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        const bool toe = low.find("toe") != std::string::npos;
        const bool ankle = !toe && (low.find("foot") != std::string::npos || low.find("ankle") != std::string::npos);
        if (!toe && !ankle)
            continue;
        FootTrack t;
        t.joint = j;
        t.side = side;
        t.kind = toe ? FootJoint::Toe : FootJoint::Ankle;
        feet.push_back(std::move(t));
    }
    return feet;
}

FootContacts footContacts(const Clip& clip, double cmPerUnit, const FootContactRule& rule)
{
    FootContacts out;
    const int frames = clip.frameCount;
    out.feet = findFeet(clip.skeleton);
    out.left.assign(std::size_t(std::max(0, frames)), false);
    out.right = out.left;
    if (frames <= 0)
        return out;

    // Foot positions in cm, and the floor (the lowest joint of the clip).
    std::vector<std::vector<Eigen::Vector3d>> track(out.feet.size(), std::vector<Eigen::Vector3d>(std::size_t(frames)));
    double floor = std::numeric_limits<double>::infinity();
    GlobalPose pose;
    for (int f = 0; f < frames; ++f) {
        forwardKinematics(clip, f, pose);
        for (const Eigen::Vector3d& p : pose.positions)
            floor = std::min(floor, p.y() * cmPerUnit);
        for (std::size_t k = 0; k < out.feet.size(); ++k)
            track[k][std::size_t(f)] = pose.positions[std::size_t(out.feet[k].joint)] * cmPerUnit;
    }
    // Displacements per frame of the clip, stretched to per 1/30 s (exactly 1 for a 30 fps clip).
    const double frameTime = clip.frameTime > 0 ? clip.frameTime : 1.0 / kFootContactFps;
    const double toRuleFrame = (1.0 / kFootContactFps) / frameTime;
    for (std::size_t k = 0; k < out.feet.size(); ++k) {
        FootTrack& t = out.feet[k];
        t.contact.assign(std::size_t(frames), false);
        const std::vector<Eigen::Vector3d>& p = track[k];
        for (int f = 0; f < frames; ++f) {
            const int a = f + 1 < frames ? f : std::max(0, f - 1);
            const int b = std::min(a + 1, frames - 1);
            Eigen::Vector3d here = p[std::size_t(f)];
            here.y() -= floor;
            const Eigen::Vector3d next = here + (p[std::size_t(b)] - p[std::size_t(a)]) * toRuleFrame;
            const bool c = footInContact(here, next, t.kind, rule);
            t.contact[std::size_t(f)] = c;
            if (c)
                (t.side == NameSide::Left ? out.left : out.right)[std::size_t(f)] = true;
        }
    }
    return out;
}

double footSkating(const Clip& clip, double cmPerUnit, const FootContactRule& rule)
{
    const FootContacts contacts = footContacts(clip, cmPerUnit, rule);
    double sum = 0;
    long long count = 0;
    GlobalPose here, next;
    for (int f = 0; f + 1 < clip.frameCount; ++f) {
        bool any = false;
        for (const FootTrack& t : contacts.feet)
            any = any || t.contact[std::size_t(f)];
        if (!any)
            continue;
        forwardKinematics(clip, f, here);
        forwardKinematics(clip, f + 1, next);
        for (const FootTrack& t : contacts.feet) {
            if (!t.contact[std::size_t(f)])
                continue;
            const Eigen::Vector3d d
                = (next.positions[std::size_t(t.joint)] - here.positions[std::size_t(t.joint)]) * cmPerUnit;
            sum += std::hypot(d.x(), d.z()) / clip.frameTime;
            ++count;
        }
    }
    return count ? sum / double(count) : 0.0;
}

} // namespace ms::io
