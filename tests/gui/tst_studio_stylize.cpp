// The style dock under Xvfb, in a real window with the shipped models: a content clip dropped on the
// content slot restyles right away off the GUI thread, and the results equal what `motionstyle
// stylize` writes for the same file, seed and options; a new seed supersedes the running job; the GUI
// thread keeps ticking meanwhile; export writes the CLI's names and asks before overwriting.

#include "gui/gui_test_main.h"
#include "gui/studio_test_utils.h"
#include "io/bvh.h"
#include "io/clip_file.h"
#include "io/kinematics.h"
#include "model/synthetic_clip.h"
#include "render/scene_view.h"
#include "test_utils.h"
#include "widgets/main_window.h"
#include "widgets/session/stylize_job.h"
#include "widgets/style_panel.h"

#include <QAbstractButton>
#include <QApplication>
#include <QDir>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QMessageBox>
#include <QMimeData>
#include <QProcess>
#include <QTest>
#include <QTimer>
#include <QUrl>

#include <algorithm>
#include <filesystem>
#include <memory>

namespace {

using ms::test::dropOn;
using ms::test::relativeError;

namespace fs = std::filesystem;

// `motionstyle stylize CONTENT --label elderly --samples N --seed S -o DIR`: the files it wrote.
QStringList runCli(const QString& content, int samples, int seed, const QString& dir)
{
    return ms::test::runStylize(MS_CLI, content,
        { "--label", "elderly", "--samples", QString::number(samples), "--seed", QString::number(seed) }, dir);
}

} // namespace

class TestStudioStylize : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void cleanupTestCase();
    void droppedContentMatchesTheCommandLine();
    void newSeedSupersedesTheRunningJob();
    void exportWritesTheCommandLinesFiles();
    void tenSecondClipTiming();
    void referenceDraggedFromTheLibrary();
    void commandLineStartRestyles();

private:
    ms::widgets::StylePanel* panel() const { return m_window->stylePanel(); }
    ms::session::StylizeRunner* runner() const { return m_window->styling().runner(); }
    bool waitForResults(int samples, unsigned long long seed)
    {
        return QTest::qWaitFor(
            [&] {
                const auto& r = m_window->styling().results();
                return !runner()->busy() && int(r.size()) == samples && r.front().seed == seed;
            },
            600000);
    }
    void compareWithCli(const QStringList& cliFiles)
    {
        ms::test::compareWithFiles(m_window->styling().results(), cliFiles);
    }

    fs::path m_dir;
    QString m_content, m_long;
    QStringList m_cli5, m_cli7;
    std::unique_ptr<ms::widgets::MainWindow> m_window;
};

void TestStudioStylize::initTestCase()
{
    m_dir = ms::test::outputDir("studio_stylize");
    fs::remove_all(m_dir / "cli5");
    fs::remove_all(m_dir / "cli7");
    fs::remove_all(m_dir / "export");
    m_content = QString::fromStdString((m_dir / "generated_walk.bvh").string());
    m_long = QString::fromStdString((m_dir / "generated_walk_10s.bvh").string());
    QVERIFY(ms::io::writeBvh(ms::model::syntheticBandaiClip(90), m_content.toStdString()).ok());
    QVERIFY(ms::io::writeBvh(ms::model::syntheticBandaiClip(300, 0.01, false, 11), m_long.toStdString()).ok());
    m_cli5 = runCli(m_content, 2, 5, QString::fromStdString((m_dir / "cli5").string()));
    m_cli7 = runCli(m_content, 2, 7, QString::fromStdString((m_dir / "cli7").string()));
    QCOMPARE(m_cli5.size(), 2);
    QCOMPARE(m_cli7.size(), 2);

    m_window = std::make_unique<ms::widgets::MainWindow>();
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    // The labels arrive from the worker thread once the supervised model is loaded.
    QVERIFY(QTest::qWaitFor([&] { return runner()->labels().contains("elderly"); }, 300000));
}

void TestStudioStylize::cleanupTestCase()
{
    m_window.reset();
}

void TestStudioStylize::droppedContentMatchesTheCommandLine()
{
    QVERIFY(panel()->setLabel("elderly"));
    panel()->setSamples(2);
    panel()->setSeed(5);
    QVERIFY(dropOn(*panel()->contentSlot(), m_content));
    QVERIFY(panel()->isBusy() || m_window->pendingLoads() > 0 || runner()->busy());
    QVERIFY(waitForResults(2, 5));
    QVERIFY(!panel()->isBusy());
    QCOMPARE(m_window->styling().contentPath(), m_content);
    compareWithCli(m_cli5);
    // The grid: the content in viewport 1, the samples beside it, each named by style and seed.
    QCOMPARE(m_window->sceneView()->gridSize(), 3);
    QCOMPARE(m_window->sceneView()->cellClipCount(0), 1);
    QCOMPARE(m_window->sceneView()->cellClipCount(1), 1);
    QCOMPARE(m_window->sceneView()->cellClipCount(2), 1);
    QCOMPARE(m_window->styling().results()[1].clip.path,
        QString::fromUtf8("generated_walk \u00b7 label elderly \u00b7 seed 6"));
    QCOMPARE(m_window->styling().results()[0].clip.clip->sourcePath.filename().string(),
        std::string("generated_walk \u00b7 label elderly \u00b7 seed 5"));
}

void TestStudioStylize::newSeedSupersedesTheRunningJob()
{
    QVERIFY(!m_window->styling().results().empty());
    int finished = 0;
    unsigned long long finishedSeed = 0;
    const auto c1 = connect(runner(), &ms::session::StylizeRunner::finished, this,
        [&](int, const std::vector<ms::session::StylizeResult>& r, double) {
            ++finished;
            finishedSeed = r.front().seed;
        });
    // Seed 7 arrives once the seed-6 job has started on the worker: whether it is still running or
    // has just finished, its results must never be shown.
    panel()->setSeed(6);
    const int six = runner()->generation();
    bool sixStarted = false;
    const auto c2 = connect(runner(), &ms::session::StylizeRunner::jobStarted, this, [&](int generation) {
        if (generation == six) {
            sixStarted = true;
            panel()->setSeed(7);
        }
    });
    QVERIFY(runner()->busy());
    QVERIFY(panel()->isBusy());
    QVERIFY(waitForResults(2, 7));
    disconnect(c1);
    disconnect(c2);
    QVERIFY(sixStarted);
    QCOMPARE(finished, 1); // seed 6 was superseded: never shown
    QCOMPARE(finishedSeed, 7ULL);
    compareWithCli(m_cli7);
}

void TestStudioStylize::exportWritesTheCommandLinesFiles()
{
    QVERIFY(waitForResults(2, 7));
    const QString dir = QString::fromStdString((m_dir / "export").string());
    QVERIFY(m_window->styling().exportResults(dir));
    QStringList written = QDir(dir).entryList({ "*.bvh" }, QDir::Files, QDir::Name);
    QStringList cliNames;
    for (const QString& f : m_cli7)
        cliNames << QFileInfo(f).fileName();
    QCOMPARE(written, cliNames);
    for (int i = 0; i < written.size(); ++i) {
        auto exported = ms::io::readClip((dir + "/" + written[i]).toStdString());
        auto cli = ms::io::readClip(m_cli7[i].toStdString());
        QVERIFY(exported.ok() && cli.ok());
        QCOMPARE(exported->skeleton.joints.size(), cli->skeleton.joints.size());
        QVERIFY(relativeError(*exported, *cli) <= 1e-4);
    }
    // Again: the files exist, so it asks; Cancel writes nothing, Yes overwrites.
    const auto answer = [](QMessageBox::StandardButton button) {
        QTimer::singleShot(0, [button] {
            for (QWidget* w : QApplication::topLevelWidgets())
                if (auto* box = qobject_cast<QMessageBox*>(w); box && box->objectName() == "overwriteResultsQuestion")
                    box->button(button)->click();
        });
    };
    const auto before = fs::last_write_time(m_dir / "export" / written[0].toStdString());
    answer(QMessageBox::Cancel);
    QVERIFY(!m_window->styling().exportResults(dir));
    QVERIFY(fs::last_write_time(m_dir / "export" / written[0].toStdString()) == before);
    answer(QMessageBox::Yes);
    QVERIFY(m_window->styling().exportResults(dir));
}

void TestStudioStylize::tenSecondClipTiming()
{
    panel()->setSamples(4);
    QVERIFY(dropOn(*panel()->contentSlot(), m_long));
    QVERIFY(QTest::qWaitFor([&] { return m_window->styling().contentPath() == m_long; }, 60000));
    QVERIFY(waitForResults(4, 7));
    QCOMPARE(m_window->styling().results().front().clip.clip->frameCount, 300);
    QCOMPARE(m_window->sceneView()->gridSize(), 5);
    // The GUI thread keeps ticking while the jobs run.
    QTimer ticker;
    QElapsedTimer sinceTick;
    qint64 worstGap = 0;
    int ticksWhileBusy = 0;
    connect(&ticker, &QTimer::timeout, this, [&] {
        if (runner()->busy()) {
            worstGap = std::max(worstGap, sinceTick.elapsed());
            ++ticksWhileBusy;
        }
        sinceTick.restart();
    });
    sinceTick.start();
    ticker.start(10);
    for (int seed : { 20, 30, 40 }) {
        // Let the grid repaint first (Mesa draws 5 viewports in about 0.2 s on the GUI thread): the
        // ticks below measure the event loop while only the job runs.
        QTest::qWait(500);
        panel()->setSeed(seed);
        QVERIFY(waitForResults(4, (unsigned long long)seed));
        qInfo("10 s clip, 4 samples, label elderly: seed change to results shown in %.2f s",
            m_window->styling().lastRestyleSeconds());
    }
    ticker.stop();
    qInfo("GUI thread while restyling: %d ticks of 10 ms, longest gap %lld ms", ticksWhileBusy, worstGap);
    // A job run on the GUI thread would block the event loop for the whole job: no tick while busy.
    // How long the longest stall is depends on the machine's load (a timing, not a behaviour), so it
    // is reported, not asserted.
    QVERIFY(ticksWhileBusy >= 5);
}

void TestStudioStylize::referenceDraggedFromTheLibrary()
{
    const QString reference = QString::fromStdString((m_dir / "generated_reference.bvh").string());
    QVERIFY(ms::io::writeBvh(ms::model::syntheticBandaiClip(64, 0.02, false, 3), reference.toStdString()).ok());
    const int before = m_window->clipCount();
    m_window->openFile(reference);
    QVERIFY(QTest::qWaitFor([&] { return m_window->clipCount() == before + 1; }, 60000));
    const int row = before; // appended
    QCOMPARE(m_window->document().library().at(row).path, reference);
    // What dragging the row from the library dock sends.
    QMimeData mime;
    mime.setData(QString::fromLatin1(ms::session::ClipLibrary::kMimeType), QByteArray::number(row));
    QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(panel()->referenceSlot(), &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent drop(QPointF(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(panel()->referenceSlot(), &drop);
    QCOMPARE(panel()->source(), ms::widgets::StylePanel::Source::Reference);
    QCOMPARE(panel()->references(), QStringList { reference });
    QVERIFY(QTest::qWaitFor(
        [&] {
            return !runner()->busy() && !m_window->styling().results().empty()
                && m_window->styling().results().front().style.startsWith("reference");
        },
        600000));
    const auto& results = m_window->styling().results();
    QCOMPARE(int(results.size()), panel()->samples());
    QCOMPARE(results.front().fileStem, QString("generated_walk_10s_ref-generated_reference_s40"));
    // The same as the command line's work on the same request.
    ms::session::StylizeRequest r;
    r.contentPath = m_long;
    r.source = ms::session::StylizeRequest::Source::Reference;
    r.references = { reference };
    r.samples = panel()->samples();
    r.seed = 40;
    auto now = ms::session::StylizeRunner::runNow(r);
    QVERIFY(now.ok());
    for (std::size_t i = 0; i < results.size(); ++i)
        QVERIFY(relativeError(*results[i].clip.clip, *(*now)[i].clip.clip) <= 1e-6);
}

// What `motionstyle-studio --content CLIP --label elderly --samples 2 --seed 5` does in a window.
void TestStudioStylize::commandLineStartRestyles()
{
    ms::widgets::MainWindow window;
    ms::widgets::StyleController::Start start;
    start.content = m_content;
    start.label = "elderly";
    start.samples = 2;
    start.seed = 5;
    window.startStyling(start);
    window.show();
    QVERIFY(QTest::qWaitFor(
        [&] {
            const auto& r = window.styling().results();
            return !window.styling().runner()->busy() && r.size() == 2 && r.front().seed == 5;
        },
        600000));
    QCOMPARE(window.stylePanel()->label(), QString("elderly"));
    for (int i = 0; i < 2; ++i) {
        auto cli = ms::io::readClip(m_cli5[i].toStdString());
        QVERIFY(cli.ok());
        QVERIFY(relativeError(*window.styling().results()[std::size_t(i)].clip.clip, *cli) <= 1e-4);
    }
}

int main(int argc, char** argv)
{
    if (!ms::test::prepareGuiTest("studio_stylize"))
        return ms::test::kNoDisplay;
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MotionStyleTest"));
    QApplication::setApplicationName(QStringLiteral("tst_studio_stylize"));
    TestStudioStylize test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "tst_studio_stylize.moc"
