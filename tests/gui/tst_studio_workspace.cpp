// The studio's workspace under Xvfb with the shipped models: undo/redo puts back the style dock and
// the results; a saved project reopens in a fresh window with the same state and the same results; a
// crash's autosave (a child process that exits without cleaning up) is offered at start and restores;
// a favourite stays through a label change; re-roll runs one sample again; a result sent to the
// content slot becomes the content; a re-rolled reference sample 0 draws from the spread instead of
// giving the mean. Results are checked against StylizeRunner::runNow, the command
// line's work, run here on its own.

#include "gui/gui_test_main.h"
#include "gui/studio_test_utils.h"
#include "io/bvh.h"
#include "io/clip_file.h"
#include "io/kinematics.h"
#include "model/synthetic_clip.h"
#include "render/scene_view.h"
#include "session/crash_with_autosave.h"
#include "test_utils.h"
#include "widgets/main_window.h"
#include "widgets/results_panel.h"
#include "widgets/session/stylize_job.h"
#include "widgets/session/workspace.h"
#include "widgets/style_panel.h"

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QProcess>
#include <QTest>
#include <QTimer>
#include <QToolButton>
#include <QUrl>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>

namespace {

using ms::test::dropOn;
using ms::test::relativeError;

namespace fs = std::filesystem;
using ms::session::ResultRef;
using ms::session::StylizeRequest;
using ms::session::StylizeResult;
using ms::session::WorkspaceState;

// What the command line's code gives for one label request, run apart from the studio.
std::vector<StylizeResult> reference(
    const QString& content, const QString& label, unsigned long long seed, int samples, bool sampleAll = false)
{
    StylizeRequest r;
    r.contentPath = content;
    r.source = StylizeRequest::Source::Label;
    r.label = label;
    r.samples = samples;
    r.seed = seed;
    r.sampleAll = sampleAll;
    auto now = ms::session::StylizeRunner::runNow(r);
    return now ? *now : std::vector<StylizeResult> {};
}

// The same for a reference style: sample 0 is the mean code unless sampleAll draws it.
std::vector<StylizeResult> referenceStyled(
    const QString& content, const QString& clip, unsigned long long seed, int samples, bool sampleAll)
{
    StylizeRequest r;
    r.contentPath = content;
    r.source = StylizeRequest::Source::Reference;
    r.references = { clip };
    r.samples = samples;
    r.seed = seed;
    r.sampleAll = sampleAll;
    auto now = ms::session::StylizeRunner::runNow(r);
    return now ? *now : std::vector<StylizeResult> {};
}

// Clicks `button` of the message box named `name` as soon as it shows.
void answerBox(const QString& name, QMessageBox::StandardButton button)
{
    auto* timer = new QTimer;
    timer->setInterval(20);
    QObject::connect(timer, &QTimer::timeout, [timer, name, button] {
        for (QWidget* w : QApplication::topLevelWidgets())
            if (auto* box = qobject_cast<QMessageBox*>(w); box && box->objectName() == name && box->isVisible()) {
                box->button(button)->click();
                timer->deleteLater();
                return;
            }
    });
    timer->start();
}

} // namespace

class TestStudioWorkspace : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void cleanupTestCase();
    void undoRedoRestoresThePanelAndTheResults();
    void favouriteSurvivesALabelChange();
    void rerollChangesOnlyThatSample();
    void resultSentToTheContentSlot();
    void projectReopensInAFreshWindow();
    void staleAutosaveIsOfferedAndRestores();
    void declinedAutosaveIsDiscarded();
    void rerolledReferenceMeanDrawsFromTheSpread();
    void closingWithUnsavedChangesAsks();
    void viewportMenuKeepsAFavourite();

private:
    ms::widgets::StylePanel* panel() const { return m_window->stylePanel(); }
    const WorkspaceState& state() const { return m_window->styling().workspace()->state(); }
    static QStringList seedsOf(const std::vector<StylizeResult>& results)
    {
        QStringList out;
        for (const StylizeResult& r : results)
            out << QString::number(r.seed);
        return out;
    }
    QToolButton* button(const QString& name) const { return m_window->resultsPanel()->findChild<QToolButton*>(name); }
    void trigger(const char* action)
    {
        QAction* a = m_window->findChild<QAction*>(QString::fromLatin1(action));
        QVERIFY(a);
        QVERIFY(a->isEnabled());
        a->trigger();
    }

    fs::path m_dir;
    QString m_content, m_other; // the content clip; a label other than elderly
    std::unique_ptr<ms::widgets::MainWindow> m_window;
};

void TestStudioWorkspace::initTestCase()
{
    m_dir = ms::test::outputDir("studio_workspace");
    fs::remove_all(m_dir / "project");
    fs::create_directories(m_dir / "project");
    m_content = QString::fromStdString((m_dir / "project" / "walk.bvh").string());
    QVERIFY(ms::io::writeBvh(ms::model::syntheticBandaiClip(90), m_content.toStdString()).ok());
    m_window = std::make_unique<ms::widgets::MainWindow>();
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    QVERIFY(QTest::qWaitFor([&] { return m_window->styling().runner()->labels().contains("elderly"); }, 300000));
    for (const QString& l : m_window->styling().runner()->labels())
        if (l != "elderly" && m_other.isEmpty())
            m_other = l;
    QVERIFY(!m_other.isEmpty());
}

void TestStudioWorkspace::cleanupTestCase()
{
    m_window.reset();
}

void TestStudioWorkspace::undoRedoRestoresThePanelAndTheResults()
{
    QVERIFY(panel()->setLabel("elderly"));
    panel()->setSamples(2);
    panel()->setSeed(5);
    QVERIFY(dropOn(*panel()->contentSlot(), m_content));
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(seedsOf(m_window->styling().results()), QStringList({ "5", "6" }));
    const std::vector<StylizeResult> elderly5 = m_window->styling().results();
    QVERIFY(m_window->isWindowModified());
    QVERIFY(m_window->windowTitle().startsWith("Untitled"));

    const int steps = m_window->styling().workspace()->undoCount();
    QVERIFY(panel()->setLabel(m_other));
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(m_window->styling().results()[0].style, "label " + m_other);
    panel()->setSeed(9);
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(seedsOf(m_window->styling().results()), QStringList({ "9", "10" }));
    const std::vector<StylizeResult> other9 = m_window->styling().results();
    QCOMPARE(m_window->styling().workspace()->undoCount(), steps + 2); // label, seed: a step each

    // Undo: the seed goes back, the label stays; the results are the ones shown before.
    QAction* undo = m_window->findChild<QAction*>("undoAction");
    QCOMPARE(undo->shortcut(), QKeySequence(QKeySequence::Undo));
    trigger("undoAction");
    QCOMPARE(panel()->seed(), 5);
    QCOMPARE(panel()->label(), m_other);
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(seedsOf(m_window->styling().results()), QStringList({ "5", "6" }));
    QCOMPARE(m_window->styling().results()[0].style, "label " + m_other);
    trigger("undoAction");
    QCOMPARE(panel()->label(), QString("elderly"));
    QCOMPARE(panel()->seed(), 5);
    QVERIFY(ms::test::waitIdle(*m_window));
    // Elderly seed 5 again, as the command line's code computes it.
    const std::vector<StylizeResult> expected = reference(m_content, "elderly", 5, 2);
    QCOMPARE(int(expected.size()), 2);
    for (std::size_t i = 0; i < 2; ++i) {
        QCOMPARE(m_window->styling().results()[i].clip.path, elderly5[i].clip.path);
        QVERIFY(relativeError(*m_window->styling().results()[i].clip.clip, *expected[i].clip.clip) <= 1e-6);
    }
    // Redo twice: the other label at seed 9.
    trigger("redoAction");
    trigger("redoAction");
    QCOMPARE(panel()->label(), m_other);
    QCOMPARE(panel()->seed(), 9);
    QVERIFY(ms::test::waitIdle(*m_window));
    QVERIFY(!m_window->findChild<QAction*>("redoAction")->isEnabled());
    for (std::size_t i = 0; i < 2; ++i)
        QVERIFY(relativeError(*m_window->styling().results()[i].clip.clip, *other9[i].clip.clip) <= 1e-9);
    // Back to elderly seed 5 for the next tests (undo restores the dock, not a new step).
    trigger("undoAction");
    trigger("undoAction");
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(panel()->label(), QString("elderly"));
}

void TestStudioWorkspace::favouriteSurvivesALabelChange()
{
    QVERIFY(ms::test::waitIdle(*m_window));
    const std::shared_ptr<const ms::io::Clip> sample1 = m_window->styling().results()[1].clip.clip;
    QToolButton* star = button("favouriteButton_s1");
    QVERIFY(star);
    QVERIFY(!star->isChecked());
    star->click();
    QCOMPARE(int(state().favourites.size()), 1);
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(int(m_window->styling().favouriteResults().size()), 1);
    // The grid: content, 2 samples, the favourite labelled with its style and seed.
    QCOMPARE(m_window->sceneView()->gridSize(), 4);
    const StylizeResult& fav = m_window->styling().favouriteResults()[0];
    QCOMPARE(QString::fromStdString(fav.clip.clip->sourcePath.filename().string()),
        QString::fromUtf8("\u2605 walk \u00b7 label elderly \u00b7 seed 6"));
    QVERIFY(relativeError(*fav.clip.clip, *sample1) <= 1e-9);
    QVERIFY(button("favouriteButton_s1")->isChecked());
    QVERIFY(button("favouriteButton_f0"));

    // Another label: the samples change, the favourite stays and is not computed again.
    QVERIFY(panel()->setLabel(m_other));
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(m_window->styling().results()[1].style, "label " + m_other);
    QCOMPARE(int(m_window->styling().favouriteResults().size()), 1);
    QCOMPARE(m_window->styling().favouriteResults()[0].style, QString("label elderly"));
    QVERIFY(relativeError(*m_window->styling().favouriteResults()[0].clip.clip, *sample1) <= 1e-9);
    QVERIFY(!button("favouriteButton_s1")->isChecked()); // this sample is not the favourite
    QCOMPARE(m_window->sceneView()->gridSize(), 4);
    QCOMPARE(m_window->sceneView()->cellClipCount(3), 1);
    // For a look: the window with the grid and the Results dock (its new rows show once the events
    // are through).
    QTest::qWait(100);
    m_window->grab().save(QString::fromStdString((m_dir / "window_with_favourite.png").string()));
    QVERIFY(panel()->setLabel("elderly"));
    QVERIFY(ms::test::waitIdle(*m_window));
}

void TestStudioWorkspace::rerollChangesOnlyThatSample()
{
    QVERIFY(ms::test::waitIdle(*m_window));
    const std::vector<StylizeResult> before = m_window->styling().results();
    QCOMPARE(seedsOf(before), QStringList({ "5", "6" }));
    int requests = 0, samples = 0;
    const auto c
        = connect(m_window->styling().runner(), &ms::session::StylizeRunner::jobStarted, this, [&] { ++requests; });
    const auto d = connect(m_window->styling().runner(), &ms::session::StylizeRunner::finished, this,
        [&](int, const std::vector<StylizeResult>& r, double) { samples += int(r.size()); });
    button("rerollButton_s0")->click();
    QVERIFY(ms::test::waitIdle(*m_window));
    disconnect(c);
    disconnect(d);
    QCOMPARE(requests, 1);
    QCOMPARE(samples, 1); // only that sample ran
    qInfo("re-roll of one of 2 samples (3 s clip): results shown in %.3f s", m_window->styling().lastRestyleSeconds());
    const std::vector<StylizeResult>& after = m_window->styling().results();
    const unsigned long long fresh = after[0].seed;
    QVERIFY(fresh != 5 && fresh != 6);
    QCOMPARE(state().seeds[0], fresh);
    QVERIFY(after[1].clip.clip == before[1].clip.clip); // untouched: the same object
    QVERIFY(relativeError(*after[0].clip.clip, *before[0].clip.clip) > 1e-3);
    QCOMPARE(after[0].clip.path, QString::fromUtf8("walk \u00b7 label elderly \u00b7 seed %1").arg(fresh));
    const std::vector<StylizeResult> expected = reference(m_content, "elderly", fresh, 1);
    QCOMPARE(int(expected.size()), 1);
    QVERIFY(relativeError(*after[0].clip.clip, *expected[0].clip.clip) <= 1e-6);
    // Undo gives the old seed back, at once.
    trigger("undoAction");
    QVERIFY(ms::test::waitIdle(*m_window));
    QVERIFY(m_window->styling().results()[0].clip.clip == before[0].clip.clip);
    qInfo("undo of the re-roll (kept results): shown in %.3f s", m_window->styling().lastRestyleSeconds());
    trigger("redoAction");
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(m_window->styling().results()[0].seed, fresh);
}

void TestStudioWorkspace::resultSentToTheContentSlot()
{
    QVERIFY(ms::test::waitIdle(*m_window));
    const StylizeResult sent = m_window->styling().results()[1];
    button("useAsContentButton_s1")->click();
    QVERIFY(QTest::qWaitFor([&] { return m_window->styling().contentPath() != m_content; }, 60000));
    QVERIFY(ms::test::waitIdle(*m_window));
    // Written into the scratch folder (there is no project yet), read back as the content.
    const QString content = m_window->styling().contentPath();
    QCOMPARE(state().content, content);
    QCOMPARE(QFileInfo(content).absolutePath(), m_window->styling().workspace()->clipsFolder());
    QCOMPARE(QFileInfo(content).fileName(), sent.fileStem + sent.extension);
    auto onDisk = ms::io::readClip(content.toStdString());
    QVERIFY(onDisk.ok());
    QVERIFY(relativeError(*onDisk, *sent.clip.clip) <= 1e-4);
    QCOMPARE(m_window->stylePanel()->contentSlot()->text(), QFileInfo(content).fileName());
    QVERIFY(m_window->styling().results()[0].clip.path.startsWith(
        sent.fileStem + QString::fromUtf8(" \u00b7 label elderly")));
    // The sample results restyle the new content.
    const std::vector<StylizeResult> expected = reference(content, "elderly", state().seeds[1], 1);
    QVERIFY(relativeError(*m_window->styling().results()[1].clip.clip, *expected[0].clip.clip) <= 1e-6);
    // Undo: the first content again.
    trigger("undoAction");
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(m_window->styling().contentPath(), m_content);
    trigger("redoAction");
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(m_window->styling().contentPath(), content);
}

void TestStudioWorkspace::projectReopensInAFreshWindow()
{
    QVERIFY(ms::test::waitIdle(*m_window));
    // Undone to the first content with the re-rolled sample and the favourite.
    trigger("undoAction");
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(m_window->styling().contentPath(), m_content);
    QVERIFY(state().seeds[0] != 5);
    QCOMPARE(int(state().favourites.size()), 1);
    const QString project = QString::fromStdString((m_dir / "project" / "study.msproj").string());
    QVERIFY(m_window->saveProject(project));
    QVERIFY(!m_window->isWindowModified());
    QVERIFY(m_window->windowTitle().startsWith("study"));
    const WorkspaceState saved = state();
    const std::vector<StylizeResult> samples = m_window->styling().results(),
                                     favourites = m_window->styling().favouriteResults();

    ms::widgets::MainWindow fresh;
    fresh.show();
    QVERIFY(QTest::qWaitForWindowExposed(&fresh));
    QVERIFY(fresh.openProject(project));
    QVERIFY(ms::test::waitIdle(fresh));
    QVERIFY(fresh.styling().workspace()->state() == saved);
    QCOMPARE(fresh.styling().contentPath(), m_content);
    QTRY_COMPARE_WITH_TIMEOUT(fresh.stylePanel()->label(), QString("elderly"), 120000); // once the labels are in
    QCOMPARE(fresh.stylePanel()->seed(), 5);
    QCOMPARE(fresh.stylePanel()->samples(), 2);
    QVERIFY(!fresh.isWindowModified());
    QVERIFY(!fresh.styling().workspace()->canUndo());
    QCOMPARE(int(fresh.styling().results().size()), int(samples.size()));
    QCOMPARE(int(fresh.styling().favouriteResults().size()), 1);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        QCOMPARE(fresh.styling().results()[i].clip.path, samples[i].clip.path);
        QVERIFY(relativeError(*fresh.styling().results()[i].clip.clip, *samples[i].clip.clip) <= 1e-6);
    }
    QVERIFY(relativeError(*fresh.styling().favouriteResults()[0].clip.clip, *favourites[0].clip.clip) <= 1e-6);

    // The sent-to-content clip, saved with the project, reopens from beside it.
    trigger("redoAction");
    QVERIFY(ms::test::waitIdle(*m_window));
    QVERIFY(m_window->saveProject(project));
    const QString moved = state().content;
    QCOMPARE(QFileInfo(moved).absolutePath(), QString::fromStdString((m_dir / "project" / "study_clips").string()));
    QVERIFY(QFileInfo::exists(moved));
    ms::widgets::MainWindow third;
    third.show();
    QVERIFY(third.openProject(project));
    QVERIFY(ms::test::waitIdle(third));
    QCOMPARE(third.styling().contentPath(), moved);
    for (std::size_t i = 0; i < m_window->styling().results().size(); ++i)
        QVERIFY(relativeError(*third.styling().results()[i].clip.clip, *m_window->styling().results()[i].clip.clip)
            <= 1e-6);

    // A malformed project: refused with file:line, the window keeps its workspace.
    const QString bad = QString::fromStdString((m_dir / "project" / "bad.msproj").string());
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(
        "{\n  \"format\": \"motionstyle-project\",\n  \"version\": 1,\n  \"style\": {\"source\": \"sideways\"}\n}\n");
    f.close();
    QVERIFY(!third.openProject(bad));
    QVERIFY2(third.lastError().startsWith(bad + ":4:"), qPrintable(third.lastError()));
    QCOMPARE(third.styling().contentPath(), moved);
}

void TestStudioWorkspace::staleAutosaveIsOfferedAndRestores()
{
    // A workspace a crashed studio left: seed 3, two samples, a favourite of the other label.
    WorkspaceState s;
    s.content = m_content;
    s.style.label = "elderly";
    s.style.samples = 2;
    s.style.seed = 3;
    ms::session::resetSeeds(s);
    ms::session::Favourite f;
    f.style.label = m_other;
    f.style.samples = 1;
    f.style.seed = 11;
    f.seed = 11;
    s.favourites.push_back(f);
    const QString crashed = QString::fromStdString((m_dir / "crashed.msproj").string());
    QVERIFY(ms::session::writeProject(s, crashed).ok());
    QProcess child;
    child.start(QCoreApplication::applicationFilePath(), { "--crash-with-autosave", crashed });
    QVERIFY(child.waitForFinished(60000));
    QCOMPARE(child.exitCode(), 0);
    QCOMPARE(int(ms::session::Workspace::leftoverAutosaves().size()), 1);

    answerBox("restoreAutosaveQuestion", QMessageBox::Yes);
    ms::widgets::MainWindow restored;
    restored.show();
    QVERIFY(QTest::qWaitFor([&] { return restored.styling().workspace()->state().content == m_content; }, 60000));
    QVERIFY(ms::test::waitIdle(restored));
    QVERIFY(restored.styling().workspace()->state() == s);
    QCOMPARE(restored.stylePanel()->seed(), 3);
    QCOMPARE(seedsOf(restored.styling().results()), QStringList({ "3", "4" }));
    QVERIFY(restored.isWindowModified()); // not saved anywhere yet
    const std::vector<StylizeResult> expected = reference(m_content, m_other, 11, 1);
    QVERIFY(relativeError(*restored.styling().favouriteResults()[0].clip.clip, *expected[0].clip.clip) <= 1e-6);
    QVERIFY(ms::session::Workspace::leftoverAutosaves().empty());
}

void TestStudioWorkspace::declinedAutosaveIsDiscarded()
{
    WorkspaceState s;
    s.content = m_content;
    s.style.label = "elderly";
    const QString crashed = QString::fromStdString((m_dir / "crashed2.msproj").string());
    QVERIFY(ms::session::writeProject(s, crashed).ok());
    QProcess child;
    child.start(QCoreApplication::applicationFilePath(), { "--crash-with-autosave", crashed });
    QVERIFY(child.waitForFinished(60000));
    QCOMPARE(int(ms::session::Workspace::leftoverAutosaves().size()), 1);
    answerBox("restoreAutosaveQuestion", QMessageBox::Discard);
    ms::widgets::MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitFor([&] { return ms::session::Workspace::leftoverAutosaves().empty(); }, 30000));
    QVERIFY(window.styling().workspace()->state().content.isEmpty());
    QVERIFY(window.styling().results().empty());
}

void TestStudioWorkspace::rerolledReferenceMeanDrawsFromTheSpread()
{
    const QString clip = QString::fromStdString((m_dir / "project" / "reference.bvh").string());
    QVERIFY(ms::io::writeBvh(ms::model::syntheticBandaiClip(64, 0.02, false, 3), clip.toStdString()).ok());
    ms::widgets::MainWindow window;
    ms::widgets::StyleController::Start start;
    start.content = m_content;
    start.references = { clip };
    start.samples = 2;
    start.seed = 5;
    window.startStyling(start);
    window.show();
    QVERIFY(ms::test::waitIdle(window));
    const std::vector<StylizeResult> mean = referenceStyled(m_content, clip, 5, 2, false);
    QCOMPARE(int(mean.size()), 2);
    QVERIFY(relativeError(*window.styling().results()[0].clip.clip, *mean[0].clip.clip) <= 1e-6); // the mean
    window.styling().rerollSample(0);
    QVERIFY(ms::test::waitIdle(window));
    const unsigned long long fresh = window.styling().results()[0].seed;
    QVERIFY(fresh != 5 && fresh != 6);
    QVERIFY(window.styling().workspace()->state().sampleAll[0]);
    const std::vector<StylizeResult> drawn = referenceStyled(m_content, clip, fresh, 1, true);
    const std::vector<StylizeResult> meanAgain = referenceStyled(m_content, clip, fresh, 1, false);
    QVERIFY(relativeError(*window.styling().results()[0].clip.clip, *drawn[0].clip.clip) <= 1e-6);
    QVERIFY(relativeError(*window.styling().results()[0].clip.clip, *meanAgain[0].clip.clip) > 1e-3);
    QVERIFY(relativeError(*window.styling().results()[1].clip.clip, *mean[1].clip.clip) <= 1e-6); // untouched
}

void TestStudioWorkspace::closingWithUnsavedChangesAsks()
{
    ms::widgets::MainWindow window;
    ms::widgets::StyleController::Start start;
    start.content = m_content;
    start.label = "elderly";
    start.samples = 1;
    window.startStyling(start);
    window.show();
    QVERIFY(ms::test::waitIdle(window));
    QVERIFY(!window.isWindowModified()); // the command line's start is no change
    QVERIFY(window.close());
    window.show();
    window.stylePanel()->setSeed(8);
    QVERIFY(window.isWindowModified());
    QVERIFY(window.windowTitle().startsWith("Untitled[*]"));
    answerBox("unsavedChangesQuestion", QMessageBox::Cancel);
    QVERIFY(!window.close());
    QVERIFY(window.isVisible());
    answerBox("unsavedChangesQuestion", QMessageBox::Discard);
    QVERIFY(window.close());
}

void TestStudioWorkspace::viewportMenuKeepsAFavourite()
{
    ms::widgets::MainWindow window;
    ms::widgets::StyleController::Start start;
    start.content = m_content;
    start.label = "elderly";
    start.samples = 2;
    start.seed = 3;
    window.startStyling(start);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(ms::test::waitIdle(window));
    ms::render::SceneView* view = window.sceneView();
    QCOMPARE(view->gridSize(), 3);
    const QPoint inCell = view->cellRect(2).center(); // sample 2 of 2: seed 4
    QCOMPARE(view->cellAt(inCell), 2);
    // A right click that does not drag opens the result's menu; pick "Keep as Favourite".
    QString shown;
    QTimer::singleShot(200, [&] {
        if (auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget())) {
            for (QAction* a : menu->actions())
                shown += a->text() + ";";
            menu->actions().front()->trigger();
            menu->close();
        }
    });
    QTest::mousePress(view, Qt::RightButton, {}, inCell);
    QTest::mouseRelease(view, Qt::RightButton, {}, inCell);
    QCOMPARE(shown, QString("Keep as Favourite;Re-roll;Use as Content;"));
    QCOMPARE(int(window.styling().workspace()->state().favourites.size()), 1);
    QCOMPARE(window.styling().workspace()->state().favourites[0].seed, 4ULL);
    QVERIFY(ms::test::waitIdle(window));
    QCOMPARE(view->gridSize(), 4);
    // A right drag (the zoom) opens nothing.
    QTest::mousePress(view, Qt::RightButton, {}, inCell);
    QTest::mouseMove(view, inCell + QPoint(0, 40));
    QTest::mouseRelease(view, Qt::RightButton, {}, inCell + QPoint(0, 40));
    QVERIFY(!QApplication::activePopupWidget());
    QCOMPARE(int(window.styling().workspace()->state().favourites.size()), 1);
}

int main(int argc, char** argv)
{
    if (argc == 3 && QByteArray(argv[1]) == "--crash-with-autosave") {
        QCoreApplication app(argc, argv);
        return ms::test::crashWithAutosave(QString::fromLocal8Bit(argv[2]));
    }
    if (!ms::test::prepareGuiTest("studio_workspace"))
        return ms::test::kNoDisplay;
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MotionStyleTest"));
    QApplication::setApplicationName(QStringLiteral("tst_studio_workspace"));
    TestStudioWorkspace test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "tst_studio_workspace.moc"
