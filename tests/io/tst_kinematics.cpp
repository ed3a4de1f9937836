// Forward kinematics on hand-built skeletons, resampling, mirroring, height and unit guesses.

#include "io/bvh.h"
#include "io/kinematics.h"
#include "io/limits.h"
#include "test_utils.h"

#include <QTest>

using namespace ms::io;

namespace {

Joint makeJoint(std::string name, int parent, Eigen::Vector3d offset, std::vector<Channel> channels = {})
{
    Joint j;
    j.name = std::move(name);
    j.parent = parent;
    j.offset = offset;
    j.channels = std::move(channels);
    return j;
}

const std::vector<Channel> kRootChannels { Channel::Xposition, Channel::Yposition, Channel::Zposition,
    Channel::Zrotation, Channel::Xrotation, Channel::Yrotation };
const std::vector<Channel> kRotChannels { Channel::Zrotation, Channel::Xrotation, Channel::Yrotation };

// A little humanoid: hips, spine, and a two-bone leg on each side (X is lateral).
Clip makeBiped(int frames)
{
    Clip clip;
    Skeleton& s = clip.skeleton;
    s.joints.push_back(makeJoint("Hips", -1, { 0, 90, 0 }, kRootChannels));
    s.joints.push_back(makeJoint("Spine", 0, { 0, 10, 0 }, kRotChannels));
    s.joints.push_back(makeJoint("LeftUpLeg", 0, { 10, 0, 0 }, kRotChannels));
    s.joints.push_back(makeJoint("LeftLeg", 2, { 0, -45, 0 }, kRotChannels));
    s.joints.push_back(makeJoint("RightUpLeg", 0, { -10, 0, 0 }, kRotChannels));
    s.joints.push_back(makeJoint("RightLeg", 4, { 0, -45, 0 }, kRotChannels));
    Joint end = makeJoint("", 5, { 0, -40, 0 });
    end.isEndSite = true;
    s.joints.push_back(end);
    clip.frameTime = 1.0 / 30.0;
    clip.resetTransforms(frames);
    for (int f = 0; f < frames; ++f) {
        clip.translation(f, 0) = Eigen::Vector3d(f * 2.0, 90, f * 0.5);
        clip.rotation(f, 0) = axisRotation(Axis::Y, 0.05 * f);
        clip.rotation(f, 2) = axisRotation(Axis::X, 0.4 * std::sin(0.3 * f));
        clip.rotation(f, 4) = axisRotation(Axis::X, -0.4 * std::sin(0.3 * f)) * axisRotation(Axis::Z, 0.1);
        clip.rotation(f, 5) = axisRotation(Axis::X, 0.2 + 0.1 * f);
    }
    return clip;
}

} // namespace

class TestKinematics : public QObject
{
    Q_OBJECT
private slots:
    void emptyClipHasNoHeight();
    void forwardKinematicsOnAChain();
    void positionChannelsReplaceOffsets();
    void resampleKeepsDurationAndKeys();
    void resampleInterpolates();
    void resampleKeepsTheLastFrameOfARoundedFrameTime();
    void resampleRefusesClipsOverTheSizeCap();
    void mirrorPairsByName_data();
    void mirrorPairsByName();
    void mirrorReflectsWorldPositions();
    void mirrorTwiceIsIdentity();
    void skeletonHeightIgnoresTheMotion();
    void unitGuess_data();
    void unitGuess();
};

void TestKinematics::emptyClipHasNoHeight()
{
    Clip clip;
    QCOMPARE(standingHeight(clip), 0.0);
    QCOMPARE(ms::test::name(guessUnit(0.0)), ms::test::name(LengthUnit::Unknown));
    QCOMPARE(resample(clip, 30).frameCount, 0);
}

void TestKinematics::forwardKinematicsOnAChain()
{
    // root at (1,2,3) turned 90 degrees about Y; child offset +X 10 -> world -Z 10; grandchild
    // offset +X 5 under a child turned 90 degrees about Z -> world +Y 5.
    Clip clip;
    clip.skeleton.joints
        = { makeJoint("a", -1, { 1, 2, 3 }), makeJoint("b", 0, { 10, 0, 0 }), makeJoint("c", 1, { 5, 0, 0 }) };
    clip.resetTransforms(1);
    clip.rotation(0, 0) = axisRotation(Axis::Y, kPi / 2);
    clip.rotation(0, 1) = axisRotation(Axis::Z, kPi / 2);
    const GlobalPose pose = forwardKinematics(clip, 0);
    QVERIFY(ms::test::near(pose.positions[0], { 1, 2, 3 }, 1e-12));
    QVERIFY(ms::test::near(pose.positions[1], { 1, 2, 3 - 10 }, 1e-12));
    // b's world rotation is Ry(90) * Rz(90): +X -> (Rz) +Y -> (Ry) +Y.
    QVERIFY(ms::test::near(pose.positions[2], { 1, 2 + 5, 3 - 10 }, 1e-12));
    QVERIFY(
        ms::test::rotationDistance(pose.rotations[2], axisRotation(Axis::Y, kPi / 2) * axisRotation(Axis::Z, kPi / 2))
        < 1e-12);
}

void TestKinematics::positionChannelsReplaceOffsets()
{
    const char* text = "HIERARCHY\nROOT r\n{\n OFFSET 100 100 100\n CHANNELS 3 Xposition Yposition Zposition\n"
                       " JOINT j\n {\n  OFFSET 1 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
                       "Yrotation\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n"
                       "5 6 7 0 0 3 0 0 90\n";
    const auto clip = parseBvh(text, "positions.bvh");
    QVERIFY2(clip.ok(), clip.ok() ? "" : ms::toDisplayString(clip.error()).c_str());
    const GlobalPose pose = forwardKinematics(*clip, 0);
    QVERIFY(ms::test::near(pose.positions[0], { 5, 6, 7 }, 1e-12)); // not 100 + 5
    QVERIFY(ms::test::near(pose.positions[1], { 5, 6, 10 }, 1e-12)); // (0,0,3) replaces OFFSET (1,0,0)
    QVERIFY(ms::test::near(pose.positions[2], { 5, 7, 10 }, 1e-12)); // Y rotation keeps +Y
}

void TestKinematics::resampleKeepsDurationAndKeys()
{
    Clip clip = makeBiped(121); // 4 s at 30 fps
    const Clip slow = resample(clip, 10);
    QCOMPARE(slow.frameCount, 41);
    QVERIFY(std::abs(slow.duration() - clip.duration()) < 1e-9);
    QVERIFY(slow.sourceChannels.size() == 0);
    for (int f = 0; f < slow.frameCount; ++f)
        for (int j = 0; j < clip.skeleton.size(); ++j) {
            QVERIFY(ms::test::near(slow.translation(f, j), clip.translation(3 * f, j), 1e-9));
            QVERIFY(ms::test::rotationDistance(slow.rotation(f, j), clip.rotation(3 * f, j)) < 1e-9);
        }
    const Clip fast = resample(clip, 120);
    QCOMPARE(fast.frameCount, 481);
    QVERIFY(std::abs(fast.fps() - 120) < 1e-9);
}

void TestKinematics::resampleInterpolates()
{
    Clip clip = makeBiped(2);
    const Clip fine = resample(clip, 60); // one new frame halfway
    QCOMPARE(fine.frameCount, 3);
    QVERIFY(ms::test::near(fine.translation(1, 0), 0.5 * (clip.translation(0, 0) + clip.translation(1, 0)), 1e-12));
    QVERIFY(ms::test::rotationDistance(fine.rotation(1, 0), axisRotation(Axis::Y, 0.025)) < 1e-12);
}

void TestKinematics::resampleKeepsTheLastFrameOfARoundedFrameTime()
{
    // A 30 fps BVH writes "Frame Time: 0.0333333": 273 frames span 272 frames of 1/30 s = 9.0667 s,
    // which at 60 fps is 544 steps, so 545 frames, the last one on the last source frame. The rounded
    // frame time makes 9.0666576 s = 543.9995 steps, which must not lose the last frame.
    Clip clip = makeBiped(273);
    clip.frameTime = 0.0333333;
    const Clip at60 = resample(clip, 60);
    QCOMPARE(at60.frameCount, 545);
    QVERIFY(ms::test::near(at60.translation(544, 0), clip.translation(272, 0), 1e-9));
    QVERIFY(ms::test::rotationDistance(at60.rotation(544, 5), clip.rotation(272, 5)) < 1e-9);
    // Going down: 273 frames at 30 fps to 10 fps is 90.67 steps, so 91 frames (no frame past the end).
    QCOMPARE(resample(clip, 10).frameCount, 91);
}

void TestKinematics::resampleRefusesClipsOverTheSizeCap()
{
    // The cap is on frames x joints (end sites included), the same one the readers apply.
    const Clip clip = makeBiped(121); // 4 s, 7 joints
    const auto ok = resampleWithinLimits(clip, 120);
    QVERIFY(ok.ok());
    QCOMPARE(ok->frameCount, 481);
    QVERIFY(resampledFrameCount(clip, 1e9) > 3.9e9);
    for (double fps : { 1e9, 1e300, 1e6 }) {
        const auto big = resampleWithinLimits(clip, fps);
        QVERIFY2(!big.ok(), qPrintable(QString::number(fps)));
        const QString message = QString::fromStdString(big.error().message);
        QVERIFY2(message.contains("more than a clip may hold"), qPrintable(message));
    }
    // Just under and just over the cap: duration x fps + 1 frames x 7 joints against kMaxClipTransforms,
    // on a clip long enough (8,572 frames at 30 fps, 285.7 s) that the cap bites below the rate limit.
    const Clip longClip = makeBiped(8572);
    const double limitFps = (double(kMaxClipTransforms) / 7 - 1) / (8571.0 / 30);
    QVERIFY(limitFps < 1 / ms::limits::kMinFrameTime);
    QVERIFY(resampleWithinLimits(longClip, std::floor(limitFps) - 1).ok());
    QVERIFY(!resampleWithinLimits(longClip, std::ceil(limitFps) + 1).ok());
    // The rate limit: 10,000 fps (ms::limits::kMinFrameTime) is the most a clip may have.
    QVERIFY(resampleWithinLimits(clip, 10000).ok());
    const auto tooFast = resampleWithinLimits(clip, 10001);
    QVERIFY(!tooFast.ok());
    QVERIFY2(tooFast.error().message.find("over the 10,000 fps") != std::string::npos, tooFast.error().message.c_str());
    // A frame time of 1000 s (a clip no reader accepts, but one a program can build) at 30 fps.
    Clip slow = makeBiped(3);
    slow.frameTime = 1e300;
    QVERIFY(!resampleWithinLimits(slow, 30).ok());
    QVERIFY(!resampleWithinLimits(clip, 0).ok());
    QVERIFY(!resampleWithinLimits(clip, -30).ok());
}

void TestKinematics::mirrorPairsByName_data()
{
    QTest::addColumn<QString>("a");
    QTest::addColumn<QString>("b");
    QTest::addRow("words") << "LeftUpLeg"
                           << "RightUpLeg";
    QTest::addRow("cmu prefix") << "LHipJoint"
                                << "RHipJoint";
    QTest::addRow("bandai suffix") << "Shoulder_L"
                                   << "Shoulder_R";
    QTest::addRow("blender suffix") << "thigh.L"
                                    << "thigh.R";
    QTest::addRow("namespace") << "mixamorig:LeftHand"
                               << "mixamorig:RightHand";
    QTest::addRow("biped spaces") << "Bip01 L Thigh"
                                  << "Bip01 R Thigh";
}

void TestKinematics::mirrorPairsByName()
{
    QFETCH(QString, a);
    QFETCH(QString, b);
    Skeleton s;
    s.joints = { makeJoint("Hips", -1, { 0, 0, 0 }), makeJoint(a.toStdString(), 0, { 1, 0, 0 }),
        makeJoint(b.toStdString(), 0, { -1, 0, 0 }), makeJoint("LowerBack", 0, { 0, 1, 0 }) };
    const auto pairs = mirrorPairs(s);
    QCOMPARE(pairs[0], 0);
    QCOMPARE(pairs[1], 2);
    QCOMPARE(pairs[2], 1);
    QCOMPARE(pairs[3], 3); // "LowerBack" starts with L but is not a side
}

void TestKinematics::mirrorReflectsWorldPositions()
{
    const Clip clip = makeBiped(20);
    QCOMPARE(ms::test::name(mirrorAxis(clip.skeleton)), ms::test::name(Axis::X));
    const Clip mirrored = mirror(clip);
    const auto pairs = mirrorPairs(clip.skeleton);
    QCOMPARE(pairs[6], 6); // only one end site, no partner
    for (int f = 0; f < clip.frameCount; f += 5) {
        const GlobalPose a = forwardKinematics(clip, f);
        const GlobalPose b = forwardKinematics(mirrored, f);
        for (int j = 0; j < 6; ++j) { // the unpaired end site is left out
            Eigen::Vector3d want = a.positions[pairs[j]];
            want.x() = -want.x();
            QVERIFY2(
                ms::test::near(b.positions[j], want, 1e-9), qPrintable(QString("frame %1 joint %2").arg(f).arg(j)));
        }
    }
}

void TestKinematics::mirrorTwiceIsIdentity()
{
    const Clip clip = makeBiped(10);
    const Clip back = mirror(mirror(clip));
    for (int f = 0; f < clip.frameCount; ++f)
        for (int j = 0; j < clip.skeleton.size(); ++j) {
            QVERIFY(ms::test::near(back.translation(f, j), clip.translation(f, j), 1e-12));
            QVERIFY(ms::test::rotationDistance(back.rotation(f, j), clip.rotation(f, j)) < 1e-12);
        }
}

void TestKinematics::skeletonHeightIgnoresTheMotion()
{
    // makeBiped: legs LeftUpLeg (10) -> LeftLeg (45) and RightUpLeg (10) -> RightLeg (45) -> end (40),
    // so the longest leg is 95; the spine is Spine (10). Height 105, whatever the clip does.
    Clip standing = makeBiped(30);
    QCOMPARE(skeletonHeight(standing.skeleton), 105.0);
    Clip crouching = makeBiped(30);
    for (int f = 0; f < crouching.frameCount; ++f) {
        crouching.rotation(f, 3) = axisRotation(Axis::X, 1.4); // knees bent far
        crouching.rotation(f, 5) = axisRotation(Axis::X, 1.4);
    }
    QVERIFY(standingHeight(crouching) < standingHeight(standing) - 10); // the motion-based figure moves
    QCOMPARE(skeletonHeight(crouching.skeleton), 105.0);
    // A chain without a pair of legs has no skeleton height.
    Clip chain;
    chain.skeleton.joints = { makeJoint("a", -1, { 0, 0, 0 }), makeJoint("b", 0, { 0, 10, 0 }) };
    QCOMPARE(skeletonHeight(chain.skeleton), 0.0);
}

void TestKinematics::unitGuess_data()
{
    QTest::addColumn<double>("height");
    QTest::addColumn<int>("unit");
    QTest::addRow("metres") << 1.75 << int(LengthUnit::Metre);
    QTest::addRow("centimetres") << 170.0 << int(LengthUnit::Centimetre);
    QTest::addRow("inches") << 68.0 << int(LengthUnit::Inch);
    QTest::addRow("cmu units") << 26.5 << int(LengthUnit::CmuUnit);
    QTest::addRow("a giant") << 900.0 << int(LengthUnit::Unknown);
}

void TestKinematics::unitGuess()
{
    QFETCH(double, height);
    QFETCH(int, unit);
    QCOMPARE(ms::test::name(guessUnit(height)), ms::test::name(LengthUnit(unit)));
    Clip biped = makeBiped(1);
    for (int j = 0; j < biped.skeleton.size(); ++j)
        biped.rotation(0, j) = Eigen::Quaterniond::Identity();
    // Straight legs: spine top at 100, hips 90, knees 45, foot end site at 5.
    QVERIFY(std::abs(standingHeight(biped) - 95.0) < 1e-9);
}

QTEST_APPLESS_MAIN(TestKinematics)
#include "tst_kinematics.moc"
