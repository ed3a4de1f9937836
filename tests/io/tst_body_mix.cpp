// Body-part mixing on two real CMU clips of one subject (01_01 and 01_03, cut to one length): the
// hips and the legs are the lower clip's bit for bit, the neck, head and arms the upper clip's, and
// the spine chain (LowerBack, Spine, Spine1 in the CMU file) lies on the arc between them at a
// quarter, a half and three quarters of the way; a clip mixed with itself is itself; other
// skeletons, other lengths and a rig without a spine are refused with a sentence saying why.

#include "io/body_mix.h"
#include "io/clip_file.h"
#include "io/kinematics.h"
#include "io/skeleton_builder.h"
#include "test_utils.h"

#include <QElapsedTimer>
#include <QTest>

#include <cmath>

using namespace ms::io;

namespace {

constexpr int kFrames = 240;

// The first `frames` frames of a clip, its file channels dropped (they would no longer match).
Clip cut(const Clip& clip, int frames)
{
    Clip out = clip;
    const std::size_t n = std::size_t(frames) * std::size_t(clip.skeleton.size());
    out.frameCount = frames;
    out.rotations.resize(n);
    out.translations.resize(n);
    out.sourceChannels.resize(0, 0);
    return out;
}

double angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b)
{
    return a.angularDistance(b);
}

} // namespace

class TestBodyMix : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void legsFromLowerArmsFromUpper();
    void spineLiesBetween();
    void unmappedJointsFollowTheirSide();
    void mixWithItselfIsIdentity();
    void wholeClipWithItsMirror();
    void refusals();

private:
    int joint(const char* name) const
    {
        const int j = m_lower.skeleton.find(name);
        if (j < 0)
            qFatal("no joint %s in the CMU file", name);
        return j;
    }
    Clip m_lower, m_upper, m_mix;
};

void TestBodyMix::initTestCase()
{
    auto a = readClip(ms::test::assimpModels() / "BVH" / "01_01.bvh");
    auto b = readClip(ms::test::assimpModels() / "BVH" / "01_03.bvh");
    if (!a.ok() || !b.ok())
        QSKIP("the CMU clips of assimp-testmodels are not installed");
    QVERIFY(a->frameCount >= kFrames && b->frameCount >= kFrames);
    m_lower = cut(*a, kFrames);
    m_upper = cut(*b, kFrames);
    auto mix = mixBodyParts(m_upper, m_lower);
    QVERIFY2(mix.ok(), mix.ok() ? "" : mix.error().message.c_str());
    m_mix = std::move(mix).value();
    QCOMPARE(m_mix.frameCount, kFrames);
    QCOMPARE(m_mix.frameTime, m_lower.frameTime);
    QCOMPARE(m_mix.skeleton.size(), m_lower.skeleton.size());
}

void TestBodyMix::legsFromLowerArmsFromUpper()
{
    const char* lowerJoints[] = { "Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RightUpLeg", "RightLeg",
        "RightFoot", "RightToeBase" };
    const char* upperJoints[] = { "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "RightShoulder",
        "RightArm", "RightForeArm", "RightHand" };
    int upperDiffers = 0; // frames where the two clips' arms differ: the test would prove nothing else
    for (int f = 0; f < kFrames; ++f) {
        for (const char* name : lowerJoints) {
            const int j = joint(name);
            QVERIFY2(m_mix.rotation(f, j).coeffs() == m_lower.rotation(f, j).coeffs(), name);
            QVERIFY2(m_mix.translation(f, j) == m_lower.translation(f, j), name);
        }
        for (const char* name : upperJoints) {
            const int j = joint(name);
            QVERIFY2(m_mix.rotation(f, j).coeffs() == m_upper.rotation(f, j).coeffs(), name);
            QVERIFY2(m_mix.translation(f, j) == m_upper.translation(f, j), name);
        }
        if (angle(m_lower.rotation(f, joint("LeftArm")), m_upper.rotation(f, joint("LeftArm"))) > 0.05)
            ++upperDiffers;
    }
    QVERIFY(upperDiffers > kFrames / 2);
    // The root's world path and the feet are the lower clip's: the root comes from the lower body.
    for (int f : { 0, kFrames / 2, kFrames - 1 }) {
        const GlobalPose mix = forwardKinematics(m_mix, f), lower = forwardKinematics(m_lower, f);
        for (const char* name : { "Hips", "LeftToeBase", "RightFoot" })
            QVERIFY(mix.positions[std::size_t(joint(name))] == lower.positions[std::size_t(joint(name))]);
    }
}

void TestBodyMix::spineLiesBetween()
{
    // The CMU chain from the hips to the neck has three joints: a quarter, a half and three quarters
    // of the way from the lower clip's rotation to the upper clip's.
    const std::pair<const char*, double> chain[] = { { "LowerBack", 0.25 }, { "Spine", 0.5 }, { "Spine1", 0.75 } };
    int checked = 0;
    for (int f = 0; f < kFrames; ++f) {
        for (const auto& [name, fraction] : chain) {
            const int j = joint(name);
            const Eigen::Quaterniond &lo = m_lower.rotation(f, j), &up = m_upper.rotation(f, j),
                                     &mix = m_mix.rotation(f, j);
            const double total = angle(lo, up);
            if (total < 0.01)
                continue;
            // On the arc between them, strictly inside, at the joint's share of the way.
            QVERIFY(angle(lo, mix) < total && angle(mix, up) < total);
            QVERIFY(std::abs(angle(lo, mix) + angle(mix, up) - total) < 1e-9);
            QVERIFY2(std::abs(angle(lo, mix) / total - fraction) < 1e-6, name);
            ++checked;
        }
    }
    QVERIFY(checked > kFrames); // the spines do differ in most frames
}

void TestBodyMix::unmappedJointsFollowTheirSide()
{
    // LHipJoint hangs off the hips (lower); Neck1 off the neck, the fingers off the hands (upper).
    for (int f : { 0, 100, kFrames - 1 }) {
        for (const char* name : { "LHipJoint", "RHipJoint" })
            QVERIFY2(m_mix.rotation(f, joint(name)).coeffs() == m_lower.rotation(f, joint(name)).coeffs(), name);
        for (const char* name : { "Neck1", "LeftFingerBase", "LFingers", "RThumb" })
            QVERIFY2(m_mix.rotation(f, joint(name)).coeffs() == m_upper.rotation(f, joint(name)).coeffs(), name);
    }
    auto map = detectJointMap(m_lower.skeleton);
    QVERIFY(map.ok());
    auto weights = bodyMixWeights(m_lower.skeleton, *map);
    QVERIFY(weights.ok());
    // Every end site takes its joint's side.
    for (int j = 0; j < m_lower.skeleton.size(); ++j)
        if (m_lower.skeleton.joints[std::size_t(j)].isEndSite)
            QCOMPARE(
                (*weights)[std::size_t(j)], (*weights)[std::size_t(m_lower.skeleton.joints[std::size_t(j)].parent)]);
}

void TestBodyMix::mixWithItselfIsIdentity()
{
    auto same = mixBodyParts(m_upper, m_upper);
    QVERIFY(same.ok());
    for (int f = 0; f < kFrames; ++f) {
        for (int j = 0; j < m_upper.skeleton.size(); ++j) {
            QVERIFY(ms::test::rotationDistance(same->rotation(f, j), m_upper.rotation(f, j)) < 1e-12);
            QVERIFY(ms::test::near(same->translation(f, j), m_upper.translation(f, j), 1e-12));
        }
    }
}

// All 4,511 frames of 01_03 under the legs of its own mirror image (a modified copy on the same
// skeleton): what the studio remakes on every change, timed.
void TestBodyMix::wholeClipWithItsMirror()
{
    auto b = readClip(ms::test::assimpModels() / "BVH" / "01_03.bvh");
    QVERIFY(b.ok());
    const Clip mirrored = mirror(*b);
    QElapsedTimer timer;
    timer.start();
    auto mix = mixBodyParts(*b, mirrored);
    const double ms = double(timer.nsecsElapsed()) * 1e-6;
    QVERIFY(mix.ok());
    qInfo("mixing %d frames of %d joints: %.1f ms", b->frameCount, b->skeleton.size(), ms);
    for (int f = 0; f < b->frameCount; f += 97) {
        QVERIFY(mix->translation(f, joint("Hips")) == mirrored.translation(f, joint("Hips")));
        QVERIFY(mix->rotation(f, joint("RightFoot")).coeffs() == mirrored.rotation(f, joint("RightFoot")).coeffs());
        QVERIFY(mix->rotation(f, joint("LeftHand")).coeffs() == b->rotation(f, joint("LeftHand")).coeffs());
    }
}

void TestBodyMix::refusals()
{
    // Another skeleton (the Boxing clip's rig: Ab, Chest, LeftCollar ...).
    auto boxing = readClip(ms::test::assimpModels() / "BVH" / "Boxing_Toes.bvh");
    QVERIFY(boxing.ok());
    auto other = mixBodyParts(cut(*boxing, std::min(boxing->frameCount, kFrames)), m_lower);
    QVERIFY(!other.ok());
    QVERIFY2(other.error().message.find("skeletons differ") != std::string::npos, other.error().message.c_str());

    // One joint renamed is another skeleton too, and the message names it.
    Clip renamed = m_upper;
    renamed.skeleton.joints[std::size_t(joint("LeftForeArm"))].name = "LeftElbow";
    auto rename = mixBodyParts(renamed, m_lower);
    QVERIFY(!rename.ok());
    QVERIFY2(rename.error().message.find("LeftForeArm") != std::string::npos, rename.error().message.c_str());

    // Another length.
    auto shorter = mixBodyParts(cut(m_upper, kFrames - 10), m_lower);
    QVERIFY(!shorter.ok());
    QVERIFY2(shorter.error().message.find("frames") != std::string::npos, shorter.error().message.c_str());

    // A rig whose neck sits on the hips has no spine to blend along.
    ms::test::SkeletonBuilder b;
    b.add("Hips", "", { 0, 90, 0 });
    b.pair("%UpLeg", "Hips", { 10, -5, 0 });
    b.pair("%Leg", "%UpLeg", { 0, -40, 0 });
    b.pair("%Foot", "%Leg", { 0, -40, 0 });
    b.add("Neck", "Hips", { 0, 50, 0 });
    b.add("Head", "Neck", { 0, 10, 0 });
    b.pair("%Arm", "Neck", { 15, 0, 0 });
    b.pair("%ForeArm", "%Arm", { 25, 0, 0 });
    b.pair("%Hand", "%ForeArm", { 20, 0, 0 });
    Clip flat;
    flat.skeleton = b.skeleton();
    flat.resetTransforms(4);
    JointMap map;
    map[BodySlot::Hips] = flat.skeleton.find("Hips");
    map[BodySlot::Neck] = flat.skeleton.find("Neck");
    map[BodySlot::Head] = flat.skeleton.find("Head");
    map[BodySlot::LeftUpperLeg] = flat.skeleton.find("LeftUpLeg");
    auto noSpine = mixBodyParts(flat, flat, map);
    QVERIFY(!noSpine.ok());
    QVERIFY2(noSpine.error().message.find("no spine") != std::string::npos, noSpine.error().message.c_str());
    QCOMPARE(noSpine.error().kind, ms::Error::Kind::Unsupported);
}

QTEST_APPLESS_MAIN(TestBodyMix)
#include "tst_body_mix.moc"
