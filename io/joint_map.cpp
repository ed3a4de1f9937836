#include "io/joint_map.h"

#include "io/body_side.h"
#include "io/file_io.h"
#include "io/json.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <set>
#include <sstream>

namespace ms::io {

namespace {

constexpr std::array<std::string_view, kBodySlotCount> kSlotNames { "Hips", "LeftUpperLeg", "LeftLowerLeg", "LeftFoot",
    "LeftToes", "RightUpperLeg", "RightLowerLeg", "RightFoot", "RightToes", "Spine", "Chest", "Neck", "Head",
    "LeftShoulder", "LeftUpperArm", "LeftLowerArm", "LeftHand", "RightShoulder", "RightUpperArm", "RightLowerArm",
    "RightHand" };

constexpr const char* kFormatTag = "motionstyle-joint-map";

// What a joint name says, before the skeleton's other names resolve the ambiguous ones.
enum class NameClass {
    None,
    Hips,
    SpineChain,
    Neck,
    Head,
    Clavicle,
    Shoulder, // a clavicle when an upper arm is named too, else the upper arm
    UpperArm,
    LowerArm,
    Hand,
    UpperLeg,
    LowerLeg,
    Ankle, // with an ankle, "foot" names the toes (SMPL)
    Foot,
    Toes,
};

bool sided(NameClass c)
{
    return c >= NameClass::Clavicle;
}

struct NameInfo {
    NameClass cls = NameClass::None;
    NameSide side = NameSide::None;
};

// Namespace gone ("mixamorig:", "Armature|"), side marker gone, lower case, no separators, known
// rig prefixes and trailing digits gone: "mixamorig:LeftForeArm" -> "forearm", "spine_01" -> "spine".
std::string coreName(const std::string& raw, NameSide& side)
{
    std::string name = raw;
    if (const std::size_t cut = name.find_last_of(":|"); cut != std::string::npos)
        name = name.substr(cut + 1);
    // Rig prefixes that end in a separator, before the side marker after them is looked for: VRoid's
    // "J_Bip_C_Hips" and "J_Bip_L_UpperLeg", iClone's "CC_Base_L_Thigh", "B_Hip_Left" (BCN_Epileptic.X).
    for (std::string_view prefix : { "J_Bip_C_", "J_Bip_", "CC_Base_", "B_" }) {
        if (name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0) {
            name.erase(0, prefix.size());
            break;
        }
    }
    const SideMarker marker = findSideMarker(name);
    side = marker.side;
    if (marker.side != NameSide::None)
        name.erase(marker.pos, marker.length);
    std::string core;
    for (char c : name)
        if (std::isalnum(static_cast<unsigned char>(c)))
            core += char(std::tolower(static_cast<unsigned char>(c)));
    for (std::string_view prefix : { "mixamorig", "bip001", "bip01", "def", "jnt", "bone" }) {
        if (core.rfind(prefix, 0) == 0 && core.size() > prefix.size()) {
            core.erase(0, prefix.size());
            while (!core.empty() && std::isdigit(static_cast<unsigned char>(core.front())))
                core.erase(0, 1);
            break;
        }
    }
    while (!core.empty() && std::isdigit(static_cast<unsigned char>(core.back())))
        core.pop_back();
    return core;
}

// The core without a trailing "Bend", "Twist", "Lower" or "Upper": DAZ splits long bones into halves
// ("lShldrBend", "lShldrTwist") and the torso into pairs ("abdomenLower", "chestUpper", "neckLower"),
// iClone and Unreal add twist bones ("NeckTwist01", "upperarm_twist_01_l"). The halves then name the
// same part, and the shallowest of them plays the slot.
std::string withoutPartSuffix(const std::string& core)
{
    for (std::string_view suffix : { "bend", "twist", "lower", "upper" })
        if (core.size() > suffix.size() && core.compare(core.size() - suffix.size(), suffix.size(), suffix) == 0)
            return core.substr(0, core.size() - suffix.size());
    return core;
}

NameInfo classify(const std::string& raw)
{
    NameInfo info;
    const std::string core = coreName(raw, info.side);
    // Leaf markers of exporters: "HeadTop_End", "Toe0Nub", "ToeTip", "Site" (looked for without a part
    // suffix: DAZ's "lThighBend" holds "end").
    const std::string body = withoutPartSuffix(core);
    for (std::string_view leaf : { "end", "nub", "tip", "site", "top" })
        if (body.size() > leaf.size() && body.find(leaf) != std::string::npos)
            return {};
    struct Entry {
        std::string_view name;
        NameClass cls;
    };
    static const Entry table[] = {
        { "hips", NameClass::Hips },
        { "pelvis", NameClass::Hips },
        { "spine", NameClass::SpineChain },
        { "chest", NameClass::SpineChain },
        { "upperchest", NameClass::SpineChain },
        { "abdomen", NameClass::SpineChain },
        { "torso", NameClass::SpineChain },
        { "lowerback", NameClass::SpineChain },
        { "upperback", NameClass::SpineChain },
        { "back", NameClass::SpineChain },
        { "waist", NameClass::SpineChain },
        { "neck", NameClass::Neck },
        { "head", NameClass::Head },
        { "clavicle", NameClass::Clavicle },
        { "collar", NameClass::Clavicle },
        { "collarbone", NameClass::Clavicle },
        { "shoulder", NameClass::Shoulder },
        { "upperarm", NameClass::UpperArm },
        { "arm", NameClass::UpperArm },
        { "uparm", NameClass::UpperArm },
        { "humerus", NameClass::UpperArm },
        { "forearm", NameClass::LowerArm },
        { "lowerarm", NameClass::LowerArm },
        { "elbow", NameClass::LowerArm },
        { "hand", NameClass::Hand },
        { "wrist", NameClass::Hand },
        { "upleg", NameClass::UpperLeg },
        { "upperleg", NameClass::UpperLeg },
        { "thigh", NameClass::UpperLeg },
        { "femur", NameClass::UpperLeg },
        { "leg", NameClass::LowerLeg },
        { "lowerleg", NameClass::LowerLeg },
        { "shin", NameClass::LowerLeg },
        { "calf", NameClass::LowerLeg },
        { "knee", NameClass::LowerLeg },
        { "ankle", NameClass::Ankle },
        { "foot", NameClass::Foot },
        { "toe", NameClass::Toes },
        { "toes", NameClass::Toes },
        { "toebase", NameClass::Toes },
        { "ball", NameClass::Toes },
        { "shldr", NameClass::Shoulder }, // DAZ: lCollar is the clavicle, lShldrBend the upper arm
        // The German names of 3ds Max's Biped (umlauts and sharp s dropped, as they are when the
        // name is read as bytes, or replaced by an underscore, or spelt out).
        { "becken", NameClass::Hips },
        { "wirbelsule", NameClass::SpineChain },
        { "wirbelsaule", NameClass::SpineChain },
        { "wirbelsaeule", NameClass::SpineChain },
        { "hals", NameClass::Neck },
        { "kopf", NameClass::Head },
        { "schlsselbein", NameClass::Clavicle },
        { "schlusselbein", NameClass::Clavicle },
        { "schluesselbein", NameClass::Clavicle },
        { "oberarm", NameClass::UpperArm },
        { "unterarm", NameClass::LowerArm },
        { "oberschenkel", NameClass::UpperLeg },
        { "unterschenkel", NameClass::LowerLeg },
        { "fu", NameClass::Foot },
        { "fus", NameClass::Foot },
        { "fuss", NameClass::Foot },
        { "zeh", NameClass::Toes },
        { "zehe", NameClass::Toes },
    };
    const auto lookUp = [&](const std::string& name) {
        for (const Entry& e : table)
            if (name == e.name)
                return e.cls;
        return NameClass::None;
    };
    info.cls = lookUp(core);
    if (info.cls == NameClass::None)
        info.cls = lookUp(withoutPartSuffix(core));
    // "LeftHip" is the thigh (100STYLE, SMPL); "Hips" with a side is nothing we know.
    if (core == "hip")
        info.cls = info.side == NameSide::None ? NameClass::Hips : NameClass::UpperLeg;
    if (info.cls != NameClass::None && sided(info.cls) != (info.side != NameSide::None))
        return {};
    return info;
}

struct Tree {
    const Skeleton& sk;
    std::vector<int> depth;
    std::vector<std::vector<int>> children; // without end sites

    explicit Tree(const Skeleton& s)
        : sk(s)
        , depth(std::size_t(s.size()), 0)
        , children(std::size_t(s.size()))
    {
        for (int j = 0; j < s.size(); ++j) {
            const int p = s.joints[std::size_t(j)].parent;
            if (p >= 0) {
                depth[std::size_t(j)] = depth[std::size_t(p)] + 1;
                if (!s.joints[std::size_t(j)].isEndSite)
                    children[std::size_t(p)].push_back(j);
            }
        }
    }
    bool isAncestor(int a, int j) const // a is j or above it
    {
        for (; j >= 0; j = sk.joints[std::size_t(j)].parent)
            if (j == a)
                return true;
        return false;
    }
    int commonAncestor(int a, int b) const
    {
        for (; a >= 0; a = sk.joints[std::size_t(a)].parent)
            if (isAncestor(a, b))
                return a;
        return -1;
    }
    // Joints from `top` (excluded) down to `bottom` (included), top first; empty when not below it.
    std::vector<int> pathDown(int top, int bottom) const
    {
        std::vector<int> path;
        for (int j = bottom; j >= 0 && j != top; j = sk.joints[std::size_t(j)].parent)
            path.push_back(j);
        if (!isAncestor(top, bottom))
            return {};
        std::reverse(path.begin(), path.end());
        return path;
    }
};

int shallowest(const std::vector<int>& joints, const Tree& tree)
{
    int best = -1;
    for (int j : joints)
        if (best < 0 || tree.depth[std::size_t(j)] < tree.depth[std::size_t(best)])
            best = j;
    return best;
}

// A family name for the messages and the saved file, from names only the scheme uses.
std::string schemeOf(const Skeleton& sk)
{
    auto has = [&](std::string_view part) {
        return std::any_of(
            sk.joints.begin(), sk.joints.end(), [&](const Joint& j) { return j.name.find(part) != std::string::npos; });
    };
    if (has("mixamorig"))
        return "Mixamo";
    if (has("joint_Root") || has("UpperLeg_L"))
        return "Bandai-Namco";
    if (has("LHipJoint") || has("LowerBack"))
        return "CMU";
    if (has("Bip0"))
        return "3ds Max Biped";
    if (has("LeftCollar") || has("Chest4"))
        return "100STYLE";
    if (has("leftThigh") || has("leftShin"))
        return "Rokoko";
    if (has("thigh_l") || has("clavicle_l"))
        return "Unreal";
    if (has("upper_arm.L") || has("thigh.L"))
        return "Rigify";
    if (has("L_Hip") || has("L_Knee"))
        return "SMPL";
    if (has("ThighBend") || has("ShldrBend") || has("lShldr"))
        return "DAZ Genesis";
    if (has("upperleg01") || has("lowerarm01"))
        return "MakeHuman";
    if (has("J_Bip_"))
        return "VRoid";
    if (has("CC_Base_"))
        return "iClone";
    if (has("LeftUpperLeg") || has("LeftLowerArm"))
        return "Mecanim";
    return "names";
}

JointMap mapByNames(const Skeleton& sk, const Tree& tree)
{
    JointMap map;
    std::vector<NameInfo> info(std::size_t(sk.size()));
    for (int j = 0; j < sk.size(); ++j)
        if (!sk.joints[std::size_t(j)].isEndSite)
            info[std::size_t(j)] = classify(sk.joints[std::size_t(j)].name);
    auto named = [&](NameClass cls, NameSide side) {
        std::vector<int> out;
        for (int j = 0; j < sk.size(); ++j)
            if (info[std::size_t(j)].cls == cls && info[std::size_t(j)].side == side)
                out.push_back(j);
        return out;
    };

    for (NameSide side : { NameSide::Left, NameSide::Right }) {
        const bool left = side == NameSide::Left;
        auto set = [&](BodySlot l, BodySlot r, const std::vector<int>& joints) {
            if (!joints.empty())
                map[left ? l : r] = shallowest(joints, tree);
        };
        std::vector<int> clavicles = named(NameClass::Clavicle, side);
        std::vector<int> upperArms = named(NameClass::UpperArm, side);
        const std::vector<int> shoulders = named(NameClass::Shoulder, side);
        // A "shoulder" is the clavicle or the upper arm, whichever is not named; with both named it is
        // neither (MakeHuman's shoulder01 sits between clavicle and upperarm01).
        if (clavicles.empty() && !upperArms.empty())
            clavicles = shoulders;
        else if (upperArms.empty())
            upperArms = shoulders;
        set(BodySlot::LeftShoulder, BodySlot::RightShoulder, clavicles);
        set(BodySlot::LeftUpperArm, BodySlot::RightUpperArm, upperArms);
        set(BodySlot::LeftLowerArm, BodySlot::RightLowerArm, named(NameClass::LowerArm, side));
        set(BodySlot::LeftHand, BodySlot::RightHand, named(NameClass::Hand, side));
        set(BodySlot::LeftUpperLeg, BodySlot::RightUpperLeg, named(NameClass::UpperLeg, side));
        set(BodySlot::LeftLowerLeg, BodySlot::RightLowerLeg, named(NameClass::LowerLeg, side));
        const std::vector<int> ankles = named(NameClass::Ankle, side);
        std::vector<int> feet = named(NameClass::Foot, side);
        std::vector<int> toes = named(NameClass::Toes, side);
        if (!ankles.empty()) {
            if (toes.empty())
                toes = feet;
            feet = ankles;
        }
        set(BodySlot::LeftFoot, BodySlot::RightFoot, feet);
        set(BodySlot::LeftToes, BodySlot::RightToes, toes);
    }

    // The hips: named, else where the legs meet.
    map[BodySlot::Hips] = shallowest(named(NameClass::Hips, NameSide::None), tree);
    if (map[BodySlot::Hips] < 0 && map[BodySlot::LeftUpperLeg] >= 0 && map[BodySlot::RightUpperLeg] >= 0) {
        const int meet = tree.commonAncestor(map[BodySlot::LeftUpperLeg], map[BodySlot::RightUpperLeg]);
        if (meet != map[BodySlot::LeftUpperLeg] && meet != map[BodySlot::RightUpperLeg])
            map[BodySlot::Hips] = meet;
    }
    // A node named Head that hangs off no spine or neck joint is not the body's (BCN_Epileptic.X has a
    // mesh frame "Head" beside its skeleton), when the rig names a spine or neck at all.
    std::vector<int> heads = named(NameClass::Head, NameSide::None);
    const auto onTheBody = [&](int j) {
        for (int a = sk.joints[std::size_t(j)].parent; a >= 0; a = sk.joints[std::size_t(a)].parent)
            if (info[std::size_t(a)].cls == NameClass::SpineChain || info[std::size_t(a)].cls == NameClass::Neck)
                return true;
        return false;
    };
    if (std::any_of(heads.begin(), heads.end(), onTheBody))
        heads.erase(std::remove_if(heads.begin(), heads.end(), [&](int j) { return !onTheBody(j); }), heads.end());
    else if (!named(NameClass::SpineChain, NameSide::None).empty() || !named(NameClass::Neck, NameSide::None).empty())
        heads.clear();
    map[BodySlot::Head] = shallowest(heads, tree);
    map[BodySlot::Neck] = shallowest(named(NameClass::Neck, NameSide::None), tree);
    // No head named: the joint that holds the eyes or the jaw is the head (BCN_Epileptic.X hangs its
    // face off B_Neck), and then no neck is named apart from it.
    if (map[BodySlot::Head] < 0) {
        std::vector<int> faceHolders;
        for (int j = 0; j < sk.size(); ++j) {
            NameSide side = NameSide::None;
            const std::string core = coreName(sk.joints[std::size_t(j)].name, side);
            if ((core == "eye" || core == "jaw") && sk.joints[std::size_t(j)].parent >= 0)
                faceHolders.push_back(sk.joints[std::size_t(j)].parent);
        }
        map[BodySlot::Head] = shallowest(faceHolders, tree);
        if (map[BodySlot::Head] >= 0 && map[BodySlot::Neck] == map[BodySlot::Head])
            map[BodySlot::Neck] = -1;
    }
    // Rigify's metarig names no neck or head: its spine bones are numbered, spine.004 (and .005) being
    // the neck and spine.006 the head. Without this the chain had no top and a Rigify skeleton fell
    // through to the geometry. Only when nothing else is named neck or head.
    if (map[BodySlot::Head] < 0 && map[BodySlot::Neck] < 0) {
        int neck = -1, head = -1;
        for (int j = 0; j < sk.size(); ++j) {
            std::string name = sk.joints[std::size_t(j)].name;
            if (const std::size_t cut = name.find_last_of(":|"); cut != std::string::npos)
                name = name.substr(cut + 1);
            for (std::string_view prefix : { "DEF-", "ORG-" })
                if (name.rfind(prefix, 0) == 0)
                    name.erase(0, prefix.size());
            if (name == "spine.004")
                neck = j;
            else if (name == "spine.006")
                head = j;
        }
        if (neck >= 0 && head >= 0 && tree.isAncestor(neck, head)) {
            map[BodySlot::Neck] = neck;
            map[BodySlot::Head] = head;
        }
    }

    // The spine chain: the joints between the hips and the neck (or head), by name when they are named
    // (Rigify's neck is "spine.004"), else all of them; the chest is where the arms branch off.
    const int top = map[BodySlot::Neck] >= 0 ? map[BodySlot::Neck] : map[BodySlot::Head];
    // Hips found where the legs meet may sit beside the spine rather than above it (BCN_Epileptic.X:
    // B_LowerPelvis holds the legs, its parent both it and the spine): then the hips are the joint above
    // both.
    if (map[BodySlot::Hips] >= 0 && top >= 0 && named(NameClass::Hips, NameSide::None).empty()
        && !tree.isAncestor(map[BodySlot::Hips], top))
        map[BodySlot::Hips] = tree.commonAncestor(map[BodySlot::Hips], top);
    // Legs that branch off the spine below a named pelvis (3ds Max's Biped hangs the thighs off its first
    // spine bone, as MotionCaptureROM.ase does): the hips are where the legs and the spine part.
    const int leftLeg = map[BodySlot::LeftUpperLeg], rightLeg = map[BodySlot::RightUpperLeg];
    if (map[BodySlot::Hips] >= 0 && top >= 0 && leftLeg >= 0 && rightLeg >= 0) {
        const int meet = tree.commonAncestor(leftLeg, rightLeg);
        if (meet >= 0 && meet != map[BodySlot::Hips] && meet != leftLeg && meet != rightLeg
            && tree.isAncestor(map[BodySlot::Hips], meet) && tree.isAncestor(meet, top))
            map[BodySlot::Hips] = meet;
    }
    const int hips = map[BodySlot::Hips];
    if (hips >= 0 && top >= 0) {
        std::vector<int> path = tree.pathDown(hips, top);
        if (!path.empty())
            path.pop_back(); // the neck or head itself
        std::vector<int> chain;
        for (int j : path)
            if (info[std::size_t(j)].cls == NameClass::SpineChain)
                chain.push_back(j);
        if (chain.empty())
            chain = path;
        if (!chain.empty()) {
            map[BodySlot::Spine] = chain.front();
            int branch = -1;
            const int la = map[BodySlot::LeftShoulder] >= 0 ? map[BodySlot::LeftShoulder] : map[BodySlot::LeftUpperArm];
            const int ra
                = map[BodySlot::RightShoulder] >= 0 ? map[BodySlot::RightShoulder] : map[BodySlot::RightUpperArm];
            if (la >= 0 && ra >= 0)
                branch = tree.commonAncestor(la, ra);
            if (branch >= 0 && branch != chain.front() && std::find(path.begin(), path.end(), branch) != path.end())
                map[BodySlot::Chest] = branch;
            else if (chain.size() > 1)
                map[BodySlot::Chest] = chain.back();
        }
    }
    map.scheme = schemeOf(sk);
    return map;
}

// --- by geometry, for rigs whose names say nothing ---------------------------------------------

std::vector<Eigen::Vector3d> restPositions(const Skeleton& sk)
{
    std::vector<Eigen::Vector3d> p(std::size_t(sk.size()), Eigen::Vector3d::Zero());
    for (int j = 0; j < sk.size(); ++j) {
        const Joint& joint = sk.joints[std::size_t(j)];
        p[std::size_t(j)] = (joint.parent >= 0 ? p[std::size_t(joint.parent)] : Eigen::Vector3d::Zero()) + joint.offset;
    }
    return p;
}

// From `start`, always into the child with the most joints below it: a limb from its root to its tip.
std::vector<int> mainChain(int start, const Tree& tree, const std::vector<int>& subtreeSize)
{
    std::vector<int> chain { start };
    for (int j = start; !tree.children[std::size_t(j)].empty();) {
        const auto& kids = tree.children[std::size_t(j)];
        j = *std::max_element(kids.begin(), kids.end(),
            [&](int a, int b) { return subtreeSize[std::size_t(a)] < subtreeSize[std::size_t(b)]; });
        chain.push_back(j);
    }
    return chain;
}

// The index in `chain` where the two longest consecutive bones start (thigh + shin, upper arm +
// forearm), with at least `after` joints after it; -1 when the chain is too short.
int longLimbStart(const std::vector<int>& chain, const std::vector<Eigen::Vector3d>& p, int after)
{
    int best = -1;
    double bestLength = 0;
    for (int i = 0; i + after < int(chain.size()); ++i) {
        const double l = (p[std::size_t(chain[std::size_t(i + 1)])] - p[std::size_t(chain[std::size_t(i)])]).norm()
            + (p[std::size_t(chain[std::size_t(i + 2)])] - p[std::size_t(chain[std::size_t(i + 1)])]).norm();
        if (l > bestLength * (1 + 1e-9)) {
            best = i;
            bestLength = l;
        }
    }
    return best;
}

JointMap mapByGeometry(const Skeleton& sk, const Tree& tree)
{
    JointMap map;
    map.scheme = "geometry";
    const int J = sk.size();
    const std::vector<Eigen::Vector3d> p = restPositions(sk);
    std::vector<int> subtree(std::size_t(J), 1);
    std::vector<double> lowY(static_cast<std::size_t>(J)), highY(static_cast<std::size_t>(J));
    for (int j = 0; j < J; ++j)
        lowY[std::size_t(j)] = highY[std::size_t(j)] = p[std::size_t(j)].y();
    for (int j = J - 1; j >= 0; --j) {
        const int parent = sk.joints[std::size_t(j)].parent;
        if (parent < 0 || sk.joints[std::size_t(j)].isEndSite)
            continue;
        subtree[std::size_t(parent)] += subtree[std::size_t(j)];
        lowY[std::size_t(parent)] = std::min(lowY[std::size_t(parent)], lowY[std::size_t(j)]);
        highY[std::size_t(parent)] = std::max(highY[std::size_t(parent)], highY[std::size_t(j)]);
    }
    double minY = 0, maxY = 0;
    for (int j = 0; j < J; ++j) {
        minY = std::min(minY, p[std::size_t(j)].y());
        maxY = std::max(maxY, p[std::size_t(j)].y());
    }
    const double height = maxY - minY;
    if (height <= 0)
        return map;

    // The hips: the first joint with two children reaching down (the legs) and one reaching up.
    for (int j = 0; j < J && map[BodySlot::Hips] < 0; ++j) {
        std::vector<int> kids = tree.children[std::size_t(j)];
        if (kids.size() < 3)
            continue;
        std::sort(kids.begin(), kids.end(), [&](int a, int b) { return lowY[std::size_t(a)] < lowY[std::size_t(b)]; });
        const double y = p[std::size_t(j)].y();
        const int up = *std::max_element(
            kids.begin(), kids.end(), [&](int a, int b) { return highY[std::size_t(a)] < highY[std::size_t(b)]; });
        if (lowY[std::size_t(kids[1])] > y - 0.25 * height || highY[std::size_t(up)] < y + 0.25 * height
            || up == kids[0] || up == kids[1])
            continue;
        map[BodySlot::Hips] = j;

        // Sides: the character's left is up x forward, forward being where the toes point (else +Z).
        std::array<std::vector<int>, 2> legs { mainChain(kids[0], tree, subtree), mainChain(kids[1], tree, subtree) };
        Eigen::Vector3d forward(0, 0, 1);
        const Eigen::Vector3d toeDir = p[std::size_t(legs[0].back())] - p[std::size_t(legs[0][legs[0].size() / 2])];
        if (Eigen::Vector2d(toeDir.x(), toeDir.z()).norm() > 0.05 * height)
            forward = Eigen::Vector3d(toeDir.x(), 0, toeDir.z()).normalized();
        const Eigen::Vector3d leftDir = Eigen::Vector3d::UnitY().cross(forward);
        const auto lateral = [&](int joint) { return (p[std::size_t(joint)] - p[std::size_t(j)]).dot(leftDir); };
        if (lateral(legs[0].back()) < lateral(legs[1].back()))
            std::swap(legs[0], legs[1]);
        for (int s = 0; s < 2; ++s) {
            const int i = longLimbStart(legs[std::size_t(s)], p, 2);
            if (i < 0)
                continue;
            const auto& c = legs[std::size_t(s)];
            map[s == 0 ? BodySlot::LeftUpperLeg : BodySlot::RightUpperLeg] = c[std::size_t(i)];
            map[s == 0 ? BodySlot::LeftLowerLeg : BodySlot::RightLowerLeg] = c[std::size_t(i + 1)];
            map[s == 0 ? BodySlot::LeftFoot : BodySlot::RightFoot] = c[std::size_t(i + 2)];
            if (i + 3 < int(c.size()))
                map[s == 0 ? BodySlot::LeftToes : BodySlot::RightToes] = c[std::size_t(i + 3)];
        }

        // The spine: always up into the child that reaches highest.
        std::vector<int> spine { up };
        for (int k = up; !tree.children[std::size_t(k)].empty();) {
            const auto& c = tree.children[std::size_t(k)];
            k = *std::max_element(
                c.begin(), c.end(), [&](int a, int b) { return highY[std::size_t(a)] < highY[std::size_t(b)]; });
            spine.push_back(k);
        }
        // The arms: the two branches off the spine that reach farthest to either side. Each joint's
        // reach over its whole subtree (end sites included) comes from one pass up the tree, parents
        // being before children: asking every joint of the skeleton for every branch took 8 s on a
        // skeleton of 60,000 joints.
        std::vector<double> mostLeft(static_cast<std::size_t>(J)), mostRight(static_cast<std::size_t>(J));
        for (int d = 0; d < J; ++d)
            mostLeft[std::size_t(d)] = mostRight[std::size_t(d)] = lateral(d);
        for (int d = J - 1; d >= 0; --d) {
            const int parent = sk.joints[std::size_t(d)].parent;
            if (parent < 0)
                continue;
            mostLeft[std::size_t(parent)] = std::max(mostLeft[std::size_t(parent)], mostLeft[std::size_t(d)]);
            mostRight[std::size_t(parent)] = std::min(mostRight[std::size_t(parent)], mostRight[std::size_t(d)]);
        }
        const std::set<int> onSpine(spine.begin(), spine.end());
        int leftArm = -1, rightArm = -1;
        double leftReach = 0, rightReach = 0;
        for (int k : spine) {
            for (int c : tree.children[std::size_t(k)]) {
                if (onSpine.count(c))
                    continue;
                if (mostLeft[std::size_t(c)] > leftReach) {
                    leftReach = mostLeft[std::size_t(c)];
                    leftArm = c;
                }
                if (-mostRight[std::size_t(c)] > rightReach) {
                    rightReach = -mostRight[std::size_t(c)];
                    rightArm = c;
                }
            }
        }
        if (leftArm < 0 || rightArm < 0 || leftArm == rightArm)
            break;
        const int chest = tree.commonAncestor(leftArm, rightArm);
        const auto at = std::find(spine.begin(), spine.end(), chest);
        if (at == spine.end())
            break;
        const std::size_t chestIndex = std::size_t(at - spine.begin());
        map[BodySlot::Spine] = spine.front();
        if (chestIndex > 0)
            map[BodySlot::Chest] = chest;
        // The head is the last joint before the tip (a tip joint with nothing below it is the head's end).
        const bool tipIsEnd = tree.children[std::size_t(spine.back())].empty()
            && std::none_of(
                sk.joints.begin(), sk.joints.end(), [&](const Joint& x) { return x.parent == spine.back(); });
        std::size_t headIndex = spine.size() - 1;
        if (tipIsEnd && headIndex > chestIndex + 2)
            --headIndex;
        if (headIndex > chestIndex)
            map[BodySlot::Head] = spine[headIndex];
        if (headIndex > chestIndex + 1)
            map[BodySlot::Neck] = spine[chestIndex + 1];
        for (int s = 0; s < 2; ++s) {
            const std::vector<int> c = mainChain(s == 0 ? leftArm : rightArm, tree, subtree);
            const int i = longLimbStart(c, p, 2);
            if (i < 0)
                continue;
            if (i > 0)
                map[s == 0 ? BodySlot::LeftShoulder : BodySlot::RightShoulder] = c[std::size_t(i - 1)];
            map[s == 0 ? BodySlot::LeftUpperArm : BodySlot::RightUpperArm] = c[std::size_t(i)];
            map[s == 0 ? BodySlot::LeftLowerArm : BodySlot::RightLowerArm] = c[std::size_t(i + 1)];
            map[s == 0 ? BodySlot::LeftHand : BodySlot::RightHand] = c[std::size_t(i + 2)];
        }
    }
    return map;
}

std::string slotList(const std::vector<BodySlot>& slots)
{
    std::string out;
    for (BodySlot s : slots)
        out += (out.empty() ? "" : ", ") + std::string(toString(s));
    return out;
}

} // namespace

std::string_view toString(BodySlot slot)
{
    return kSlotNames[std::size_t(slot)];
}

std::optional<BodySlot> bodySlotFromName(std::string_view name)
{
    for (int s = 0; s < kBodySlotCount; ++s)
        if (kSlotNames[std::size_t(s)] == name)
            return BodySlot(s);
    return std::nullopt;
}

bool isRequired(BodySlot slot)
{
    switch (slot) {
    case BodySlot::Chest:
    case BodySlot::Neck:
    case BodySlot::LeftShoulder:
    case BodySlot::RightShoulder:
    case BodySlot::LeftToes:
    case BodySlot::RightToes: return false;
    default: return true;
    }
}

std::optional<BodySlot> nextSlot(BodySlot slot)
{
    switch (slot) {
    case BodySlot::Hips: return BodySlot::Spine;
    case BodySlot::Spine: return BodySlot::Chest;
    case BodySlot::Chest: return BodySlot::Neck;
    case BodySlot::Neck: return BodySlot::Head;
    case BodySlot::Head:
    case BodySlot::LeftHand:
    case BodySlot::RightHand:
    case BodySlot::LeftToes:
    case BodySlot::RightToes: return std::nullopt;
    default: return BodySlot(int(slot) + 1);
    }
}

BodySlot mirrorSlot(BodySlot slot)
{
    const int s = int(slot);
    if (s >= 1 && s <= 8)
        return BodySlot(s <= 4 ? s + 4 : s - 4);
    if (s >= 13)
        return BodySlot(s <= 16 ? s + 4 : s - 4);
    return slot;
}

std::optional<BodySlot> JointMap::slotOf(int joint) const
{
    for (int s = 0; s < kBodySlotCount; ++s)
        if (joint >= 0 && joints[std::size_t(s)] == joint)
            return BodySlot(s);
    return std::nullopt;
}

std::vector<BodySlot> JointMap::missingRequired() const
{
    std::vector<BodySlot> out;
    for (int s = 0; s < kBodySlotCount; ++s)
        if (isRequired(BodySlot(s)) && joints[std::size_t(s)] < 0)
            out.push_back(BodySlot(s));
    return out;
}

int JointMap::mappedCount() const
{
    return int(std::count_if(joints.begin(), joints.end(), [](int j) { return j >= 0; }));
}

std::string checkJointMap(const JointMap& map, const Skeleton& skeleton)
{
    const std::vector<BodySlot> missing = map.missingRequired();
    if (!missing.empty())
        return "no joint for the body slots " + slotList(missing);
    const Tree tree(skeleton);
    std::vector<int> usedBy(std::size_t(skeleton.size()), -1);
    for (int s = 0; s < kBodySlotCount; ++s) {
        const int j = map.joints[std::size_t(s)];
        if (j < 0)
            continue;
        const std::string slot(toString(BodySlot(s)));
        if (j >= skeleton.size())
            return "slot " + slot + " names joint " + std::to_string(j) + ", the skeleton has "
                + std::to_string(skeleton.size());
        if (skeleton.joints[std::size_t(j)].isEndSite)
            return "slot " + slot + " is an end site; it needs a joint";
        if (usedBy[std::size_t(j)] >= 0)
            return "joint '" + skeleton.joints[std::size_t(j)].name + "' plays both "
                + std::string(toString(BodySlot(usedBy[std::size_t(j)]))) + " and " + slot;
        usedBy[std::size_t(j)] = s;
        if (!tree.isAncestor(map[BodySlot::Hips], j))
            return "slot " + slot + " ('" + skeleton.joints[std::size_t(j)].name + "') is not below the hips";
    }
    // Along each chain, a slot's joint is below the previous mapped slot's.
    for (int s = 0; s < kBodySlotCount; ++s) {
        const int j = map.joints[std::size_t(s)];
        std::optional<BodySlot> next = nextSlot(BodySlot(s));
        while (j >= 0 && next && map[*next] < 0)
            next = nextSlot(*next);
        if (j >= 0 && next && !tree.isAncestor(j, map[*next]))
            return "slot " + std::string(toString(*next)) + " ('" + skeleton.joints[std::size_t(map[*next])].name
                + "') is not below " + std::string(toString(BodySlot(s))) + " ('" + skeleton.joints[std::size_t(j)].name
                + "')";
    }
    const int torso = map[BodySlot::Chest] >= 0 ? map[BodySlot::Chest] : map[BodySlot::Spine];
    for (BodySlot arm : { BodySlot::LeftUpperArm, BodySlot::RightUpperArm })
        if (!tree.isAncestor(map[BodySlot::Spine], map[arm]) || tree.isAncestor(map[arm], torso))
            return "slot " + std::string(toString(arm)) + " is not a branch of the spine";
    for (BodySlot leg : { BodySlot::LeftUpperLeg, BodySlot::RightUpperLeg })
        if (tree.isAncestor(map[BodySlot::Spine], map[leg]))
            return "slot " + std::string(toString(leg)) + " is below the spine";
    return {};
}

Result<JointMap> detectJointMap(const Skeleton& skeleton)
{
    const Tree tree(skeleton);
    const JointMap byNames = mapByNames(skeleton, tree);
    const std::string namesVerdict = checkJointMap(byNames, skeleton);
    if (namesVerdict.empty())
        return byNames;
    const JointMap byGeometry = mapByGeometry(skeleton, tree);
    // The geometry only where it agrees with every slot the names did find: a CMU skeleton without
    // hands otherwise came out with the clavicle as the upper arm and the forearm as the hand (the
    // longest bone pair of a chain that ends at the forearm).
    bool agrees = true;
    for (int s = 0; s < kBodySlotCount; ++s)
        if (byNames.joints[std::size_t(s)] >= 0 && byGeometry.joints[std::size_t(s)] != byNames.joints[std::size_t(s)])
            agrees = false;
    if (agrees && checkJointMap(byGeometry, skeleton).empty())
        return byGeometry;
    // The names' verdict is the more useful one: it says which slots a mapping file must name.
    return makeError(Error::Kind::Unsupported,
        "cannot map the skeleton (" + std::to_string(skeleton.jointCountWithoutEndSites())
            + " joints) onto a human body: " + namesVerdict
            + "; write a joint map (motionstyle retarget --save-map shows the format)");
}

std::string jointMapToJson(const JointMap& map, const Skeleton& skeleton)
{
    auto quoted = [](const std::string& s) {
        std::string out = "\"";
        for (char c : s) {
            if (c == '"' || c == '\\')
                out += '\\';
            if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(static_cast<unsigned char>(c)));
                out += buf;
                continue;
            }
            out += c;
        }
        return out + "\"";
    };
    std::ostringstream out;
    out << "{\n  \"format\": \"" << kFormatTag << "\",\n  \"version\": 1,\n  \"scheme\": " << quoted(map.scheme)
        << ",\n  \"slots\": {\n";
    for (int s = 0; s < kBodySlotCount; ++s) {
        const int j = map.joints[std::size_t(s)];
        out << "    \"" << kSlotNames[std::size_t(s)]
            << "\": " << (j >= 0 && j < skeleton.size() ? quoted(skeleton.joints[std::size_t(j)].name) : "null")
            << (s + 1 < kBodySlotCount ? ",\n" : "\n");
    }
    out << "  }\n}\n";
    return out.str();
}

Result<JointMap> jointMapFromJson(std::string_view text, const Skeleton& skeleton, const std::filesystem::path& file)
{
    Result<JsonValue> doc = parseJson(text, file);
    if (!doc)
        return doc.error();
    const JsonValue* format = doc->find("format");
    if (doc->type != JsonValue::Type::Object || !format || format->text != kFormatTag)
        return makeError(Error::Kind::Parse,
            std::string("expected a joint map: an object with \"format\": \"") + kFormatTag + "\"", file, doc->line);
    const JsonValue* slots = doc->find("slots");
    if (!slots || slots->type != JsonValue::Type::Object)
        return makeError(Error::Kind::Parse, "expected \"slots\": {\"Hips\": \"joint name\", ...}", file,
            slots ? slots->line : doc->line);
    JointMap map;
    map.scheme = "file";
    for (const auto& [name, value] : slots->members) {
        const std::optional<BodySlot> slot = bodySlotFromName(name);
        if (!slot)
            return makeError(Error::Kind::Parse,
                "unknown body slot '" + name + "' (the slots are Hips, LeftUpperLeg, ..., RightHand)", file,
                value.line);
        if (value.type == JsonValue::Type::Null)
            continue;
        if (value.type != JsonValue::Type::String)
            return makeError(
                Error::Kind::Parse, "slot " + name + " needs a joint name in quotes or null", file, value.line);
        const int j = skeleton.find(value.text);
        if (j < 0)
            return makeError(Error::Kind::Parse, "slot " + name + ": the skeleton has no joint '" + value.text + "'",
                file, value.line);
        map[*slot] = j;
    }
    if (const std::string verdict = checkJointMap(map, skeleton); !verdict.empty())
        return makeError(Error::Kind::Unsupported, "the joint map does not fit the skeleton: " + verdict, file);
    return map;
}

Result<JointMap> loadJointMap(const std::filesystem::path& file, const Skeleton& skeleton)
{
    Result<std::string> text = readFileBytes(file);
    if (!text)
        return text.error();
    return jointMapFromJson(*text, skeleton, file);
}

Status saveJointMap(const JointMap& map, const Skeleton& skeleton, const std::filesystem::path& file)
{
    return writeFileAtomically(file, jointMapToJson(map, skeleton));
}

} // namespace ms::io
