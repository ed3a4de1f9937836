// The style dock's live sliders and interpolation under Xvfb, in a real window with the shipped
// models: dragging the strength slider updates the shown results while it moves, in their viewports
// (same grid, same library rows and colours, the clock where it was), and they equal the full path's
// (StylizeRunner::runNow) for the final strength; interpolation set through the panel (a second
// label, a second prior seed, the mix slider dragged) equals `motionstyle stylize --towards ...
// --mix W` with the same seed.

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

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QProcess>
#include <QSlider>
#include <QTest>
#include <QTimer>

#include <algorithm>
#include <filesystem>
#include <memory>

namespace {

using ms::test::relativeError;

namespace fs = std::filesystem;

// `motionstyle stylize CONTENT ARGS... -o DIR --force`: the files it wrote, by name.
QStringList runCli(const QString& content, const QStringList& args, const QString& dir)
{
    return ms::test::runStylize(MS_CLI, content, args, dir);
}

} // namespace

class TestStudioLive : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void cleanupTestCase();
    void draggedStrengthUpdatesTheShownResults();
    void labelInterpolationEqualsTheCommandLine();
    void priorInterpolationEqualsTheCommandLine();

private:
    ms::widgets::StylePanel* panel() const { return m_window->stylePanel(); }
    ms::session::StylizeRunner* runner() const { return m_window->styling().runner(); }
    QSlider* slider(const char* name) const { return panel()->findChild<QSlider*>(QString::fromLatin1(name)); }
    bool waitIdle()
    {
        return QTest::qWaitFor([&] { return !runner()->busy(); }, 600000);
    }
    // Drags `s` through `values` (slider units) and releases it: every move is a live update.
    void drag(QSlider* s, const std::vector<int>& values)
    {
        s->setSliderDown(true);
        for (int v : values) {
            s->setValue(v);
            QTest::qWait(30); // a hand's pace: the worker is mid-update now and then
        }
    }
    void compareWithCli(const QStringList& cliFiles)
    {
        ms::test::compareWithFiles(m_window->styling().results(), cliFiles);
    }

    fs::path m_dir;
    QString m_content;
    std::unique_ptr<ms::widgets::MainWindow> m_window;
};

void TestStudioLive::initTestCase()
{
    m_dir = ms::test::outputDir("studio_live");
    fs::remove_all(m_dir / "cli");
    m_content = QString::fromStdString((m_dir / "generated_walk_10s.bvh").string());
    QVERIFY(ms::io::writeBvh(ms::model::syntheticBandaiClip(300, 0.01, false, 3), m_content.toStdString()).ok());
    m_window = std::make_unique<ms::widgets::MainWindow>();
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    QVERIFY(QTest::qWaitFor([&] { return runner()->labels().contains("elderly"); }, 300000));
    QVERIFY(slider("styleStrength"));
    QVERIFY(slider("styleTowards"));
}

void TestStudioLive::cleanupTestCase()
{
    m_window.reset();
}

void TestStudioLive::draggedStrengthUpdatesTheShownResults()
{
    QVERIFY(panel()->setLabel("elderly"));
    panel()->setSamples(2);
    panel()->setSeed(4);
    m_window->openFile(m_content);
    QVERIFY(QTest::qWaitFor([&] { return m_window->clipCount() == 1; }, 60000));
    QVERIFY(m_window->styling().setContentRow(0));
    QVERIFY(QTest::qWaitFor([&] { return !runner()->busy() && m_window->styling().results().size() == 2; }, 600000));

    // What stays while the slider moves: the grid, the library rows and colours, the clock.
    ms::session::Document& doc = m_window->document();
    doc.clock().pause();
    doc.clock().seek(2.5);
    const int grid = m_window->sceneView()->gridSize();
    const int rows = m_window->clipCount();
    const int colour = m_window->styling().results()[1].clip.colourIndex;
    const ms::io::Clip* before = m_window->styling().results()[0].clip.clip.get();
    const ms::io::Clip startClip = *before;
    const int liveBefore = m_window->styling().liveUpdatesShown();
    int ticks = 0;
    QTimer tick;
    connect(&tick, &QTimer::timeout, this, [&] { ++ticks; });
    tick.start(10);
    std::vector<int> gridSeen, rowsSeen;
    // After the window's own slot (connected first) has shown each update.
    const auto watch = connect(runner(), &ms::session::StylizeRunner::updated, this, [&] {
        gridSeen.push_back(m_window->sceneView()->gridSize());
        rowsSeen.push_back(m_window->clipCount());
    });

    QSlider* strength = slider("styleStrength");
    drag(strength, { 95, 85, 75, 65, 55, 45, 35 });
    // Shown while still dragging: the newest value's update arrives last.
    QVERIFY(waitIdle());
    QTest::qWait(20);
    disconnect(watch);
    QVERIFY(strength->isSliderDown());
    QVERIFY2(m_window->styling().liveUpdatesShown() >= liveBefore + 1, "no live update was shown while dragging");
    QVERIFY(m_window->styling().results()[0].clip.clip.get() != before);
    QVERIFY(relativeError(*m_window->styling().results()[0].clip.clip, startClip) > 1e-3); // the motion changed
    for (int g : gridSeen)
        QCOMPARE(g, grid);
    for (int r : rowsSeen)
        QCOMPARE(r, rows);
    QCOMPARE(m_window->styling().results()[1].clip.colourIndex, colour);
    QCOMPARE(doc.clock().time(), 2.5);
    QVERIFY(ticks > 0); // the GUI thread ran meanwhile

    // The shown results are the full path's for the final strength.
    ms::session::StylizeRequest r;
    r.contentPath = m_content;
    r.label = "elderly";
    r.samples = 2;
    r.seed = 4;
    r.strength = 0.35;
    auto now = ms::session::StylizeRunner::runNow(r);
    QVERIFY(now.ok());
    QCOMPARE(m_window->styling().results().size(), now->size());
    for (std::size_t i = 0; i < now->size(); ++i) {
        const double e = relativeError(*m_window->styling().results()[i].clip.clip, *(*now)[i].clip.clip);
        QVERIFY2(e <= 1e-5, qPrintable(QStringLiteral("live sample %1: %2 of the height").arg(i).arg(e)));
        QCOMPARE(m_window->styling().results()[i].fileStem, (*now)[i].fileStem);
    }

    // The release restyles on the full path, in place again.
    const ms::io::Clip* live = m_window->styling().results()[0].clip.clip.get();
    const int started = runner()->generation();
    strength->setSliderDown(false);
    QVERIFY(runner()->generation() > started);
    QVERIFY(waitIdle());
    QVERIFY(m_window->styling().results()[0].clip.clip.get() != live);
    QCOMPARE(m_window->sceneView()->gridSize(), grid);
    QCOMPARE(m_window->clipCount(), rows);
    QCOMPARE(m_window->styling().results()[1].clip.colourIndex, colour);
    QCOMPARE(doc.clock().time(), 2.5);
    for (std::size_t i = 0; i < now->size(); ++i)
        QVERIFY(relativeError(*m_window->styling().results()[i].clip.clip, *(*now)[i].clip.clip) <= 1e-6);
    panel()->setStrength(1.0);
    QVERIFY(waitIdle());
}

void TestStudioLive::labelInterpolationEqualsTheCommandLine()
{
    const QStringList cli = runCli(m_content,
        { "--label", "elderly", "--towards", "label:youthful", "--mix", "0.3", "--samples", "2", "--seed", "4" },
        QString::fromStdString((m_dir / "cli" / "label").string()));
    QCOMPARE(cli.size(), 2);
    QVERIFY(QFileInfo(cli[0]).fileName().contains("to-label-youthful-30"));
    QCOMPARE(panel()->strength(), 1.0);
    QVERIFY(panel()->setTowardsLabel("youthful"));
    panel()->setInterpolate(true);
    QVERIFY(waitIdle());
    drag(slider("styleTowards"), { 60, 45, 30 });
    QVERIFY(waitIdle());
    slider("styleTowards")->setSliderDown(false);
    QVERIFY(waitIdle());
    QCOMPARE(panel()->towardsWeight(), 0.3);
    compareWithCli(cli);
    // For a look at the dock (not compared): the interpolation rows of a label source.
    panel()->grab().save(QString::fromStdString((m_dir / "style_panel_label.png").string()));
    m_window->grab().save(QString::fromStdString((m_dir / "window_label.png").string()));
}

void TestStudioLive::priorInterpolationEqualsTheCommandLine()
{
    const QStringList cli = runCli(m_content,
        { "--prior", "--towards", "prior", "--towards-seed", "9", "--mix", "0.6", "--samples", "2", "--seed", "4" },
        QString::fromStdString((m_dir / "cli" / "prior").string()));
    QCOMPARE(cli.size(), 2);
    panel()->setTowardsSeed(9);
    panel()->setSource(ms::widgets::StylePanel::Source::Prior);
    QVERIFY(waitIdle());
    QVERIFY(panel()->interpolate());
    drag(slider("styleTowards"), { 40, 50, 60 });
    slider("styleTowards")->setSliderDown(false);
    QVERIFY(waitIdle());
    QCOMPARE(panel()->towardsWeight(), 0.6);
    compareWithCli(cli);
    // Another towards seed is another second style.
    const ms::io::Clip mixed = *m_window->styling().results()[0].clip.clip;
    panel()->setTowardsSeed(10);
    QVERIFY(waitIdle());
    QVERIFY(relativeError(*m_window->styling().results()[0].clip.clip, mixed) > 1e-3);
}

int main(int argc, char** argv)
{
    if (!ms::test::prepareGuiTest("studio_live"))
        return ms::test::kNoDisplay;
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MotionStyleTest"));
    QApplication::setApplicationName(QStringLiteral("tst_studio_live"));
    TestStudioLive test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "tst_studio_live.moc"
