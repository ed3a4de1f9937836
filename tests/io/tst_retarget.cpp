// Retargeting on generated clips: forward then backward gives the clip back, bones point the same way
// on rigs with other rest poses, the hips scale by the leg-length ratio, a planted foot stays planted,
// and resampleToFrames keeps the asked frame count.

#include "io/kinematics.h"
#include "io/retarget.h"
#include "io/skeleton_builder.h"
#include "test_utils.h"

#include <QTest>

#include <cmath>

using namespace ms::io;
using ms::Result;
using ms::test::SkeletonBuilder;

namespace {

using Quat = Eigen::Quaterniond;
using Vec = Eigen::Vector3d;

// --- the rigs -------------------------------------------------------------------------------------

// (a) CMU, T-pose rest, CMU units, 120 fps.
Clip cmuClip(int frames = 300)
{
    return ms::test::animate(ms::test::cmuSkeleton(), frames, 1.0 / 120.0, 0.05);
}

// The Bandai-Namco body in a T-pose (cm, facing +Z, left on +X), Spine first below Hips and Neck
// first below Chest.
Skeleton bandaiTPose()
{
    SkeletonBuilder b;
    b.add("joint_Root", "", { 0, 0, 0 });
    b.add("Hips", "joint_Root", { 0, 92, 0 });
    b.add("Spine", "Hips", { 0, 10, -1 });
    b.add("Chest", "Spine", { 0, 15, 0 });
    b.add("Neck", "Chest", { 0, 18, -1 });
    b.add("Head", "Neck", { 0, 8, 2 });
    b.end("Head", { 0, 16, 0 });
    b.pair("Shoulder_^", "Chest", { 3, 13, 0 });
    b.pair("UpperArm_^", "Shoulder_^", { 13, 0, -1 });
    b.pair("LowerArm_^", "UpperArm_^", { 24, 0, 0 });
    b.pair("Hand_^", "LowerArm_^", { 22, 0, 0 });
    b.pairEnd("Hand_^", { 8, 0, 0 });
    b.pair("UpperLeg_^", "Hips", { 8, -5, 0 });
    b.pair("LowerLeg_^", "UpperLeg_^", { 0, -39, 1 });
    b.pair("Foot_^", "LowerLeg_^", { 0, -41, -2 });
    b.pair("Toes_^", "Foot_^", { 0, -5, 11 });
    b.pairEnd("Toes_^", { 0, 0, 6 });
    Skeleton sk = b.skeleton();
    // The Bandai files animate the hips' position and leave joint_Root at the origin.
    sk.joints[1].channels.insert(
        sk.joints[1].channels.begin(), { Channel::Xposition, Channel::Yposition, Channel::Zposition });
    sk.joints[0].channels.clear();
    return sk;
}

// `tpose` with every joint's axes turned so that the bone to its first child lies along +X, the way
// Bandai-Namco's rig is built: the zero pose is then a line. `standing` receives the local rotations
// that give the T-pose back.
Skeleton boneAligned(const Skeleton& tpose, std::vector<Quat>& standing)
{
    const int J = tpose.size();
    std::vector<Quat> world(std::size_t(J), Quat::Identity());
    Skeleton out = tpose;
    standing.assign(std::size_t(J), Quat::Identity());
    for (int j = 0; j < J; ++j) {
        const Joint& joint = tpose.joints[std::size_t(j)];
        const Quat parentWorld = joint.parent >= 0 ? world[std::size_t(joint.parent)] : Quat::Identity();
        out.joints[std::size_t(j)].offset = parentWorld.conjugate() * joint.offset; // T-pose offsets are world
        int child = -1;
        for (int k = j + 1; k < J && child < 0; ++k)
            if (tpose.joints[std::size_t(k)].parent == j)
                child = k;
        world[std::size_t(j)] = child >= 0 && joint.parent >= 0
            ? Quat::FromTwoVectors(Vec::UnitX(), tpose.joints[std::size_t(child)].offset)
            : parentWorld;
        standing[std::size_t(j)] = (parentWorld.conjugate() * world[std::size_t(j)]).normalized();
    }
    return out;
}

// (b) Bandai-like: bones along +X at rest, so the reference is frame 0; 30 fps, cm.
Clip bandaiClip(int frames = 300)
{
    std::vector<Quat> standing;
    const Skeleton sk = boneAligned(bandaiTPose(), standing);
    Clip clip = ms::test::animate(sk, frames, 1.0 / 30.0, 1.2, standing, 0.35);
    for (int f = 0; f < frames; ++f)
        clip.rotation(f, 0) = Quat::Identity(); // joint_Root stays put
    return clip;
}

// (c) An Unreal-like rig in metres, arms in an A-pose (45 degrees down), other proportions (long legs,
// short arms), a root joint under the pelvis, twist bones and a finger without slots, and no toes.
Skeleton aPoseSkeleton()
{
    const auto arm = [](double length) { return Vec(length * std::cos(M_PI / 4), -length * std::sin(M_PI / 4), 0); };
    SkeletonBuilder b;
    b.add("root", "", { 0, 0, 0 });
    b.add("pelvis", "root", { 0, 1.02, 0 });
    b.add("spine_01", "pelvis", { 0, 0.08, -0.01 });
    b.add("spine_02", "spine_01", { 0, 0.1, 0 });
    b.add("spine_03", "spine_02", { 0, 0.11, 0.01 });
    b.add("neck_01", "spine_03", { 0, 0.13, -0.01 });
    b.add("head", "neck_01", { 0, 0.09, 0.02 });
    b.end("head", { 0, 0.17, 0 });
    b.pair("clavicle_?", "spine_03", { 0.03, 0.1, 0.01 });
    b.pair("upperarm_?", "clavicle_?", { 0.12, 0, -0.01 });
    b.pair("lowerarm_?", "upperarm_?", arm(0.26));
    b.pair("hand_?", "lowerarm_?", arm(0.23));
    b.pair("index_01_?", "hand_?", arm(0.08));
    b.pairEnd("index_01_?", arm(0.04));
    b.pair("upperarm_twist_01_?", "upperarm_?", arm(0.1));
    b.pair("thigh_?", "pelvis", { 0.1, -0.05, 0 });
    b.pair("thigh_twist_01_?", "thigh_?", { 0, -0.2, 0 });
    b.pair("calf_?", "thigh_?", { 0, -0.5, 0.01 });
    b.pair("foot_?", "calf_?", { 0, -0.46, -0.02 });
    b.pairEnd("foot_?", { 0, -0.06, 0.15 });
    return b.skeleton();
}

Clip aPoseClip(int frames = 300)
{
    return ms::test::animate(aPoseSkeleton(), frames, 1.0 / 60.0, 0.012);
}

Clip rigClip(const QString& name)
{
    if (name == "CMU")
        return cmuClip();
    if (name == "Bandai")
        return bandaiClip();
    return aPoseClip();
}

RetargetRig rigOf(const Clip& clip)
{
    Result<RetargetRig> rig = makeRig(clip);
    if (!rig)
        qFatal("no rig: %s", rig.error().message.c_str());
    return *rig;
}

// Both legs, hip to knee to ankle, from the offsets (the knee and ankle are direct children there).
double legLengthFromOffsets(
    const Skeleton& sk, const char* lowerLeft, const char* footLeft, const char* lowerRight, const char* footRight)
{
    double total = 0;
    for (const char* name : { lowerLeft, footLeft, lowerRight, footRight })
        total += sk.joints[std::size_t(sk.find(name))].offset.norm();
    return total;
}

double expectedLegLength(const QString& name, const Skeleton& sk)
{
    if (name == "CMU")
        return legLengthFromOffsets(sk, "LeftLeg", "LeftFoot", "RightLeg", "RightFoot");
    if (name == "Bandai")
        return legLengthFromOffsets(sk, "LowerLeg_L", "Foot_L", "LowerLeg_R", "Foot_R");
    return legLengthFromOffsets(sk, "calf_l", "foot_l", "calf_r", "foot_r");
}

std::vector<GlobalPose> allPoses(const Clip& clip)
{
    std::vector<GlobalPose> poses(std::size_t(clip.frameCount));
    for (int f = 0; f < clip.frameCount; ++f)
        forwardKinematics(clip, f, poses[std::size_t(f)]);
    return poses;
}

double angleBetween(const Vec& a, const Vec& b)
{
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

// --- a walk with a planted foot --------------------------------------------------------------------

// Mixamo's legs (straight down at rest) with the hips moving forward along +Z at `speed` cm a frame
// and bobbing; the left ankle is held at one world point over frames [kPlantStart, kPlantEnd] by
// two-bone IK in the sagittal plane (the hips do not turn), ahead of the hips before and behind them
// after. The rest of the body moves by animate().
constexpr int kWalkFrames = 120, kPlantStart = 40, kPlantEnd = 70;

Clip plantedWalk()
{
    const Skeleton sk = ms::test::mixamoSkeleton("");
    Clip clip = ms::test::animate(sk, kWalkFrames, 1.0 / 60.0, 1.0, {}, 0.3);
    const int hips = sk.find("Hips"), upLeg = sk.find("LeftUpLeg"), leg = sk.find("LeftLeg"),
              foot = sk.find("LeftFoot"), toe = sk.find("LeftToeBase");
    const double l1 = sk.joints[std::size_t(leg)].offset.norm(), l2 = sk.joints[std::size_t(foot)].offset.norm();
    // Within reach: the socket is 79.5 to 82.5 above the ankle and at most 15 from it along Z, under the
    // 85 of the straight leg.
    const double speed = 1.0, reach = speed * (kPlantEnd - kPlantStart) / 2.0, ankleY = 8.0;
    const double plantZ = speed * (kPlantStart + kPlantEnd) / 2.0;
    for (int f = 0; f < kWalkFrames; ++f) {
        const Vec hipsPos(0, 95 + 1.5 * std::sin(0.2 * f), speed * f);
        clip.translation(f, hips) = hipsPos;
        clip.rotation(f, hips) = Quat::Identity();
        const Vec socket = hipsPos + sk.joints[std::size_t(upLeg)].offset;
        const double ankleZ = f < kPlantStart ? hipsPos.z() + reach : f > kPlantEnd ? hipsPos.z() - reach : plantZ;
        // In the (z, y) plane a bone of length L at angle phi from straight down ends at
        // L (sin phi, -cos phi); a rotation by -phi about X turns (0, -L, 0) there.
        const double dz = ankleZ - socket.z(), dy = ankleY - socket.y();
        const double r = std::hypot(dz, dy);
        const double alpha = std::atan2(dz, -dy);
        const double atHip = std::acos((l1 * l1 + r * r - l2 * l2) / (2 * l1 * r));
        const double atAnkle = std::acos((l2 * l2 + r * r - l1 * l1) / (2 * l2 * r));
        const double thigh = alpha + atHip, shin = alpha - atAnkle; // the knee bends forward
        clip.rotation(f, upLeg) = axisRotation(Axis::X, -thigh);
        clip.rotation(f, leg) = axisRotation(Axis::X, -(shin - thigh));
        clip.rotation(f, foot) = axisRotation(Axis::X, shin); // the foot stays level
        clip.rotation(f, toe) = Quat::Identity();
    }
    return clip;
}

// The largest distance of `joint` from where it was at kPlantStart, over the planted frames.
double skating(const Clip& clip, int joint)
{
    const Vec start = forwardKinematics(clip, kPlantStart).positions[std::size_t(joint)];
    double worst = 0;
    for (int f = kPlantStart; f <= kPlantEnd; ++f) {
        const double d = (forwardKinematics(clip, f).positions[std::size_t(joint)] - start).norm();
        if (!std::isfinite(d))
            return HUGE_VAL;
        worst = std::max(worst, d);
    }
    return worst;
}

// Mixamo's skeleton in metres with its namespace, the arms in an A-pose: the same proportions as
// plantedWalk()'s rig in another unit and another rest pose.
Skeleton mixamoInMetres()
{
    Skeleton sk = ms::test::mixamoSkeleton("mixamorig:");
    for (Joint& j : sk.joints)
        j.offset *= 0.01;
    for (const char* side : { "Left", "Right" }) {
        // The arm hangs 40 degrees down from the shoulder: the forearm and hand offsets turn about Z.
        const double a = (side[0] == 'L' ? -1 : 1) * 40.0 * M_PI / 180.0;
        for (const char* part : { "ForeArm", "Hand" }) {
            Joint& j = sk.joints[std::size_t(sk.find(std::string("mixamorig:") + side + part))];
            j.offset = axisRotation(Axis::Z, a) * j.offset;
        }
    }
    return sk;
}

} // namespace

class TestRetarget : public QObject
{
    Q_OBJECT
private slots:
    void referencePoses();
    void forwardThenBackwardGivesTheClipBack_data();
    void forwardThenBackwardGivesTheClipBack();
    void bonesPointLikeTheSourceOnAnAPoseRig();
    void hipsScaleByLegLength_data();
    void hipsScaleByLegLength();
    void withoutABaseUnmappedJointsKeepTheReference();
    void plantedFootStaysPlanted();
    void resampleToFramesKeepsTheCount();
};

void TestRetarget::referencePoses()
{
    QCOMPARE(QString::fromStdString(rigOf(cmuClip(10)).reference), QString("rest pose"));
    QCOMPARE(QString::fromStdString(rigOf(aPoseClip(10)).reference), QString("rest pose"));
    const Clip bandai = bandaiClip(10);
    QVERIFY(!restPoseProblem(bandai.skeleton, *detectJointMap(bandai.skeleton)).empty());
    const RetargetRig rig = rigOf(bandai);
    QCOMPARE(QString::fromStdString(rig.reference), QString("frame 0"));
    for (int j = 0; j < bandai.skeleton.size(); ++j)
        QVERIFY(ms::test::rotationDistance(rig.referenceRotations[std::size_t(j)], bandai.rotation(0, j)) < 1e-15);
    // A rig of another frame when asked, and an error for a frame the clip lacks.
    Result<RetargetRig> third = makeRig(bandai, rig.map, 3);
    QVERIFY(third.ok());
    QCOMPARE(QString::fromStdString(third->reference), QString("frame 3"));
    Result<RetargetRig> beyond = makeRig(bandai, rig.map, 10);
    QVERIFY(!beyond.ok());
    QVERIFY2(QString::fromStdString(beyond.error().message).contains("no frame 10"), beyond.error().message.c_str());
}

void TestRetarget::forwardThenBackwardGivesTheClipBack_data()
{
    QTest::addColumn<QString>("from");
    QTest::addColumn<QString>("to");
    for (auto [from, to] : { std::pair { "CMU", "Bandai" }, { "CMU", "A-pose" }, { "Bandai", "A-pose" },
             { "Bandai", "CMU" }, { "A-pose", "CMU" }, { "A-pose", "Bandai" } })
        QTest::addRow("%s to %s", from, to) << QString(from) << QString(to);
}

void TestRetarget::forwardThenBackwardGivesTheClipBack()
{
    QFETCH(QString, from);
    QFETCH(QString, to);
    const Clip source = rigClip(from);
    const Clip target = rigClip(to);
    const Retargeter r(rigOf(source), rigOf(target));
    const Clip there = r.forward(source);
    QCOMPARE(there.frameCount, source.frameCount);
    QCOMPARE(there.frameTime, source.frameTime);
    QCOMPARE(there.skeleton.size(), target.skeleton.size());
    const Clip back = r.backward(there, &source);
    QCOMPARE(back.frameCount, source.frameCount);
    QCOMPARE(back.frameTime, source.frameTime);

    const double height = standingHeight(source);
    QVERIFY(height > 0);
    const std::vector<GlobalPose> want = allPoses(source), got = allPoses(back);
    double worst = 0;
    for (int f = 0; f < source.frameCount; ++f)
        for (int j = 0; j < source.skeleton.size(); ++j)
            worst = std::max(worst,
                (got[std::size_t(f)].positions[std::size_t(j)] - want[std::size_t(f)].positions[std::size_t(j)]).norm()
                    / height);
    qDebug("%s -> %s -> %s: worst joint position error %.3g of the height", qPrintable(from), qPrintable(to),
        qPrintable(from), worst);
    QVERIFY2(worst < 1e-9, qPrintable(QString::number(worst)));

    // The joints without a slot in the target take the base clip's own local transforms.
    const RetargetRig& fromRig = r.from();
    const RetargetRig& toRig = r.to();
    int unmapped = 0;
    for (int j = 0; j < source.skeleton.size(); ++j) {
        const std::optional<BodySlot> slot = fromRig.map.slotOf(j);
        if (slot && toRig.map[*slot] >= 0)
            continue;
        ++unmapped;
        for (int f = 0; f < source.frameCount; ++f) {
            if (j != fromRig.map[BodySlot::Hips])
                QVERIFY(back.translation(f, j) == source.translation(f, j));
            QVERIFY(ms::test::rotationDistance(back.rotation(f, j), source.rotation(f, j)) < 1e-15);
        }
    }
    QVERIFY(unmapped > 0); // end sites at least
}

void TestRetarget::bonesPointLikeTheSourceOnAnAPoseRig()
{
    // A T-pose CMU clip whose joints without a slot (LHipJoint, Spine between LowerBack and Spine1, Neck1, fingers)
    // hold their rest pose: they carry nothing to the target, so their own turning could not show in
    // its bones.
    Clip source = cmuClip();
    const RetargetRig from = rigOf(source);
    for (int j = 0; j < source.skeleton.size(); ++j)
        if (!from.map.slotOf(j))
            for (int f = 0; f < source.frameCount; ++f)
                source.rotation(f, j) = Quat::Identity();
    const Clip aPose = aPoseClip(10);
    const RetargetRig to = rigOf(aPose);
    const Retargeter r(from, to);
    const Clip there = r.forward(source);
    const std::vector<GlobalPose> src = allPoses(source), dst = allPoses(there);

    // Every bone from a slot to the next slot down its chain that both rigs have.
    int bones = 0;
    double worst = 0;
    for (int s = 0; s < kBodySlotCount; ++s) {
        const BodySlot slot = BodySlot(s);
        std::optional<BodySlot> next = nextSlot(slot);
        while (next && (from.map[*next] < 0 || to.map[*next] < 0))
            next = nextSlot(*next);
        if (!next || from.map[slot] < 0 || to.map[slot] < 0)
            continue;
        ++bones;
        for (int f = 0; f < source.frameCount; ++f) {
            const Vec a = src[std::size_t(f)].positions[std::size_t(from.map[*next])]
                - src[std::size_t(f)].positions[std::size_t(from.map[slot])];
            const Vec b = dst[std::size_t(f)].positions[std::size_t(to.map[*next])]
                - dst[std::size_t(f)].positions[std::size_t(to.map[slot])];
            worst = std::max(worst, angleBetween(a, b));
        }
    }
    // Hips-Spine-Chest-Neck-Head, two legs to the foot (the A-pose rig has no toes), two arms from the
    // clavicle: 4 + 2 * 2 + 2 * 3.
    QCOMPARE(bones, 14);
    qDebug("T-pose CMU -> A-pose rig: worst bone direction difference %.3g rad", worst);
    QVERIFY2(worst < 1e-6, qPrintable(QString::number(worst)));
}

void TestRetarget::hipsScaleByLegLength_data()
{
    QTest::addColumn<QString>("from");
    QTest::addColumn<QString>("to");
    for (auto [from, to] : { std::pair { "CMU", "A-pose" }, { "CMU", "Bandai" }, { "Bandai", "A-pose" } })
        QTest::addRow("%s to %s", from, to) << QString(from) << QString(to);
}

void TestRetarget::hipsScaleByLegLength()
{
    QFETCH(QString, from);
    QFETCH(QString, to);
    const Clip source = rigClip(from);
    const Clip target = rigClip(to);
    const RetargetRig fromRig = rigOf(source), toRig = rigOf(target);
    const double ratio = expectedLegLength(to, target.skeleton) / expectedLegLength(from, source.skeleton);
    QVERIFY(std::abs(legLength(fromRig) - expectedLegLength(from, source.skeleton)) < 1e-12 * legLength(fromRig));
    const Retargeter r(fromRig, toRig);
    QVERIFY2(std::abs(r.scale() - ratio) < 1e-12 * ratio, qPrintable(QString::number(r.scale())));
    const Clip there = r.forward(source);
    const int sh = fromRig.map[BodySlot::Hips], th = toRig.map[BodySlot::Hips];
    double worst = 0;
    for (int f = 0; f < source.frameCount; ++f) {
        const Vec want = ratio * forwardKinematics(source, f).positions[std::size_t(sh)];
        worst = std::max(worst, (forwardKinematics(there, f).positions[std::size_t(th)] - want).norm());
    }
    QVERIFY2(worst < 1e-9 * expectedLegLength(to, target.skeleton), qPrintable(QString::number(worst)));
}

void TestRetarget::withoutABaseUnmappedJointsKeepTheReference()
{
    const Clip source = cmuClip(50);
    const Clip target = aPoseClip(10);
    const Retargeter r(rigOf(source), rigOf(target));
    const Clip there = r.forward(source);
    for (const char* name : { "root", "upperarm_twist_01_l", "thigh_twist_01_r", "index_01_l" }) {
        const int j = target.skeleton.find(name);
        QVERIFY(j >= 0);
        for (int f = 0; f < there.frameCount; ++f) {
            QVERIFY(ms::test::rotationDistance(there.rotation(f, j), Quat::Identity()) < 1e-15);
            QVERIFY(there.translation(f, j) == target.skeleton.joints[std::size_t(j)].offset);
        }
    }
    // With a base they take its motion; a base shorter than the clip is not used.
    const int twist = target.skeleton.find("upperarm_twist_01_l");
    const Clip shortBase = r.forward(source, &target);
    QCOMPARE(shortBase.frameCount, source.frameCount);
    QVERIFY(ms::test::rotationDistance(shortBase.rotation(5, twist), Quat::Identity()) < 1e-15);
    const Clip longTarget = aPoseClip(60);
    const Clip withBase = r.forward(source, &longTarget);
    for (int f = 0; f < withBase.frameCount; ++f)
        QVERIFY(ms::test::rotationDistance(withBase.rotation(f, twist), longTarget.rotation(f, twist)) < 1e-15);
}

void TestRetarget::plantedFootStaysPlanted()
{
    const Clip walk = plantedWalk();
    const int ankle = walk.skeleton.find("LeftFoot"), toe = walk.skeleton.find("LeftToeBase");
    const double legs = 2 * (43 + 42);
    QVERIFY2(skating(walk, ankle) < 1e-9 * legs, qPrintable(QString::number(skating(walk, ankle))));
    QVERIFY(skating(walk, toe) < 1e-9 * legs);
    // Outside the planted frames the foot does move.
    const Vec before = forwardKinematics(walk, 0).positions[std::size_t(ankle)];
    QVERIFY((forwardKinematics(walk, kPlantStart).positions[std::size_t(ankle)] - before).norm() > 10);
    for (int f = 0; f < walk.frameCount; ++f)
        QVERIFY(forwardKinematics(walk, f).positions[std::size_t(ankle)].allFinite());

    // The same proportions in metres and with the arms in an A-pose: still planted.
    Clip metres;
    metres.skeleton = mixamoInMetres();
    metres.resetTransforms(1);
    const Retargeter same(rigOf(walk), rigOf(metres));
    QVERIFY(std::abs(same.scale() - 0.01) < 1e-12);
    const Clip onMetres = same.forward(walk);
    const int ankleM = metres.skeleton.find("mixamorig:LeftFoot");
    const double skateM = skating(onMetres, ankleM);
    qDebug("planted foot on the same proportions in metres: skating %.3g m (%.3g of the leg length)", skateM,
        skateM / (legs * 0.01));
    QVERIFY2(skateM < 1e-9 * legs * 0.01, qPrintable(QString::number(skateM)));

    // Other proportions (the A-pose rig: longer legs, other thigh/shin ratio): the hips follow the
    // leg-length ratio but the foot slides; reported, not asserted tightly.
    const Clip other = aPoseClip(10);
    const Retargeter r(rigOf(walk), rigOf(other));
    const Clip onOther = r.forward(walk);
    const int ankleO = other.skeleton.find("foot_l");
    const double legsO = expectedLegLength("A-pose", other.skeleton);
    const double skateO = skating(onOther, ankleO);
    qDebug("planted foot on other proportions: skating %.3g m over %d frames (%.3g of the leg length)", skateO,
        kPlantEnd - kPlantStart, skateO / legsO);
    QVERIFY(skateO < 0.25 * legsO); // a sanity bound only
    // And on CMU's legs, which splay outwards and have other thigh/shin ratios.
    Clip cmu;
    cmu.skeleton = ms::test::cmuSkeleton();
    cmu.resetTransforms(1);
    const Retargeter toCmu(rigOf(walk), rigOf(cmu));
    const double legsC = expectedLegLength("CMU", cmu.skeleton);
    const double skateC = skating(toCmu.forward(walk), cmu.skeleton.find("LeftFoot"));
    qDebug("planted foot on CMU: skating %.3g CMU units over %d frames (%.3g of the leg length)", skateC,
        kPlantEnd - kPlantStart, skateC / legsC);
    QVERIFY(skateC < 0.25 * legsC);
}

void TestRetarget::resampleToFramesKeepsTheCount()
{
    const Clip clip = cmuClip(301); // 2.5 s at 120 fps
    // Down to 30 fps for exactly the frames asked, beyond the clip's end too.
    for (int frames : { 1, 50, 76, 100 }) {
        const Clip out = resampleToFrames(clip, 30, frames);
        QCOMPARE(out.frameCount, frames);
        QCOMPARE(out.frameTime, 1.0 / 30.0);
        QCOMPARE(int(out.rotations.size()), frames * clip.skeleton.size());
    }
    const Clip out = resampleToFrames(clip, 30, 100);
    // Frame k at 30 fps is frame 4k at 120 fps; past the end (frame 75 = 2.5 s is the last) the last
    // pose holds.
    for (int j = 0; j < clip.skeleton.size(); ++j) {
        QVERIFY(ms::test::rotationDistance(out.rotation(10, j), clip.rotation(40, j)) < 1e-12);
        QVERIFY(ms::test::near(out.translation(10, j), clip.translation(40, j), 1e-12));
        for (int f = 75; f < 100; ++f) {
            QVERIFY(ms::test::rotationDistance(out.rotation(f, j), clip.rotation(300, j)) < 1e-12);
            QVERIFY(ms::test::near(out.translation(f, j), clip.translation(300, j), 1e-12));
        }
    }
    // Up again to 120 fps for the original count: the frames on the 30 fps grid come back.
    const Clip up = resampleToFrames(out, 120, clip.frameCount);
    QCOMPARE(up.frameCount, clip.frameCount);
    QCOMPARE(up.frameTime, 1.0 / 120.0);
    for (int j = 0; j < clip.skeleton.size(); ++j)
        QVERIFY(ms::test::rotationDistance(up.rotation(200, j), clip.rotation(200, j)) < 1e-9);
    // Nothing from nothing.
    QCOMPARE(resampleToFrames(clip, 30, 0).frameCount, 0);
    QCOMPARE(resampleToFrames(Clip {}, 30, 10).frameCount, 0);
}

QTEST_APPLESS_MAIN(TestRetarget)
#include "tst_retarget.moc"
