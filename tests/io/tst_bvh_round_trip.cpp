// Read -> write -> read gives the same hierarchy and channels: exactly for unedited clips, and through
// derived channels (transforms -> Euler in each joint's order) within float error for edited ones.

#include "io/bvh.h"
#include "io/kinematics.h"
#include "test_utils.h"

#include <QTest>

#include <filesystem>

using namespace ms::io;

namespace {

Clip readOrFail(const std::filesystem::path& file)
{
    auto clip = readBvh(file);
    if (!clip)
        qFatal("%s", ms::toDisplayString(clip.error()).c_str());
    return std::move(*clip);
}

void compareHierarchy(const Skeleton& a, const Skeleton& b)
{
    QCOMPARE(a.size(), b.size());
    for (int j = 0; j < a.size(); ++j) {
        QCOMPARE(a.joints[j].name, b.joints[j].name);
        QCOMPARE(a.joints[j].parent, b.joints[j].parent);
        QCOMPARE(a.joints[j].isEndSite, b.joints[j].isEndSite);
        QVERIFY(a.joints[j].channels == b.joints[j].channels);
        QVERIFY(ms::test::near(a.joints[j].offset, b.joints[j].offset, 1e-12));
    }
}

// Largest world-position difference over all frames and joints.
double worstPositionError(const Clip& a, const Clip& b)
{
    double worst = 0;
    GlobalPose pa, pb;
    for (int f = 0; f < a.frameCount; ++f) {
        forwardKinematics(a, f, pa);
        forwardKinematics(b, f, pb);
        for (std::size_t j = 0; j < pa.positions.size(); ++j)
            worst = std::max(worst, (pa.positions[j] - pb.positions[j]).cwiseAbs().maxCoeff());
    }
    return worst;
}

} // namespace

class TestBvhRoundTrip : public QObject
{
    Q_OBJECT
private slots:
    void writeRefusesAnInvalidSkeleton();
    void writeToAMissingFolderFails();
    void exactRoundTrip_data();
    void exactRoundTrip();
    void derivedChannelsKeepThePose_data();
    void derivedChannelsKeepThePose();
    void fixedDecimalsStayWithinTolerance();
    void resampledClipWritesAndReads();
};

void TestBvhRoundTrip::writeRefusesAnInvalidSkeleton()
{
    Clip clip;
    Joint a, b;
    a.name = "a";
    a.parent = 1; // child before parent
    b.name = "b";
    clip.skeleton.joints = { a, b };
    clip.resetTransforms(1);
    const auto path = ms::test::outputDir("round_trip") / "invalid.bvh";
    const ms::Status written = writeBvh(clip, path);
    QVERIFY(!written.ok());
    QVERIFY(QString::fromStdString(written.error().message).contains("comes before its parent"));
    QVERIFY(!std::filesystem::exists(path));
}

void TestBvhRoundTrip::writeToAMissingFolderFails()
{
    const Clip clip = readOrFail(ms::test::assimpModels() / "BVH/01_01.bvh");
    const ms::Status written = writeBvh(clip, "/nonexistent-folder/out.bvh");
    QVERIFY(!written.ok());
    QVERIFY(QString::fromStdString(ms::toDisplayString(written.error())).contains("/nonexistent-folder/out.bvh"));
}

void TestBvhRoundTrip::exactRoundTrip_data()
{
    QTest::addColumn<QString>("file");
    for (const char* name : { "01_01.bvh", "01_03.bvh", "Boxing_Toes.bvh" })
        QTest::addRow("%s", name) << QString::fromStdString((ms::test::assimpModels() / "BVH" / name).string());
}

void TestBvhRoundTrip::exactRoundTrip()
{
    QFETCH(QString, file);
    const Clip clip = readOrFail(file.toStdString());
    const auto out = ms::test::outputDir("round_trip") / std::filesystem::path(file.toStdString()).filename();
    const ms::Status written = writeBvh(clip, out);
    QVERIFY2(written.ok(), written.ok() ? "" : ms::toDisplayString(written.error()).c_str());
    const Clip back = readOrFail(out);
    compareHierarchy(clip.skeleton, back.skeleton);
    QCOMPARE(back.frameCount, clip.frameCount);
    QCOMPARE(back.frameTime, clip.frameTime);
    QCOMPARE((back.sourceChannels - clip.sourceChannels).cwiseAbs().maxCoeff(), 0.0); // exact, not just 1e-4
    QVERIFY(back.warnings.empty()); // e.g. Boxing's surplus frame is now declared
}

void TestBvhRoundTrip::derivedChannelsKeepThePose_data()
{
    exactRoundTrip_data();
}

void TestBvhRoundTrip::derivedChannelsKeepThePose()
{
    // Dropping the source channels makes the writer derive Euler angles from the quaternions in
    // each joint's own order; the world pose must survive.
    QFETCH(QString, file);
    Clip clip = readOrFail(file.toStdString());
    clip.sourceChannels.resize(0, 0);
    const auto back = parseBvh(formatBvh(clip), "derived.bvh");
    QVERIFY(back.ok());
    compareHierarchy(clip.skeleton, back->skeleton);
    QVERIFY(worstPositionError(clip, *back) < 1e-6);
    // Continuity: no frame-to-frame jump of 180 degrees or more in any derived rotation channel, apart
    // from the whole turn a channel steps back by at +-360 degrees (01_03 turns round: unbounded, its
    // root would keep growing), and every rotation channel within +-360.
    const ChannelMatrix& c = back->sourceChannels;
    std::vector<bool> rotation;
    for (const Joint& joint : back->skeleton.joints)
        for (Channel ch : joint.channels)
            rotation.push_back(!isPosition(ch));
    double worstJump = 0, largest = 0;
    for (Eigen::Index f = 0; f < c.rows(); ++f)
        for (Eigen::Index k = 0; k < c.cols(); ++k) {
            if (!rotation[std::size_t(k)])
                continue;
            largest = std::max(largest, std::abs(c(f, k)));
            if (f > 0)
                worstJump = std::max(worstJump, std::abs(std::remainder(c(f, k) - c(f - 1, k), 360.0)));
        }
    QVERIFY2(worstJump < 180.0, qPrintable(QString("jump of %1 degrees").arg(worstJump)));
    QVERIFY2(largest <= 360.0, qPrintable(QString("angle of %1 degrees").arg(largest)));
}

void TestBvhRoundTrip::fixedDecimalsStayWithinTolerance()
{
    const Clip clip = readOrFail(ms::test::assimpModels() / "BVH/Boxing_Toes.bvh");
    BvhWriteOptions options;
    options.decimals = 6;
    const auto back = parseBvh(formatBvh(clip, options), "fixed.bvh");
    QVERIFY(back.ok());
    QVERIFY((back->sourceChannels - clip.sourceChannels).cwiseAbs().maxCoeff() <= 5e-7);
}

void TestBvhRoundTrip::resampledClipWritesAndReads()
{
    const Clip clip = readOrFail(ms::test::assimpModels() / "BVH/01_01.bvh");
    const Clip at30 = resample(clip, 30);
    QCOMPARE(at30.frameCount, 688); // 2752 frames at 120 fps = 22.925 s
    const auto back = parseBvh(formatBvh(at30), "30fps.bvh");
    QVERIFY(back.ok());
    QCOMPARE(back->frameCount, 688);
    QVERIFY(std::abs(back->fps() - 30.0) < 1e-9);
    QVERIFY(worstPositionError(at30, *back) < 1e-6);
    // Every 4th source frame is a resampled frame (up to the file's rounded frame time, .0083333 s).
    GlobalPose a, b;
    forwardKinematics(clip, 400, a);
    forwardKinematics(*back, 100, b);
    for (std::size_t j = 0; j < a.positions.size(); ++j)
        QVERIFY(ms::test::near(a.positions[j], b.positions[j], 1e-2));
}

QTEST_APPLESS_MAIN(TestBvhRoundTrip)
#include "tst_bvh_round_trip.moc"
