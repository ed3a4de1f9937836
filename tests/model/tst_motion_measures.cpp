// The measures of model/motion_measures.h on generated clips whose answers follow from how they were
// built: a hand raised to a known height over a known floor, hips on a straight line and on a circle.

#include "generated_clip.h"

#include "model/motion_measures.h"

#include "io/kinematics.h"

#include <QtTest>

#include <cmath>

using namespace ms;
using namespace ms::model;

namespace {

constexpr double kDeg = M_PI / 180;

// A small humanoid in centimetres (hips at 95, head at 170, so the unit reads as cm): hips with two
// legs and a spine; the hips' translation follows `hips(f)` (x, z in cm).
template <typename Fn> io::Clip pathClip(int frames, Fn hips)
{
    io::Clip clip;
    auto add = [&](const char* name, int parent, Eigen::Vector3d offset, bool root = false) {
        io::Joint j;
        j.name = name;
        j.parent = parent;
        j.offset = offset;
        if (root)
            j.channels = { io::Channel::Xposition, io::Channel::Yposition, io::Channel::Zposition };
        j.channels.insert(j.channels.end(), { io::Channel::Zrotation, io::Channel::Xrotation, io::Channel::Yrotation });
        clip.skeleton.joints.push_back(j);
    };
    add("Hips", -1, { 0, 0, 0 }, true);
    add("LeftUpLeg", 0, { 10, 0, 0 });
    add("LeftFoot", 1, { 0, -95, 0 });
    add("RightUpLeg", 0, { -10, 0, 0 });
    add("RightFoot", 3, { 0, -95, 0 });
    add("Spine", 0, { 0, 50, 0 });
    add("Head", 5, { 0, 25, 0 });
    clip.frameTime = 1.0 / 30;
    clip.resetTransforms(frames);
    for (int f = 0; f < frames; ++f) {
        const Eigen::Vector2d xz = hips(f);
        clip.translation(f, 0) = Eigen::Vector3d(xz.x(), 95, xz.y());
    }
    return clip;
}

} // namespace

class TestMotionMeasures : public QObject
{
    Q_OBJECT

private slots:
    void handPeaksOverTheFloor();
    void handPeaksOfAGeneratedClip();
    void straightPathHeadings();
    void circleHeadingsAndDeviation();
    void standingSecondsAreNotCompared();
    void pathLengthRatioOfAFasterWalk();
};

void TestMotionMeasures::handPeaksOverTheFloor()
{
    JointTrack t;
    t.frames = 20;
    t.positions.assign(std::size_t(t.frames) * kJoints, Eigen::Vector3d(0, 50, 0));
    t.positions[std::size_t(3) * kJoints + 4].y() = -5; // a toe 5 cm under y = 0 at frame 3: the floor
    t.positions[std::size_t(10) * kJoints + kLeftHandSlot].y() = 150;
    t.positions[std::size_t(12) * kJoints + kRightHandSlot].y() = 90;
    t.positions[std::size_t(13) * kJoints + 12].y() = 400; // the head is not a hand
    const HandPeaks p = handPeakHeights(t);
    QCOMPARE(p.left, 155.0);
    QCOMPARE(p.right, 95.0);
}

void TestMotionMeasures::handPeaksOfAGeneratedClip()
{
    // Through the model's joint track against forward kinematics of the file's own joints.
    const io::Clip clip = generatedClip(90, 0.01, false);
    Result<JointTrack> track = modelJointTrack(clip);
    QVERIFY(track.ok());
    double floor = 1e9, left = -1e9, right = -1e9;
    for (int f = 0; f < clip.frameCount; ++f) {
        const io::GlobalPose pose = io::forwardKinematics(clip, f);
        for (int j = 1; j < clip.skeleton.size(); ++j) // not joint_Root, nor the end site
            if (!clip.skeleton.joints[std::size_t(j)].isEndSite)
                floor = std::min(floor, pose.positions[std::size_t(j)].y());
        left = std::max(left, pose.positions[std::size_t(clip.skeleton.find("Hand_L"))].y());
        right = std::max(right, pose.positions[std::size_t(clip.skeleton.find("Hand_R"))].y());
    }
    const HandPeaks p = handPeakHeights(*track);
    QVERIFY2(std::abs(p.left - (left - floor)) < 1e-6, qPrintable(QString::number(p.left)));
    QVERIFY2(std::abs(p.right - (right - floor)) < 1e-6, qPrintable(QString::number(p.right)));
    QVERIFY(p.left > 20 && p.right > 20);
}

void TestMotionMeasures::straightPathHeadings()
{
    // 1 m/s along 30 degrees from +z towards +x, for 4 s: headings of 30 degrees, 4 m.
    const Eigen::Vector2d dir(std::sin(30 * kDeg), std::cos(30 * kDeg));
    const GroundPath p
        = hipsGroundPath(pathClip(121, [&](int f) -> Eigen::Vector2d { return dir * (100.0 * f / 30); }));
    QCOMPARE(int(p.xz.size()), 121);
    QCOMPARE(p.fps, 30.0);
    QVERIFY((p.xz[30] - dir).norm() < 1e-9); // metres
    const std::vector<std::optional<double>> h = travelHeadings(p);
    QCOMPARE(int(h.size()), 4);
    for (const auto& a : h) {
        QVERIFY(a.has_value());
        QVERIFY(std::abs(*a - 30 * kDeg) < 1e-9);
    }
    QVERIFY(std::abs(pathLength(p) - 4.0) < 1e-9);
}

void TestMotionMeasures::circleHeadingsAndDeviation()
{
    // A circle of radius 2 m started along +z, turning towards +x at w = 0.5 rad/s: the chord of
    // second s points along the tangent at its middle, heading w (s + 1/2).
    const double w = 0.5, r = 200;
    const GroundPath circle = hipsGroundPath(pathClip(181, [&](int f) -> Eigen::Vector2d {
        const double a = w * f / 30;
        return { r * (1 - std::cos(a)), r * std::sin(a) };
    }));
    const std::vector<std::optional<double>> h = travelHeadings(circle);
    QCOMPARE(int(h.size()), 6);
    for (int s = 0; s < 6; ++s)
        QVERIFY2(std::abs(*h[std::size_t(s)] - w * (s + 0.5)) < 1e-9, qPrintable(QString::number(*h[std::size_t(s)])));
    // Against a straight walk along +z: the last second is the worst, w * 5.5 rad.
    const GroundPath straight = hipsGroundPath(pathClip(181, [&](int f) -> Eigen::Vector2d {
        return { 0, 100.0 * f / 30 };
    }));
    const HeadingDeviation d = maxHeadingDeviation(straight, circle);
    QCOMPARE(d.seconds, 6);
    QCOMPARE(d.worstSecond, 5);
    QVERIFY(std::abs(d.maxDegrees - w * 5.5 / kDeg) < 1e-6);
    QCOMPARE(maxHeadingDeviation(circle, circle).maxDegrees, 0.0);
    // The other way round the deviation wraps: heading 350 degrees against 10 degrees is 20.
    const Eigen::Vector2d a(std::sin(-10 * kDeg), std::cos(-10 * kDeg)), b(std::sin(10 * kDeg), std::cos(10 * kDeg));
    const GroundPath left
        = hipsGroundPath(pathClip(61, [&](int f) -> Eigen::Vector2d { return a * (100.0 * f / 30); }));
    const GroundPath right
        = hipsGroundPath(pathClip(61, [&](int f) -> Eigen::Vector2d { return b * (100.0 * f / 30); }));
    QVERIFY(std::abs(maxHeadingDeviation(left, right).maxDegrees - 20) < 1e-6);
}

void TestMotionMeasures::standingSecondsAreNotCompared()
{
    // The content stands for 2 s, then walks along +x for 2 s; the result walks along +z all along.
    const GroundPath content = hipsGroundPath(pathClip(121, [](int f) -> Eigen::Vector2d {
        return { f < 60 ? 0.0 : 100.0 * (f - 60) / 30, 0 };
    }));
    const GroundPath result = hipsGroundPath(pathClip(121, [](int f) -> Eigen::Vector2d {
        return { 0, 100.0 * f / 30 };
    }));
    const std::vector<std::optional<double>> h = travelHeadings(content);
    QCOMPARE(int(h.size()), 4);
    QVERIFY(!h[0] && !h[1] && h[2] && h[3]);
    const HeadingDeviation d = maxHeadingDeviation(content, result);
    QCOMPARE(d.seconds, 2);
    QVERIFY(std::abs(d.maxDegrees - 90) < 1e-6);
    // A result that stands where the content walks is off by the most there is.
    const GroundPath still = hipsGroundPath(pathClip(121, [](int) -> Eigen::Vector2d { return { 0, 0 }; }));
    QCOMPARE(maxHeadingDeviation(content, still).maxDegrees, 180.0);
    QCOMPARE(maxHeadingDeviation(still, content).seconds, 0);
    QVERIFY(!pathLengthRatio(still, content));
}

void TestMotionMeasures::pathLengthRatioOfAFasterWalk()
{
    // 1 m/s and 1.5 m/s along the same line for 3 s; and the 2 m circle against the straight line:
    // 180 chords of 2 r sin(w / 60) each, against 6 m.
    const GroundPath slow = hipsGroundPath(pathClip(91, [](int f) -> Eigen::Vector2d {
        return { 0, 100.0 * f / 30 };
    }));
    const GroundPath fast = hipsGroundPath(pathClip(91, [](int f) -> Eigen::Vector2d {
        return { 0, 150.0 * f / 30 };
    }));
    QVERIFY(std::abs(*pathLengthRatio(slow, fast) - 1.5) < 1e-9);
    QVERIFY(std::abs(*pathLengthRatio(fast, slow) - 1 / 1.5) < 1e-9);
    const double w = 0.5;
    const GroundPath circle = hipsGroundPath(pathClip(181, [&](int f) -> Eigen::Vector2d {
        const double a = w * f / 30;
        return { 200 * (1 - std::cos(a)), 200 * std::sin(a) };
    }));
    const GroundPath line = hipsGroundPath(pathClip(181, [](int f) -> Eigen::Vector2d {
        return { 0, 100.0 * f / 30 };
    }));
    QVERIFY(std::abs(*pathLengthRatio(line, circle) - 180 * 2 * 2 * std::sin(w / 60) / 6) < 1e-9);
}

QTEST_GUILESS_MAIN(TestMotionMeasures)
#include "tst_motion_measures.moc"
