// Skeletal animation export through Assimp 5.2: a hand-built aiScene with one node per joint (end sites
// included, without channels) under a root node, and one aiAnimation with a key per frame for every
// joint's position and rotation. See reference-field.md C2/C3 and reference-engineering.md pitfall 19.

#include "io/assimp_io.h"
#include "io/file_io.h"
#include "io/rotation.h"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <cmath>
#include <exception>
#include <memory>
#include <string_view>
#include <unordered_set>
#include <vector>

namespace ms::io {

namespace {

constexpr std::size_t kMaxNameLength = 1000; // aiString holds at most 1023 bytes and drops longer names

aiQuaternion toAi(const Eigen::Quaterniond& q)
{
    const auto wxyz = quatToWxyz(q.normalized());
    return {ai_real(wxyz[0]), ai_real(wxyz[1]), ai_real(wxyz[2]), ai_real(wxyz[3])};
}

aiVector3D toAi(const Eigen::Vector3d& v) { return {ai_real(v.x()), ai_real(v.y()), ai_real(v.z())}; }

// Node names must be unique and non-empty: channels find their node by name.
std::vector<std::string> nodeNames(const Skeleton& sk, std::string& rootName)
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
        // Unnamed BVH end sites get Assimp's own BVH name for them, so an import shows the same tree.
        if (name.empty())
            name = joint.isEndSite && joint.parent >= 0 ? "EndSite_" + names[joint.parent] : "joint" + std::to_string(j);
        names[j] = claim(name);
    }
    rootName = claim("RootNode");
    return names;
}

struct ExportTarget {
    std::string assimpId;
    bool keyTimesInSeconds = false; // FBX/Collada exporters ignore mTicksPerSecond (C2)
    bool keysPerFrameForScaling = false;
};

std::unique_ptr<aiScene> buildScene(const Clip& clip, const ExportTarget& target)
{
    const Skeleton& sk = clip.skeleton;
    const int J = sk.size();
    const int F = clip.frameCount;
    std::string rootName;
    const std::vector<std::string> names = nodeNames(sk, rootName);

    auto scene = std::make_unique<aiScene>();
    // Exporters look up materials even without meshes; one default material keeps them happy.
    scene->mNumMaterials = 1;
    scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
    const aiString materialName("DefaultMaterial");
    scene->mMaterials[0]->AddProperty(&materialName, AI_MATKEY_NAME);

    // Nodes: rest translation = offset, rest rotation = frame 0's (a clip has no other rest rotation).
    scene->mRootNode = new aiNode(rootName);
    std::vector<std::unique_ptr<aiNode>> owned(std::size_t(J));
    std::vector<std::vector<aiNode*>> children(std::size_t(J) + 1); // [J] is the root node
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

    // One channel per joint with channels (end sites stay static nodes, so they import as end sites).
    const double fps = clip.fps();
    auto* anim = new aiAnimation();
    scene->mAnimations = new aiAnimation*[1]{anim};
    scene->mNumAnimations = 1;
    const std::string animName = clip.sourcePath.empty() ? "motion" : clip.sourcePath.stem().string();
    anim->mName = aiString(animName.substr(0, kMaxNameLength));
    anim->mTicksPerSecond = target.keyTimesInSeconds ? 1.0 : fps;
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
        const int scalingKeys = target.keysPerFrameForScaling ? F : 1;
        ch->mNumScalingKeys = unsigned(scalingKeys);
        ch->mScalingKeys = new aiVectorKey[std::size_t(scalingKeys)];
        for (int f = 0; f < scalingKeys; ++f)
            ch->mScalingKeys[f] = aiVectorKey(keyTime(f), aiVector3D(1, 1, 1));
    }
    return scene;
}

std::string checkClip(const Clip& clip)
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
    for (const Joint& joint : sk.joints)
        if (!joint.offset.allFinite())
            return "joint '" + joint.name + "' has a non-finite offset";
    for (std::size_t i = 0; i < n; ++i)
        if (!clip.translations[i].allFinite() || !clip.rotations[i].coeffs().allFinite() ||
            clip.rotations[i].norm() < 1e-12)
            return "frame " + std::to_string(i / std::size_t(sk.size())) + " holds a non-finite transform";
    return {};
}

void removeAll(const std::filesystem::path& dir)
{
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
}

} // namespace

Status exportWithAssimp(const Clip& clip, const std::filesystem::path& file, const std::string& formatId)
{
    ExportTarget target;
    if (formatId == "gltf2" || formatId == "glb2") {
        target.assimpId = formatId;
    } else if (formatId == "fbx" || formatId == "fbxa") {
        // Binary FBX from Assimp 5.2 does not read back (C2); ASCII does, with key times in seconds.
        target.assimpId = "fbxa";
        target.keyTimesInSeconds = true;
        target.keysPerFrameForScaling = true;
    } else {
        return makeError(Error::Kind::Unsupported,
                         "cannot export as '" + formatId + "': the formats are gltf2, glb2 and fbx", file);
    }
    if (std::string problem = checkClip(clip); !problem.empty())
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
        return makeError(Error::Kind::Io, "cannot write: " + (ec ? ec.message() : std::string("staging folder exists")),
                         file);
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

    // Companion files first, the main file last: a reader never sees the new file without its buffers.
    std::vector<std::filesystem::path> companions;
    for (const auto& entry : std::filesystem::directory_iterator(staging, ec))
        if (entry.path() != staged)
            companions.push_back(entry.path());
    for (const std::filesystem::path& p : companions) {
        const Status moved = replaceFile(p, folder / p.filename());
        if (!moved) {
            removeAll(staging);
            return moved;
        }
    }
    Status moved = replaceFile(staged, file);
    removeAll(staging);
    return moved;
}

} // namespace ms::io
