// Rotation maths: every Euler order against explicit quaternion products, and back.

#include "io/rotation.h"
#include "test_utils.h"

#include <QTest>

#include <random>

using namespace ms::io;

namespace {

// An independent reference: rotation matrices written out by hand, multiplied in listed order.
Eigen::Matrix3d basicMatrix(Axis axis, double a)
{
    const double c = std::cos(a), s = std::sin(a);
    Eigen::Matrix3d m;
    switch (axis) {
    case Axis::X: m << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case Axis::Y: m << c, 0, s, 0, 1, 0, -s, 0, c; break;
    case Axis::Z: m << c, -s, 0, s, c, 0, 0, 0, 1; break;
    }
    return m;
}

Eigen::Matrix3d referenceMatrix(const Eigen::Vector3d& angles, RotationOrder order)
{
    const auto axes = axesOf(order);
    return basicMatrix(axes[0], angles[0]) * basicMatrix(axes[1], angles[1]) * basicMatrix(axes[2], angles[2]);
}

} // namespace

class TestRotation : public QObject
{
    Q_OBJECT
private slots:
    void rejectsRepeatedAxes();
    void wxyzHelpersSpellTheOrder();
    void basicRotationsFollowTheRightHandRule();
    void eulerMatchesMatrixProduct_data();
    void eulerMatchesMatrixProduct();
    void eulerRoundTrip_data();
    void eulerRoundTrip();
    void gimbalLockRoundTrip_data();
    void gimbalLockRoundTrip();
    void nearSolutionAvoidsFlips();
    void slerpTakesTheShortArc();
};

void TestRotation::rejectsRepeatedAxes()
{
    QVERIFY(!rotationOrderFromAxes(Axis::Z, Axis::X, Axis::Z));
    QVERIFY(!rotationOrderFromAxes(Axis::X, Axis::X, Axis::Y));
    for (RotationOrder order : kAllRotationOrders) {
        const auto axes = axesOf(order);
        QCOMPARE(ms::test::name(rotationOrderFromAxes(axes[0], axes[1], axes[2]).value()), ms::test::name(order));
    }
    QCOMPARE(toString(RotationOrder::Zxy), std::string_view("ZXY"));
}

void TestRotation::wxyzHelpersSpellTheOrder()
{
    const Eigen::Quaterniond q = quatFromWxyz(0.1, 0.2, 0.3, 0.4);
    QCOMPARE(q.w(), 0.1);
    QCOMPARE(q.x(), 0.2);
    QCOMPARE(q.z(), 0.4);
    const auto wxyz = quatToWxyz(q);
    QCOMPARE(wxyz[0], 0.1);
    QCOMPARE(wxyz[3], 0.4);
}

void TestRotation::basicRotationsFollowTheRightHandRule()
{
    // +90 degrees about Z turns +X into +Y; about X turns +Y into +Z; about Y turns +Z into +X.
    const double a = degToRad(90);
    QVERIFY(ms::test::near(axisRotation(Axis::Z, a) * Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 1e-12));
    QVERIFY(ms::test::near(axisRotation(Axis::X, a) * Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 1e-12));
    QVERIFY(ms::test::near(axisRotation(Axis::Y, a) * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), 1e-12));
}

void TestRotation::eulerMatchesMatrixProduct_data()
{
    QTest::addColumn<int>("order");
    for (RotationOrder order : kAllRotationOrders)
        QTest::addRow("%s", toString(order).data()) << int(order);
}

void TestRotation::eulerMatchesMatrixProduct()
{
    QFETCH(int, order);
    std::mt19937 rng(1234 + order);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (int i = 0; i < 200; ++i) {
        const Eigen::Vector3d e(angle(rng), angle(rng), angle(rng));
        const Eigen::Matrix3d got = eulerToQuaternion(e, RotationOrder(order)).toRotationMatrix();
        const Eigen::Matrix3d want = referenceMatrix(e, RotationOrder(order));
        QVERIFY2((got - want).cwiseAbs().maxCoeff() < 1e-12, qPrintable(QString("sample %1").arg(i)));
    }
    // The quaternion product in listed order, written with Eigen's AngleAxis as a second reference.
    const auto axes = axesOf(RotationOrder(order));
    const Eigen::Vector3d e(0.3, -1.1, 2.0);
    const Eigen::Quaterniond byAngleAxis = Eigen::AngleAxisd(e[0], Eigen::Vector3d::Unit(int(axes[0])))
        * Eigen::AngleAxisd(e[1], Eigen::Vector3d::Unit(int(axes[1])))
        * Eigen::AngleAxisd(e[2], Eigen::Vector3d::Unit(int(axes[2])));
    QVERIFY(ms::test::rotationDistance(byAngleAxis, eulerToQuaternion(e, RotationOrder(order))) < 1e-12);
}

void TestRotation::eulerRoundTrip_data()
{
    eulerMatchesMatrixProduct_data();
}

void TestRotation::eulerRoundTrip()
{
    QFETCH(int, order);
    std::mt19937 rng(99 + order);
    std::uniform_real_distribution<double> outer(-kPi + 1e-6, kPi - 1e-6), middle(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
    for (int i = 0; i < 500; ++i) {
        const Eigen::Vector3d e(outer(rng), middle(rng), outer(rng));
        const Eigen::Quaterniond q = eulerToQuaternion(e, RotationOrder(order));
        const Eigen::Vector3d back = quaternionToEuler(q, RotationOrder(order));
        // Within the principal ranges the angles themselves come back.
        QVERIFY2((back - e).cwiseAbs().maxCoeff() < 1e-9,
            qPrintable(QString("sample %1: %2 %3 %4").arg(i).arg(back[0]).arg(back[1]).arg(back[2])));
    }
}

void TestRotation::gimbalLockRoundTrip_data()
{
    QTest::addColumn<int>("order");
    QTest::addColumn<double>("middle");
    for (RotationOrder order : kAllRotationOrders) {
        QTest::addRow("%s +90", toString(order).data()) << int(order) << kPi / 2;
        QTest::addRow("%s -90", toString(order).data()) << int(order) << -kPi / 2;
    }
}

void TestRotation::gimbalLockRoundTrip()
{
    QFETCH(int, order);
    QFETCH(double, middle);
    const Eigen::Quaterniond q = eulerToQuaternion({ 0.7, middle, -0.4 }, RotationOrder(order));
    const Eigen::Vector3d back = quaternionToEuler(q, RotationOrder(order));
    QVERIFY(std::abs(std::abs(back[1]) - kPi / 2) < 1e-6);
    QVERIFY(ms::test::rotationDistance(eulerToQuaternion(back, RotationOrder(order)), q) < 1e-6);
}

void TestRotation::nearSolutionAvoidsFlips()
{
    // A rotation about Z sweeping through 180 degrees: the principal solution jumps by 360, the near
    // one keeps going, up to 360 degrees; past that it steps back by 360 (the same rotation), so that a
    // joint that keeps turning (or drifts near gimbal lock) stays within +-360 (issue 13: imported clips
    // reached 1,303 degrees).
    Eigen::Vector3d previous(0, 0, 0);
    for (int deg = 0; deg <= 1500; deg += 10) {
        const Eigen::Quaterniond q = eulerToQuaternion({ degToRad(deg), 0.2, 0.1 }, RotationOrder::Zxy);
        const Eigen::Vector3d e = quaternionToEulerNear(q, RotationOrder::Zxy, previous);
        QVERIFY(ms::test::rotationDistance(eulerToQuaternion(e, RotationOrder::Zxy), q) < 1e-9);
        const double expected = deg <= 360 ? deg : deg - 360.0 * std::floor((deg - 1) / 360.0);
        QVERIFY2(std::abs(radToDeg(e[0]) - expected) < 1e-6,
            qPrintable(QString("at %1 got %2, expected %3").arg(deg).arg(radToDeg(e[0])).arg(expected)));
        QVERIFY(std::abs(e[0]) <= 2 * kPi + 1e-12);
        previous = e;
    }
    // Descending too.
    previous.setZero();
    for (int deg = 0; deg >= -1500; deg -= 10) {
        const Eigen::Quaterniond q = eulerToQuaternion({ degToRad(deg), 0.2, 0.1 }, RotationOrder::Zxy);
        const Eigen::Vector3d e = quaternionToEulerNear(q, RotationOrder::Zxy, previous);
        QVERIFY(ms::test::rotationDistance(eulerToQuaternion(e, RotationOrder::Zxy), q) < 1e-9);
        QVERIFY2(std::abs(e[0]) <= 2 * kPi + 1e-12, qPrintable(QString("at %1 got %2").arg(deg).arg(radToDeg(e[0]))));
        previous = e;
    }
}

void TestRotation::slerpTakesTheShortArc()
{
    const Eigen::Quaterniond a = axisRotation(Axis::Y, degToRad(10));
    Eigen::Quaterniond b = axisRotation(Axis::Y, degToRad(30));
    b.coeffs() = -b.coeffs(); // same rotation, other hemisphere
    const Eigen::Quaterniond mid = slerpShortest(a, b, 0.5);
    QVERIFY(ms::test::rotationDistance(mid, axisRotation(Axis::Y, degToRad(20))) < 1e-12);
}

QTEST_APPLESS_MAIN(TestRotation)
#include "tst_rotation.moc"
