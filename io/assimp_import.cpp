// Skeletal animation import through Assimp 5.2 (FBX, glTF 2, Collada and the other formats that can
// carry skeletal animation).
//
// The skeleton is the set of nodes the animation's channels target plus their ancestors below the scene
// root (and nodes that skin a mesh), with Assimp's FBX pivot helper chains collapsed into their joint.
// Static ancestors above the top joint that lead to a single joint (the scene root, a Blender
// "Armature" object, a Collada up-axis node) are folded into the root joint's transform rather than kept
// as joints: the clip's roots are in world space, so nothing is lost, and the skeleton keeps only the
// joints the motion is about. A static ancestor with several animated branches is kept as a root joint.
// Plain static leaves and empties below joints (Blender's "_end" bones, BVH end sites) are kept too.
//
// Clip has no scale: a joint's uniform scale is baked into its descendants' translations, which keeps
// every world position and rotation exact (e.g. Blender's Armature at scale 100); non-uniform scale can
// only be approximated and is reported in Clip::warnings.

#include "io/assimp_io.h"
#include "io/assimp_scene.h"
#include "io/clip_values.h"
#include "io/frame_grid.h"
#include "io/limits.h"
#include "io/rotation.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

// Debian builds Assimp with its internal assertions on, and the library's handler for a failed one
// calls abort(): a damaged binary FBX (five bytes changed in huesitos.fbx, found by fuzz_assimp;
// tst_cli assimpAssertionIsAnErrorNotAnAbort) ended `motionstyle info` with SIGABRT in FBXConverter.cpp. The library
// calls this exported function through the dynamic linker, so the executable's definition here takes the library's
// place: it throws instead, BaseImporter::ReadFile catches the exception, and the file is reported as one Assimp cannot
// read.
namespace Assimp {
void aiAssertViolation(const char* failedExpression, const char* file, int line)
{
    throw std::runtime_error(
        std::string("internal check failed (") + failedExpression + " at " + file + ":" + std::to_string(line) + ")");
}
} // namespace Assimp

namespace ms::io {

namespace {

using Matrix4 = Eigen::Matrix4d;

struct Trs {
    Eigen::Vector3d t { 0, 0, 0 };
    Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
    Eigen::Vector3d s { 1, 1, 1 };
};

Matrix4 toEigen(const aiMatrix4x4& m)
{
    Matrix4 out;
    for (unsigned r = 0; r < 4; ++r)
        for (unsigned c = 0; c < 4; ++c)
            out(r, c) = double(m[r][c]);
    return out;
}

Matrix4 toMatrix(const Trs& x)
{
    Matrix4 m = Matrix4::Identity();
    m.topLeftCorner<3, 3>() = x.r.toRotationMatrix() * x.s.asDiagonal();
    m.topRightCorner<3, 1>() = x.t;
    return m;
}

// M = T * R * S, as Assimp composes a node anim. A mirror (det < 0) comes out as a negative scale on every
// axis times a proper rotation, which is exact for any one-axis or point mirror with uniform scale.
Trs decompose(const Matrix4& m)
{
    Trs out;
    out.t = m.topRightCorner<3, 1>();
    const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
    Eigen::Vector3d s(a.col(0).norm(), a.col(1).norm(), a.col(2).norm());
    if (a.determinant() < 0)
        s = -s;
    out.s = s;
    if (!(s.cwiseAbs().minCoeff() > 1e-12)) // degenerate (or NaN): no rotation to recover
        return out;
    Eigen::Matrix3d r = a * s.cwiseInverse().asDiagonal();
    if (!(r.transpose() * r).isIdentity(1e-9)) {
        // Shear from non-uniform scale under a rotation: keep the nearest rotation.
        Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Eigen::Matrix3d u = svd.matrixU();
        if ((u * svd.matrixV().transpose()).determinant() < 0)
            u.col(2) = -u.col(2);
        r = u * svd.matrixV().transpose();
    }
    out.r = Eigen::Quaterniond(r).normalized();
    return out;
}

// The single factor a scale contributes to the offsets below it: the signed geometric mean.
double uniformFactor(const Eigen::Vector3d& s)
{
    const double m = std::cbrt(std::abs(s.x() * s.y() * s.z()));
    return s.x() * s.y() * s.z() < 0 ? -m : m;
}

// ---- keys ----------------------------------------------------------------------------------------

struct VecKey {
    double time;
    Eigen::Vector3d value;
};
struct QuatKey {
    double time;
    Eigen::Quaterniond value;
};

// One aiNodeAnim with its keys in double, finite, normalised and sorted by time.
struct Track {
    std::string name;
    std::vector<VecKey> positions, scalings;
    std::vector<QuatKey> rotations;
    bool used = false;
};

template <class Key> void sortByTime(std::vector<Key>& keys)
{
    const auto earlier = [](const Key& a, const Key& b) { return a.time < b.time; };
    if (!std::is_sorted(keys.begin(), keys.end(), earlier))
        std::stable_sort(keys.begin(), keys.end(), earlier);
}

// Whether the key times as stored never go back (checked before sorting).
template <class AiKey> bool timesIncrease(const AiKey* keys, unsigned count)
{
    for (unsigned i = 1; keys && i < count; ++i)
        if (keys[i].mTime < keys[i - 1].mTime)
            return false;
    return true;
}

std::vector<VecKey> readVecKeys(const aiVectorKey* keys, unsigned count, int& dropped)
{
    std::vector<VecKey> out;
    if (!keys)
        return out;
    out.reserve(count);
    for (unsigned i = 0; i < count; ++i) {
        const aiVectorKey& k = keys[i];
        const Eigen::Vector3d v(k.mValue.x, k.mValue.y, k.mValue.z);
        if (!std::isfinite(k.mTime) || !v.allFinite()) {
            ++dropped;
            continue;
        }
        out.push_back({ k.mTime, v });
    }
    sortByTime(out);
    return out;
}

std::vector<QuatKey> readQuatKeys(const aiQuatKey* keys, unsigned count, int& dropped, int& zero)
{
    std::vector<QuatKey> out;
    if (!keys)
        return out;
    out.reserve(count);
    for (unsigned i = 0; i < count; ++i) {
        const aiQuatKey& k = keys[i];
        Eigen::Quaterniond q = quatFromWxyz(k.mValue.w, k.mValue.x, k.mValue.y, k.mValue.z);
        const double n = q.norm();
        if (!std::isfinite(k.mTime) || !std::isfinite(n)) {
            ++dropped;
            continue;
        }
        if (n < 1e-12) { // (0, 0, 0, 0) is no rotation at all
            ++zero;
            continue;
        }
        q.coeffs() /= n;
        out.push_back({ k.mTime, q });
    }
    sortByTime(out);
    return out;
}

// Index of the first key later than t (keys non-empty, t strictly inside their range).
template <class Key> std::size_t nextKey(const std::vector<Key>& keys, double t)
{
    return std::size_t(std::upper_bound(keys.begin(), keys.end(), t, [](double x, const Key& k) { return x < k.time; })
        - keys.begin());
}

// Linear between keys, held before the first and after the last (Assimp's DEFAULT pre/post state).
Eigen::Vector3d sample(const std::vector<VecKey>& keys, double t)
{
    if (t <= keys.front().time)
        return keys.front().value;
    if (t >= keys.back().time)
        return keys.back().value;
    const std::size_t i = nextKey(keys, t);
    const VecKey& a = keys[i - 1];
    const VecKey& b = keys[i];
    const double span = b.time - a.time;
    const double u = span > 0 ? (t - a.time) / span : 0.0;
    return a.value + u * (b.value - a.value);
}

Eigen::Quaterniond sample(const std::vector<QuatKey>& keys, double t)
{
    if (t <= keys.front().time)
        return keys.front().value;
    if (t >= keys.back().time)
        return keys.back().value;
    const std::size_t i = nextKey(keys, t);
    const QuatKey& a = keys[i - 1];
    const QuatKey& b = keys[i];
    const double span = b.time - a.time;
    const double u = span > 0 ? (t - a.time) / span : 0.0;
    return slerpShortest(a.value, b.value, u);
}

// ---- the node tree with pivot chains collapsed -----------------------------------------------------

struct Part {
    const aiNode* node = nullptr;
    Matrix4 rest = Matrix4::Identity();
    Trs restTrs;
    int track = -1; // index into the tracks, -1 when this part is not animated
};

// One joint candidate: an aiNode, or an FBX pivot chain X_$AssimpFbx$_* ... X taken as one node X.
struct LogicalNode {
    std::string name;
    int parent = -1;
    std::vector<int> children;
    std::vector<Part> parts; // helper parts in parent-to-child order, then the node itself (FBX C4 step 3)
    bool animated = false;
    bool bone = false; // skins a mesh
    bool holder = false; // holds meshes, or is a camera or light
    bool cameraOrLight = false;
};

bool splitHelperName(std::string_view name, std::string_view& base, std::string_view& part)
{
    const std::string_view tag = detail::kFbxHelperTag;
    const std::size_t pos = name.rfind(tag);
    if (pos == std::string_view::npos)
        return false;
    base = name.substr(0, pos);
    part = name.substr(pos + tag.size());
    return true;
}

bool startsWith(std::string_view s, std::string_view prefix)
{
    return s.substr(0, prefix.size()) == prefix;
}
bool endsWith(std::string_view s, std::string_view suffix)
{
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

std::string_view nameOf(const aiNode* node)
{
    return { node->mName.C_Str(), node->mName.length };
}

struct SceneTree {
    std::vector<LogicalNode> nodes; // [0] is the scene root; parents before children (depth-first)
    // aiNode name -> (logical node, part) of its first depth-first occurrence, as Assimp binds channels.
    std::unordered_map<std::string, std::pair<int, int>> byName;
    int brokenChains = 0;
};

Part makePart(const aiNode* node)
{
    Part p;
    p.node = node;
    p.rest = toEigen(node->mTransformation);
    p.restTrs = decompose(p.rest);
    return p;
}

SceneTree buildTree(const aiNode* root)
{
    SceneTree tree;
    std::unordered_set<const aiNode*> seen { root }; // a malformed scene could share or loop nodes

    const auto addNode = [&](std::vector<const aiNode*> chain, const aiNode* node, int parent) {
        LogicalNode ln;
        ln.name = std::string(nameOf(node));
        ln.parent = parent;
        const int index = int(tree.nodes.size());
        for (const aiNode* c : chain) {
            std::string_view base, part;
            splitHelperName(nameOf(c), base, part);
            // Geometric* parts only place X's own meshes (C4 step 1); a joint ignores them.
            if (startsWith(part, "Geometric"))
                continue;
            ln.parts.push_back(makePart(c));
        }
        ln.parts.push_back(makePart(node));
        for (int i = 0; i < int(ln.parts.size()); ++i)
            tree.byName.emplace(std::string(nameOf(ln.parts[i].node)), std::make_pair(index, i));
        if (parent >= 0)
            tree.nodes[parent].children.push_back(index);
        tree.nodes.push_back(std::move(ln));
        return index;
    };

    struct Item {
        const aiNode* node;
        int parent;
    };
    std::vector<Item> stack;
    const auto pushChildren = [&](const aiNode* node, int parent) {
        if (!node->mChildren)
            return;
        for (unsigned i = node->mNumChildren; i-- > 0;) {
            const aiNode* c = node->mChildren[i];
            if (c && seen.insert(c).second)
                stack.push_back({ c, parent });
        }
    };

    pushChildren(root, addNode({}, root, -1));
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        const aiNode* node = item.node;
        std::string_view base, part;
        if (!splitHelperName(nameOf(node), base, part)) {
            pushChildren(node, addNode({}, node, item.parent));
            continue;
        }
        // Geometric*Inverse helpers sit between X and X's children only to undo X's geometric transform:
        // X's children hang from X directly here.
        if (startsWith(part, "Geometric") && endsWith(part, "Inverse") && item.parent >= 0
            && tree.nodes[item.parent].name == base) {
            pushChildren(node, item.parent);
            continue;
        }
        // A chain: single-child helpers named after the same X, ending at the node named X.
        std::vector<const aiNode*> chain { node };
        const aiNode* terminal = nullptr;
        for (const aiNode* cur = node; cur->mNumChildren == 1 && cur->mChildren && cur->mChildren[0];) {
            const aiNode* next = cur->mChildren[0];
            if (seen.count(next) || std::find(chain.begin(), chain.end(), next) != chain.end() || chain.size() > 64)
                break;
            if (nameOf(next) == base) {
                terminal = next;
                break;
            }
            std::string_view b, p;
            if (!splitHelperName(nameOf(next), b, p) || b != base)
                break;
            chain.push_back(next);
            cur = next;
        }
        if (terminal) {
            seen.insert(chain.begin(), chain.end());
            seen.insert(terminal);
            pushChildren(terminal, addNode(chain, terminal, item.parent));
        } else {
            // Not a chain Assimp makes: keep the helper as an ordinary node.
            ++tree.brokenChains;
            pushChildren(node, addNode({}, node, item.parent));
        }
    }
    return tree;
}

std::string lowerExtension(const std::filesystem::path& file)
{
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

std::string formatNameFor(const std::filesystem::path& file)
{
    const std::string ext = lowerExtension(file);
    if (ext == ".fbx")
        return "FBX";
    if (ext == ".gltf" || ext == ".glb")
        return "glTF";
    if (ext == ".dae" || ext == ".zae")
        return "Collada";
    if (ext == ".bvh")
        return "BVH (Assimp)";
    return ext.empty() ? "Assimp" : "Assimp (" + ext.substr(1) + ")";
}

// The frame rate an ASE file declares ("*SCENE_FRAMESPEED 30" in its first lines); 0 when absent.
double aseFrameSpeed(const std::filesystem::path& file)
{
    std::FILE* f = std::fopen(file.c_str(), "rb");
    if (!f)
        return 0;
    char head[4096];
    const std::size_t n = std::fread(head, 1, sizeof head - 1, f);
    std::fclose(f);
    head[n] = '\0';
    const char* at = std::strstr(head, "*SCENE_FRAMESPEED");
    if (!at)
        return 0;
    const double fps = std::strtod(at + std::strlen("*SCENE_FRAMESPEED"), nullptr);
    return std::isfinite(fps) && fps > 0 && fps <= 1000 ? fps : 0;
}

std::string numberText(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// The channel list our exporter records in a node's metadata (kChannelOrderKey); nullopt when absent or
// not a valid BVH channel list (unknown name, a channel twice, more than six).
std::optional<std::vector<Channel>> recordedChannels(const aiNode* node)
{
    aiString text;
    if (!node || !node->mMetaData || !node->mMetaData->Get(detail::kChannelOrderKey, text))
        return std::nullopt;
    std::vector<Channel> out;
    const std::string_view all(text.C_Str(), text.length);
    for (std::size_t pos = 0; pos < all.size();) {
        const std::size_t end = std::min(all.find(' ', pos), all.size());
        if (end > pos) {
            const std::optional<Channel> c = channelFromName(all.substr(pos, end - pos));
            if (!c || std::find(out.begin(), out.end(), *c) != out.end() || out.size() == 6)
                return std::nullopt;
            out.push_back(*c);
        }
        pos = end + 1;
    }
    if (out.empty())
        return std::nullopt;
    return out;
}

// No synthetic BVH skeleton mesh (pitfall 20); pivot helpers kept so nodes and channels agree (C4);
// bones without weights kept so that skinned rigs keep their static bones.
void configureImporter(Assimp::Importer& importer)
{
    importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, true);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_REMOVE_EMPTY_BONES, false);
}

// Assimp's read in a child process (assimp_contained.cpp), then the clip built here from what came back.
Result<Clip> importContained(const std::function<const aiScene*(Assimp::Importer&, std::string&)>& read,
    std::uint64_t bytes, const AssimpImportOptions& options, const std::filesystem::path& file)
{
    detail::ContainmentLimits limits = detail::defaultLimits(bytes);
    if (options.timeLimitSeconds > 0)
        limits.seconds = options.timeLimitSeconds;
    if (options.memoryLimitBytes > 0)
        limits.memoryBytes = options.memoryLimitBytes;
    Result<std::string> sent = detail::runContained(read, options.animationIndex, limits);
    if (!sent)
        return makeError(sent.error().kind, sent.error().message, file);
    Result<std::unique_ptr<aiScene>> scene = detail::decodeScene(*sent);
    if (!scene) {
        const std::string& why = scene.error().message;
        return makeError(Error::Kind::Parse,
            why == "out of memory" || why.find("bad_alloc") != std::string::npos ? "Assimp needed more than the "
                    + std::to_string(limits.memoryBytes >> 20) + " MiB of memory this program lets one import use"
                                                                                 : "Assimp cannot read it: " + why,
            file);
    }
    return detail::clipFromScene(**scene, options, file, formatNameFor(file));
}

} // namespace

namespace detail {

Result<Clip> importFromMemory(std::string_view bytes, const std::string& extension, const AssimpImportOptions& options)
{
    const std::filesystem::path name = "memory." + extension;
    if (bytes.size() > kMaxAssimpFileBytes)
        return makeError(Error::Kind::Unsupported, "larger than the limit for Assimp", name);
    return importContained(
        [&](Assimp::Importer& importer, std::string& why) -> const aiScene* {
            configureImporter(importer);
            const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, extension.c_str());
            if (!scene)
                why = importer.GetErrorString();
            return scene;
        },
        bytes.size(), options, name);
}

Result<Clip> clipFromScene(const aiScene& scene, const AssimpImportOptions& options, const std::filesystem::path& file,
    const std::string& formatName)
{
    if (!scene.mRootNode)
        return makeError(Error::Kind::Parse, "has no node hierarchy", file);
    if (scene.mNumAnimations == 0 || !scene.mAnimations)
        return makeError(Error::Kind::Unsupported,
            "has no animation (Assimp found " + std::to_string(scene.mNumMeshes) + " meshes and no animation in it)",
            file);
    if (options.animationIndex < 0 || unsigned(options.animationIndex) >= scene.mNumAnimations
        || !scene.mAnimations[options.animationIndex])
        return makeError(Error::Kind::Usage,
            "has no animation " + std::to_string(options.animationIndex) + " (it has "
                + std::to_string(scene.mNumAnimations) + ")",
            file);
    if (!(options.fps >= 0) || !std::isfinite(options.fps))
        return makeError(Error::Kind::Usage, "the frame rate must be 0 (the file's) or positive", file);

    const aiAnimation& anim = *scene.mAnimations[options.animationIndex];
    const bool bvh = formatName == "BVH (Assimp)";
    const bool timeInMilliseconds = formatName == "glTF" || formatName == "Collada";
    std::vector<std::string> warnings;
    if (scene.mNumAnimations > 1)
        warnings.push_back("the file has " + std::to_string(scene.mNumAnimations) + " animations; this is number "
            + std::to_string(options.animationIndex) + " ('" + anim.mName.C_Str() + "')");

    // Tracks, first channel per node name (Assimp binds one channel per node).
    std::vector<Track> tracks;
    std::unordered_map<std::string, int> trackByName;
    int droppedKeys = 0, zeroQuaternions = 0;
    for (unsigned c = 0; c < anim.mNumChannels && anim.mChannels; ++c) {
        const aiNodeAnim* ch = anim.mChannels[c];
        if (!ch)
            continue;
        Track t;
        t.name = std::string(ch->mNodeName.C_Str(), ch->mNodeName.length);
        // glTF requires strictly increasing times per sampler: keys that go back are a broken file, not
        // something to sort quietly. (FBX keys are merged from several curves by Assimp and are sorted.)
        if (formatName == "glTF"
            && !(timesIncrease(ch->mPositionKeys, ch->mNumPositionKeys)
                && timesIncrease(ch->mRotationKeys, ch->mNumRotationKeys)
                && timesIncrease(ch->mScalingKeys, ch->mNumScalingKeys)))
            return makeError(Error::Kind::Parse,
                "the key times of node '" + t.name + "' do not increase (glTF requires increasing times)", file);
        if (!trackByName.emplace(t.name, int(tracks.size())).second) {
            warnings.push_back("a second channel for node '" + t.name + "' was ignored");
            continue;
        }
        t.positions = readVecKeys(ch->mPositionKeys, ch->mNumPositionKeys, droppedKeys);
        t.rotations = readQuatKeys(ch->mRotationKeys, ch->mNumRotationKeys, droppedKeys, zeroQuaternions);
        t.scalings = readVecKeys(ch->mScalingKeys, ch->mNumScalingKeys, droppedKeys);
        tracks.push_back(std::move(t));
    }
    if (droppedKeys > 0)
        warnings.push_back(std::to_string(droppedKeys) + " keys with non-finite values were dropped");
    if (zeroQuaternions > 0)
        warnings.push_back(std::to_string(zeroQuaternions) + " rotation keys with a zero quaternion were dropped");

    SceneTree tree = buildTree(scene.mRootNode);
    std::vector<LogicalNode>& nodes = tree.nodes;
    if (tree.brokenChains > 0)
        warnings.push_back(std::to_string(tree.brokenChains)
            + " FBX pivot helper nodes were not in a chain Assimp makes and were kept as joints");

    for (Track& t : tracks) {
        const auto it = tree.byName.find(t.name);
        if (it == tree.byName.end()) {
            warnings.push_back("the channel for '" + t.name + "' names no node of the scene and was ignored");
            continue;
        }
        nodes[it->second.first].parts[it->second.second].track = int(&t - tracks.data());
        t.used = true;
    }

    std::unordered_set<std::string> camerasAndLights, bones;
    for (unsigned i = 0; i < scene.mNumCameras && scene.mCameras; ++i)
        if (scene.mCameras[i])
            camerasAndLights.insert(scene.mCameras[i]->mName.C_Str());
    for (unsigned i = 0; i < scene.mNumLights && scene.mLights; ++i)
        if (scene.mLights[i])
            camerasAndLights.insert(scene.mLights[i]->mName.C_Str());
    // BVH: Assimp's synthetic skeleton mesh (pitfall 20) names every joint; its bones say nothing.
    for (unsigned m = 0; !bvh && m < scene.mNumMeshes && scene.mMeshes; ++m) {
        const aiMesh* mesh = scene.mMeshes[m];
        for (unsigned b = 0; mesh && mesh->mBones && b < mesh->mNumBones; ++b)
            if (mesh->mBones[b])
                bones.insert(mesh->mBones[b]->mName.C_Str());
    }

    const int n = int(nodes.size());
    std::vector<char> needed(n, 0);
    bool anyAnimated = false;
    for (LogicalNode& ln : nodes) {
        const aiNode* self = ln.parts.back().node;
        ln.cameraOrLight = camerasAndLights.count(ln.name) > 0;
        ln.holder = (!bvh && self->mNumMeshes > 0) || ln.cameraOrLight;
        ln.bone = bones.count(ln.name) > 0;
        ln.animated = std::any_of(ln.parts.begin(), ln.parts.end(), [](const Part& p) { return p.track >= 0; });
        if (ln.animated && ln.cameraOrLight)
            warnings.push_back("the animation of camera or light '" + ln.name + "' is not part of the skeleton");
        const bool joint = (ln.animated && !ln.cameraOrLight) || ln.bone;
        needed[&ln - nodes.data()] = joint;
        anyAnimated = anyAnimated || (ln.animated && !ln.cameraOrLight);
    }
    if (!anyAnimated)
        return makeError(Error::Kind::Unsupported, "has no skeleton (no animated nodes)", file);
    for (int k = n - 1; k > 0; --k) // children come after parents: one backward pass propagates up
        if (needed[k])
            needed[nodes[k].parent] = 1;

    // Which nodes become joints: needed ones minus the folded static prefix, plus plain static nodes
    // hanging below joints (end sites when they are leaves).
    const bool rootIsJoint = nodes[0].animated && !nodes[0].cameraOrLight;
    std::vector<char> folded(n, 0), selected(n, 0);
    folded[0] = !rootIsJoint;
    selected[0] = rootIsJoint;
    for (int k = 1; k < n; ++k) {
        const LogicalNode& ln = nodes[k];
        const int p = ln.parent;
        if (needed[k]) {
            const int neededChildren
                = int(std::count_if(ln.children.begin(), ln.children.end(), [&](int c) { return needed[c] != 0; }));
            folded[k] = folded[p] && !ln.animated && !ln.bone && neededChildren == 1;
            selected[k] = !folded[k];
        } else {
            selected[k] = selected[p] && !ln.holder;
        }
    }

    // Static world transform of folded nodes: the prefix of the root joints below them.
    std::vector<Matrix4> foldedWorld(n, Matrix4::Identity());
    const auto localRest = [&](int k) {
        Matrix4 m = Matrix4::Identity();
        for (const Part& p : nodes[k].parts)
            m = m * p.rest;
        return m;
    };
    for (int k = 0; k < n; ++k)
        if (folded[k])
            foldedWorld[k] = (k == 0 ? Matrix4::Identity() : foldedWorld[nodes[k].parent]) * localRest(k);

    // The skeleton, in node order (parents first).
    Clip clip;
    clip.sourcePath = file;
    clip.sourceFormat = formatName;
    // FBX declares its unit (GlobalSettings UnitScaleFactor, in centimetres); Assimp leaves the lengths in
    // file units (no GlobalScale step is run) and the factor in the scene's metadata.
    if (formatName == "FBX" && scene.mMetaData) {
        double factor = 0;
        float factorF = 0;
        if (!scene.mMetaData->Get("UnitScaleFactor", factor) && scene.mMetaData->Get("UnitScaleFactor", factorF))
            factor = factorF;
        if (std::isfinite(factor) && factor > 0 && factor < 1e7)
            clip.declaredMetresPerUnit = factor * 0.01;
        else if (factor != 0)
            warnings.push_back("the file's UnitScaleFactor (" + numberText(factor) + ") was ignored");
    }
    std::vector<int> jointOf(n, -1), nodeOf;
    std::vector<std::optional<Matrix4>> prefix;
    std::unordered_set<std::string> usedNames;
    for (int k = 0; k < n; ++k) {
        if (!selected[k])
            continue;
        Joint joint;
        joint.name = nodes[k].name.empty() ? "node" + std::to_string(k) : nodes[k].name;
        if (!usedNames.insert(joint.name).second) {
            std::string unique;
            for (int i = 2; !usedNames.insert(unique = joint.name + "_" + std::to_string(i)).second; ++i) { }
            warnings.push_back("a second joint named '" + joint.name + "' was renamed '" + unique + "'");
            joint.name = unique;
        }
        const int p = k == 0 ? -1 : nodes[k].parent;
        joint.parent = p >= 0 ? jointOf[p] : -1;
        joint.isEndSite = !needed[k] && std::none_of(nodes[k].children.begin(), nodes[k].children.end(), [&](int c) {
            return selected[c] != 0;
        });
        jointOf[k] = clip.skeleton.size();
        nodeOf.push_back(k);
        prefix.push_back(
            joint.parent < 0 && p >= 0 && folded[p] ? std::optional<Matrix4>(foldedWorld[p]) : std::nullopt);
        clip.skeleton.joints.push_back(std::move(joint));
    }
    const int J = clip.skeleton.size();

    // Time grid.
    const double tps = anim.mTicksPerSecond > 0 && std::isfinite(anim.mTicksPerSecond) ? anim.mTicksPerSecond : 30.0;
    if (!(anim.mTicksPerSecond > 0))
        warnings.push_back("the file gives no tick rate; ticks were read as 30 per second");
    double first = 0.0, last = 0.0;
    bool anyKey = false;
    std::vector<double> keySeconds;
    const auto addTimes = [&](double t) {
        first = anyKey ? std::min(first, t) : t;
        last = anyKey ? std::max(last, t) : t;
        anyKey = true;
        if (timeInMilliseconds && options.fps <= 0)
            keySeconds.push_back(t / tps);
    };
    for (const Track& t : tracks) {
        if (!t.used)
            continue;
        for (const VecKey& k : t.positions)
            addTimes(k.time);
        for (const QuatKey& k : t.rotations)
            addTimes(k.time);
        for (const VecKey& k : t.scalings)
            addTimes(k.time);
    }
    const double start = anyKey ? first : 0.0;
    const double duration = anim.mDuration > 0 && std::isfinite(anim.mDuration) ? anim.mDuration : 0.0;
    const double end = std::max(anyKey ? last : 0.0, duration);
    // A tick rate above 1000 per second is a clock, not a frame rate: ASE and X files count 3ds Max ticks,
    // 4,800 a second, and sampling each tick made a 45 s clip 216,801 frames. Their frames are found
    // from the key grid like glTF's (the caller passes an ASE file's declared rate in options.fps).
    const bool ticksAreAClock = !timeInMilliseconds && tps > 1000;
    if (ticksAreAClock && options.fps <= 0)
        for (const Track& t : tracks) {
            if (!t.used)
                continue;
            for (const VecKey& k : t.positions)
                keySeconds.push_back(k.time / tps);
            for (const QuatKey& k : t.rotations)
                keySeconds.push_back(k.time / tps);
            for (const VecKey& k : t.scalings)
                keySeconds.push_back(k.time / tps);
        }
    double fps = options.fps;
    bool gridFromKeys = false;
    if (fps <= 0) {
        if (timeInMilliseconds || ticksAreAClock) {
            if (const auto inferred = inferFrameGrid(std::move(keySeconds))) {
                fps = inferred->fps;
                gridFromKeys = true;
            } else {
                fps = 30.0;
                warnings.push_back("the keys are not on a regular frame grid; sampled at 30 fps");
            }
        } else {
            fps = tps;
        }
    }
    // Frames that fit in the duration. Key times and rates stored as floats (glTF and Collada times, an
    // FBX custom frame rate) make a whole number of frames come out up to ~1e-4 frames short, hence a
    // tolerance wider than 1e-6; a last frame at most 1e-3 frames past the end just holds the last key.
    // A grid found from the keys holds every key within kKeyGridTolerance of a frame, the last one too.
    const double epsilon = gridFromKeys ? kKeyGridTolerance : 1e-3;
    const double frameSpan = (end - start) / tps * fps;
    if (!std::isfinite(frameSpan) || frameSpan < 0
        || (frameSpan + 1.0) * double(std::max(J, 1)) > double(kMaxClipTransforms))
        return makeError(Error::Kind::Unsupported,
            "animation is too long to sample (" + numberText(frameSpan + 1) + " frames at " + numberText(fps) + " fps, "
                + std::to_string(J) + " joints)",
            file);
    if (fps > 1.0 / limits::kMinFrameTime)
        return makeError(Error::Kind::Unsupported,
            "the animation's frame rate, " + numberText(fps) + " fps, is over 10,000 fps, which no recording has",
            file);
    const int frames = int(std::floor(frameSpan + epsilon)) + 1;
    const double ticksPerFrame = tps / fps;
    clip.frameTime = 1.0 / fps;

    // Local transform of joint j at a tick (rest: every part at its static matrix).
    const auto partTrs = [&](const Part& part, double tick, bool rest) {
        Trs x = part.restTrs;
        if (rest || part.track < 0)
            return x;
        const Track& t = tracks[std::size_t(part.track)];
        if (!t.positions.empty())
            x.t = sample(t.positions, tick);
        if (!t.rotations.empty())
            x.r = sample(t.rotations, tick);
        if (!t.scalings.empty())
            x.s = sample(t.scalings, tick);
        return x;
    };
    const auto localTrs = [&](int j, double tick, bool rest) {
        const std::vector<Part>& parts = nodes[nodeOf[j]].parts;
        if (!prefix[j] && parts.size() == 1)
            return partTrs(parts[0], tick, rest);
        // C4 step 3: the chain's parts (animated or static) multiplied in order, then X itself.
        Matrix4 m = prefix[j] ? *prefix[j] : Matrix4::Identity();
        for (const Part& p : parts)
            m = m * (rest || p.track < 0 ? p.rest : toMatrix(partTrs(p, tick, rest)));
        return decompose(m);
    };

    // Rest pose -> offsets (translations scaled by the ancestors' uniform scale).
    std::vector<double> factor(J, 1.0);
    for (int j = 0; j < J; ++j) {
        const Trs x = localTrs(j, 0.0, true);
        const int p = clip.skeleton.joints[j].parent;
        const double above = p >= 0 ? factor[p] : 1.0;
        clip.skeleton.joints[j].offset = above * x.t;
        factor[j] = above * uniformFactor(x.s);
    }

    clip.resetTransforms(frames);
    std::vector<double> maxScaleError(J, 0.0), maxNonUniform(J, 0.0);
    std::vector<char> mirrored(J, 0);
    std::vector<double> scaleSeen(J, 1.0);
    for (int f = 0; f < frames; ++f) {
        const double tick = start + f * ticksPerFrame;
        for (int j = 0; j < J; ++j) {
            const Trs x = localTrs(j, tick, false);
            const int p = clip.skeleton.joints[j].parent;
            const double above = p >= 0 ? factor[p] : 1.0;
            const double u = uniformFactor(x.s);
            factor[j] = above * u;
            clip.translation(f, j) = above * x.t;
            Eigen::Quaterniond q = x.r;
            if (f > 0 && q.dot(clip.rotation(f - 1, j)) < 0)
                q.coeffs() = -q.coeffs(); // same rotation, continuous sign for readers of raw quaternions
            clip.rotation(f, j) = q;
            if (std::abs(u - 1.0) > maxScaleError[j]) {
                maxScaleError[j] = std::abs(u - 1.0);
                scaleSeen[j] = u;
            }
            const Eigen::Vector3d a = x.s.cwiseAbs();
            if (a.maxCoeff() > 0)
                maxNonUniform[j] = std::max(maxNonUniform[j], (a.maxCoeff() - a.minCoeff()) / a.maxCoeff());
            mirrored[j] = mirrored[j] || u < 0;
        }
    }

    // Keys are finite (readVecKeys drops the others), but products of huge scales and offsets can still
    // overflow (found by fuzz_assimp): such a clip is refused rather than passed on with inf in it.
    for (const Joint& joint : clip.skeleton.joints)
        if (!joint.offset.allFinite())
            return makeError(Error::Kind::Parse,
                "the rest pose of '" + joint.name + "' overflows (scale or translation too large)", file);
    for (std::size_t i = 0; i < clip.translations.size(); ++i)
        if (!clip.translations[i].allFinite() || !clip.rotations[i].coeffs().allFinite())
            return makeError(Error::Kind::Parse,
                "the animation of '" + clip.skeleton.joints[i % std::size_t(J)].name
                    + "' overflows (scale or translation too large)",
                file);

    // Finite values that no motion holds (an FBX stores doubles: 1e300 is finite) are refused too.
    if (const std::string problem = clipValueProblem(clip); !problem.empty())
        return makeError(Error::Kind::Parse, "the animation holds a value no motion holds: " + problem, file);

    std::vector<char> hasChildren(J, 0);
    for (const Joint& joint : clip.skeleton.joints)
        if (joint.parent >= 0)
            hasChildren[joint.parent] = 1;
    for (int j = 0; j < J; ++j) {
        Joint& joint = clip.skeleton.joints[j];
        const std::string& name = joint.name;
        if (maxNonUniform[j] > 1e-4)
            warnings.push_back("joint '" + name + "' has non-uniform scale; only its mean is kept, so positions "
                + "below it are approximate");
        else if (mirrored[j])
            warnings.push_back("joint '" + name + "' is mirrored (negative scale): positions below it are kept, "
                + "orientations are not mirrored");
        else if (maxScaleError[j] > 1e-6)
            warnings.push_back("joint '" + name + "' is scaled (x" + numberText(scaleSeen[j]) + "); "
                + (hasChildren[j] ? "the scale is baked into the offsets below it" : "the scale of a leaf is ignored"));

        if (joint.isEndSite) {
            for (int f = 0; f < frames; ++f)
                clip.translation(f, j) = joint.offset;
            continue;
        }
        // The channels our exporter recorded for the joint, when it wrote the file; otherwise six channels
        // where the translation moves (so the BVH writer keeps it), three elsewhere, in the Euler order
        // the format itself uses: FBX's default XYZ (Rz * Ry * Rx, a BVH "Zrotation Yrotation Xrotation";
        // Assimp bakes a Model's own RotationOrder into the matrices and does not say which it was), the
        // BVH convention ZXY for the formats that store quaternions or matrices.
        const double tolerance = 1e-5 * (1.0 + joint.offset.norm());
        bool moves = joint.parent < 0;
        for (int f = 0; f < frames && !moves; ++f)
            moves = (clip.translation(f, j) - joint.offset).cwiseAbs().maxCoeff() > tolerance;
        const std::optional<std::vector<Channel>> recorded = recordedChannels(nodes[nodeOf[j]].parts.back().node);
        const bool fbx = formatName == "FBX";
        const std::vector<Channel> rotation = fbx
            ? std::vector<Channel> { Channel::Zrotation, Channel::Yrotation, Channel::Xrotation }
            : std::vector<Channel> { Channel::Zrotation, Channel::Xrotation, Channel::Yrotation };
        if (recorded) {
            joint.channels = *recorded;
            moves = std::any_of(joint.channels.begin(), joint.channels.end(), isPosition);
        } else {
            joint.channels = rotation;
            if (moves)
                joint.channels.insert(
                    joint.channels.begin(), { Channel::Xposition, Channel::Yposition, Channel::Zposition });
        }
        if (!moves)
            for (int f = 0; f < frames; ++f)
                clip.translation(f, j) = joint.offset;
    }

    const std::string problem = clip.skeleton.validate();
    if (!problem.empty())
        return makeError(Error::Kind::Model, "gives an invalid skeleton: " + problem, file);
    clip.warnings = std::move(warnings);
    return clip;
}

} // namespace detail

Result<Clip> importWithAssimp(const std::filesystem::path& file, const AssimpImportOptions& options)
{
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
        return makeError(Error::Kind::Io, "no such file", file);
    if (std::filesystem::is_directory(file, ec))
        return makeError(Error::Kind::Io, "is a folder, not a file", file);
    if (std::FILE* f = std::fopen(file.c_str(), "rb"))
        std::fclose(f);
    else
        return makeError(Error::Kind::Io, std::string("cannot open: ") + std::strerror(errno), file);
    // Assimp holds the whole file and builds its scene beside it, several times the file's size; a
    // file over the cap is refused before it is read.
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    if (!ec && size > kMaxAssimpFileBytes)
        return makeError(Error::Kind::Unsupported,
            "is " + std::to_string(size >> 20) + " MiB, larger than the " + std::to_string(kMaxAssimpFileBytes >> 20)
                + " MiB this program hands to Assimp",
            file);
    AssimpImportOptions effective = options;
    if (effective.fps <= 0 && lowerExtension(file) == ".ase")
        effective.fps = aseFrameSpeed(file);

    // One importer per call (a reused importer fails on every BVH file after the first, pitfall 24), in
    // a child process of its own.
    const std::string path = file.string();
    return importContained(
        [&](Assimp::Importer& importer, std::string& why) -> const aiScene* {
            configureImporter(importer);
            const aiScene* scene = importer.ReadFile(path, 0); // no post-processing: only nodes and keys
            if (!scene)
                why = importer.GetErrorString();
            return scene;
        },
        ec ? 0 : size, effective, file);
}

} // namespace ms::io
