// The one foot-contact rule (io/foot_contact.h): its thresholds, and the same answers for a clip in
// other units and at another frame rate once converted.

#include "io/foot_contact.h"

#include <QTest>

#include <cmath>
#include <functional>

namespace {

using ms::io::FootJoint;

// Hips standing still at 90 cm, a left ankle and a right toe whose positions (cm, floor at 0) come
// from `left` and `right` at time t, sampled at `fps`, stored in file units of `cmPerUnit`.
ms::io::Clip feetClip(double fps, double seconds, double cmPerUnit, const std::function<Eigen::Vector3d(double)>& left,
    const std::function<Eigen::Vector3d(double)>& right)
{
    ms::io::Clip clip;
    ms::io::Joint hips;
    hips.name = "Hips";
    clip.skeleton.joints.push_back(hips);
    ms::io::Joint ankle;
    ankle.name = "LeftFoot";
    ankle.parent = 0;
    clip.skeleton.joints.push_back(ankle);
    ms::io::Joint toe;
    toe.name = "RightToeBase";
    toe.parent = 0;
    clip.skeleton.joints.push_back(toe);
    clip.frameTime = 1.0 / fps;
    const int frames = int(std::lround(seconds * fps)) + 1;
    clip.resetTransforms(frames);
    const Eigen::Vector3d hipsAt(0, 90, 0);
    for (int f = 0; f < frames; ++f) {
        const double t = f / fps;
        clip.translation(f, 0) = hipsAt / cmPerUnit;
        clip.translation(f, 1) = (left(t) - hipsAt) / cmPerUnit;
        clip.translation(f, 2) = (right(t) - hipsAt) / cmPerUnit;
        for (int j = 0; j < 3; ++j)
            clip.rotation(f, j) = Eigen::Quaterniond::Identity();
    }
    return clip;
}

} // namespace

class TestFootContact : public QObject
{
    Q_OBJECT

private slots:
    void thresholds();
    void findsFeetByName();
    void sameAnswerInOtherUnitsAndRates();
};

void TestFootContact::thresholds()
{
    using ms::io::footInContact;
    const Eigen::Vector3d low(0, 16.3, 0), high(0, 16.5, 0);
    QVERIFY(footInContact(low, low, FootJoint::Ankle));
    QVERIFY(!footInContact(high, high, FootJoint::Ankle));
    QVERIFY(!footInContact(Eigen::Vector3d(0, 11.0, 0), Eigen::Vector3d(0, 11.0, 0), FootJoint::Toe));
    QVERIFY(footInContact(Eigen::Vector3d(0, 10.8, 0), Eigen::Vector3d(0, 10.8, 0), FootJoint::Toe));
    // Speed: 1.50 cm^2 per frame^2, i.e. |dp| < 1.2247 cm per 1/30 s.
    const Eigen::Vector3d p(0, 1, 0);
    QVERIFY(footInContact(p, p + Eigen::Vector3d(1.22, 0, 0), FootJoint::Ankle));
    QVERIFY(!footInContact(p, p + Eigen::Vector3d(1.23, 0, 0), FootJoint::Ankle));
    QVERIFY(!footInContact(p, p + Eigen::Vector3d(0, 0.8, 1.0), FootJoint::Toe));
}

void TestFootContact::findsFeetByName()
{
    const auto clip = feetClip(
        30, 1, 1, [](double) { return Eigen::Vector3d(10, 0, 0); }, [](double) { return Eigen::Vector3d(-10, 0, 0); });
    const std::vector<ms::io::FootTrack> feet = ms::io::findFeet(clip.skeleton);
    QCOMPARE(int(feet.size()), 2);
    QCOMPARE(feet[0].joint, 1);
    QVERIFY(feet[0].side == ms::io::NameSide::Left && feet[0].kind == FootJoint::Ankle);
    QCOMPARE(feet[1].joint, 2);
    QVERIFY(feet[1].side == ms::io::NameSide::Right && feet[1].kind == FootJoint::Toe);
}

void TestFootContact::sameAnswerInOtherUnitsAndRates()
{
    // The left ankle slides at 30 cm/s for a second (in contact: below 36.7 cm/s), then at 45 cm/s
    // (not), then lifts to 20 cm (not). The right toe stands on the floor throughout (the floor).
    auto left = [](double t) {
        if (t < 1.0)
            return Eigen::Vector3d(30 * t, 5, 0);
        if (t < 2.0)
            return Eigen::Vector3d(30 + 45 * (t - 1), 5, 0);
        return Eigen::Vector3d(75, 20, 0);
    };
    auto right = [](double) { return Eigen::Vector3d(-10, 0, 0); };
    const auto cm30 = ms::io::footContacts(feetClip(30, 3, 1.0, left, right), 1.0);
    const auto m120 = ms::io::footContacts(feetClip(120, 3, 100.0, left, right), 100.0);
    QCOMPARE(int(cm30.left.size()), 91);
    QCOMPARE(int(m120.left.size()), 361);
    auto at
        = [](const std::vector<bool>& v, double t, double fps) { return bool(v[std::size_t(std::lround(t * fps))]); };
    for (double t : { 0.1, 0.5, 0.9 }) {
        QVERIFY(at(cm30.left, t, 30) && at(m120.left, t, 120));
        QVERIFY(at(cm30.right, t, 30) && at(m120.right, t, 120));
    }
    for (double t : { 1.2, 1.5, 1.9, 2.5 }) {
        QVERIFY(!at(cm30.left, t, 30) && !at(m120.left, t, 120));
        QVERIFY(at(cm30.right, t, 30) && at(m120.right, t, 120));
    }
    // The last frame takes the speed of the one before it.
    QCOMPARE(bool(cm30.right.back()), true);
    // At 30 fps in cm, footContacts() is footInContact() on the raw positions, frame by frame.
    for (int f = 0; f + 1 < 91; ++f)
        QCOMPARE(bool(cm30.left[std::size_t(f)]),
            ms::io::footInContact(left(f / 30.0), left((f + 1) / 30.0), FootJoint::Ankle));
}

QTEST_APPLESS_MAIN(TestFootContact)
#include "tst_foot_contact.moc"
