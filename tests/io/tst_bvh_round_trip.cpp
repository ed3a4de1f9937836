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
    void derivedClipsGetThreeOrSixChannels();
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
void TestBvhRoundTrip::derivedClipsGetThreeOrSixChannels()
{
    // Joints with 0, 1, 2 or 4 channels: read as they are, written back exactly while
    // the clip has its source channels; once derived (edited, stylized), every joint gets 3 rotation
    // channels, or 6 with positions, which Blender 3.4's BVH importer needs, with the same pose.
    const std::string text = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 4 Xposition Yposition Zposition "
                             "Yrotation\n\tJOINT Spine\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 2 Xrotation Zrotation\n"
                             "\t\tJOINT Neck\n\t\t{\n\t\t\tOFFSET 0 30 0\n\t\t\tCHANNELS 0\n\t\t\tJOINT Head\n\t\t\t{\n"
                             "\t\t\t\tOFFSET 0 10 0\n\t\t\t\tCHANNELS 1 Yrotation\n"
                             "\t\t\t\tEnd Site\n\t\t\t\t{\n\t\t\t\t\tOFFSET 0 5 0\n\t\t\t\t}\n\t\t\t}\n\t\t}\n\t}\n"
                             "\tJOINT Arm\n\t{\n\t\tOFFSET 10 20 0\n\t\tCHANNELS 2 Yposition Zrotation\n"
                             "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 20 0 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\n"
                             "Frame Time: 0.0333333\n1 90 2 30 10 20 15 5 40\n2 91 3 35 12 25 20 8 45\n";
    const auto read = parseBvh(text, "odd.bvh");
    QVERIFY2(read, read ? "" : ms::toDisplayString(read.error()).c_str());
    QCOMPARE(formatBvh(*read), text); // source channels: exact, layout and all

    Clip derived = *read;
    derived.sourceChannels.resize(0, 0);
    const auto back = parseBvh(formatBvh(derived), "derived.bvh");
    QVERIFY(back);
    using C = Channel;
    const std::vector<std::vector<Channel>> expected = {
        { C::Xposition, C::Yposition, C::Zposition, C::Yrotation, C::Xrotation, C::Zrotation }, // Hips: Y, then X Z
        { C::Xrotation, C::Zrotation, C::Yrotation }, // Spine: its own two, then Y
        { C::Zrotation, C::Xrotation, C::Yrotation }, // Neck: none, so ZXY
        { C::Yrotation, C::Xrotation, C::Zrotation }, // Head: Y, then X Z
        {}, // end site
        { C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation, C::Yrotation }, // Arm
        {},
    };
    QCOMPARE(back->skeleton.size(), int(expected.size()));
    for (int j = 0; j < back->skeleton.size(); ++j)
        QVERIFY2(back->skeleton.joints[j].channels == expected[std::size_t(j)], back->skeleton.joints[j].name.c_str());
    QVERIFY(worstPositionError(derived, *back) < 1e-9); // the same pose

    // The option off keeps each joint's layout.
    BvhWriteOptions keep;
    keep.threeOrSixChannels = false;
    const auto kept = parseBvh(formatBvh(derived, keep), "kept.bvh");
    QVERIFY(kept);
    for (int j = 0; j < kept->skeleton.size(); ++j)
        QVERIFY(kept->skeleton.joints[j].channels == read->skeleton.joints[j].channels);
}

#include "tst_bvh_round_trip.moc"
