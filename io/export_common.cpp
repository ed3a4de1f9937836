#include "io/export_common.h"

#include "io/clip_values.h"

#include <cmath>
#include <unordered_set>

namespace ms::io::detail {

namespace {
constexpr std::size_t kMaxNameLength = 1000;
}

std::vector<std::string> exportNodeNames(const Skeleton& sk, std::string& rootName)
{
    std::unordered_set<std::string> used;
    std::vector<std::string> names(sk.joints.size());
    const auto claim = [&](std::string name) {
        if (name.size() > kMaxNameLength)
            name.resize(kMaxNameLength);
        std::string unique = name;
        for (int i = 2; !used.insert(unique).second; ++i)
            unique = name + "_" + std::to_string(i);
        return unique;
    };
    for (int j = 0; j < sk.size(); ++j) {
        const Joint& joint = sk.joints[j];
        std::string name = joint.name;
        if (name.empty())
            name
                = joint.isEndSite && joint.parent >= 0 ? "EndSite_" + names[joint.parent] : "joint" + std::to_string(j);
        names[j] = claim(name);
    }
    rootName = claim("RootNode");
    return names;
}

ClipUnit exportUnit(const Clip& clip)
{
    const double skeletal = skeletonHeight(clip.skeleton);
    return clipUnit(clip, skeletal > 0 ? skeletal : standingHeight(clip));
}

std::string channelList(const Joint& joint)
{
    std::string out;
    for (Channel c : joint.channels)
        out += (out.empty() ? "" : " ") + std::string(toString(c));
    return out;
}

std::string exportProblem(const Clip& clip)
{
    const Skeleton& sk = clip.skeleton;
    if (sk.size() == 0)
        return "the clip has no joints";
    if (clip.frameCount < 1)
        return "the clip has no frames";
    if (!(clip.frameTime > 0) || !std::isfinite(clip.frameTime))
        return "the clip has no valid frame time";
    const std::size_t n = std::size_t(clip.frameCount) * std::size_t(sk.size());
    if (clip.translations.size() != n || clip.rotations.size() != n)
        return "the clip's transforms do not match its frame and joint counts";
    if (std::string problem = sk.validate(); !problem.empty())
        return problem;
    return clipValueProblem(clip);
}

} // namespace ms::io::detail
