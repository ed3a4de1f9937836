// The way of a user's clip onto the model skeleton and back (model/model_rig): a CMU clip comes back
// as it was, a Bandai-Namco clip passes without retargeting and keeps its joint_Root.

#include "model/model_rig.h"
#include "model/synthetic_clip.h"

#include "io/kinematics.h"
#include "io/skeleton_builder.h"
#include "test_utils.h"

#include <QTest>

#include <cmath>

using namespace ms;
using namespace ms::model;

namespace {

// Worst distance between the joints of two clips on one skeleton, over the frames in `frames`
// (every frame when empty), as a fraction of `height`.
double worstPositionError(const io::Clip& a, const io::Clip& b, double height, const std::vector<int>& frames = {})
{
    std::vector<int> list = frames;
    if (list.empty())
        for (int f = 0; f < a.frameCount; ++f)
            list.push_back(f);
    double worst = 0;
    for (int f : list) {
        const io::GlobalPose pa = io::forwardKinematics(a, f), pb = io::forwardKinematics(b, f);
        for (int j = 0; j < a.skeleton.size(); ++j)
            worst = std::max(worst, (pa.positions[std::size_t(j)] - pb.positions[std::size_t(j)]).norm() / height);
    }
    return worst;
}

void verifySameSkeleton(const io::Skeleton& got, const io::Skeleton& want)
{
    QCOMPARE(got.size(), want.size());
    for (int j = 0; j < want.size(); ++j) {
        const io::Joint& g = got.joints[std::size_t(j)];
        const io::Joint& w = want.joints[std::size_t(j)];
        QCOMPARE(QString::fromStdString(g.name), QString::fromStdString(w.name));
        QCOMPARE(g.parent, w.parent);
        QVERIFY(g.offset == w.offset);
        QVERIFY(g.channels == w.channels);
        QCOMPARE(g.isEndSite, w.isEndSite);
    }
}

// What the stylizer hands back for a Bandai-Namco input: a clip on the model's 21 joints, joint_Root
// folded into the hips.
io::Clip onModelSkeleton(const io::Clip& bandai, const io::Skeleton& model)
{
    io::Clip out;
    out.skeleton = model;
    out.frameTime = bandai.frameTime;
    out.resetTransforms(bandai.frameCount);
    for (int f = 0; f < bandai.frameCount; ++f) {
        const io::GlobalPose pose = io::forwardKinematics(bandai, f);
        for (int j = 0; j < model.size(); ++j) {
            const int k = bandai.skeleton.find(model.joints[std::size_t(j)].name);
            if (model.joints[std::size_t(j)].parent < 0) {
                out.rotation(f, j) = pose.rotations[std::size_t(k)];
                out.translation(f, j) = pose.positions[std::size_t(k)];
            } else {
                out.rotation(f, j) = bandai.rotation(f, k);
            }
        }
    }
    return out;
}

} // namespace

class TestModelRig : public QObject
{
    Q_OBJECT
private slots:
    void cmuClipComesBack();
    void cmuClipComesBackFromTheModelRate();
    void bandaiClipPassesUnretargeted_data();
    void bandaiClipPassesUnretargeted();
    void unmappableClipNamesTheSlots();
};

void TestModelRig::cmuClipComesBack()
{
    const io::Clip clip = ms::test::animate(ms::test::cmuSkeleton(), 240, 1.0 / 120.0, 0.05);
    QCOMPARE(clip.skeleton.jointCountWithoutEndSites(), 31);
    Result<ModelInput> in = toModelSkeleton(clip);
    QVERIFY2(in.ok(), in.ok() ? "" : in.error().message.c_str());
    QVERIFY(in->retargeted);
    QVERIFY2(QString::fromStdString(in->mapping).startsWith("CMU, 21 of 21 slots"), in->mapping.c_str());
    QCOMPARE(in->clip.skeleton.size(), 21);
    QCOMPARE(QString::fromStdString(in->clip.skeleton.joints[0].name), QString("Hips"));
    QCOMPARE(QString::fromStdString(in->clip.skeleton.joints[16].name), QString("Hand_L"));
    QCOMPARE(in->clip.frameCount, clip.frameCount);
    QCOMPARE(in->clip.frameTime, clip.frameTime);

    const io::Clip back = toInputSkeleton(*in, in->clip);
    verifySameSkeleton(back.skeleton, clip.skeleton);
    QCOMPARE(back.frameCount, clip.frameCount);
    QCOMPARE(back.frameTime, clip.frameTime);
    const double worst = worstPositionError(back, clip, io::standingHeight(clip));
    qDebug("CMU -> model -> CMU: worst joint position error %.3g of the height", worst);
    QVERIFY2(worst < 1e-6, qPrintable(QString::number(worst)));
}

void TestModelRig::cmuClipComesBackFromTheModelRate()
{
    // The stylizer works at 30 fps: a 120 fps clip comes back with its own rate and frame count, and
    // on the frames of the 30 fps grid where it was.
    const io::Clip clip = ms::test::animate(ms::test::cmuSkeleton(), 241, 1.0 / 120.0, 0.05);
    Result<ModelInput> in = toModelSkeleton(clip);
    QVERIFY(in.ok());
    const io::Clip at30 = io::resample(in->clip, 30);
    QCOMPARE(at30.frameCount, 61);
    const io::Clip back = toInputSkeleton(*in, at30);
    QCOMPARE(back.frameCount, clip.frameCount);
    QCOMPARE(back.frameTime, clip.frameTime);
    verifySameSkeleton(back.skeleton, clip.skeleton);
    std::vector<int> grid;
    for (int f = 0; f < clip.frameCount; f += 4)
        grid.push_back(f);
    const double worst = worstPositionError(back, clip, io::standingHeight(clip), grid);
    qDebug("CMU 120 fps -> model 30 fps -> CMU: worst joint position error on the 30 fps frames %.3g of the height",
        worst);
    QVERIFY2(worst < 1e-6, qPrintable(QString::number(worst)));
}

void TestModelRig::bandaiClipPassesUnretargeted_data()
{
    QTest::addColumn<bool>("rootMoves");
    QTest::newRow("static joint_Root") << false;
    QTest::newRow("moving joint_Root") << true;
}

void TestModelRig::bandaiClipPassesUnretargeted()
{
    QFETCH(bool, rootMoves);
    const io::Clip clip = syntheticBandaiClip(90, 0.01, rootMoves);
    QCOMPARE(QString::fromStdString(clip.skeleton.joints[0].name), QString("joint_Root"));
    QCOMPARE((clip.translation(clip.frameCount - 1, 0) - clip.translation(0, 0)).norm() > 1, rootMoves);
    Result<ModelInput> in = toModelSkeleton(clip);
    QVERIFY2(in.ok(), in.ok() ? "" : in.error().message.c_str());
    QVERIFY(!in->retargeted);
    QCOMPARE(QString::fromStdString(in->mapping), QString("Bandai-Namco (the model's skeleton)"));
    verifySameSkeleton(in->clip.skeleton, clip.skeleton); // read as it is, joint_Root included
    QCOMPARE(in->clip.frameCount, clip.frameCount);

    const io::Clip onModel = onModelSkeleton(clip, in->retargeter.to().skeleton);
    const io::Clip back = toInputSkeleton(*in, onModel);
    verifySameSkeleton(back.skeleton, clip.skeleton);
    QCOMPARE(back.frameCount, clip.frameCount);
    QCOMPARE(back.frameTime, clip.frameTime);
    for (int f = 0; f < clip.frameCount; ++f)
        QVERIFY(back.translation(f, 0) == clip.translation(f, 0)); // joint_Root's own motion
    const double worst = worstPositionError(back, clip, io::standingHeight(clip));
    qDebug("Bandai -> model -> Bandai: worst joint position error %.3g of the height", worst);
    QVERIFY2(worst < 1e-6, qPrintable(QString::number(worst)));
}

void TestModelRig::unmappableClipNamesTheSlots()
{
    const io::Clip clip = ms::test::animate(ms::test::cmuSkeleton(false), 10, 1.0 / 120.0, 0.05);
    Result<ModelInput> in = toModelSkeleton(clip);
    QVERIFY(!in.ok());
    QVERIFY2(QString::fromStdString(in.error().message).contains("no joint for the body slots LeftHand, RightHand"),
        in.error().message.c_str());
}

QTEST_APPLESS_MAIN(TestModelRig)
#include "tst_model_rig.moc"
