// The kinematic judge (model/kinematic_judge.h): its features on generated clips with known answers,
// the logistic regression on problems whose optimum is known, and a judge trained on generated
// one-hand actions that must tell the raised hand apart, mirrors included.

#include "generated_clip.h"

#include "model/kinematic_judge.h"

#include "io/kinematics.h"
#include "io/rotation.h"

#include <QtTest>

#include <cmath>

using namespace ms;
using namespace ms::model;

namespace {

// Feature offsets of joint j's groups (see kinematicFeatures()).
int heightAt(int j)
{
    return 15 * j;
}
int speedAt(int j)
{
    return 15 * j + 4;
}

// A generated walk with the left arm turned by `raise` radians at the shoulder, every frame; the right
// arm's version is that clip mirrored by io::mirror (the clip's own mirror, not the feature mirror
// the judge trains with).
io::Clip armClip(int frames, unsigned seed, bool left, double raise)
{
    io::Clip clip = generatedClip(frames, 0.01, false, seed);
    const int joint = clip.skeleton.find("UpperArm_L");
    for (int f = 0; f < frames; ++f)
        clip.rotation(f, joint) = io::axisRotation(io::Axis::Z, raise) * clip.rotation(f, joint);
    return left ? clip : io::mirror(clip);
}

} // namespace

class TestKinematicJudge : public QObject
{
    Q_OBJECT

private slots:
    void featuresOfAStillPose();
    void regressionOfAConstantInputGivesTheClassShares();
    void regressionSeparatesSeparableClasses();
    void regressionIsDeterministic();
    void judgeTellsTheRaisedHandAndMirrors();
    void unknownLabelIsAnError();
};

void TestKinematicJudge::featuresOfAStillPose()
{
    // Every row the same pose: heights are constant (std 0, percentiles = mean), speeds 0, and the
    // heights are the ric y the rows hold.
    Result<PoseFeatures> f = computeFeatures(generatedClip(40, 0.0, false));
    QVERIFY(f.ok());
    std::vector<float> rows(std::size_t(f->rows.rows()) * kFeatureDim);
    for (int t = 0; t < int(f->rows.rows()); ++t)
        for (int c = 0; c < kFeatureDim; ++c)
            rows[std::size_t(t) * kFeatureDim + std::size_t(c)] = f->rows(0, c);
    for (int t = 0; t < int(f->rows.rows()); ++t)
        for (int c = FeatureLayout::vel; c < FeatureLayout::vel + 3 * kJoints; ++c)
            rows[std::size_t(t) * kFeatureDim + std::size_t(c)] = 0;
    const Eigen::VectorXd k = kinematicFeatures(rows.data(), int(f->rows.rows()));
    QCOMPARE(int(k.size()), kKinematicFeatureDim);
    for (int j = 0; j < kJoints; ++j) {
        const double y = f->rows(0, FeatureLayout::ric + 3 * j + 1);
        QVERIFY(std::abs(k[heightAt(j)] - y) < 1e-4);
        QVERIFY(std::abs(k[heightAt(j) + 1]) < 1e-4);
        QVERIFY(std::abs(k[heightAt(j) + 2] - y) < 1e-4 && std::abs(k[heightAt(j) + 3] - y) < 1e-4);
        QCOMPARE(k[speedAt(j)], 0.0);
    }
    // The head is above the hips.
    QVERIFY(k[heightAt(12)] > k[heightAt(0)] + 30);
}

void TestKinematicJudge::regressionOfAConstantInputGivesTheClassShares()
{
    // A constant input carries no information: the optimum is the bias whose softmax is the share of
    // each class (3, 1 of 4 here: 0.75, 0.25), whatever the penalty on the (unused) weights.
    const Eigen::MatrixXd x = Eigen::MatrixXd::Constant(4, 3, 2.0);
    Result<SoftmaxRegression> m = SoftmaxRegression::fit(x, { 0, 0, 1, 0 }, 2);
    QVERIFY(m.ok());
    const Eigen::VectorXd p = m->probabilities(Eigen::VectorXd::Constant(3, 2.0));
    QVERIFY2(std::abs(p[0] - 0.75) < 1e-5 && std::abs(p[1] - 0.25) < 1e-5, qPrintable(QString::number(p[0])));
}

void TestKinematicJudge::regressionSeparatesSeparableClasses()
{
    // Three classes on a line (around -5, 0, 5) plus a noise feature: every training point and the
    // class centres come out right.
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0, 1);
    Eigen::MatrixXd x(90, 2);
    std::vector<int> y;
    for (int i = 0; i < 90; ++i) {
        const int c = i % 3;
        x(i, 0) = 5.0 * (c - 1) + 0.5 * n(rng);
        x(i, 1) = n(rng);
        y.push_back(c);
    }
    Result<SoftmaxRegression> m = SoftmaxRegression::fit(x, y, 3);
    QVERIFY(m.ok());
    for (int i = 0; i < 90; ++i)
        QCOMPARE(m->predict(x.row(i).transpose()), y[std::size_t(i)]);
    for (int c = 0; c < 3; ++c)
        QCOMPARE(m->predict(Eigen::Vector2d(5.0 * (c - 1), 0)), c);
    QVERIFY(m->iterations() > 0);
    // Errors: a class without samples, a label out of range.
    QVERIFY(!SoftmaxRegression::fit(x, y, 4).ok());
    std::vector<int> bad = y;
    bad[0] = 7;
    QVERIFY(!SoftmaxRegression::fit(x, bad, 3).ok());
}

void TestKinematicJudge::regressionIsDeterministic()
{
    Eigen::MatrixXd x(6, 2);
    x << 0, 1, 1, 0, 2, 2, 3, 1, 4, 0, 5, 2;
    const std::vector<int> y { 0, 0, 0, 1, 1, 1 };
    Result<SoftmaxRegression> a = SoftmaxRegression::fit(x, y, 2), b = SoftmaxRegression::fit(x, y, 2);
    QVERIFY(a.ok() && b.ok());
    const Eigen::Vector2d probe(2.6, 1);
    QCOMPARE(a->probabilities(probe)[0], b->probabilities(probe)[0]);
}

void TestKinematicJudge::judgeTellsTheRaisedHandAndMirrors()
{
    // Actions "raise-left-hand" and "walk" from generated clips (different seeds per clip; the
    // raised clips turn the left arm by 1.6 rad). Training sees no right-hand clip: the mirrors must
    // supply "raise-right-hand", as the neural classifier's training does.
    const std::vector<std::string> labels { "raise-left-hand", "raise-right-hand", "walk" };
    std::vector<ClipEntry> entries;
    entries.reserve(64);
    std::vector<FeatureClip> clips;
    clips.reserve(64);
    auto add = [&](unsigned seed, bool raised, bool left) {
        Result<PoseFeatures> f
            = computeFeatures(raised ? armClip(120, seed, left, 1.6) : generatedClip(120, 0.01, false, seed));
        QVERIFY(f.ok());
        ClipEntry e;
        e.name = "clip" + std::to_string(seed);
        e.file = e.name + ".bvh";
        e.content = raised ? (left ? "raise-left-hand" : "raise-right-hand") : "walk";
        e.style = "normal";
        entries.push_back(e);
        FeatureClip c;
        c.entry = &entries.back();
        c.rows = int(f->rows.rows());
        c.data.assign(f->rows.data(), f->rows.data() + f->rows.size());
        clips.push_back(std::move(c));
    };
    for (unsigned s = 1; s <= 16; ++s)
        add(s, s % 2 == 0, true); // training: raised left and walking
    for (unsigned s = 101; s <= 106; ++s)
        add(s, s % 3 != 0, s % 2 == 1); // test: raised left, raised right and walking
    std::vector<const FeatureClip*> train, test;
    for (std::size_t i = 0; i < clips.size(); ++i)
        (i < 16 ? train : test).push_back(&clips[i]);

    KinematicJudgeOptions o;
    o.window = 60;
    o.stride = 30;
    Result<KinematicJudge> judge = KinematicJudge::train(ClassifierTarget::Content, labels, train, test, o);
    QVERIFY2(judge.ok(), judge ? "" : judge.error().message.c_str());
    // Clips of 119 rows: windows at rows 0 and 30 (a window at 60 would end past row 119), each with
    // its mirror.
    QCOMPARE(judge->report().trainWindows, 16 * 2 * 2);
    QCOMPARE(judge->report().testWindows, 6 * 2 * 2);
    QCOMPARE(judge->report().trainAccuracy, 1.0);
    QCOMPARE(judge->report().testAccuracy, 1.0);
    for (const FeatureClip* c : test) {
        const int want = judge->labelIndex(c->entry->content);
        QCOMPARE(judge->classify(c->data.data(), c->rows), want);
        std::vector<float> m = c->data;
        mirrorFeatures(m.data(), c->rows);
        QCOMPARE(judge->classify(m.data(), c->rows), judge->labelIndex(mirroredLabel(c->entry->content, labels)));
    }
}

void TestKinematicJudge::unknownLabelIsAnError()
{
    Result<PoseFeatures> f = computeFeatures(generatedClip(40, 0.0, false));
    QVERIFY(f.ok());
    ClipEntry e;
    e.name = "odd";
    e.file = "odd.bvh";
    e.style = "sleepy";
    FeatureClip c;
    c.entry = &e;
    c.rows = int(f->rows.rows());
    c.data.assign(f->rows.data(), f->rows.data() + f->rows.size());
    Result<KinematicJudge> judge = KinematicJudge::train(ClassifierTarget::Style, { "normal", "old" }, { &c }, {});
    QVERIFY(!judge.ok());
    QVERIFY2(judge.error().message.find("odd.bvh") != std::string::npos
            && judge.error().message.find("sleepy") != std::string::npos,
        judge.error().message.c_str());
}

QTEST_GUILESS_MAIN(TestKinematicJudge)
#include "tst_kinematic_judge.moc"
