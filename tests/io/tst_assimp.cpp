// Import and export through Assimp 5.2 (io/assimp_io.h) against Debian's assimp-testmodels: error
// messages, the skeleton Assimp's node tree gives, FBX pivot helper chains collapsed without moving any
// joint, BVH through Assimp against our own reader, and glTF/GLB/FBX round trips.
//
// World transforms are checked against a small reference animator over Assimp's own, uncollapsed node
// tree (each animated node's matrix replaced by its keys' T*R*S at a tick, multiplied up the parents).
// Assimp keeps scale in those matrices while a Clip bakes uniform scale into offsets, so rotations are
// compared after dividing the matrix by its uniform scale.

#include "io/assimp_io.h"
#include "io/assimp_scene.h"
#include "io/bvh.h"
#include "io/clip_file.h"
#include "io/fbx_writer.h"
#include "io/file_io.h"
#include "io/kinematics.h"
#include "test_utils.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>

#include <QObject>
#include <QTest>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace ms;
using namespace ms::io;

namespace {

std::filesystem::path sample(const char* relative)
{
    return ms::test::assimpModels() / relative;
}

std::string display(const Error& e)
{
    return toDisplayString(e);
}

QString text(const std::string& s)
{
    return QString::fromStdString(s);
}

bool contains(const std::string& haystack, const std::string& needle)
{
    return haystack.find(needle) != std::string::npos;
}

Clip importOrFail(const std::filesystem::path& file, const AssimpImportOptions& options = {})
{
    auto clip = importWithAssimp(file, options);
    if (!clip)
        qFatal("%s", display(clip.error()).c_str());
    return std::move(*clip);
}

// ---- reference animator on Assimp's node tree ------------------------------------------------------

Eigen::Matrix4d toEigen(const aiMatrix4x4& m)
{
    Eigen::Matrix4d out;
    for (unsigned r = 0; r < 4; ++r)
        for (unsigned c = 0; c < 4; ++c)
            out(r, c) = m[r][c];
    return out;
}

Eigen::Vector3d sampleKeys(const aiVectorKey* keys, unsigned n, double t)
{
    const auto v = [&](unsigned i) { return Eigen::Vector3d(keys[i].mValue.x, keys[i].mValue.y, keys[i].mValue.z); };
    if (t <= keys[0].mTime)
        return v(0);
    for (unsigned i = 1; i < n; ++i)
        if (t < keys[i].mTime) {
            const double u = (t - keys[i - 1].mTime) / (keys[i].mTime - keys[i - 1].mTime);
            return (1 - u) * v(i - 1) + u * v(i);
        }
    return v(n - 1);
}

Eigen::Quaterniond sampleKeys(const aiQuatKey* keys, unsigned n, double t)
{
    const auto q = [&](unsigned i) {
        return quatFromWxyz(keys[i].mValue.w, keys[i].mValue.x, keys[i].mValue.y, keys[i].mValue.z).normalized();
    };
    if (t <= keys[0].mTime)
        return q(0);
    for (unsigned i = 1; i < n; ++i)
        if (t < keys[i].mTime) {
            const double u = (t - keys[i - 1].mTime) / (keys[i].mTime - keys[i - 1].mTime);
            return q(i - 1).slerp(u, q(i));
        }
    return q(n - 1);
}

struct Animator {
    const aiScene* scene = nullptr;
    const aiAnimation* anim = nullptr;

    // Assimp binds a channel to the first node of that name (aiNode::FindNode).
    const aiNodeAnim* channelOf(const aiNode* node) const
    {
        for (unsigned c = 0; anim && c < anim->mNumChannels; ++c)
            if (anim->mChannels[c]->mNodeName == node->mName)
                return scene->mRootNode->FindNode(node->mName) == node ? anim->mChannels[c] : nullptr;
        return nullptr;
    }

    Eigen::Matrix4d local(const aiNode* node, double tick) const
    {
        const aiNodeAnim* ch = channelOf(node);
        if (!ch)
            return toEigen(node->mTransformation);
        aiVector3D s, t;
        aiQuaternion r;
        node->mTransformation.Decompose(s, r, t); // kinds without keys keep the node's own value
        Eigen::Vector3d pos(t.x, t.y, t.z), scale(s.x, s.y, s.z);
        Eigen::Quaterniond rot = quatFromWxyz(r.w, r.x, r.y, r.z);
        if (ch->mNumPositionKeys)
            pos = sampleKeys(ch->mPositionKeys, ch->mNumPositionKeys, tick);
        if (ch->mNumRotationKeys)
            rot = sampleKeys(ch->mRotationKeys, ch->mNumRotationKeys, tick);
        if (ch->mNumScalingKeys)
            scale = sampleKeys(ch->mScalingKeys, ch->mNumScalingKeys, tick);
        Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
        m.topLeftCorner<3, 3>() = rot.normalized().toRotationMatrix() * scale.asDiagonal();
        m.topRightCorner<3, 1>() = pos;
        return m;
    }

    Eigen::Matrix4d world(const aiNode* node, double tick) const
    {
        Eigen::Matrix4d m = local(node, tick);
        for (const aiNode* p = node->mParent; p; p = p->mParent)
            m = local(p, tick) * m;
        return m;
    }
};

// Empty when joint j of `pose` sits where Assimp's world matrix `w` puts it (positions within `tolerance`,
// rotations within 1e-5 once the matrix's uniform scale is divided out); else what differs.
QByteArray worldMismatch(const GlobalPose& pose, int j, const Eigen::Matrix4d& w, double tolerance)
{
    const Eigen::Vector3d p = w.topRightCorner<3, 1>();
    Eigen::Matrix3d a = w.topLeftCorner<3, 3>();
    a /= std::cbrt(a.determinant());
    const double dp = (pose.positions[j] - p).cwiseAbs().maxCoeff();
    const double dr = (pose.rotations[j].toRotationMatrix() - a).cwiseAbs().maxCoeff();
    if (dp <= tolerance && dr <= 1e-5)
        return {};
    char buf[256];
    std::snprintf(buf, sizeof buf,
        "joint %d: position off by %.3g (ours %.6g %.6g %.6g, Assimp %.6g %.6g %.6g), rotation by %.3g", j, dp,
        pose.positions[j].x(), pose.positions[j].y(), pose.positions[j].z(), p.x(), p.y(), p.z(), dr);
    return buf;
}

// ---- hand-built scenes ---------------------------------------------------------------------------

aiMatrix4x4 trs(const aiVector3D& t, const aiQuaternion& r = aiQuaternion(), const aiVector3D& s = aiVector3D(1, 1, 1))
{
    return aiMatrix4x4(s, r, t);
}

aiQuaternion axisAngle(float x, float y, float z, float degrees)
{
    return aiQuaternion(aiVector3D(x, y, z).Normalize(), float(degToRad(degrees)));
}

aiNode* makeNode(const char* name, const aiMatrix4x4& m, const std::vector<aiNode*>& children = {})
{
    auto* n = new aiNode(name);
    n->mTransformation = m;
    if (!children.empty()) {
        n->mNumChildren = unsigned(children.size());
        n->mChildren = new aiNode*[children.size()];
        for (std::size_t i = 0; i < children.size(); ++i) {
            n->mChildren[i] = children[i];
            children[i]->mParent = n;
        }
    }
    return n;
}

aiNodeAnim* makeChannel(
    const char* node, const std::vector<aiVectorKey>& positions, const std::vector<aiQuatKey>& rotations)
{
    auto* ch = new aiNodeAnim();
    ch->mNodeName = aiString(node);
    if (!positions.empty()) {
        ch->mNumPositionKeys = unsigned(positions.size());
        ch->mPositionKeys = new aiVectorKey[positions.size()];
        std::copy(positions.begin(), positions.end(), ch->mPositionKeys);
    }
    if (!rotations.empty()) {
        ch->mNumRotationKeys = unsigned(rotations.size());
        ch->mRotationKeys = new aiQuatKey[rotations.size()];
        std::copy(rotations.begin(), rotations.end(), ch->mRotationKeys);
    }
    return ch;
}

void addAnimation(aiScene& scene, double ticksPerSecond, double duration, const std::vector<aiNodeAnim*>& channels)
{
    auto* anim = new aiAnimation();
    anim->mTicksPerSecond = ticksPerSecond;
    anim->mDuration = duration;
    anim->mNumChannels = unsigned(channels.size());
    anim->mChannels = new aiNodeAnim*[channels.size()];
    std::copy(channels.begin(), channels.end(), anim->mChannels);
    delete[] scene.mAnimations;
    scene.mAnimations = new aiAnimation* [1] { anim };
    scene.mNumAnimations = 1;
}

// Root -> Armature (static, rotated, scale 100) -> Hips as an FBX pivot chain with animated Translation
// and Rotation parts, a pivot, Pre/PostRotation and a geometric translation (whose inverse sits between
// Hips and its children, as Assimp places it) -> Spine (animated) -> Spine_end, and LeftLeg (a static
// Translation/PreRotation chain with an animated rotation on the node itself). 10 ticks per second.
std::unique_ptr<aiScene> pivotScene()
{
    const char* tag = "_$AssimpFbx$_";
    const auto helper = [&](const char* joint, const char* part) { return std::string(joint) + tag + part; };
    aiNode* spine = makeNode("Spine", trs({ 0, 1, 0 }), { makeNode("Spine_end", trs({ 0, 1, 0 })) });
    aiNode* leftLeg = makeNode(helper("LeftLeg", "Translation").c_str(), trs({ 0.2f, -1, 0 }),
        { makeNode(helper("LeftLeg", "PreRotation").c_str(), trs({ 0, 0, 0 }, axisAngle(0, 0, 1, 180)),
            { makeNode("LeftLeg", trs({ 0, 0, 0 })) }) });
    aiNode* hips = makeNode("Hips", aiMatrix4x4(),
        { makeNode(helper("Hips", "GeometricTranslationInverse").c_str(), trs({ 0, 0, -5 }), { spine, leftLeg }) });
    aiNode* chain = hips;
    chain = makeNode(helper("Hips", "GeometricTranslation").c_str(), trs({ 0, 0, 5 }), { chain });
    chain = makeNode(helper("Hips", "RotationPivotInverse").c_str(), trs({ -0.5f, 0, 0 }), { chain });
    chain = makeNode(helper("Hips", "PostRotation").c_str(), trs({ 0, 0, 0 }, axisAngle(1, 0, 0, -10)), { chain });
    chain = makeNode(helper("Hips", "Rotation").c_str(), aiMatrix4x4(), { chain });
    chain = makeNode(helper("Hips", "PreRotation").c_str(), trs({ 0, 0, 0 }, axisAngle(0, 0, 1, 30)), { chain });
    chain = makeNode(helper("Hips", "RotationPivot").c_str(), trs({ 0.5f, 0, 0 }), { chain });
    chain = makeNode(helper("Hips", "Translation").c_str(), trs({ 1, 2, 3 }), { chain });
    aiNode* armature = makeNode("Armature", trs({ 0, 0, 0 }, axisAngle(1, 0, 0, -90), { 100, 100, 100 }), { chain });

    auto scene = std::make_unique<aiScene>();
    scene->mRootNode = makeNode("RootNode", aiMatrix4x4(), { armature });
    addAnimation(*scene, 10.0, 10.0,
        { makeChannel(
              helper("Hips", "Translation").c_str(), { aiVectorKey(0, { 1, 2, 3 }), aiVectorKey(10, { 2, 2, 4 }) }, {}),
            makeChannel(helper("Hips", "Rotation").c_str(), {},
                { aiQuatKey(0, aiQuaternion()), aiQuatKey(10, axisAngle(0, 1, 0, 90)) }),
            makeChannel("Spine", {}, { aiQuatKey(2, aiQuaternion()), aiQuatKey(8, axisAngle(1, 0, 0, 45)) }),
            makeChannel(
                "LeftLeg", {}, { aiQuatKey(0, axisAngle(1, 0, 0, 20)), aiQuatKey(10, axisAngle(1, 0, 0, -20)) }) });
    return scene;
}

// A Bandai-Namco-like clip: six channels on every joint, moving translations, one end site, 30 fps.
Clip bandaiLikeClip()
{
    struct Spec {
        const char* name;
        int parent;
        Eigen::Vector3d offset;
    };
    const Spec specs[] = {
        { "Hips", -1, { 0, 95, 0 } },
        { "Spine", 0, { 0, 10, 1 } },
        { "Chest", 1, { 0, 15, -1 } },
        { "Neck", 2, { 0, 20, 0 } },
        { "Head", 3, { 0, 10, 2 } },
        { "", 4, { 0, 15, 0 } },
        { "Shoulder_L", 2, { 5, 15, 0 } },
        { "UpperArm_L", 6, { 12, 0, 0 } },
        { "LowerArm_L", 7, { 25, 0, 0 } },
        { "Hand_L", 8, { 22, 0, 0 } },
        { "UpperLeg_R", 0, { -9, -5, 0 } },
        { "LowerLeg_R", 10, { 0, -42, 0 } },
        { "Foot_R", 11, { 0, -40, -3 } },
    };
    Clip clip;
    for (const Spec& s : specs) {
        Joint j;
        j.name = s.name;
        j.parent = s.parent;
        j.offset = s.offset;
        j.isEndSite = std::string(s.name).empty();
        if (!j.isEndSite)
            j.channels = { Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Zrotation,
                Channel::Yrotation, Channel::Xrotation };
        clip.skeleton.joints.push_back(j);
    }
    clip.frameTime = 1.0 / 30.0;
    clip.sourceFormat = "generated";
    const int frames = 90;
    clip.resetTransforms(frames);
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < clip.skeleton.size(); ++j) {
            if (clip.skeleton.joints[j].isEndSite)
                continue;
            const double t = 0.1 * f + j;
            clip.translation(f, j)
                = specs[j].offset + Eigen::Vector3d(0.5 * std::sin(t), 0.3 * std::cos(t), 0.2 * std::sin(2 * t));
            clip.rotation(f, j) = eulerToQuaternion(
                { 0.6 * std::sin(t), 0.4 * std::cos(0.7 * t), 0.9 * std::sin(0.5 * t) }, RotationOrder::Zyx);
        }
    return clip;
}

// The name a joint has after an export: unnamed end sites are written with Assimp's BVH name for them.
std::string exportedName(const Skeleton& sk, int j)
{
    const Joint& joint = sk.joints[j];
    return joint.name.empty() && joint.isEndSite ? "EndSite_" + sk.joints[joint.parent].name : joint.name;
}

} // namespace

class TestAssimp : public QObject
{
    Q_OBJECT
private slots:
    // invalid input first
    void missingFileIsNamed();
    void folderIsRefused();
    void garbageFileIsNamed();
    void staticSceneHasNoAnimation();
    void animationIndexOutOfRange();
    void sceneWithoutAnimatedNodes();
    void exportToMissingFolderFails();
    void exportRejectsUnknownFormatAndEmptyClips();
    // import
    void animationWithSkeleton();
    void pivotChainsOfSampleFileCollapse();
    void animatedPivotChainsCollapse();
    void otherAnimatedSamplesImport_data();
    void otherAnimatedSamplesImport();
    void bvhThroughAssimpMatchesOwnReader();
    // export
    void exportRoundTrip_data();
    void exportRoundTrip();
    void exportWritesNoTemporaryFiles();
    void longGltfKeepsItsFrameGrid_data();
    void longGltfKeepsItsFrameGrid();
    void aseIsSampledAtItsFrameRate();
    void xFileIsSampledOnItsKeyGrid();
    void zeroQuaternionIsNamedAsSuch();
    void gltfKeyTimesMustIncrease();
    void importRefusesFilesOverTheSizeCap();
    void overflowingTransformsAreRefused();
    // Assimp in a child process
    void containedImportMatchesInProcessImport();
    void crashInsideAssimpIsAnError();
    void hangInsideAssimpIsStopped();
    void runawayAllocationInsideAssimpIsStopped();
    void outOfMemoryOffIsContained();
    void childHoldsNoDescriptorOfTheCaller();
    void slowColladaIsStopped();
    void damagedTransportIsRefused();
    // units and angles
    void fbxUnitScaleFactorIsRead();
    void roundTripAnglesMatchTheSource_data();
    void roundTripAnglesMatchTheSource();
    void foreignFbxGetsFbxRotationOrder();
    void gltfExportHasASkin();
    void binaryFbxHasLimbNodesAndItsUnit();
    void writersRefuseValuesNoMotionHolds();
};

void TestAssimp::missingFileIsNamed()
{
    const auto file = ms::test::outputDir("assimp") / "no_such_file.fbx";
    std::filesystem::remove(file);
    const auto clip = importWithAssimp(file);
    QVERIFY(!clip);
    QCOMPARE(int(clip.error().kind), int(Error::Kind::Io));
    QVERIFY2(contains(display(clip.error()), "no_such_file.fbx"), display(clip.error()).c_str());
}

void TestAssimp::folderIsRefused()
{
    const auto clip = importWithAssimp(ms::test::outputDir("assimp"));
    QVERIFY(!clip);
    QCOMPARE(int(clip.error().kind), int(Error::Kind::Io));
}

void TestAssimp::garbageFileIsNamed()
{
    const auto dir = ms::test::outputDir("assimp");
    std::mt19937 rng(7);
    for (const char* name : { "garbage.fbx", "garbage.gltf", "garbage.bvh", "empty.glb" }) {
        const auto file = dir / name;
        {
            std::ofstream out(file, std::ios::binary);
            if (std::string(name) != "empty.glb")
                for (int i = 0; i < 4096; ++i)
                    out.put(char(rng() & 0xff));
        }
        const auto clip = importWithAssimp(file);
        QVERIFY2(!clip, name);
        qInfo("%s", display(clip.error()).c_str());
        QCOMPARE(int(clip.error().kind), int(Error::Kind::Parse));
        QVERIFY2(contains(display(clip.error()), name), display(clip.error()).c_str());
        QVERIFY(contains(clip.error().message, "Assimp"));
    }
}

void TestAssimp::staticSceneHasNoAnimation()
{
    for (const char* name : { "FBX/box.fbx", "FBX/cubes_with_mirroring_and_pivot.fbx" }) {
        const auto clip = importWithAssimp(sample(name));
        QVERIFY2(!clip, name);
        QVERIFY2(contains(clip.error().message, "has no animation"), display(clip.error()).c_str());
        QVERIFY(contains(display(clip.error()), std::filesystem::path(name).filename().string()));
    }
}

void TestAssimp::animationIndexOutOfRange()
{
    AssimpImportOptions options;
    options.animationIndex = 3;
    const auto clip = importWithAssimp(sample("FBX/animation_with_skeleton.fbx"), options);
    QVERIFY(!clip);
    QCOMPARE(int(clip.error().kind), int(Error::Kind::Usage));
    options.animationIndex = 0;
    options.fps = -5;
    QVERIFY(!importWithAssimp(sample("FBX/animation_with_skeleton.fbx"), options));
}

void TestAssimp::sceneWithoutAnimatedNodes()
{
    auto scene = std::make_unique<aiScene>();
    scene->mRootNode = makeNode("RootNode", aiMatrix4x4(), { makeNode("A", trs({ 1, 0, 0 })) });
    addAnimation(*scene, 30, 10, { makeChannel("NotInTheScene", { aiVectorKey(0, { 0, 0, 0 }) }, {}) });
    const auto clip = detail::clipFromScene(*scene, {}, "hand-built.fbx", "FBX");
    QVERIFY(!clip);
    QVERIFY2(contains(clip.error().message, "has no skeleton (no animated nodes)"), display(clip.error()).c_str());
}

void TestAssimp::exportToMissingFolderFails()
{
    const Clip clip = bandaiLikeClip();
    const auto file = ms::test::outputDir("assimp") / "no_such_folder" / "out.gltf";
    std::filesystem::remove_all(file.parent_path());
    for (const char* id : { "gltf2", "glb2", "fbx" }) {
        const Status st = exportWithAssimp(clip, file, id);
        QVERIFY2(!st, id);
        QCOMPARE(int(st.error().kind), int(Error::Kind::Io));
        QVERIFY2(contains(display(st.error()), "out.gltf"), display(st.error()).c_str());
    }
    QVERIFY(!std::filesystem::exists(file.parent_path()));
}

void TestAssimp::exportRejectsUnknownFormatAndEmptyClips()
{
    const auto dir = ms::test::outputDir("assimp");
    const Status unknown = exportWithAssimp(bandaiLikeClip(), dir / "out.obj", "obj");
    QVERIFY(!unknown);
    QCOMPARE(int(unknown.error().kind), int(Error::Kind::Unsupported));
    QVERIFY(!std::filesystem::exists(dir / "out.obj"));

    Clip empty;
    const Status noJoints = exportWithAssimp(empty, dir / "empty.gltf", "gltf2");
    QVERIFY(!noJoints);
    Clip noFrames = bandaiLikeClip();
    noFrames.resetTransforms(0);
    QVERIFY(!exportWithAssimp(noFrames, dir / "empty.gltf", "gltf2"));
    QVERIFY(!std::filesystem::exists(dir / "empty.gltf"));
}

void TestAssimp::animationWithSkeleton()
{
    const auto file = sample("FBX/animation_with_skeleton.fbx");
    const Clip clip = importOrFail(file);
    const Skeleton& sk = clip.skeleton;
    QString names;
    for (const Joint& j : sk.joints)
        names += QString::fromStdString(j.name) + (j.isEndSite ? "(end) " : " ");
    qInfo() << "joints:" << sk.size() << "frames:" << clip.frameCount << "fps:" << clip.fps() << names;
    for (const std::string& w : clip.warnings)
        qInfo("warning: %s", w.c_str());

    // What Assimp's own tree says: the channels' nodes and their ancestors below the root, plus the
    // static leaves below them (Blender's "_end" bones).
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(file.string(), 0);
    QVERIFY(scene && scene->mNumAnimations == 1);
    const aiAnimation* anim = scene->mAnimations[0];
    std::set<std::string> expected;
    for (unsigned c = 0; c < anim->mNumChannels; ++c)
        for (const aiNode* n = scene->mRootNode->FindNode(anim->mChannels[c]->mNodeName); n && n != scene->mRootNode;
             n = n->mParent) {
            expected.insert(n->mName.C_Str());
            for (unsigned k = 0; k < n->mNumChildren; ++k)
                if (n->mChildren[k]->mNumChildren == 0 && n->mChildren[k]->mNumMeshes == 0)
                    expected.insert(n->mChildren[k]->mName.C_Str());
        }
    std::set<std::string> got;
    for (const Joint& j : sk.joints)
        got.insert(j.name);
    QVERIFY(got == expected);

    const std::vector<std::string> order
        = { "Armature", "Bone", "Bone.001", "Bone.002", "Bone.003", "Bone.004", "Bone.005", "Bone.006", "Bone.006_end",
              "Bone.007", "Bone.008", "Bone.009", "Bone.010", "Bone.011", "Bone.012", "Bone.013", "Bone.013_end" };
    QCOMPARE(sk.size(), 17);
    for (int j = 0; j < sk.size(); ++j)
        QCOMPARE(sk.joints[j].name, order[j]);
    QVERIFY(sk.joints[8].isEndSite && sk.joints[16].isEndSite);
    QVERIFY(sk.roots() == std::vector<int> { 0 });
    QCOMPARE(sk.joints[0].channels.size(), std::size_t(6));
    QCOMPARE(sk.joints[sk.find("Bone.005")].channels.size(), std::size_t(3));

    // 20 ticks at 24 per second -> 21 frames at 24 fps.
    QCOMPARE(anim->mTicksPerSecond, 24.0);
    QCOMPARE(anim->mDuration, 20.0);
    QCOMPARE(clip.frameCount, 21);
    QCOMPARE(clip.fps(), 24.0);
    QCOMPARE(clip.sourceFormat, std::string("FBX"));
    QVERIFY(clip.sourceChannels.size() == 0);

    QCOMPARE(text(sk.validate()), QString());
    for (int j = 0; j < sk.size(); ++j)
        QVERIFY(sk.joints[j].parent < j);

    // Bone.005 has 14 keys: it really moves.
    const int b5 = sk.find("Bone.005");
    QVERIFY(ms::test::rotationDistance(clip.rotation(0, b5), clip.rotation(10, b5)) > 0.01);

    // The Armature's scale 100 is baked into the offsets below it, so every joint sits exactly where
    // Assimp's world matrices put it, at every frame (one tick per frame).
    QVERIFY(std::any_of(clip.warnings.begin(), clip.warnings.end(),
        [](const std::string& w) { return contains(w, "'Armature' is scaled"); }));
    const Animator animator { scene, anim };
    for (int f : { 0, 5, 10, 13, 20 }) {
        const GlobalPose pose = forwardKinematics(clip, f);
        for (int j = 0; j < sk.size(); ++j) {
            const aiNode* node = scene->mRootNode->FindNode(sk.joints[j].name.c_str());
            QVERIFY(node);
            const QByteArray why = worldMismatch(pose, j, animator.world(node, f), 1e-6 * 4000);
            QVERIFY2(why.isEmpty(), why.constData());
        }
    }
}

void TestAssimp::pivotChainsOfSampleFileCollapse()
{
    // The only sample with pivot chains is static; give it an animation on one helper part (keys start at
    // the part's own value) and compare with Assimp's world matrices of the uncollapsed chain.
    Assimp::Importer importer;
    importer.ReadFile(sample("FBX/cubes_with_mirroring_and_pivot.fbx").string(), 0);
    std::unique_ptr<aiScene> scene(importer.GetOrphanedScene());
    QVERIFY(scene);
    const char* part = "Cube1_$AssimpFbx$_Translation";
    const aiNode* helper = scene->mRootNode->FindNode(part);
    QVERIFY(helper);
    const aiNode* cube1 = helper; // the chain's end: the real Cube1 (the file has a second, plain Cube1)
    while (cube1 && std::string(cube1->mName.C_Str()) != "Cube1")
        cube1 = cube1->mNumChildren == 1 ? cube1->mChildren[0] : nullptr;
    QVERIFY(cube1);
    const aiVector3D t0(helper->mTransformation.a4, helper->mTransformation.b4, helper->mTransformation.c4);
    addAnimation(
        *scene, 10, 10, { makeChannel(part, { aiVectorKey(0, t0), aiVectorKey(10, t0 + aiVector3D(1, 2, 0)) }, {}) });

    const auto result = detail::clipFromScene(*scene, {}, "cubes_with_mirroring_and_pivot.fbx", "FBX");
    QVERIFY2(result, result ? "" : display(result.error()).c_str());
    const Clip& clip = *result;
    for (const Joint& j : clip.skeleton.joints) {
        qInfo("joint %s", j.name.c_str());
        QVERIFY2(!contains(j.name, "$AssimpFbx$"), j.name.c_str());
    }
    // Cube3 is a static single-child ancestor: folded into Cube1, the only joint.
    QCOMPARE(clip.skeleton.size(), 1);
    QCOMPARE(clip.skeleton.joints[0].name, std::string("Cube1"));
    QCOMPARE(clip.frameCount, 11);

    // Rest: the offset of the (root) joint is Assimp's static world position of Cube1.
    const Animator still { scene.get(), nullptr };
    const Eigen::Matrix4d rest = still.world(cube1, 0);
    QVERIFY(ms::test::near(clip.skeleton.joints[0].offset, rest.topRightCorner<3, 1>(), 1e-5));
    const Animator animator { scene.get(), scene->mAnimations[0] };
    for (int f : { 0, 4, 10 }) {
        const QByteArray why = worldMismatch(forwardKinematics(clip, f), 0, animator.world(cube1, f), 1e-5);
        QVERIFY2(why.isEmpty(), why.constData());
    }
    const QByteArray why = worldMismatch(forwardKinematics(clip, 0), 0, rest, 1e-5);
    QVERIFY2(why.isEmpty(), why.constData());
}

void TestAssimp::animatedPivotChainsCollapse()
{
    const std::unique_ptr<aiScene> scene = pivotScene();
    const auto result = detail::clipFromScene(*scene, {}, "hand-built.fbx", "FBX");
    QVERIFY2(result, result ? "" : display(result.error()).c_str());
    const Clip& clip = *result;
    const Skeleton& sk = clip.skeleton;

    // The static Armature (and the root) fold into Hips; the chains become their joints.
    QCOMPARE(sk.size(), 4);
    QCOMPARE(sk.joints[0].name, std::string("Hips"));
    QCOMPARE(sk.joints[1].name, std::string("Spine"));
    QCOMPARE(sk.joints[2].name, std::string("Spine_end"));
    QCOMPARE(sk.joints[3].name, std::string("LeftLeg"));
    QCOMPARE(sk.joints[1].parent, 0);
    QCOMPARE(sk.joints[2].parent, 1);
    QCOMPARE(sk.joints[3].parent, 0);
    QVERIFY(sk.joints[2].isEndSite);
    QCOMPARE(sk.joints[0].channels.size(), std::size_t(6));
    QCOMPARE(sk.joints[1].channels.size(), std::size_t(3));
    QCOMPARE(sk.joints[3].channels.size(), std::size_t(3));
    QCOMPARE(clip.frameCount, 11);
    QCOMPARE(clip.fps(), 10.0);

    // Each joint against Assimp's node of the same name; Hips against the node its children hang from
    // (after the geometric inverse), since geometric transforms only place Hips' own meshes.
    const Animator animator { scene.get(), scene->mAnimations[0] };
    const aiNode* nodes[] = { scene->mRootNode->FindNode("Hips_$AssimpFbx$_GeometricTranslationInverse"),
        scene->mRootNode->FindNode("Spine"), scene->mRootNode->FindNode("Spine_end"),
        scene->mRootNode->FindNode("LeftLeg") };
    for (int f = 0; f < clip.frameCount; ++f) {
        const GlobalPose pose = forwardKinematics(clip, f);
        for (int j = 0; j < sk.size(); ++j) {
            const QByteArray why = worldMismatch(pose, j, animator.world(nodes[j], f), 1e-5);
            QVERIFY2(why.isEmpty(),
                (sk.joints[j].name + " at frame " + std::to_string(f) + ": " + why.toStdString()).c_str());
        }
    }
    // The rotation pivot makes Hips' translation move with its rotation even between translation keys.
    QVERIFY(!ms::test::near(clip.translation(3, 0),
        clip.translation(0, 0) + 0.3 * (clip.translation(10, 0) - clip.translation(0, 0)), 1e-3));
}

void TestAssimp::otherAnimatedSamplesImport_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<int>("joints");
    QTest::addColumn<int>("frames");
    QTest::addColumn<double>("fps");
    QTest::newRow("huesitos.fbx") << "FBX/huesitos.fbx" << 12 << 40 << 25.0;
    // Collada and glTF count ticks in ms: the rate comes from the key spacing.
    QTest::newRow("box_nested_animation.dae") << "Collada/box_nested_animation.dae" << 1 << 40 << 24.0;
    QTest::newRow("simple_skin.gltf") << "glTF2/simple_skin/simple_skin.gltf" << 2 << 12 << 2.0;
}

void TestAssimp::otherAnimatedSamplesImport()
{
    QFETCH(QString, file);
    QFETCH(int, joints);
    QFETCH(int, frames);
    QFETCH(double, fps);
    const Clip clip = importOrFail(sample(file.toUtf8().constData()));
    QCOMPARE(clip.skeleton.size(), joints);
    QCOMPARE(clip.frameCount, frames);
    QCOMPARE(clip.fps(), fps);
    QCOMPARE(text(clip.skeleton.validate()), QString());
}

void TestAssimp::bvhThroughAssimpMatchesOwnReader()
{
    const auto file = sample("BVH/01_01.bvh");
    const auto ours = readBvh(file);
    QVERIFY(ours);
    const Clip assimp = importOrFail(file);
    QCOMPARE(assimp.sourceFormat, std::string("BVH (Assimp)"));
    // Assimp's synthetic skeleton mesh is not part of the skeleton; end sites come back as EndSite_<joint>.
    QCOMPARE(assimp.skeleton.size(), ours->skeleton.size());
    QCOMPARE(assimp.frameCount, ours->frameCount);
    QCOMPARE(assimp.frameCount, 2752);
    QVERIFY(std::abs(assimp.fps() - ours->fps()) < 1e-4);
    for (int j = 0; j < ours->skeleton.size(); ++j) {
        QCOMPARE(assimp.skeleton.joints[j].name, exportedName(ours->skeleton, j));
        QCOMPARE(assimp.skeleton.joints[j].parent, ours->skeleton.joints[j].parent);
        QCOMPARE(assimp.skeleton.joints[j].isEndSite, ours->skeleton.joints[j].isEndSite);
    }
    for (int f : { 0, 1000 }) {
        const GlobalPose a = forwardKinematics(assimp, f), b = forwardKinematics(*ours, f);
        for (int j = 0; j < ours->skeleton.size(); ++j)
            QVERIFY2(ms::test::near(a.positions[j], b.positions[j], 0.01),
                (ours->skeleton.joints[j].name + " at frame " + std::to_string(f)).c_str());
    }
}

void TestAssimp::exportRoundTrip_data()
{
    QTest::addColumn<QString>("clipName");
    QTest::addColumn<QString>("formatId");
    QTest::addColumn<QString>("fileName");
    for (const char* clip : { "cmu", "bandai-like" }) {
        QTest::addRow("%s gltf2", clip) << clip << "gltf2" << QString("%1.gltf").arg(clip);
        QTest::addRow("%s glb2", clip) << clip << "glb2" << QString("%1.glb").arg(clip);
        QTest::addRow("%s fbx", clip) << clip << "fbx" << QString("%1.fbx").arg(clip);
        QTest::addRow("%s binary fbx", clip) << clip << "fbx-binary" << QString("%1-binary.fbx").arg(clip);
    }
}

namespace {

// "fbx-binary" is our own binary FBX writer (io/fbx_writer.h, what writeClip writes for .fbx); the other
// ids are Assimp's exporters.
Status exportAs(const Clip& clip, const std::filesystem::path& file, const QString& formatId)
{
    if (formatId == "fbx-binary")
        return writeFbx(clip, file);
    return exportWithAssimp(clip, file, formatId.toStdString());
}

} // namespace

void TestAssimp::exportRoundTrip()
{
    QFETCH(QString, clipName);
    QFETCH(QString, formatId);
    QFETCH(QString, fileName);
    Clip original;
    if (clipName == "cmu") {
        auto read = readBvh(sample("BVH/01_01.bvh"));
        QVERIFY(read);
        original = std::move(*read);
    } else {
        original = bandaiLikeClip();
    }
    const auto file = ms::test::outputDir("assimp") / fileName.toStdString();
    const Status st = exportAs(original, file, formatId);
    QVERIFY2(st, st ? "" : display(st.error()).c_str());
    const Clip back = importOrFail(file);

    // Same joints by name (unnamed end sites come back as EndSite_<parent>), same parents, end sites
    // still end sites, six channels exactly where the translation moves.
    const Skeleton& a = original.skeleton;
    const Skeleton& b = back.skeleton;
    QCOMPARE(b.size(), a.size());
    std::vector<int> match(std::size_t(a.size()), -1);
    for (int j = 0; j < a.size(); ++j) {
        match[j] = b.find(exportedName(a, j));
        QVERIFY2(match[j] >= 0, exportedName(a, j).c_str());
        QCOMPARE(b.joints[match[j]].isEndSite, a.joints[j].isEndSite);
        QCOMPARE(b.joints[match[j]].parent < 0 ? std::string() : b.joints[b.joints[match[j]].parent].name,
            a.joints[j].parent < 0 ? std::string() : exportedName(a, a.joints[j].parent));
        // The source's channels come back in its own order (the exporter records them in the file; the
        // Bandai-like clip lists ZYX, CMU ZXY); before, every joint came back ZXY.
        if (!a.joints[j].isEndSite)
            QVERIFY2(b.joints[match[j]].channels == a.joints[j].channels, a.joints[j].name.c_str());
        QVERIFY(ms::test::near(b.joints[match[j]].offset, a.joints[j].offset, 1e-4));
    }

    // Timing: glTF stores seconds (the rate comes back from the key spacing); FBX after the seconds fix
    // (C2) and the rewritten time mode and stack end (see fixFbxTiming in assimp_export.cpp).
    qInfo("%s: %d frames at %.6f fps -> %d frames at %.6f fps (%.6f s -> %.6f s)", qPrintable(formatId),
        original.frameCount, original.fps(), back.frameCount, back.fps(), original.duration(), back.duration());
    QCOMPARE(back.frameCount, original.frameCount);
    QVERIFY(std::abs(back.fps() - original.fps()) < 1e-5 * original.fps());
    QVERIFY(std::abs(back.duration() - original.duration()) < original.frameTime);

    // World positions at every frame. Measured worst errors (file units, CMU ~ 20 units tall, Bandai-like
    // in cm): glTF/GLB 1.2e-4 (CMU) and 5e-5 (Bandai-like), float storage only. ASCII FBX 1.2e-3 (CMU, at a
    // few frames; mean 4e-6) and 2.3e-4: Assimp's FBX writer stores rotations as Euler angles decomposed
    // per key, and its reader merges the curves' key times, so a few keys are interpolated across an
    // Euler wrap over a tiny time step. Binary FBX (ours: the joints' own Euler channels as float curves,
    // every curve keyed at every frame): 6.3e-6 (CMU) and 2.5e-5 (Bandai-like).
    const double tolerance = formatId == "fbx" ? 5e-3 : formatId == "fbx-binary" ? 1e-4 : 1e-3;
    double worst = 0;
    int worstFrame = 0;
    GlobalPose pa, pb;
    for (int f = 0; f < original.frameCount; ++f) {
        forwardKinematics(original, f, pa);
        forwardKinematics(back, f, pb);
        for (int j = 0; j < a.size(); ++j) {
            const double e = (pa.positions[j] - pb.positions[match[j]]).cwiseAbs().maxCoeff();
            if (e > worst) {
                worst = e;
                worstFrame = f;
            }
        }
    }
    qInfo("worst position error %.3g (frame %d)", worst, worstFrame);
    QVERIFY2(worst < tolerance, qPrintable(QString::number(worst)));
}

void TestAssimp::exportWritesNoTemporaryFiles()
{
    const auto dir = ms::test::outputDir("assimp") / "clean";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const Clip clip = bandaiLikeClip();
    QVERIFY(exportWithAssimp(clip, dir / "walk.gltf", "gltf2"));
    QVERIFY(exportWithAssimp(clip, dir / "walk.glb", "glb2"));
    QVERIFY(exportWithAssimp(clip, dir / "walk.fbx", "fbx"));
    QVERIFY(exportWithAssimp(clip, dir / "walk.fbx", "fbx")); // replaces the previous file
    std::set<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        files.insert(entry.path().filename().string());
    QVERIFY(files == (std::set<std::string> { "walk.bin", "walk.fbx", "walk.glb", "walk.gltf" }));
    // The .gltf names its buffer after the final file, not the staging name.
    std::ifstream in(dir / "walk.gltf");
    const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    QVERIFY(contains(json, "\"walk.bin\""));
    // ASCII FBX (binary FBX from Assimp 5.2 does not read back), with the clip's own frame rate.
    std::ifstream fbx(dir / "walk.fbx");
    std::string head(5, '\0');
    fbx.read(head.data(), 5);
    QCOMPARE(head, std::string("; FBX"));
}

void TestAssimp::longGltfKeepsItsFrameGrid_data()
{
    QTest::addColumn<int>("frames");
    QTest::addColumn<double>("fps");
    // glTF stores key times as 32-bit floats: at 37 s one float step is 3.8e-6 s, so frame spacings
    // differ by that much, and the frame grid must be found through it. 4,511 at 120 fps is CMU 01_03,
    // 3,070 at 100 the Boxing clip; short clips worked before, long ones came back at 30 fps.
    QTest::newRow("300 at 30") << 300 << 30.0;
    QTest::newRow("2500 at 120") << 2500 << 120.0;
    QTest::newRow("3070 at 100") << 3070 << 100.0;
    QTest::newRow("4511 at 120") << 4511 << 120.0;
    QTest::newRow("20000 at 60") << 20000 << 60.0;
    // A BVH's rounded Frame Time: 0.008333 s is 120.0048 fps and 0.016667 s 59.9988 fps. The rate must
    // stay what the file holds (Blender reads 140 keys), not snap to 120 or 60 and lose the last frame.
    QTest::newRow("140 at 1/0.008333") << 140 << 1 / 0.008333;
    QTest::newRow("150 at 1/0.008333") << 150 << 1 / 0.008333;
    QTest::newRow("189 at 1/0.008333") << 189 << 1 / 0.008333;
    QTest::newRow("140 at 1/0.016667") << 140 << 1 / 0.016667;
    QTest::newRow("4511 at 1/0.008333") << 4511 << 1 / 0.008333;
}

void TestAssimp::longGltfKeepsItsFrameGrid()
{
    QFETCH(int, frames);
    QFETCH(double, fps);
    Clip clip;
    Joint root;
    root.name = "Root";
    root.channels = { Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Zrotation,
        Channel::Xrotation, Channel::Yrotation };
    clip.skeleton.joints.push_back(root);
    Joint child;
    child.name = "Child";
    child.parent = 0;
    child.offset = { 0, 10, 0 };
    child.channels = { Channel::Zrotation, Channel::Xrotation, Channel::Yrotation };
    clip.skeleton.joints.push_back(child);
    clip.frameTime = 1.0 / fps;
    clip.resetTransforms(frames);
    for (int f = 0; f < frames; ++f) {
        clip.translation(f, 0) = { std::sin(0.01 * f), 90, 0.1 * f };
        clip.rotation(f, 0) = axisRotation(Axis::Y, 0.3 * std::sin(0.02 * f));
        clip.rotation(f, 1) = axisRotation(Axis::X, 0.5 * std::sin(0.05 * f));
    }
    const auto file = ms::test::outputDir("assimp") / ("long_" + std::to_string(frames) + ".glb");
    QVERIFY(exportWithAssimp(clip, file, "glb2"));
    const Clip back = importOrFail(file);
    QCOMPARE(back.frameCount, frames);
    if (fps == std::round(fps))
        QCOMPARE(back.fps(), fps);
    else // float key times: the rate within their precision (1e-7 of it), far from the whole rate
        QVERIFY2(std::abs(back.fps() / fps - 1) < 1e-6, QByteArray::number(back.fps(), 'g', 10));
    for (const std::string& w : back.warnings)
        QVERIFY2(!contains(w, "frame grid"), w.c_str());
    GlobalPose a, b;
    forwardKinematics(clip, frames - 1, a);
    forwardKinematics(back, frames - 1, b);
    QVERIFY(ms::test::near(a.positions[1], b.positions[1], 1e-3));
}

void TestAssimp::aseIsSampledAtItsFrameRate()
{
    // The file says *SCENE_FRAMESPEED 30 and *SCENE_TICKSPERFRAME 160, and its keys run every 800 ticks
    // from 0 to 216,800 (grep the *CONTROL_*_SAMPLE lines): that is frames 0..1355 at 30 fps, 1,356
    // frames, not 216,801 (one per tick of Assimp's 4,800 a second).
    const Clip clip = importOrFail(sample("ASE/MotionCaptureROM.ase"));
    QCOMPARE(clip.fps(), 30.0);
    QCOMPARE(clip.frameCount, 1356);
}

void TestAssimp::xFileIsSampledOnItsKeyGrid()
{
    // BCN_Epileptic.X declares "AnimTicksPerSecond fps { 4800; }" and keys every 160 ticks from 0 to
    // 15,840 (grep the "N;4;" key lines): 30 fps, 3.3 s, 100 frames. Sampled at every one of Assimp's
    // 4,800 ticks a second it was 15,841 frames.
    const Clip clip = importOrFail(sample("X/BCN_Epileptic.X"));
    QCOMPARE(clip.frameCount, 100);
    QCOMPARE(clip.fps(), 30.0);
    QVERIFY(std::abs(clip.duration() - 3.3) < 1e-9);
}

void TestAssimp::zeroQuaternionIsNamedAsSuch()
{
    auto scene = std::make_unique<aiScene>();
    scene->mRootNode = makeNode("RootNode", aiMatrix4x4(), { makeNode("A", trs({ 1, 0, 0 })) });
    addAnimation(*scene, 1000, 1000,
        { makeChannel("A", {},
            { aiQuatKey(0, aiQuaternion()), aiQuatKey(500, aiQuaternion(0, 0, 0, 0)),
                aiQuatKey(1000, axisAngle(0, 1, 0, 90)) }) });
    const auto clip = detail::clipFromScene(*scene, {}, "zero.gltf", "glTF");
    QVERIFY2(clip, clip ? "" : display(clip.error()).c_str());
    std::string all;
    for (const std::string& w : clip->warnings)
        all += w + "\n";
    QVERIFY2(contains(all, "1 rotation keys with a zero quaternion were dropped"), all.c_str());
    QVERIFY2(!contains(all, "non-finite"), all.c_str());
}

void TestAssimp::gltfKeyTimesMustIncrease()
{
    // glTF requires strictly increasing key times; a file whose times go back is refused, naming the node.
    auto scene = std::make_unique<aiScene>();
    scene->mRootNode = makeNode("RootNode", aiMatrix4x4(), { makeNode("A", trs({ 1, 0, 0 })) });
    addAnimation(*scene, 1000, 1000,
        { makeChannel("A", {},
            { aiQuatKey(0, aiQuaternion()), aiQuatKey(1000, axisAngle(0, 1, 0, 90)),
                aiQuatKey(500, axisAngle(0, 1, 0, 45)) }) });
    const auto clip = detail::clipFromScene(*scene, {}, "backwards.gltf", "glTF");
    QVERIFY(!clip);
    QVERIFY2(contains(clip.error().message, "key times of node 'A' do not increase"), display(clip.error()).c_str());
    // The same keys from FBX (whose reader merges curves) are sorted, as before.
    QVERIFY(detail::clipFromScene(*scene, {}, "backwards.fbx", "FBX"));
}

void TestAssimp::importRefusesFilesOverTheSizeCap()
{
    // A sparse file of 1 GiB + 1 byte: refused from its size, before Assimp reads a byte of it.
    const auto file = ms::test::outputDir("assimp") / "huge.fbx";
    {
        std::ofstream out(file, std::ios::binary);
        out.seekp(std::streamoff(kMaxAssimpFileBytes));
        out.put('\n');
    }
    const auto clip = importWithAssimp(file);
    std::filesystem::remove(file);
    QVERIFY(!clip);
    QVERIFY2(contains(clip.error().message, "larger than the 1024 MiB"), display(clip.error()).c_str());
}

void TestAssimp::overflowingTransformsAreRefused()
{
    // huesitos.fbx with 20 bytes changed (found by fuzz_assimp): every key is finite, but the sampled
    // transforms overflowed to inf. The import must refuse it, not hand on a clip with inf in it.
    std::ifstream in(sample("FBX/huesitos.fbx"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::pair<std::size_t, unsigned char> patch[] = { { 5620, 66 }, { 21406, 57 }, { 27568, 49 }, { 27706, 93 },
        { 35755, 81 }, { 35757, 55 }, { 35758, 192 }, { 35759, 25 }, { 35760, 112 }, { 35761, 76 }, { 40045, 239 },
        { 40431, 153 }, { 40432, 190 }, { 47453, 161 }, { 65179, 108 }, { 65180, 97 }, { 65181, 121 }, { 65182, 117 },
        { 65183, 86 }, { 65184, 101 } };
    for (const auto& [offset, value] : patch) {
        QVERIFY(offset < bytes.size());
        bytes[offset] = char(value);
    }
    const auto file = ms::test::outputDir("assimp") / "overflowing_huesitos.fbx";
    {
        std::ofstream out(file, std::ios::binary);
        out.write(bytes.data(), std::streamsize(bytes.size()));
    }
    const auto clip = importWithAssimp(file);
    if (clip) { // whatever Assimp makes of it, nothing non-finite may come out
        for (std::size_t i = 0; i < clip->translations.size(); ++i)
            QVERIFY(clip->translations[i].allFinite() && clip->rotations[i].coeffs().allFinite());
        QFAIL("expected the overflow to be refused");
    }
    QVERIFY2(
        contains(clip.error().message, "overflows (scale or translation too large)"), display(clip.error()).c_str());
}

QTEST_APPLESS_MAIN(TestAssimp)

namespace {

// The import as importWithAssimp configures it, in the test's own process (for comparison).
const aiScene* readLikeTheProgram(Assimp::Importer& importer, const std::filesystem::path& file)
{
    importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, true);
    importer.SetPropertyBool(AI_CONFIG_IMPORT_REMOVE_EMPTY_BONES, false);
    return importer.ReadFile(file.string(), 0);
}

detail::ContainmentLimits shortLimits()
{
    detail::ContainmentLimits limits;
    limits.seconds = 1; // CPU; the wall clock gets 3 s
    limits.memoryBytes = std::uint64_t(256) << 20;
    return limits;
}

} // namespace

void TestAssimp::containedImportMatchesInProcessImport()
{
    // What comes back from the child is every part of the scene the clip is built from: the clip is
    // the same, value for value, as one built from Assimp's scene in this process.
    for (const char* name : { "FBX/huesitos.fbx", "FBX/animation_with_skeleton.fbx",
             "glTF2/simple_skin/simple_skin.gltf", "Collada/box_nested_animation.dae" }) {
        Assimp::Importer importer;
        const aiScene* direct = readLikeTheProgram(importer, sample(name));
        QVERIFY2(direct, name);
        const std::string format = std::string(name).rfind("FBX", 0) == 0 ? "FBX"
            : std::string(name).rfind("glTF", 0) == 0                     ? "glTF"
                                                                          : "Collada";
        const auto expected = detail::clipFromScene(*direct, {}, sample(name), format);
        const auto contained = importWithAssimp(sample(name));
        QCOMPARE(bool(contained), bool(expected));
        if (!expected) {
            QCOMPARE(text(contained.error().message), text(expected.error().message));
            continue;
        }
        const Clip& a = *contained;
        const Clip& b = *expected;
        QCOMPARE(a.skeleton.size(), b.skeleton.size());
        QCOMPARE(a.frameCount, b.frameCount);
        QCOMPARE(a.frameTime, b.frameTime);
        QCOMPARE(a.warnings.size(), b.warnings.size());
        for (int j = 0; j < a.skeleton.size(); ++j) {
            QCOMPARE(text(a.skeleton.joints[j].name), text(b.skeleton.joints[j].name));
            QCOMPARE(a.skeleton.joints[j].parent, b.skeleton.joints[j].parent);
            QVERIFY(a.skeleton.joints[j].offset == b.skeleton.joints[j].offset);
            QVERIFY(a.skeleton.joints[j].channels == b.skeleton.joints[j].channels);
        }
        for (std::size_t i = 0; i < a.translations.size(); ++i) {
            QVERIFY(a.translations[i] == b.translations[i]);
            QVERIFY(a.rotations[i].coeffs() == b.rotations[i].coeffs());
        }
    }
}

void TestAssimp::crashInsideAssimpIsAnError()
{
    // Fuzzing found double frees inside Debian's Assimp 5.2 (after its FBX reader fails): in the
    // program's own process they ended it. A fault in the child is a message, and the caller goes on.
    const auto doubleFree = [](Assimp::Importer&, std::string&) -> const aiScene* {
        char* volatile p = static_cast<char*>(std::malloc(64));
        std::free(p);
        std::free(p);
        return nullptr;
    };
    const auto sent = detail::runContained(doubleFree, 0, shortLimits());
    QVERIFY(!sent);
    qInfo("%s", sent.error().message.c_str());
    QVERIFY2(contains(sent.error().message, "Assimp crashed while reading it")
            || contains(sent.error().message, "Assimp failed inside the library"),
        sent.error().message.c_str());
    QVERIFY2(contains(sent.error().message, "double"), sent.error().message.c_str()); // glibc's or ASan's report

    const auto segfault = [](Assimp::Importer&, std::string&) -> const aiScene* {
        std::raise(SIGSEGV);
        return nullptr;
    };
    const auto crashed = detail::runContained(segfault, 0, shortLimits());
    QVERIFY(!crashed);
    QVERIFY2(
        contains(crashed.error().message, "Assimp crashed while reading it (SIGSEGV"), crashed.error().message.c_str());
    // The caller is intact: the next import works.
    QVERIFY(importWithAssimp(sample("FBX/huesitos.fbx")));
}

void TestAssimp::hangInsideAssimpIsStopped()
{
    // Assimp's Collada reader spent minutes on 14 KB inputs: busy, the CPU limit stops it; stuck (a
    // lock, a sleep), the wall clock does.
    const auto busy = [](Assimp::Importer&, std::string&) -> const aiScene* {
        volatile unsigned long n = 0;
        for (;;)
            n = n + 1;
    };
    const auto start = std::chrono::steady_clock::now();
    const auto spun = detail::runContained(busy, 0, shortLimits());
    QVERIFY(!spun);
    QVERIFY2(
        contains(spun.error().message, "Assimp used more than 1 s of CPU time on it"), spun.error().message.c_str());
    const auto stuck = [](Assimp::Importer&, std::string&) -> const aiScene* {
        std::this_thread::sleep_for(std::chrono::seconds(60));
        return nullptr;
    };
    const auto slept = detail::runContained(stuck, 0, shortLimits());
    QVERIFY(!slept);
    QVERIFY2(contains(slept.error().message, "Assimp took longer than 3 s on it"), slept.error().message.c_str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    QVERIFY2(seconds < 15, std::to_string(seconds).c_str());
}

void TestAssimp::runawayAllocationInsideAssimpIsStopped()
{
    // A reader that trusts a count in the file (OFF: 309 bytes asked for 15.9 GB) runs into the
    // memory limit; the caller's memory is untouched.
    const auto greedy = [](Assimp::Importer&, std::string&) -> const aiScene* {
        std::vector<std::unique_ptr<char[]>> blocks;
        static volatile char sink = 0; // read back, so that the compiler cannot drop the allocations
        for (;;) {
            blocks.emplace_back(new char[std::size_t(64) << 20]);
            std::memset(blocks.back().get(), 1, std::size_t(64) << 20);
            sink = sink + blocks.back()[std::size_t(1) << 20];
        }
    };
    // CPU time to spare: the child may first reuse heap the test process has freed (inside the limit,
    // which is counted on top of the address space the process already has), copy-on-write faults and all.
    detail::ContainmentLimits limits = shortLimits();
    limits.seconds = 20;
    const auto sent = detail::runContained(greedy, 0, limits);
    QVERIFY2(sent, sent ? "" : sent.error().message.c_str()); // the child reported it
    const auto scene = detail::decodeScene(*sent);
    QVERIFY(!scene);
    QCOMPARE(text(scene.error().message), QString("out of memory"));
}

void TestAssimp::outOfMemoryOffIsContained()
{
    // The OutOfMemory.off (309 bytes; 85 s and 15.9 GB in Assimp's OFF reader): readClip refuses
    // .off unopened, but handed to Assimp anyway, the import is now held to its memory limit.
    const auto start = std::chrono::steady_clock::now();
    AssimpImportOptions options;
    options.memoryLimitBytes = std::uint64_t(512) << 20;
    const auto clip = importWithAssimp(sample("invalid/OutOfMemory.off"), options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    QVERIFY(!clip);
    qInfo("%s (%.2f s)", display(clip.error()).c_str(), seconds);
    QVERIFY2(contains(clip.error().message,
                 "Assimp needed more than the 512 MiB of memory this program lets one import use"),
        display(clip.error()).c_str());
    QVERIFY(contains(display(clip.error()), "OutOfMemory.off"));
    QVERIFY2(seconds < 20, std::to_string(seconds).c_str());
}

void TestAssimp::slowColladaIsStopped()
{
    // box_nested_animation.dae (14 KB) with 8 bytes changed, found by the contained fuzz_assimp run:
    // Assimp 5.2's Collada reader was still busy on it after 120 s (plain build). The import stops it at
    // its CPU limit (60 s + 1 s per MB by default; 2 s here) with a message, and the caller goes on.
    std::ifstream in(sample("Collada/box_nested_animation.dae"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::pair<std::size_t, char> patch[] = { { 3583, char(0xd0) }, { 8061, '2' }, { 8062, '3' }, { 8063, '5' },
        { 8064, '6' }, { 8065, '6' }, { 8066, '0' }, { 8067, '8' } };
    for (const auto& [offset, value] : patch) {
        QVERIFY(offset < bytes.size());
        bytes[offset] = value;
    }
    const auto file = ms::test::outputDir("assimp") / "slow_box_nested_animation.dae";
    {
        std::ofstream out(file, std::ios::binary);
        out.write(bytes.data(), std::streamsize(bytes.size()));
    }
    AssimpImportOptions options;
    options.timeLimitSeconds = 2;
    const auto start = std::chrono::steady_clock::now();
    const auto clip = importWithAssimp(file, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    QVERIFY(!clip);
    qInfo("%s (%.2f s)", display(clip.error()).c_str(), seconds);
    QVERIFY2(contains(clip.error().message, "Assimp used more than 2 s of CPU time on it and was stopped")
            || contains(clip.error().message, "Assimp took longer than 5 s on it"),
        display(clip.error()).c_str());
    QVERIFY(seconds < 10);
    QVERIFY(importWithAssimp(sample("Collada/box_nested_animation.dae"))); // the undamaged file still reads
}

void TestAssimp::childHoldsNoDescriptorOfTheCaller()
{
    // The studio loads off the GUI thread. A child forked for one import must not hold the caller's
    // other descriptors (files, sockets, the pipes of an import another thread started at the same
    // moment, whose reader would then wait for this child's end): only stdin, stdout, stderr and its
    // pipe to the caller (fd 3) stay open.
    std::FILE* held = std::fopen(sample("FBX/huesitos.fbx").c_str(), "rb");
    QVERIFY(held);
    const auto listFds = [](Assimp::Importer&, std::string& why) -> const aiScene* {
        for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd"))
            why += entry.path().filename().string() + " ";
        return nullptr;
    };
    const auto sent = detail::runContained(listFds, 0, shortLimits());
    std::fclose(held);
    QVERIFY(sent);
    const auto scene = detail::decodeScene(*sent);
    QVERIFY(!scene);
    // The listing's own descriptor (the directory being read) is the one more.
    std::set<int> fds;
    std::istringstream words(scene.error().message);
    for (int fd; words >> fd;)
        fds.insert(fd);
    qInfo("open in the child: %s", scene.error().message.c_str());
    QVERIFY(fds.size() <= 5);
    for (int fd : { 0, 1, 2, 3 })
        QVERIFY(fds.count(fd));
    QVERIFY(std::count_if(fds.begin(), fds.end(), [](int fd) { return fd > 3; }) <= 1);
}

void TestAssimp::damagedTransportIsRefused()
{
    // The bytes from the child are decoded with every count checked: cut or altered, they give an
    // error or a scene, never a crash or an allocation beyond what the bytes could hold.
    const auto read = [](Assimp::Importer& importer, std::string&) {
        return readLikeTheProgram(importer, sample("FBX/animation_with_skeleton.fbx"));
    };
    const auto sent = detail::runContained(read, 0, detail::defaultLimits(0));
    QVERIFY(sent);
    QVERIFY(detail::decodeScene(*sent));
    const std::string& bytes = *sent;
    for (std::size_t cut : { std::size_t(0), std::size_t(3), std::size_t(5), bytes.size() / 2, bytes.size() - 1 })
        QVERIFY(!detail::decodeScene(bytes.substr(0, cut)));
    QVERIFY(!detail::decodeScene(bytes + "x"));
    std::mt19937 rng(13);
    for (int i = 0; i < 300; ++i) {
        std::string damaged = bytes;
        for (int k = 0; k < 4; ++k)
            damaged[rng() % damaged.size()] = char(rng() & 0xff);
        const auto scene = detail::decodeScene(damaged);
        if (scene) // whatever decoded must still make a consistent clip or a clear error
            (void)detail::clipFromScene(**scene, {}, "damaged.fbx", "FBX");
    }
}

void TestAssimp::fbxUnitScaleFactorIsRead()
{
    // FBX GlobalSettings UnitScaleFactor counts centimetres per unit. The samples: huesitos.fbx says 1 (cm).
    const Clip huesitos = importOrFail(sample("FBX/huesitos.fbx"));
    QCOMPARE(huesitos.declaredMetresPerUnit, 0.01);
    QCOMPARE(int(clipUnit(huesitos, 1000.0).unit), int(LengthUnit::Centimetre)); // the file's, not a guess
    QVERIFY(clipUnit(huesitos, 1000.0).declared);

    // Our export writes the clip's unit: CMU 01_01 (CMU units, 1/0.45 inch) comes back declared as such.
    auto cmu = readBvh(sample("BVH/01_01.bvh"));
    QVERIFY(cmu);
    const auto file = ms::test::outputDir("assimp") / "unit_cmu.fbx";
    QVERIFY(exportWithAssimp(*cmu, file, "fbx"));
    const Clip back = importOrFail(file);
    QVERIFY2(std::abs(back.declaredMetresPerUnit - 0.0254 / 0.45) < 1e-6,
        std::to_string(back.declaredMetresPerUnit).c_str());
    QCOMPARE(int(clipUnit(back, skeletonHeight(back.skeleton)).unit), int(LengthUnit::CmuUnit));

    // A file that says 100 (metres) is read as metres, whatever its height suggests.
    std::string text = *readFileBytes(file);
    const std::size_t at = text.find("P: \"UnitScaleFactor\", \"double\", \"Number\", \"\", ");
    QVERIFY(at != std::string::npos);
    const std::size_t end = text.find('\n', at);
    text.replace(at, end - at, "P: \"UnitScaleFactor\", \"double\", \"Number\", \"\", 100");
    const auto metres = ms::test::outputDir("assimp") / "unit_metres.fbx";
    QVERIFY(writeFileAtomically(metres, text));
    const Clip m = importOrFail(metres);
    QCOMPARE(m.declaredMetresPerUnit, 1.0);
    QCOMPARE(int(clipUnit(m, 30.0).unit), int(LengthUnit::Metre));
    // BVH and glTF declare nothing: the unit is guessed from the height.
    QCOMPARE(cmu->declaredMetresPerUnit, 0.0);
    QVERIFY(!clipUnit(*cmu, 30.0).declared);
}

namespace {

// A root that turns five times about Y (3 degrees a frame, YXZ channels) and a spine turned about 90
// degrees about X, last in its ZYX order (well away from gimbal lock there; in ZXY, the order every
// imported joint used to get, X is the middle axis and the spine sits at gimbal lock), 600 frames at 30 fps.
Clip spinningClip()
{
    Clip clip;
    Joint hips;
    hips.name = "Hips";
    hips.channels = { Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Yrotation,
        Channel::Xrotation, Channel::Zrotation };
    Joint spine;
    spine.name = "Spine";
    spine.parent = 0;
    spine.offset = { 0, 10, 0 };
    spine.channels = { Channel::Zrotation, Channel::Yrotation, Channel::Xrotation };
    Joint head;
    head.name = "Head";
    head.parent = 1;
    head.offset = { 0, 10, 0 };
    head.isEndSite = true;
    clip.skeleton.joints = { hips, spine, head };
    clip.frameTime = 1.0 / 30.0;
    const int frames = 600;
    clip.resetTransforms(frames);
    clip.sourceChannels.resize(frames, clip.skeleton.channelCount());
    for (int f = 0; f < frames; ++f) {
        const double t = f / 30.0;
        const double row[] = { 0.5 * t, 90, 0, 3.0 * f, 10 * std::sin(t), 5 * std::cos(t), 20 * std::sin(2 * t),
            10 * std::sin(1.3 * t), 90 + 5 * std::cos(t) };
        for (int k = 0; k < clip.skeleton.channelCount(); ++k)
            clip.sourceChannels(f, k) = row[k];
        applyChannelRow(clip, f, row);
    }
    return clip;
}

} // namespace

void TestAssimp::roundTripAnglesMatchTheSource_data()
{
    QTest::addColumn<QString>("clipName");
    QTest::addColumn<QString>("formatId");
    for (const char* clip : { "cmu", "spinning" })
        for (const char* format : { "glb2", "gltf2", "fbx", "fbx-binary" })
            QTest::addRow("%s %s", clip, format) << clip << format;
}

void TestAssimp::roundTripAnglesMatchTheSource()
{
    // A clip through a glTF or FBX round trip and back to BVH channels (what convert writes): the
    // source's channel order, every rotation channel within +-360 degrees, and no frame-to-frame jump
    // (a whole turn aside) larger than the source's own. Before: ZXY everywhere and angles unwrapped
    // without bound (the spinning root reached 1,800 degrees; the issue saw 1,303 on real files).
    QFETCH(QString, clipName);
    QFETCH(QString, formatId);
    Clip source;
    if (clipName == "cmu") {
        auto read = readBvh(sample("BVH/01_01.bvh"));
        QVERIFY(read);
        source = std::move(*read);
    } else {
        source = spinningClip();
    }
    const std::string extension = formatId == "glb2" ? ".glb" : formatId == "gltf2" ? ".gltf" : ".fbx";
    const auto file = ms::test::outputDir("assimp")
        / ("angles_" + clipName.toStdString() + "_" + formatId.toStdString() + extension);
    QVERIFY(exportAs(source, file, formatId));
    const Clip back = importOrFail(file);
    QCOMPARE(back.skeleton.size(), source.skeleton.size());
    for (int j = 0; j < source.skeleton.size(); ++j)
        QVERIFY2(back.skeleton.joints[j].channels == source.skeleton.joints[j].channels,
            source.skeleton.joints[j].name.c_str());
    const ChannelMatrix a = source.sourceChannels;
    const ChannelMatrix b = channelMatrix(back);
    QCOMPARE(b.rows(), a.rows());
    QCOMPARE(b.cols(), a.cols());
    double largest = 0, jumpA = 0, jumpB = 0;
    int column = 0;
    for (const Joint& joint : source.skeleton.joints) {
        for (Channel c : joint.channels) {
            if (!isPosition(c))
                for (int f = 0; f < a.rows(); ++f) {
                    largest = std::max(largest, std::abs(b(f, column)));
                    if (f > 0) {
                        jumpA = std::max(jumpA, std::abs(std::remainder(a(f, column) - a(f - 1, column), 360.0)));
                        jumpB = std::max(jumpB, std::abs(std::remainder(b(f, column) - b(f - 1, column), 360.0)));
                    }
                }
            ++column;
        }
    }
    qInfo("largest angle %.1f degrees; largest step %.2f (source %.2f)", largest, jumpB, jumpA);
    QVERIFY(largest <= 360.0 + 1e-9);
    QVERIFY2(jumpB <= jumpA + 1.0, std::to_string(jumpB).c_str());
}

void TestAssimp::foreignFbxGetsFbxRotationOrder()
{
    // An FBX we did not write carries no recorded order: its joints get FBX's own default Euler order
    // (XYZ, R = Rz * Ry * Rx, written in BVH as Zrotation Yrotation Xrotation), not BVH's ZXY.
    const Clip clip = importOrFail(sample("FBX/huesitos.fbx"));
    const std::vector<Channel> zyx { Channel::Zrotation, Channel::Yrotation, Channel::Xrotation };
    int checked = 0;
    for (const Joint& joint : clip.skeleton.joints) {
        if (joint.isEndSite)
            continue;
        QVERIFY(joint.channels.size() == 3 || joint.channels.size() == 6);
        QVERIFY2(std::vector<Channel>(joint.channels.end() - 3, joint.channels.end()) == zyx, joint.name.c_str());
        ++checked;
    }
    QVERIFY(checked > 0);
}

void TestAssimp::gltfExportHasASkin()
{
    // A skin over every joint with channels (not the end sites), on a helper mesh of one triangle per joint:
    // what makes Blender build an armature. Our importer leaves the mesh out (exportRoundTrip: same joints).
    auto cmu = readBvh(sample("BVH/01_01.bvh"));
    QVERIFY(cmu);
    const auto file = ms::test::outputDir("assimp") / "skin.gltf";
    QVERIFY(exportWithAssimp(*cmu, file, "gltf2"));
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(file.string(), 0);
    QVERIFY2(scene, importer.GetErrorString());
    QCOMPARE(scene->mNumMeshes, 1u);
    QCOMPARE(int(scene->mMeshes[0]->mNumBones), cmu->skeleton.jointCountWithoutEndSites());
    QCOMPARE(int(scene->mMeshes[0]->mNumVertices), 3 * cmu->skeleton.jointCountWithoutEndSites());
    for (unsigned b = 0; b < scene->mMeshes[0]->mNumBones; ++b)
        QCOMPARE(scene->mMeshes[0]->mBones[b]->mNumWeights, 3u); // no joint lost to joined vertices
    const std::string json = *readFileBytes(file);
    QVERIFY(contains(json, "\"skins\""));
    const Clip back = importOrFail(file);
    QCOMPARE(back.skeleton.size(), cmu->skeleton.size());
    QCOMPARE(back.skeleton.find("MotionStyleSkin"), -1);
}

void TestAssimp::binaryFbxHasLimbNodesAndItsUnit()
{
    // writeClip writes .fbx as binary FBX 7.4 (ours); Assimp reads every joint back as a node, end sites
    // included, under the scene root, and the clip's unit (CMU units) from UnitScaleFactor.
    auto cmu = readBvh(sample("BVH/01_01.bvh"));
    QVERIFY(cmu);
    const auto file = ms::test::outputDir("assimp") / "binary_cmu.fbx";
    const Status written = writeClip(*cmu, file);
    QVERIFY2(written, written ? "" : display(written.error()).c_str());
    const std::string bytes = *readFileBytes(file);
    QCOMPARE(bytes.substr(0, 23), std::string("Kaydara FBX Binary  \0\x1a\0", 23));
    std::uint32_t version = 0;
    std::memcpy(&version, bytes.data() + 23, 4);
    QCOMPARE(version, 7400u);
    for (const char* tag : { "LimbNode", "AnimationStack", "AnimationLayer", "AnimationCurveNode", "Lcl Rotation",
             "RotationOrder", "KeyTime", "UnitScaleFactor", "UpAxis" })
        QVERIFY2(contains(bytes, tag), tag);
    const Clip back = importOrFail(file);
    QCOMPARE(back.sourceFormat, std::string("FBX"));
    QCOMPARE(back.skeleton.size(), cmu->skeleton.size());
    QCOMPARE(back.frameCount, cmu->frameCount);
    QVERIFY2(std::abs(back.declaredMetresPerUnit - 0.0254 / 0.45) < 1e-6,
        std::to_string(back.declaredMetresPerUnit).c_str());
    // A clip without a unit to go by (no legs, no declared unit) says centimetres, FBX's default.
    Clip bare = bandaiLikeClip();
    bare.declaredMetresPerUnit = 0;
    for (Joint& j : bare.skeleton.joints)
        j.name = "j" + std::to_string(&j - bare.skeleton.joints.data());
    const auto unitless = ms::test::outputDir("assimp") / "binary_unitless.fbx";
    QVERIFY(writeFbx(bare, unitless));
    QCOMPARE(importOrFail(unitless).declaredMetresPerUnit, 0.01);
    // An empty clip is refused with a message, and nothing is written.
    const auto empty = ms::test::outputDir("assimp") / "binary_empty.fbx";
    std::filesystem::remove(empty);
    const Status refused = writeFbx(Clip {}, empty);
    QVERIFY(!refused);
    QVERIFY2(contains(display(refused.error()), "no joints"), display(refused.error()).c_str());
    QVERIFY(!std::filesystem::exists(empty));
}

void TestAssimp::writersRefuseValuesNoMotionHolds()
{
    // No writer may write a number that is not finite (a stylized clip wrote 861 "nan" to a BVH), nor one
    // past the clip value limit that readers refuse: the file would not read back. Each refuses naming
    // the joint and the 1-based frame, and leaves no file.
    Clip clip = readBvh(sample("BVH/01_01.bvh")).value();
    clip.sourceChannels.resize(0, 0); // as a stylized clip: derived from the transforms
    const int joint = clip.skeleton.find("LeftArm");
    QVERIFY(joint >= 0);
    for (const double bad : { std::nan(""), HUGE_VAL, 1e39 }) {
        Clip broken = clip;
        if (bad == 1e39)
            broken.translation(41, 0).x() = bad; // the root, frame 42
        else
            broken.rotation(41, joint).coeffs().setConstant(bad);
        const std::string where = bad == 1e39 ? "joint 'Hips', frame 42" : "joint 'LeftArm', frame 42";
        for (const char* name : { "nan.bvh", "nan.glb", "nan.gltf", "nan.fbx" }) {
            const auto file = ms::test::outputDir("assimp") / name;
            std::filesystem::remove(file);
            const Status written = writeClip(broken, file);
            QVERIFY2(!written, name);
            QVERIFY2(contains(written.error().message, where), display(written.error()).c_str());
            QVERIFY(!std::filesystem::exists(file));
        }
    }
}

#include "tst_assimp.moc"
