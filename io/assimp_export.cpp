// Skeletal animation export through Assimp 5.2: a hand-built aiScene with one node per joint (end sites
// included, without channels) under a root node, and one aiAnimation with a key per frame for every
// joint's position and rotation, and for glTF a skin over the joints. Only glTF 2 keeps such an
// animation exactly in Assimp 5.2; binary FBX is ours (io/fbx_writer.h), ASCII FBX stays here.

#include "io/assimp_io.h"
#include "io/assimp_scene.h"
#include "io/export_common.h"
#include "io/file_io.h"
#include "io/kinematics.h"
#include "io/rotation.h"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <string_view>
#include <unordered_set>
#include <utility>
#include <vector>

namespace ms::io {

namespace {

aiQuaternion toAi(const Eigen::Quaterniond& q)
{
    const auto wxyz = quatToWxyz(q.normalized());
    return { ai_real(wxyz[0]), ai_real(wxyz[1]), ai_real(wxyz[2]), ai_real(wxyz[3]) };
}

aiVector3D toAi(const Eigen::Vector3d& v)
{
    return { ai_real(v.x()), ai_real(v.y()), ai_real(v.z()) };
}

struct ExportTarget {
    std::string assimpId;
    bool keyTimesInSeconds = false; // FBX/Collada exporters ignore mTicksPerSecond (C2)
    bool skin = false; // a helper mesh skinned to the joints (glTF)
};

aiMatrix4x4 toAi(const Eigen::Matrix4d& m)
{
    aiMatrix4x4 out;
    for (unsigned r = 0; r < 4; ++r)
        for (unsigned c = 0; c < 4; ++c)
            out[r][c] = ai_real(m(r, c));
    return out;
}

// glTF: a skin is what makes other tools (Blender) build an armature from the joints; without one
// they are plain nodes (empties). Assimp's glTF 2 exporter writes a skin for a mesh with bones, and no
// skin without a mesh, so the scene gets a tiny helper mesh: one small triangle by each joint with
// channels, weighted fully to it, on a node of its own under the scene root. Our importer leaves it
// out of the skeleton (a node holding a mesh is not a joint; the bones are joints anyway). End sites
// are not in the skin: they stay leaf nodes, so they import as end sites (Blender: empties on the
// bones' tips). We keep Assimp's exporter rather than writing glTF ourselves because it is exact
// (tested) and already carries the channel-order extras.
void addSkin(aiScene& scene, const Clip& clip, const std::vector<std::string>& names, const std::string& meshName)
{
    const Skeleton& sk = clip.skeleton;
    const int J = sk.size();
    // Bind pose = the nodes' rest transforms (offset, frame 0's rotation), as buildScene sets them.
    std::vector<Eigen::Matrix4d> world(static_cast<std::size_t>(J), Eigen::Matrix4d::Identity());
    for (int j = 0; j < J; ++j) {
        Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
        local.topLeftCorner<3, 3>() = clip.rotation(0, j).normalized().toRotationMatrix();
        local.topRightCorner<3, 1>() = sk.joints[j].offset;
        const int p = sk.joints[j].parent;
        world[j] = p >= 0 ? world[p] * local : local;
    }
    std::vector<int> joints;
    for (int j = 0; j < J; ++j)
        if (!sk.joints[j].isEndSite)
            joints.push_back(j);
    if (joints.empty())
        return; // only end sites: nothing to skin
    const double height = skeletonHeight(sk);
    const double size = 0.01 * (height > 0 ? height : 1.0);

    auto* mesh = new aiMesh();
    scene.mMeshes = new aiMesh* [1] { mesh };
    scene.mNumMeshes = 1;
    mesh->mName = aiString(meshName);
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mMaterialIndex = 0;
    const unsigned n = unsigned(joints.size());
    mesh->mNumVertices = 3 * n;
    mesh->mVertices = new aiVector3D[3 * n];
    mesh->mNumFaces = n;
    mesh->mFaces = new aiFace[n];
    mesh->mNumBones = n;
    mesh->mBones = new aiBone*[n];
    for (unsigned b = 0; b < n; ++b) {
        const int j = joints[b];
        // The exporter joins identical vertices (bone weights aside), which would take a joint out of the
        // skin where joints coincide (CMU's Hips and LHipJoint): each triangle gets a size of its own.
        const double s = size * (1.0 + 1e-3 * b);
        const Eigen::Vector3d corners[3] = { { s, 0, 0 }, { 0, s, 0 }, { 0, 0, s } };
        for (unsigned c = 0; c < 3; ++c)
            mesh->mVertices[3 * b + c] = toAi(Eigen::Vector3d((world[j] * corners[c].homogeneous()).head<3>()));
        aiFace& face = mesh->mFaces[b];
        face.mNumIndices = 3;
        face.mIndices = new unsigned[3] { 3 * b, 3 * b + 1, 3 * b + 2 };
        auto* bone = new aiBone();
        mesh->mBones[b] = bone;
        bone->mName = aiString(names[j]);
        bone->mOffsetMatrix = toAi(Eigen::Matrix4d(world[j].inverse()));
        bone->mNumWeights = 3;
        bone->mWeights = new aiVertexWeight[3] { { 3 * b, 1.0f }, { 3 * b + 1, 1.0f }, { 3 * b + 2, 1.0f } };
    }
    auto* material = new aiMaterial();
    const aiString materialName(meshName);
    material->AddProperty(&materialName, AI_MATKEY_NAME);
    scene.mMaterials = new aiMaterial* [1] { material };
    scene.mNumMaterials = 1;

    auto* node = new aiNode(meshName);
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1] { 0 };
    aiNode* root = scene.mRootNode;
    auto** children = new aiNode*[root->mNumChildren + 1];
    for (unsigned i = 0; i < root->mNumChildren; ++i)
        children[i] = root->mChildren[i];
    children[root->mNumChildren] = node;
    delete[] root->mChildren;
    root->mChildren = children;
    ++root->mNumChildren;
    node->mParent = root;
}

std::unique_ptr<aiScene> buildScene(const Clip& clip, const ExportTarget& target)
{
    const Skeleton& sk = clip.skeleton;
    const int J = sk.size();
    const int F = clip.frameCount;
    std::string rootName;
    const std::vector<std::string> names = detail::exportNodeNames(sk, rootName);

    // No meshes and no materials for fbxa (5.2's exporter accepts that); glTF gets the skin's helper
    // mesh and its material (addSkin).
    auto scene = std::make_unique<aiScene>();
    if (target.keyTimesInSeconds) {
        // FBX says what its unit is (UnitScaleFactor, centimetres per unit); the clip's is declared by its
        // source or guessed from its height. Unknown: Assimp's default (1, centimetres) stays.
        const ClipUnit unit = detail::exportUnit(clip);
        if (unit.declared || unit.unit != LengthUnit::Unknown) {
            scene->mMetaData = aiMetadata::Alloc(1);
            scene->mMetaData->Set(0, "UnitScaleFactor", unit.metresPerUnit * 100.0);
        }
    }

    // Nodes: rest translation = offset, rest rotation = frame 0's (a clip has no other rest rotation).
    scene->mRootNode = new aiNode(rootName);
    std::vector<std::unique_ptr<aiNode>> owned(static_cast<std::size_t>(J));
    std::vector<std::vector<aiNode*>> children(static_cast<std::size_t>(J) + 1); // [J] is the root node
    for (int j = 0; j < J; ++j) {
        owned[j] = std::make_unique<aiNode>(names[j]);
        const Eigen::Quaterniond q = F > 0 ? clip.rotation(0, j) : Eigen::Quaterniond::Identity();
        owned[j]->mTransformation = aiMatrix4x4(aiVector3D(1, 1, 1), toAi(q), toAi(sk.joints[j].offset));
        const int p = sk.joints[j].parent;
        children[p >= 0 ? std::size_t(p) : std::size_t(J)].push_back(owned[j].get());
    }
    for (int j = 0; j <= J; ++j) {
        aiNode* parent = j == J ? scene->mRootNode : owned[j].get();
        const std::vector<aiNode*>& list = children[j];
        if (list.empty())
            continue;
        parent->mChildren = new aiNode*[list.size()];
        parent->mNumChildren = unsigned(list.size());
        for (std::size_t i = 0; i < list.size(); ++i) {
            parent->mChildren[i] = list[i];
            list[i]->mParent = parent;
        }
    }
    for (auto& node : owned)
        node.release(); // now owned by their parents
    if (target.skin) {
        std::string meshName = "MotionStyleSkin";
        for (int i = 2; std::find(names.begin(), names.end(), meshName) != names.end() || meshName == rootName; ++i)
            meshName = "MotionStyleSkin_" + std::to_string(i);
        addSkin(*scene, clip, names, meshName);
    }

    // One channel per joint with channels (end sites stay static nodes, so they import as end sites).
    const double fps = clip.fps();
    auto* anim = new aiAnimation();
    scene->mAnimations = new aiAnimation* [1] { anim };
    scene->mNumAnimations = 1;
    const std::string animName = clip.sourcePath.empty() ? "motion" : clip.sourcePath.stem().string();
    anim->mName = aiString(animName.substr(0, 1000));
    anim->mTicksPerSecond = target.keyTimesInSeconds ? 1.0 : fps;
    // FBX: the exporter writes the stack's LocalStop as whole seconds (int(mDuration) / int(tps)), which
    // makes Assimp's importer drop every key after it; fixFbxTiming() writes the exact value afterwards.
    anim->mDuration = target.keyTimesInSeconds ? (F - 1) / fps : double(F - 1);
    const auto keyTime = [&](int f) { return target.keyTimesInSeconds ? f / fps : double(f); };

    std::vector<int> animated;
    for (int j = 0; j < J; ++j)
        if (!sk.joints[j].isEndSite)
            animated.push_back(j);
    anim->mChannels = new aiNodeAnim*[animated.size()]();
    for (int j : animated) {
        auto* ch = new aiNodeAnim();
        anim->mChannels[anim->mNumChannels++] = ch;
        ch->mNodeName = aiString(names[j]);
        ch->mNumPositionKeys = unsigned(F);
        ch->mPositionKeys = new aiVectorKey[std::size_t(F)];
        ch->mNumRotationKeys = unsigned(F);
        ch->mRotationKeys = new aiQuatKey[std::size_t(F)];
        Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
        for (int f = 0; f < F; ++f) {
            ch->mPositionKeys[f] = aiVectorKey(keyTime(f), toAi(clip.translation(f, j)));
            Eigen::Quaterniond q = clip.rotation(f, j);
            if (f > 0 && q.dot(previous) < 0)
                q.coeffs() = -q.coeffs(); // keep neighbours in one hemisphere so players interpolate short
            previous = q;
            ch->mRotationKeys[f] = aiQuatKey(keyTime(f), toAi(q));
        }
        ch->mNumScalingKeys = 1; // a clip has no scale
        ch->mScalingKeys = new aiVectorKey[1] { aiVectorKey(0.0, aiVector3D(1, 1, 1)) };
    }
    return scene;
}

// Assimp 5.2's exporters drop node metadata, so the channel order of each joint (kChannelOrderKey) is
// written into the files afterwards; its importers read it back as node metadata (FBX: a Model
// property it does not interpret; glTF: the node's extras).

// ASCII FBX: one property line at the top of each Model's Properties70.
std::string addFbxChannelOrders(const std::string& text, const std::map<std::string, std::string>& orders)
{
    std::string out;
    out.reserve(text.size() + orders.size() * 80);
    std::size_t pos = 0;
    const std::string* pending = nullptr;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        end = end == std::string::npos ? text.size() : end + 1;
        const std::string_view line(text.data() + pos, end - pos);
        out.append(line);
        const std::size_t first = line.find_first_not_of(" \t");
        if (first != std::string_view::npos && line.substr(first, 7) == "Model: ") {
            pending = nullptr;
            const std::size_t open = line.find("\"Model::");
            const std::size_t close = open == std::string_view::npos ? open : line.find("\", \"", open);
            if (close != std::string_view::npos) {
                const auto it = orders.find(std::string(line.substr(open + 8, close - open - 8)));
                if (it != orders.end())
                    pending = &it->second;
            }
        } else if (pending && first != std::string_view::npos && line.substr(first, 13) == "Properties70:") {
            out.append(line.substr(0, first)).append("\tP: \"").append(detail::kChannelOrderKey);
            out.append("\", \"KString\", \"\", \"\", \"").append(*pending).append("\"\n");
            pending = nullptr;
        }
        pos = end;
    }
    return out;
}

// glTF JSON: `"extras": {"motionstyleChannels": "..."}` first in each node object, found by its name.
std::string addGltfChannelOrders(const std::string& json, const std::map<std::string, std::string>& orders)
{
    const std::size_t key = json.find("\"nodes\"");
    const std::size_t start = key == std::string::npos ? key : json.find('[', key);
    if (start == std::string::npos)
        return json;
    // Unescapes the JSON string starting at json[i] == '"'; i ends after the closing quote.
    const auto readString = [&](std::size_t& i) {
        std::string s;
        for (++i; i < json.size() && json[i] != '"'; ++i) {
            if (json[i] != '\\' || i + 1 >= json.size()) {
                s += json[i];
                continue;
            }
            const char e = json[++i];
            switch (e) {
            case 'n': s += '\n'; break;
            case 't': s += '\t'; break;
            case 'r': s += '\r'; break;
            case 'b': s += '\b'; break;
            case 'f': s += '\f'; break;
            case 'u':
                if (i + 4 < json.size()) {
                    const unsigned long cp = std::strtoul(json.substr(i + 1, 4).c_str(), nullptr, 16);
                    s += cp < 0x80 ? char(cp) : '?';
                    i += 4;
                }
                break;
            default: s += e;
            }
        }
        ++i;
        return s;
    };
    std::vector<std::pair<std::size_t, const std::string*>> inserts; // position after a node's '{'
    int depth = 0;
    std::size_t objectStart = 0;
    for (std::size_t i = start; i < json.size();) {
        const char c = json[i];
        if (c == '"') {
            const std::string s = readString(i);
            if (depth == 2 && s == "name") {
                std::size_t j = json.find_first_not_of(" \t\r\n", i);
                if (j != std::string::npos && json[j] == ':') {
                    j = json.find_first_not_of(" \t\r\n", j + 1);
                    if (j != std::string::npos && json[j] == '"') {
                        const auto it = orders.find(readString(j));
                        if (it != orders.end())
                            inserts.emplace_back(objectStart, &it->second);
                        i = j;
                    }
                }
            }
            continue;
        }
        if (c == '[' || c == '{') {
            ++depth;
            if (depth == 2 && c == '{')
                objectStart = i + 1;
        } else if (c == ']' || c == '}') {
            if (--depth == 0)
                break;
        }
        ++i;
    }
    std::string out;
    out.reserve(json.size() + inserts.size() * 80);
    std::size_t from = 0;
    for (const auto& [at, order] : inserts) {
        out.append(json, from, at - from);
        out.append("\"extras\": {\"").append(detail::kChannelOrderKey).append("\": \"").append(*order).append("\"}, ");
        from = at;
    }
    out.append(json, from, std::string::npos);
    return out;
}

// The same for a GLB: its JSON chunk rewritten (padded with spaces to 4 bytes) and the lengths fixed.
std::string addGlbChannelOrders(const std::string& glb, const std::map<std::string, std::string>& orders)
{
    const auto u32 = [&](std::size_t at) {
        std::uint32_t v = 0;
        std::memcpy(&v, glb.data() + at, 4);
        return v;
    };
    if (glb.size() < 20 || glb.compare(0, 4, "glTF") != 0 || glb.compare(16, 4, "JSON") != 0)
        return glb;
    const std::uint32_t jsonLength = u32(12);
    if (20 + std::size_t(jsonLength) > glb.size())
        return glb;
    std::string json = addGltfChannelOrders(glb.substr(20, jsonLength), orders);
    while (json.size() % 4 != 0)
        json += ' ';
    std::string out = glb.substr(0, 12);
    const auto put = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    put(std::uint32_t(json.size()));
    out.append("JSON").append(json);
    out.append(glb, 20 + jsonLength, std::string::npos);
    const std::uint32_t total = std::uint32_t(out.size());
    std::memcpy(out.data() + 8, &total, 4);
    return out;
}

Status addChannelOrders(const std::filesystem::path& file, const std::string& assimpId, const Clip& clip)
{
    std::string rootName;
    const std::vector<std::string> names = detail::exportNodeNames(clip.skeleton, rootName);
    std::map<std::string, std::string> orders;
    for (int j = 0; j < clip.skeleton.size(); ++j)
        if (!clip.skeleton.joints[j].isEndSite)
            orders[names[j]] = detail::channelList(clip.skeleton.joints[j]);
    Result<std::string> bytes = readFileBytes(file);
    if (!bytes)
        return bytes.error();
    std::string patched;
    if (assimpId == "fbxa")
        patched = addFbxChannelOrders(*bytes, orders);
    else if (assimpId == "gltf2")
        patched = addGltfChannelOrders(*bytes, orders);
    else
        patched = addGlbChannelOrders(*bytes, orders);
    return writeFileAtomically(file, patched);
}

// Assimp 5.2's ASCII FBX writer always says 24 fps (TimeMode 11), a one-second time span and a stack
// ending at a whole second (int(mDuration) / int(mTicksPerSecond) seconds, which also divides by zero
// for a rate below 1); Assimp's importer then reads the clip at 24 ticks per second and drops the keys
// after that second. Measured on CMU 01_01 (2752 frames at 120 fps, 22.92 s): it came back as 529
// frames at 24 fps, 22.0 s, 2641 of 2752 keys per channel. The key times themselves are right (in
// seconds, C2), so the timing lines are rewritten here: the clip's frame rate, and the span and stack
// ending at the last key; the same clip then comes back with 2752 frames at 120 fps. Lines it does not
// recognise are left alone (the file stays what Assimp wrote).
Status fixFbxTiming(const std::filesystem::path& file, double fps, int frames)
{
    Result<std::string> bytes = readFileBytes(file);
    if (!bytes)
        return bytes.error();
    const std::string& text = *bytes;
    if (text.compare(0, 5, "; FBX") != 0)
        return Ok {}; // not the ASCII writer's output

    // FBX time modes (FbxTime::EMode) Assimp's importer maps back to a rate; anything else is custom (14).
    struct Mode {
        double fps;
        int code;
    };
    constexpr Mode kModes[]
        = { { 120, 1 }, { 100, 2 }, { 60, 3 }, { 50, 4 }, { 48, 5 }, { 30, 6 }, { 25, 10 }, { 24, 11 }, { 1000, 12 } };
    int mode = 14;
    for (const Mode& m : kModes)
        if (std::abs(fps - m.fps) <= 1e-9 * m.fps)
            mode = m.code;
    constexpr double kFbxTicksPerSecond = 46186158000.0;
    const long long stop = std::llround((frames - 1) / fps * kFbxTicksPerSecond);
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.17g", fps);

    const std::pair<std::string_view, std::string> patches[] = {
        { "P: \"TimeMode\", \"enum\"", std::to_string(mode) },
        { "P: \"CustomFrameRate\", \"double\"", mode == 14 ? std::string(rate) : std::string("-1") },
        { "P: \"TimeSpanStop\", \"KTime\"", std::to_string(stop) },
        { "P: \"LocalStop\", \"KTime\"", std::to_string(stop) },
        { "P: \"ReferenceStop\", \"KTime\"", std::to_string(stop) },
    };
    std::string out;
    out.reserve(text.size() + 256);
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        end = end == std::string::npos ? text.size() : end + 1;
        std::string_view line(text.data() + pos, end - pos);
        const std::size_t first = line.find_first_not_of(" \t");
        const std::size_t comma = line.rfind(',');
        bool patched = false;
        if (first != std::string_view::npos && comma != std::string_view::npos && line.substr(first, 2) == "P:") {
            for (const auto& [prefix, value] : patches) {
                if (line.substr(first, prefix.size()) == prefix) {
                    out.append(line.substr(0, comma + 1));
                    out.append(" ").append(value).append("\n");
                    patched = true;
                    break;
                }
            }
        }
        if (!patched)
            out.append(line);
        pos = end;
    }
    return writeFileAtomically(file, out);
}

void removeAll(const std::filesystem::path& dir)
{
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
}

} // namespace

Status exportWithAssimp(
    const Clip& clip, const std::filesystem::path& file, const std::string& formatId, WriteMode mode)
{
    ExportTarget target;
    if (formatId == "gltf2" || formatId == "glb2") {
        target.assimpId = formatId;
        target.skin = true;
    } else if (formatId == "fbx" || formatId == "fbxa") {
        // Binary FBX from Assimp 5.2 does not read back (C2); ASCII does, with key times in seconds.
        target.assimpId = "fbxa";
        target.keyTimesInSeconds = true;
    } else {
        return makeError(
            Error::Kind::Unsupported, "cannot export as '" + formatId + "': the formats are gltf2, glb2 and fbx", file);
    }
    if (std::string problem = detail::exportProblem(clip); !problem.empty())
        return makeError(Error::Kind::Model, "cannot export: " + problem, file);

    std::error_code ec;
    const std::filesystem::path folder = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
    if (!std::filesystem::is_directory(folder, ec))
        return makeError(Error::Kind::Io, "cannot write: the folder " + folder.string() + " does not exist", file);
    if (file.filename().empty() || std::filesystem::is_directory(file, ec))
        return makeError(Error::Kind::Io, "cannot write: not a file name", file);

    // Assimp writes the file itself (and a .bin beside a .gltf, named after the file), so it writes into a
    // private sibling folder under the final name, and the results are renamed into place afterwards.
    const std::filesystem::path staging = temporarySibling(file);
    if (!std::filesystem::create_directory(staging, ec))
        return makeError(
            Error::Kind::Io, "cannot write: " + (ec ? ec.message() : std::string("staging folder exists")), file);
    const std::filesystem::path staged = staging / file.filename();

    std::string exportError;
    try {
        const std::unique_ptr<aiScene> scene = buildScene(clip, target);
        Assimp::Exporter exporter;
        if (exporter.Export(scene.get(), target.assimpId, staged.string()) != aiReturn_SUCCESS) {
            exportError = exporter.GetErrorString();
            if (exportError.empty())
                exportError = "unknown error";
        }
    } catch (const std::exception& e) {
        exportError = e.what();
    }
    if (!exportError.empty()) {
        removeAll(staging);
        return makeError(Error::Kind::Io, "Assimp could not export it (" + target.assimpId + "): " + exportError, file);
    }
    if (!std::filesystem::is_regular_file(staged, ec)) {
        removeAll(staging);
        return makeError(Error::Kind::Io, "Assimp reported success but wrote no file (" + target.assimpId + ")", file);
    }

    if (target.assimpId == "fbxa") {
        const Status fixed = fixFbxTiming(staged, clip.fps(), clip.frameCount);
        if (!fixed) {
            removeAll(staging);
            return fixed.error(); // already "cannot write: <why>"
        }
    }

    if (const Status ordered = addChannelOrders(staged, target.assimpId, clip); !ordered) {
        removeAll(staging);
        return ordered.error();
    }

    // Companion files first, the main file last: a reader never sees the new file without its buffers.
    std::vector<std::filesystem::path> companions;
    for (const auto& entry : std::filesystem::directory_iterator(staging, ec))
        if (entry.path() != staged)
            companions.push_back(entry.path());
    std::vector<std::filesystem::path> placed; // the companions this call created, removed if the main file fails
    const auto undo = [&] {
        if (mode == WriteMode::CreateNew)
            for (const std::filesystem::path& p : placed)
                std::filesystem::remove(p, ec);
        removeAll(staging);
    };
    for (const std::filesystem::path& p : companions) {
        const Status moved = replaceFile(p, folder / p.filename(), mode);
        if (!moved) {
            undo();
            return moved;
        }
        placed.push_back(folder / p.filename());
    }
    Status moved = replaceFile(staged, file, mode);
    if (!moved)
        undo();
    else
        removeAll(staging);
    return moved;
}

} // namespace ms::io
