// The studio's style map job without a display, on a generated library: the worker gives what
// runNow() gives; a request for the same folders with new results lets the running library map
// finish and reuses it (only the results are encoded); a request for other folders or cancel()
// drops the running one; a copy of a library clip lands nearest that clip's point.

#include "io/bvh.h"
#include "model/synthetic_clip.h"
#include "test_utils.h"
#include "widgets/session/style_map_job.h"

#include <QCoreApplication>
#include <QTest>

#include <filesystem>
#include <fstream>
#include <memory>

using ms::session::StyleMapData;
using ms::session::StyleMapRequest;
using ms::session::StyleMapRunner;

class TestStyleMapJob : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void workerMatchesRunNow();
    void sameFoldersKeepTheRunningLibrary();
    void otherFoldersAndCancelDropTheRunningMap();

private:
    QString m_lib, m_other;
    std::shared_ptr<const ms::io::Clip> m_copy; // a library clip, as an extra
};

void TestStyleMapJob::initTestCase()
{
    const std::filesystem::path dir = ms::test::outputDir("style_map_job");
    std::filesystem::remove_all(dir / "lib");
    std::filesystem::remove_all(dir / "other");
    std::filesystem::create_directories(dir / "lib");
    std::filesystem::create_directories(dir / "other");
    for (int i = 0; i < 10; ++i) {
        const ms::io::Clip clip = ms::model::syntheticBandaiClip(64 + 8 * i, 0.01 * (i % 4), i % 2 == 0, unsigned(i));
        QVERIFY(ms::io::writeBvh(clip, dir / "lib" / ("gen_" + std::to_string(i) + ".bvh")).ok());
        if (i < 3)
            QVERIFY(ms::io::writeBvh(clip, dir / "other" / ("gen_" + std::to_string(i) + ".bvh")).ok());
        if (i == 4)
            m_copy = std::make_shared<const ms::io::Clip>(clip);
    }
    m_lib = QString::fromStdString((dir / "lib").string());
    m_other = QString::fromStdString((dir / "other").string());
}

void TestStyleMapJob::workerMatchesRunNow()
{
    StyleMapRequest r;
    r.inputs = { m_lib };
    r.extras.push_back({ "copy of gen_4", m_copy });
    int codes = 0, iterations = 0;
    auto now = StyleMapRunner::runNow(r, [&](ms::model::StyleMapStage stage, int, int) {
        ++(stage == ms::model::StyleMapStage::Codes ? codes : iterations);
        return true;
    });
    QVERIFY(now.ok());
    QVERIFY(codes >= 1 && iterations >= 1);
    const StyleMapData& a = **now;
    QCOMPARE(int(a.clips.size()), 10);
    QCOMPARE(a.files, 10);
    QVERIFY(a.exact);
    QCOMPARE(int(a.extras.size()), 1);
    // A copy of gen_4 has gen_4's code: its nearest library row is gen_4 (distance 0), which gets the
    // largest weight, so it lands nearer gen_4's point than any other clip's (here; a library with
    // tight clusters could pull it towards a neighbour).
    const Eigen::RowVector2d at(a.extras[0].x, a.extras[0].y);
    int nearest = -1;
    double best = 1e300;
    for (int i = 0; i < 10; ++i)
        if ((a.points.row(i) - at).norm() < best) {
            best = (a.points.row(i) - at).norm();
            nearest = i;
        }
    QCOMPARE(QString::fromStdString(a.clips[std::size_t(nearest)].name), QString("gen_4"));

    StyleMapRunner runner;
    std::shared_ptr<const StyleMapData> got;
    connect(&runner, &StyleMapRunner::finished, this,
        [&](int, std::shared_ptr<const StyleMapData> map) { got = std::move(map); });
    runner.request(r);
    QVERIFY(runner.busy());
    QVERIFY(runner.waitForIdle());
    QVERIFY(got);
    QCOMPARE(got->csv(), a.csv());
}

void TestStyleMapJob::sameFoldersKeepTheRunningLibrary()
{
    StyleMapRunner runner;
    std::vector<std::pair<int, std::shared_ptr<const StyleMapData>>> delivered;
    connect(&runner, &StyleMapRunner::finished, this,
        [&](int generation, std::shared_ptr<const StyleMapData> map) { delivered.emplace_back(generation, map); });
    bool tsneRunning = false;
    int second = 0;
    StyleMapRequest r;
    r.inputs = { m_lib };
    connect(&runner, &StyleMapRunner::progress, this, [&](int generation, int stage, int, int) {
        if (generation == 1 && stage == 1 && !tsneRunning) { // the first map's t-SNE has begun
            tsneRunning = true;
            StyleMapRequest more = r;
            more.extras.push_back({ "copy of gen_4", m_copy });
            second = runner.request(more);
        }
    });
    QCOMPARE(runner.request(r), 1);
    QVERIFY(QTest::qWaitFor([&] { return tsneRunning && !runner.busy(); }, 300000));
    QCOMPARE(int(delivered.size()), 1);
    QCOMPARE(delivered[0].first, second);
    QCOMPARE(int(delivered[0].second->extras.size()), 1);
    // The library came from the first request's finished work, not from a second computation:
    // the delivered map reports no library time of its own.
    QCOMPARE(delivered[0].second->codeSeconds, 0.0);
    QCOMPARE(delivered[0].second->tsneSeconds, 0.0);
}

void TestStyleMapJob::otherFoldersAndCancelDropTheRunningMap()
{
    StyleMapRunner runner;
    QStringList delivered;
    connect(&runner, &StyleMapRunner::finished, this,
        [&](int, std::shared_ptr<const StyleMapData> map) { delivered << map->inputs.join('|'); });
    runner.request({ { m_lib }, {} });
    runner.request({ { m_other }, {} });
    QVERIFY(runner.waitForIdle());
    QTest::qWait(100);
    QCOMPARE(delivered, QStringList { m_other });
    QCOMPARE(runner.generation(), 2);

    runner.request({ { m_lib }, {} });
    runner.cancel();
    QVERIFY(!runner.busy());
    QTest::qWait(3000); // long enough for the 10 clips' map, had it gone on
    QCOMPARE(delivered, QStringList { m_other });
    // A failure is reported, with the file.
    QString message;
    connect(&runner, &StyleMapRunner::failed, this, [&](int, const QString& m) { message = m; });
    runner.request({ { m_lib + "/nowhere" }, {} });
    QVERIFY(runner.waitForIdle());
    QVERIFY2(message.contains("nowhere") && message.contains("no such file or folder"), qPrintable(message));
}

QTEST_GUILESS_MAIN(TestStyleMapJob)
#include "tst_style_map_job.moc"
