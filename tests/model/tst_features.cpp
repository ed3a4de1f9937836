// Pose features: recovery to joint positions, features -> clip -> features, mirroring, any length.
// The generated-clip cases are unit tests; the Bandai-Namco cases run only with MS_DATA_TESTS=1.

#include "model/dataset.h"
#include "model/features.h"

#include "../test_utils.h"
#include "generated_clip.h"
#include "io/bvh.h"
#include "io/kinematics.h"

#include <QFile>
#include <QTest>

#include <cmath>
#include <random>

using namespace ms;
using namespace ms::model;

namespace {

// Max distance (cm) between recovered world positions and the clip's own FK positions.
double recoveryError(const io::Clip& clip, const PoseFeatures& feat)
{
    JointTrack rec = recoverPositions(feat.rows.data(), int(feat.rows.rows()));
    applyPlacement(rec, feat.placement);
    Result<JointTrack> truth = modelJointTrack(clip);
    if (!truth || truth->frames != rec.frames)
        return 1e9;
    double worst = 0;
    for (std::size_t i = 0; i < rec.positions.size(); ++i)
        worst = std::max(worst, (rec.positions[i] - truth->positions[i]).norm());
    return worst;
}

} // namespace

class TestFeatures : public QObject
{
    Q_OBJECT
private slots:
    void rejectsTooShortAndForeignSkeletons();
    void layoutIs260();
    void contactChannelsFollowTheSharedRule();
    void recoversGeneratedClip_data();
    void recoversGeneratedClip();
    void featuresClipFeaturesRoundTrip();
    void mirrorIsAReflection();
    void mirrorTwiceIsIdentity();
    void groupStdIsAveraged();
    void splitIsStableByName();
    void recoversBandaiClips();
};

void TestFeatures::rejectsTooShortAndForeignSkeletons()
{
    Result<PoseFeatures> one = computeFeatures(generatedClip(1, 0, false));
    QVERIFY(!one);
    QVERIFY(one.error().message.find("at least 2 frames") != std::string::npos);
    io::Clip other = generatedClip(5, 0, false);
    other.skeleton.joints[3].name = "LeftKnee";
    Result<PoseFeatures> foreign = computeFeatures(other);
    QVERIFY(!foreign);
    QVERIFY(foreign.error().message.find("LowerLeg_L") != std::string::npos);
}

void TestFeatures::layoutIs260()
{
    QCOMPARE(kFeatureDim, 260);
    QCOMPARE(FeatureLayout::rot, 67);
    QCOMPARE(FeatureLayout::vel, 193);
    QCOMPARE(FeatureLayout::contacts, 256);
    int covered = 0;
    for (const auto& g : featureGroups())
        covered += g[1] - g[0];
    QCOMPARE(covered, kFeatureDim);
}

// The four contact channels are the shared rule (io/foot_contact.h) applied to the model's feet, with
// the floor at the lowest joint; the generated walk has frames of each kind.
void TestFeatures::contactChannelsFollowTheSharedRule()
{
    const io::Clip clip = generatedClip(120, 0.01, false);
    Result<PoseFeatures> f = computeFeatures(clip);
    QVERIFY(f.ok());
    Result<JointTrack> track = modelJointTrack(clip);
    QVERIFY(track.ok());
    double floor = INFINITY;
    for (const Eigen::Vector3d& p : track->positions)
        floor = std::min(floor, p.y());
    const Eigen::Vector3d down(0, floor, 0);
    int on = 0, off = 0;
    for (int t = 0; t + 1 < track->frames; ++t) {
        for (int k = 0; k < 4; ++k) {
            const int j = ModelSkeleton::kFeet[std::size_t(k)];
            const bool expected = io::footInContact(track->position(t, j) - down, track->position(t + 1, j) - down,
                k % 2 == 0 ? io::FootJoint::Ankle : io::FootJoint::Toe);
            QCOMPARE(f->rows(t, FeatureLayout::contacts + k), expected ? 1.0f : 0.0f);
            ++(expected ? on : off);
        }
    }
    QVERIFY2(on > 0 && off > 0, qPrintable(QStringLiteral("%1 in contact, %2 not").arg(on).arg(off)));
}

void TestFeatures::recoversGeneratedClip_data()
{
    QTest::addColumn<int>("frames");
    QTest::addColumn<double>("turn");
    QTest::addColumn<bool>("rootMoves");
    QTest::addRow("2 frames") << 2 << 0.02 << false;
    QTest::addRow("3 frames") << 3 << 0.02 << false;
    QTest::addRow("7 frames") << 7 << 0.05 << false;
    QTest::addRow("61 frames turning through -Z") << 61 << 0.04 << false;
    QTest::addRow("250 frames, fast left turn") << 250 << 0.09 << false;
    QTest::addRow("250 frames, right turn") << 250 << -0.06 << false;
    QTest::addRow("90 frames, moving joint_Root") << 90 << 0.03 << true;
}

void TestFeatures::recoversGeneratedClip()
{
    QFETCH(int, frames);
    QFETCH(double, turn);
    QFETCH(bool, rootMoves);
    const io::Clip clip = generatedClip(frames, turn, rootMoves);
    Result<PoseFeatures> f = computeFeatures(clip);
    QVERIFY2(f.ok(), f ? "" : f.error().message.c_str());
    QCOMPARE(int(f->rows.rows()), frames - 1);
    const double err = recoveryError(clip, *f);
    QVERIFY2(err < 0.01, qPrintable(QString("max recovery error %1 cm").arg(err))); // 0.1 mm
}

void TestFeatures::featuresClipFeaturesRoundTrip()
{
    const io::Clip clip = generatedClip(120, 0.05, false);
    Result<PoseFeatures> f = computeFeatures(clip);
    QVERIFY(f.ok());
    const io::Clip back = featuresToClip(*f);
    QCOMPARE(back.frameCount, clip.frameCount);
    // Positions of the rebuilt clip (FK of the decoded rotations) match the original, all frames but
    // the last (which reuses the previous row's rotations: features describe frames 0 .. F-2).
    Result<JointTrack> a = modelJointTrack(clip);
    Result<JointTrack> b = modelJointTrack(back);
    QVERIFY(a && b);
    double worst = 0;
    for (int fr = 0; fr + 1 < a->frames; ++fr)
        for (int j = 0; j < kJoints; ++j)
            worst = std::max(worst, (a->position(fr, j) - b->position(fr, j)).norm());
    QVERIFY2(worst < 0.01, qPrintable(QString("FK of the rebuilt clip is off by %1 cm").arg(worst)));
    // Features again: equal up to float error away from the end, where the heading smoothing
    // (radius 40 frames) sees the approximated last frame.
    Result<PoseFeatures> g = computeFeatures(back);
    QVERIFY(g.ok());
    double worstRow = 0;
    for (int t = 0; t + 41 < int(f->rows.rows()); ++t)
        for (int d = 0; d < FeatureLayout::contacts; ++d)
            worstRow = std::max(worstRow, double(std::abs(f->rows(t, d) - g->rows(t, d))));
    QVERIFY2(worstRow < 1e-3, qPrintable(QString("features differ by %1").arg(worstRow)));
}

void TestFeatures::mirrorIsAReflection()
{
    const io::Clip clip = generatedClip(80, 0.04, false);
    Result<PoseFeatures> f = computeFeatures(clip);
    QVERIFY(f.ok());
    PoseFeatures m = *f;
    mirrorFeatures(m.rows.data(), int(m.rows.rows()));
    m.placement = Placement {};
    const JointTrack orig = recoverPositions(f->rows.data(), int(f->rows.rows()));
    const JointTrack mirr = recoverPositions(m.rows.data(), int(m.rows.rows()));
    const auto partner = ModelSkeleton::mirrorPartner();
    double worst = 0;
    for (int fr = 0; fr < orig.frames; ++fr)
        for (int j = 0; j < kJoints; ++j) {
            Eigen::Vector3d p = orig.position(fr, partner[std::size_t(j)]);
            p.x() = -p.x();
            worst = std::max(worst, (p - mirr.position(fr, j)).norm());
        }
    QVERIFY2(worst < 1e-3, qPrintable(QString("mirrored positions off by %1 cm").arg(worst)));
    // The mirrored rotations drive the same skeleton to the mirrored positions (section 8.4's L_j).
    const io::Clip back = featuresToClip(m);
    Result<JointTrack> fk = modelJointTrack(back);
    QVERIFY(fk.ok());
    worst = 0;
    for (int fr = 0; fr + 1 < mirr.frames; ++fr)
        for (int j = 0; j < kJoints; ++j)
            worst = std::max(worst, (fk->position(fr, j) - mirr.position(fr, j)).norm());
    QVERIFY2(worst < 0.01, qPrintable(QString("FK of mirrored rotations off by %1 cm").arg(worst)));
}

void TestFeatures::mirrorTwiceIsIdentity()
{
    Result<PoseFeatures> f = computeFeatures(generatedClip(30, 0.04, false));
    QVERIFY(f.ok());
    PoseFeatures m = *f;
    mirrorFeatures(m.rows.data(), int(m.rows.rows()));
    QVERIFY((m.rows - f->rows).cwiseAbs().maxCoeff() > 0.01f);
    mirrorFeatures(m.rows.data(), int(m.rows.rows()));
    QCOMPARE((m.rows - f->rows).cwiseAbs().maxCoeff(), 0.0f);
}

void TestFeatures::groupStdIsAveraged()
{
    Result<PoseFeatures> f = computeFeatures(generatedClip(100, 0.04, false));
    QVERIFY(f.ok());
    FeatureClip c;
    c.rows = int(f->rows.rows());
    c.data.assign(f->rows.data(), f->rows.data() + f->rows.size());
    const Normalisation n = computeNormalisation({ &c });
    for (const auto& g : featureGroups())
        for (int d = g[0]; d < g[1]; ++d) {
            QCOMPARE(n.std[std::size_t(d)], n.std[std::size_t(g[0])]);
            QVERIFY(n.std[std::size_t(d)] > 0);
        }
}

void TestFeatures::splitIsStableByName()
{
    int counts[3] = { 0, 0, 0 };
    for (int i = 0; i < 2000; ++i)
        ++counts[int(splitOfName("clip_" + std::to_string(i)))];
    QVERIFY(counts[0] > 1500 && counts[0] < 1700);
    QVERIFY(counts[1] > 140 && counts[1] < 260);
    QVERIFY(counts[2] > 140 && counts[2] < 260);
    // Stable: every clip keeps the split the shipped models were trained with.
    QFile file(QStringLiteral(MS_MODELS_DIR "/split-dataset-2.csv"));
    QVERIFY(file.open(QIODevice::ReadOnly | QIODevice::Text));
    const char* names[] = { "train", "val", "test" };
    int checked = 0;
    while (!file.atEnd()) {
        const QList<QByteArray> cells = file.readLine().trimmed().split(',');
        if (cells.size() < 2 || cells[0].startsWith('#') || cells[0] == "name")
            continue;
        QCOMPARE(QByteArray(names[int(splitOfName(cells[0].toStdString()))]), cells[1]);
        ++checked;
    }
    QVERIFY(checked > 100);
}

void TestFeatures::recoversBandaiClips()
{
    if (qgetenv("MS_DATA_TESTS") != "1")
        QSKIP("Bandai-Namco data test: run with MS_DATA_TESTS=1 (ctest -L data)");
    const std::filesystem::path root = test::sharedData() / "bandai-namco";
    double worst = 0;
    int clips = 0;
    for (const char* set : { "dataset-1", "dataset-2" }) {
        std::vector<std::filesystem::path> files;
        for (const auto& e : std::filesystem::directory_iterator(root / set / "data"))
            if (e.path().extension() == ".bvh")
                files.push_back(e.path());
        std::sort(files.begin(), files.end());
        // Every clip of both datasets (dataset-1 includes the joint_Root loop clips).
        for (std::size_t i = 0; i < files.size(); ++i) {
            const std::string name = files[i].stem().string();
            Result<io::Clip> clip = io::readBvh(files[i]);
            QVERIFY2(clip.ok(), clip ? "" : toDisplayString(clip.error()).c_str());
            Result<PoseFeatures> f = computeFeatures(*clip);
            QVERIFY2(f.ok(), f ? "" : f.error().message.c_str());
            const double err = recoveryError(*clip, *f);
            // The claim of the README and the model card: within 2e-5 cm (the worst clip is at 1.03e-5).
            QVERIFY2(
                err < 2e-5, qPrintable(QString("%1: recovery error %2 cm").arg(QString::fromStdString(name)).arg(err)));
            worst = std::max(worst, err);
            ++clips;
        }
    }
    qInfo("%d Bandai-Namco clips, worst recovered joint position error %.3g cm", clips, worst);
    QVERIFY(clips > 1000);
}

QTEST_GUILESS_MAIN(TestFeatures)
#include "tst_features.moc"
