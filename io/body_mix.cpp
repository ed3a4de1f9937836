#include "io/body_mix.h"

#include <algorithm>
#include <cmath>

namespace ms::io {

namespace {

bool isLowerSlot(BodySlot s)
{
    return s >= BodySlot::Hips && s <= BodySlot::RightToes;
}

bool isUpperSlot(BodySlot s)
{
    return s >= BodySlot::Neck; // neck, head, clavicles and arms
}

} // namespace

Result<std::vector<double>> bodyMixWeights(const Skeleton& skeleton, const JointMap& map)
{
    const int n = skeleton.size();
    for (int s = 0; s < kBodySlotCount; ++s)
        if (map.joints[std::size_t(s)] >= n)
            return makeError(Error::Kind::Unsupported,
                "the joint map's " + std::string(toString(BodySlot(s))) + " is joint "
                    + std::to_string(map.joints[std::size_t(s)]) + " of a skeleton of " + std::to_string(n)
                    + " joints");
    const int hips = map[BodySlot::Hips];
    const int neck = map[BodySlot::Neck] >= 0 ? map[BodySlot::Neck] : map[BodySlot::Head];
    if (hips < 0)
        return makeError(Error::Kind::Unsupported, "cannot mix body parts: the skeleton has no hips joint");
    if (neck < 0)
        return makeError(Error::Kind::Unsupported, "cannot mix body parts: the skeleton has no neck or head joint");

    // The spine chain: the joints from the neck's parent down to the hips' child.
    std::vector<int> chain;
    int j = skeleton.joints[std::size_t(neck)].parent;
    while (j >= 0 && j != hips) {
        chain.push_back(j);
        j = skeleton.joints[std::size_t(j)].parent;
    }
    const std::string neckName = skeleton.joints[std::size_t(neck)].name;
    const std::string hipsName = skeleton.joints[std::size_t(hips)].name;
    if (j != hips)
        return makeError(Error::Kind::Unsupported,
            "cannot mix body parts: the neck '" + neckName + "' does not hang below the hips '" + hipsName + "'");
    if (chain.empty())
        return makeError(Error::Kind::Unsupported,
            "cannot mix body parts: no spine joint between the hips '" + hipsName + "' and the neck '" + neckName
                + "' to blend along");
    std::reverse(chain.begin(), chain.end()); // from the hips up

    std::vector<double> weights(std::size_t(n), -1.0);
    std::vector<bool> onChain(std::size_t(n), false);
    for (std::size_t k = 0; k < chain.size(); ++k) {
        weights[std::size_t(chain[k])] = double(k + 1) / double(chain.size() + 1);
        onChain[std::size_t(chain[k])] = true;
    }
    // Parents come before children, so a joint's parent is decided when it is reached.
    for (int i = 0; i < n; ++i) {
        if (onChain[std::size_t(i)])
            continue;
        const std::optional<BodySlot> slot = map.slotOf(i);
        const int parent = skeleton.joints[std::size_t(i)].parent;
        double w = 0;
        if (slot && isLowerSlot(*slot))
            w = 0;
        else if (slot && isUpperSlot(*slot))
            w = 1;
        else if (parent < 0)
            w = 0; // a root above the hips, or a prop beside the body: the root comes from the lower body
        else if (onChain[std::size_t(parent)])
            w = 1; // hangs off the torso, beside the spine: rides with the upper body
        else
            w = weights[std::size_t(parent)];
        weights[std::size_t(i)] = w;
    }
    return weights;
}

std::string compareSkeletons(const Skeleton& a, const Skeleton& b)
{
    if (a.size() != b.size())
        return "the skeletons differ: " + std::to_string(a.size()) + " joints against " + std::to_string(b.size());
    for (int i = 0; i < a.size(); ++i) {
        const Joint& x = a.joints[std::size_t(i)];
        const Joint& y = b.joints[std::size_t(i)];
        if (x.name != y.name)
            return "the skeletons differ at joint " + std::to_string(i) + ": '" + x.name + "' against '" + y.name + "'";
        if (x.parent != y.parent || x.isEndSite != y.isEndSite)
            return "the skeletons differ at joint '" + x.name + "': another parent or end site";
    }
    return {};
}

Result<Clip> mixBodyParts(const Clip& upper, const Clip& lower, const JointMap& map)
{
    if (std::string why = compareSkeletons(upper.skeleton, lower.skeleton); !why.empty())
        return makeError(Error::Kind::Unsupported, "cannot mix body parts: " + why);
    if (upper.frameCount != lower.frameCount)
        return makeError(Error::Kind::Unsupported,
            "cannot mix body parts: the upper body has " + std::to_string(upper.frameCount) + " frames, the lower body "
                + std::to_string(lower.frameCount));
    if (std::abs(upper.frameTime - lower.frameTime) > 1e-9 * std::max(1.0, lower.frameTime))
        return makeError(Error::Kind::Unsupported,
            "cannot mix body parts: the upper body runs at " + std::to_string(upper.fps()) + " fps, the lower body at "
                + std::to_string(lower.fps()) + " fps");
    const std::size_t transforms = std::size_t(lower.frameCount) * std::size_t(lower.skeleton.size());
    if (upper.rotations.size() != transforms || lower.rotations.size() != transforms
        || upper.translations.size() != transforms || lower.translations.size() != transforms)
        return makeError(Error::Kind::Unsupported, "cannot mix body parts: a clip's transforms do not fill its frames");
    Result<std::vector<double>> weights = bodyMixWeights(lower.skeleton, map);
    if (!weights)
        return weights.error();

    Clip out = lower;
    out.sourceChannels.resize(0, 0);
    const int n = lower.skeleton.size();
    for (int f = 0; f < lower.frameCount; ++f) {
        for (int j = 0; j < n; ++j) {
            const double w = (*weights)[std::size_t(j)];
            if (w <= 0)
                continue;
            if (w >= 1) {
                out.rotation(f, j) = upper.rotation(f, j);
                out.translation(f, j) = upper.translation(f, j);
                continue;
            }
            out.rotation(f, j) = slerpShortest(lower.rotation(f, j), upper.rotation(f, j), w);
            out.translation(f, j) = (1 - w) * lower.translation(f, j) + w * upper.translation(f, j);
        }
    }
    return out;
}

Result<Clip> mixBodyParts(const Clip& upper, const Clip& lower)
{
    Result<JointMap> map = detectJointMap(lower.skeleton);
    if (!map)
        return makeError(map.error().kind, "cannot mix body parts: " + map.error().message, map.error().file);
    return mixBodyParts(upper, lower, *map);
}

} // namespace ms::io
