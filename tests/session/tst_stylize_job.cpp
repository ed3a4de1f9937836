// The studio's stylize job without a display: the worker thread gives what runNow() (the command
// line's work) gives, names results as `motionstyle stylize` does, and drops superseded requests;
// live updates coalesce (the running one finishes, only the newest waits) and equal runNow's.

#include "io/bvh.h"
#include "io/kinematics.h"
#include "model/synthetic_clip.h"
#include "test_utils.h"
#include "widgets/session/stylize_job.h"

#include <QCoreApplication>
#include <QTest>

#include <filesystem>

using ms::session::StylizeRequest;
using ms::session::StylizeResult;
using ms::session::StylizeRunner;

class TestStylizeJob : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void workerMatchesRunNow();
    void supersededRequestsAreDropped();
    void referenceAndPriorNames();
    void liveUpdatesCoalesce();

private:
    StylizeRequest request(unsigned long long seed) const
    {
        StylizeRequest r;
        r.contentPath = m_content;
        r.source = StylizeRequest::Source::Label;
        r.label = "elderly";
        r.samples = 2;
        r.seed = seed;
        return r;
    }
    QString m_content, m_reference;
};

void TestStylizeJob::initTestCase()
{
    const std::filesystem::path dir = ms::test::outputDir("stylize_job");
    m_content = QString::fromStdString((dir / "content.bvh").string());
    m_reference = QString::fromStdString((dir / "reference.bvh").string());
    QVERIFY(ms::io::writeBvh(ms::model::syntheticBandaiClip(64), m_content.toStdString()).ok());
    QVERIFY(ms::io::writeBvh(ms::model::syntheticBandaiClip(64, 0.02, false, 3), m_reference.toStdString()).ok());
}

void TestStylizeJob::workerMatchesRunNow()
{
    auto now = StylizeRunner::runNow(request(5));
    QVERIFY(now.ok());
    QCOMPARE(int(now->size()), 2);
    QCOMPARE((*now)[0].fileStem, QString("content_label-elderly_s5"));
    QCOMPARE((*now)[1].fileStem, QString("content_label-elderly_s6"));
    QCOMPARE((*now)[0].extension, QString(".bvh"));
    QCOMPARE((*now)[0].style, QString("label elderly"));
    QCOMPARE((*now)[0].clip.path, QString::fromUtf8("content \u00b7 label elderly \u00b7 seed 5"));

    StylizeRunner runner;
    std::vector<StylizeResult> got;
    connect(
        &runner, &StylizeRunner::finished, this, [&](int, const std::vector<StylizeResult>& r, double) { got = r; });
    runner.request(request(5));
    QVERIFY(runner.busy());
    QVERIFY(runner.waitForIdle());
    QCOMPARE(int(got.size()), 2);
    for (std::size_t i = 0; i < got.size(); ++i) {
        const ms::io::Clip& a = *got[i].clip.clip;
        const ms::io::Clip& b = *(*now)[i].clip.clip;
        QCOMPARE(a.frameCount, b.frameCount);
        for (int f = 0; f < a.frameCount; f += 7) {
            const auto pa = ms::io::forwardKinematics(a, f), pb = ms::io::forwardKinematics(b, f);
            for (std::size_t j = 0; j < pa.positions.size(); ++j)
                QVERIFY((pa.positions[j] - pb.positions[j]).norm() < 1e-9);
        }
    }
    QVERIFY(runner.labels().contains("elderly"));
}

void TestStylizeJob::supersededRequestsAreDropped()
{
    StylizeRunner runner;
    int finished = 0, lastGeneration = 0;
    unsigned long long seed = 0;
    connect(&runner, &StylizeRunner::finished, this, [&](int g, const std::vector<StylizeResult>& r, double) {
        ++finished;
        lastGeneration = g;
        seed = r.front().seed;
    });
    runner.request(request(1));
    runner.request(request(2));
    const int last = runner.request(request(3));
    QVERIFY(runner.waitForIdle());
    QCOMPARE(finished, 1);
    QCOMPARE(lastGeneration, last);
    QCOMPARE(seed, 3ULL);
    // Cancelled: nothing is reported.
    runner.request(request(4));
    runner.cancel();
    QVERIFY(!runner.busy());
    QTest::qWait(2000); // long enough for the cancelled job to finish on the worker
    QCOMPARE(finished, 1);
}

void TestStylizeJob::referenceAndPriorNames()
{
    StylizeRequest r = request(2);
    r.source = StylizeRequest::Source::Reference;
    r.references = { m_reference };
    r.samples = 1;
    auto ref = StylizeRunner::runNow(r);
    QVERIFY2(ref.ok(), ref.ok() ? "" : ms::toDisplayString(ref.error()).c_str());
    QCOMPARE((*ref)[0].fileStem, QString("content_ref-reference_s2"));
    r.source = StylizeRequest::Source::Prior;
    r.strength = 0.5;
    auto prior = StylizeRunner::runNow(r);
    QVERIFY(prior.ok());
    QCOMPARE((*prior)[0].fileStem, QString("content_prior-w50_s2"));
    QCOMPARE((*prior)[0].clip.clip->frameCount, 64);
}

void TestStylizeJob::liveUpdatesCoalesce()
{
    StylizeRunner runner;
    std::vector<int> shown; // generations of the updates shown
    std::vector<std::vector<StylizeResult>> results;
    int finished = 0;
    connect(&runner, &StylizeRunner::updated, this, [&](int g, const std::vector<StylizeResult>& r, double) {
        shown.push_back(g);
        results.push_back(r);
    });
    connect(
        &runner, &StylizeRunner::finished, this, [&](int, const std::vector<StylizeResult>&, double) { ++finished; });
    // The first update prepares; wait until it runs, then queue five more at once.
    StylizeRequest r = request(3);
    r.strength = 0.9;
    const int first = runner.requestLive(r);
    int started = 0;
    connect(&runner, &StylizeRunner::jobStarted, this, [&](int g) { started = std::max(started, g); });
    QVERIFY(QTest::qWaitFor([&] { return started == first; }, 300000));
    int newest = 0;
    for (double s : { 0.8, 0.7, 0.6, 0.5, 0.4 }) {
        r.strength = s;
        newest = runner.requestLive(r);
    }
    QVERIFY(runner.busy());
    QVERIFY(runner.waitForIdle());
    // The running one and the newest are shown, in order; the three between never ran.
    QCOMPARE(int(shown.size()), 2);
    QCOMPARE(shown[0], first);
    QCOMPARE(shown[1], newest);
    QCOMPARE(finished, 0);
    QCOMPARE(results[1].front().fileStem, QString("content_label-elderly-w40_s3"));
    // They are the full path's results at the newest strength.
    auto now = StylizeRunner::runNow(r);
    QVERIFY(now.ok());
    QCOMPARE(results[1].size(), now->size());
    for (std::size_t i = 0; i < now->size(); ++i) {
        const ms::io::Clip& a = *results[1][i].clip.clip;
        const ms::io::Clip& b = *(*now)[i].clip.clip;
        QCOMPARE(a.frameCount, b.frameCount);
        for (int f = 0; f < a.frameCount; f += 5) {
            const auto pa = ms::io::forwardKinematics(a, f), pb = ms::io::forwardKinematics(b, f);
            for (std::size_t j = 0; j < pa.positions.size(); ++j)
                QVERIFY((pa.positions[j] - pb.positions[j]).norm() < 1e-4);
        }
    }
    // A full request supersedes a running live update: only the full result is reported.
    r.strength = 0.3;
    runner.requestLive(r);
    r.strength = 0.2;
    runner.request(r);
    QVERIFY(runner.waitForIdle());
    QCOMPARE(finished, 1);
    QCOMPARE(int(shown.size()), 2);
}

QTEST_GUILESS_MAIN(TestStylizeJob)
#include "tst_stylize_job.moc"
