// model::LiveStylizer (the studio's slider path) against Stylizer::stylize on the shipped models and
// a real clip: the same results for several strengths and interpolation weights, windowed (10 s)
// and whole (4 s) clips, label, prior and reference sources.

#include "model/live_stylizer.h"
#include "model/model_rig.h"
#include "model/stylizer.h"

#include "io/bvh.h"
#include "io/clip_file.h"

#include "test_utils.h"

#include <QTest>

#include <algorithm>
#include <cmath>
#include <optional>

using namespace ms;
using namespace ms::model;

namespace {

// The largest difference of any joint's translation (file units) or rotation (quaternion
// coefficient, sign-free) between two clips of one skeleton; infinity when their sizes differ.
double maxDifference(const io::Clip& a, const io::Clip& b)
{
    if (a.frameCount != b.frameCount || a.skeleton.size() != b.skeleton.size())
        return INFINITY;
    double d = 0;
    for (int f = 0; f < a.frameCount; ++f)
        for (int j = 0; j < a.skeleton.size(); ++j) {
            d = std::max(d, (a.translation(f, j) - b.translation(f, j)).cwiseAbs().maxCoeff());
            d = std::max(d, test::rotationDistance(a.rotation(f, j), b.rotation(f, j)));
        }
    return d;
}

io::Clip frames(const io::Clip& clip, int first, int count)
{
    io::Clip out = clip;
    out.resetTransforms(count);
    for (int f = 0; f < count; ++f)
        for (int j = 0; j < clip.skeleton.size(); ++j) {
            out.translation(f, j) = clip.translation(first + f, j);
            out.rotation(f, j) = clip.rotation(first + f, j);
        }
    return out;
}

} // namespace

class TestLiveStylizer : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void labelStrengthsAndWeightsEqualTheFullPath_data();
    void labelStrengthsAndWeightsEqualTheFullPath();
    void priorAndReferenceInterpolationEqualTheFullPath();
    void towardsSeedDrawsASecondPrior();

private:
    // CMU 01_01 on the model skeleton, 10 s (windowed through the stylizer) and 4 s (whole).
    std::optional<io::Clip> m_long, m_short;
    std::optional<Stylizer> m_supervised, m_unsupervised;

    // Each sample of live.update(strength, weight) against stylize with those options.
    void compare(const Stylizer& s, const io::Clip& content, const StyleSource& style, StylizeOptions o,
        const LiveStylizer& live, double strength, double weight);
};

void TestLiveStylizer::initTestCase()
{
    const std::filesystem::path cmu = test::assimpModels() / "BVH" / "01_01.bvh";
    if (!std::filesystem::exists(cmu))
        QSKIP("assimp-testmodels' BVH/01_01.bvh is not installed");
    Result<io::Clip> clip = io::readClip(cmu);
    QVERIFY2(clip, clip ? "" : toDisplayString(clip.error()).c_str());
    Result<ModelInput> input = toModelSkeleton(*clip);
    QVERIFY(input);
    QVERIFY(std::abs(input->clip.fps() - 120.0) < 0.01);
    m_long = frames(input->clip, 0, 1201);
    m_short = frames(input->clip, 1500, 481);
    Result<Stylizer> sup = Stylizer::loadShipped(true, 1, MS_MODELS_DIR);
    QVERIFY2(sup, sup ? "" : toDisplayString(sup.error()).c_str());
    m_supervised.emplace(std::move(*sup));
    Result<Stylizer> uns = Stylizer::loadShipped(false, 1, MS_MODELS_DIR);
    QVERIFY(uns);
    m_unsupervised.emplace(std::move(*uns));
}

void TestLiveStylizer::compare(const Stylizer& s, const io::Clip& content, const StyleSource& style, StylizeOptions o,
    const LiveStylizer& live, double strength, double weight)
{
    Result<std::vector<StylizedClip>> fast = live.update(strength, weight);
    QVERIFY2(fast, fast ? "" : toDisplayString(fast.error()).c_str());
    o.strength = strength;
    o.towardsWeight = weight;
    Result<std::vector<StylizedClip>> full = s.stylize(content, style, o);
    QVERIFY2(full, full ? "" : toDisplayString(full.error()).c_str());
    QCOMPARE(int(fast->size()), o.samples);
    QCOMPARE(int(full->size()), o.samples);
    for (int i = 0; i < o.samples; ++i) {
        const StylizedClip& a = (*fast)[std::size_t(i)];
        const StylizedClip& b = (*full)[std::size_t(i)];
        QCOMPARE(a.clip.frameCount, content.frameCount);
        const double d = maxDifference(a.clip, b.clip);
        QVERIFY2(d < 1e-4,
            qPrintable(QStringLiteral("sample %1 at strength %2, weight %3: %4 apart")
                           .arg(i)
                           .arg(strength)
                           .arg(weight)
                           .arg(d)));
        QCOMPARE(a.seed, b.seed);
        QCOMPARE(QString::fromStdString(a.style), QString::fromStdString(b.style));
    }
}

void TestLiveStylizer::labelStrengthsAndWeightsEqualTheFullPath_data()
{
    QTest::addColumn<bool>("longClip");
    QTest::newRow("10 s, windowed") << true;
    QTest::newRow("4 s, whole") << false;
}

void TestLiveStylizer::labelStrengthsAndWeightsEqualTheFullPath()
{
    QFETCH(bool, longClip);
    const io::Clip& content = longClip ? *m_long : *m_short;
    const Stylizer& s = *m_supervised;
    const StyleSource style = StyleSource::fromLabel("elderly");
    StylizeOptions o;
    o.samples = 2; // sample 2 draws its own noise
    o.seed = 3;
    o.towards = StyleSource::fromLabel("youthful");
    Result<LiveStylizer> live = LiveStylizer::prepare(s, content, style, o);
    QVERIFY2(live, live ? "" : toDisplayString(live.error()).c_str());
    QVERIFY(live->interpolates());
    for (const auto& [strength, weight] : std::vector<std::pair<double, double>> {
             { 1.0, 0.0 }, { 0.3, 0.0 }, { 0.75, 0.5 }, { 0.0, 1.0 }, { 1.0, 0.2 } }) {
        compare(s, content, style, o, *live, strength, weight);
        if (QTest::currentTestFailed())
            return;
    }

    // Weight 0 is the first source alone: stylize without a second source gives it too.
    StylizeOptions plain = o;
    plain.towards.reset();
    plain.strength = 0.6;
    Result<std::vector<StylizedClip>> alone = s.stylize(content, style, plain);
    Result<std::vector<StylizedClip>> fast = live->update(0.6, 0.0);
    QVERIFY(alone && fast);
    QVERIFY(maxDifference((*alone)[0].clip, (*fast)[0].clip) < 1e-4);
    // The sliders change the motion: strength 0.6 and 1, weight 0 and 1 are far apart.
    Result<std::vector<StylizedClip>> full = live->update(1.0, 0.0);
    Result<std::vector<StylizedClip>> other = live->update(0.6, 1.0);
    QVERIFY(full && other);
    QVERIFY(maxDifference((*fast)[0].clip, (*full)[0].clip) > 1e-2);
    QVERIFY(maxDifference((*fast)[0].clip, (*other)[0].clip) > 1e-2);
    // Out of range is refused, as stylize refuses it.
    QVERIFY(!live->update(1.5, 0.0));
    QVERIFY(!live->update(1.0, -0.1));
}

void TestLiveStylizer::priorAndReferenceInterpolationEqualTheFullPath()
{
    const Stylizer& s = *m_unsupervised;
    const io::Clip& content = *m_short;
    // Prior towards a second prior draw.
    StylizeOptions o;
    o.samples = 2;
    o.seed = 5;
    o.towards = StyleSource::prior();
    o.towardsSeed = 40;
    Result<LiveStylizer> live = LiveStylizer::prepare(s, content, StyleSource::prior(), o);
    QVERIFY(live);
    for (const auto& [strength, weight] : std::vector<std::pair<double, double>> { { 1.0, 0.5 }, { 0.4, 0.9 } }) {
        compare(s, content, StyleSource::prior(), o, *live, strength, weight);
        if (QTest::currentTestFailed())
            return;
    }
    // A reference (the walk at the end of 01_01's 10 s) towards another part of the clip.
    const StyleSource first = StyleSource::fromReferences({ frames(*m_long, 0, 600) });
    StylizeOptions r;
    r.samples = 3; // samples 2 and 3 draw around the mean
    r.towards = StyleSource::fromReferences({ frames(*m_long, 600, 600) });
    Result<LiveStylizer> refs = LiveStylizer::prepare(s, content, first, r);
    QVERIFY(refs);
    for (const auto& [strength, weight] : std::vector<std::pair<double, double>> { { 1.0, 0.3 }, { 0.5, 1.0 } }) {
        compare(s, content, first, r, *refs, strength, weight);
        if (QTest::currentTestFailed())
            return;
    }
}

void TestLiveStylizer::towardsSeedDrawsASecondPrior()
{
    const Stylizer& s = *m_unsupervised;
    StylizeOptions o;
    o.seed = 5;
    o.towards = StyleSource::prior();
    // The same draw at both ends: every weight gives the first source's result.
    o.towardsSeed = 5;
    Result<LiveStylizer> same = LiveStylizer::prepare(s, *m_short, StyleSource::prior(), o);
    QVERIFY(same);
    Result<std::vector<StylizedClip>> a = same->update(1.0, 0.0), b = same->update(1.0, 0.7);
    QVERIFY(a && b);
    QVERIFY(maxDifference((*a)[0].clip, (*b)[0].clip) < 1e-4);
    // Another seed is another style: the result moves with the weight.
    o.towardsSeed = 6;
    Result<LiveStylizer> other = LiveStylizer::prepare(s, *m_short, StyleSource::prior(), o);
    QVERIFY(other);
    Result<std::vector<StylizedClip>> c = other->update(1.0, 0.7);
    QVERIFY(c);
    QVERIFY(maxDifference((*a)[0].clip, (*c)[0].clip) > 1e-2);
}

QTEST_GUILESS_MAIN(TestLiveStylizer)
#include "tst_live_stylizer.moc"
