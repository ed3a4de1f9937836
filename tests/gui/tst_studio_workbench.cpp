// The studio as an animator keeps it open all day, driven by real Qt events under Xvfb with the shipped
// models and real files: a restyle keeps the clock, the cameras and playback; each result keeps one
// colour that reads on the floor; titles keep the style and seed; the default framing shows the
// figures; the window fits a 1366x768 screen with its docks; File > Open never loads over a result;
// linked, following cameras keep every figure in its viewport; the reference slot refuses a picture;
// export says what it wrote; the panels agree with the view at start-up.

#include "gui/gui_test_main.h"
#include "gui/studio_test_utils.h"
#include "io/bvh.h"
#include "model/synthetic_clip.h"
#include "render/palette.h"
#include "render/scene_view.h"
#include "test_utils.h"
#include "widgets/export_dialog.h"
#include "widgets/main_window.h"
#include "widgets/message_bar.h"
#include "widgets/results_panel.h"
#include "widgets/session/stylize_job.h"
#include "widgets/session/workspace.h"
#include "widgets/style_map_view.h"
#include "widgets/style_panel.h"
#include "widgets/timeline.h"

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QMimeData>
#include <QRegularExpression>
#include <QSet>
#include <QSpinBox>
#include <QStatusBar>
#include <QTest>
#include <QTimer>
#include <QToolButton>
#include <QUrl>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <set>

namespace {

namespace fs = std::filesystem;
using ms::session::StylizeResult;

// Calls `f` with the first visible top-level widget for which `match` holds, polling every 20 ms.
void whenShown(std::function<bool(QWidget*)> match, std::function<void(QWidget*)> f, int tries = 1500)
{
    QTimer::singleShot(20, [match, f, tries] {
        for (QWidget* w : QApplication::topLevelWidgets())
            if (w->isVisible() && match(w)) {
                f(w);
                return;
            }
        if (tries > 0)
            whenShown(match, f, tries - 1);
    });
}

// WCAG's relative luminance and contrast ratio, written out here from the definition.
double luminance(const QColor& c)
{
    auto lin = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
    return 0.2126 * lin(c.redF()) + 0.7152 * lin(c.greenF()) + 0.0722 * lin(c.blueF());
}

double contrast(const QColor& a, const QColor& b)
{
    const double la = luminance(a), lb = luminance(b);
    return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

} // namespace

class TestStudioWorkbench : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void cleanupTestCase();
    void restyleKeepsTimeCamerasAndPlaying();
    void eachResultKeepsOneReadableColour();
    void referenceSlotRefusesAPicture();
    void failedRestyleBannerGoesAfterASuccess();
    void exportSaysWhatItWrote();
    void openNeverLoadsOverAResult();
    void titlesKeepStyleAndSeed();
    void defaultFramingShowsTheFigures();
    void linkedFollowingCamerasKeepEveryFigure();
    void fitsALaptopScreen();
    void styleNamesSurviveACopiedFolder();
    void panelsAgreeWithTheViewAtStartUp();

private:
    ms::widgets::StylePanel* panel() const { return m_window->stylePanel(); }
    ms::render::SceneView* view() const { return m_window->sceneView(); }
    ms::session::Clock& clock() const { return m_window->document().clock(); }
    ms::widgets::MessageBar* bar() const
    {
        return m_window->findChild<ms::widgets::MessageBar*>(QStringLiteral("messageBar"));
    }
    // Types a seed into the dock's seed box, as a user does (select all, type, Enter).
    void typeSeed(int seed)
    {
        auto* box = panel()->findChild<QSpinBox*>(QStringLiteral("styleSeed"));
        QVERIFY(box);
        box->setFocus();
        QTest::keyClick(box, Qt::Key_A, Qt::ControlModifier);
        QTest::keyClicks(box, QString::number(seed));
        QTest::keyClick(box, Qt::Key_Return);
        QCOMPARE(panel()->seed(), seed);
    }
    QToolButton* button(const QString& name) const { return m_window->resultsPanel()->findChild<QToolButton*>(name); }
    int colourOf(const ms::io::Clip* clip) const
    {
        const int row = m_window->document().library().rowOf(clip);
        return row < 0 ? -1 : m_window->document().library().at(row).colourIndex;
    }
    // The content, label elderly, `samples` samples from `seed`.
    void styleContent(const QString& content, int samples, int seed)
    {
        QVERIFY(panel()->setLabel("elderly"));
        panel()->setSamples(samples);
        panel()->setSeed(seed);
        QVERIFY(ms::test::dropOn(*panel()->contentSlot(), content));
        QVERIFY(ms::test::waitIdle(*m_window));
    }

    fs::path m_dir;
    QString m_content;
    std::unique_ptr<ms::widgets::MainWindow> m_window;
};

void TestStudioWorkbench::initTestCase()
{
    m_dir = ms::test::outputDir("studio_workbench");
    fs::remove_all(m_dir / "clips");
    fs::create_directories(m_dir / "clips");
    // Named as a Bandai-Namco clip: its results' names are as long as the studio's users see.
    m_content = QString::fromStdString((m_dir / "clips" / "dataset-2_walk_normal_001.bvh").string());
    QVERIFY(ms::io::writeBvh(ms::model::syntheticBandaiClip(90), m_content.toStdString()).ok());
    m_window = std::make_unique<ms::widgets::MainWindow>();
    m_window->resize(1280, 800);
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    m_window->activateWindow(); // keys reach the focused widget of the active window only
    QVERIFY(QTest::qWaitForWindowActive(m_window.get()));
    QVERIFY(QTest::qWaitFor([&] { return m_window->styling().runner()->labels().contains("elderly"); }, 300000));
    styleContent(m_content, 2, 5);
}

void TestStudioWorkbench::cleanupTestCase()
{
    m_window.reset();
}

// Defect 1: a seed typed into the dock restyles without sending the clock to frame 0, reframing the
// camera the user turned, or stopping playback.
void TestStudioWorkbench::restyleKeepsTimeCamerasAndPlaying()
{
    QCOMPARE(view()->gridSize(), 3);
    ms::widgets::Scrubber* s = m_window->timeline()->scrubber();
    QTest::mouseClick(s, Qt::LeftButton, Qt::NoModifier, QPoint(s->xForTime(0.6 * clock().duration()), 5));
    const double time = clock().time();
    QVERIFY(time > 0.5 * clock().duration());
    // Turn sample 1's camera: a left drag in its viewport.
    const QPoint a = view()->cellRect(1).center();
    QTest::mousePress(view(), Qt::LeftButton, {}, a);
    for (int i = 1; i <= 4; ++i) {
        QMouseEvent move(QEvent::MouseMove, QPointF(a + QPoint(20 * i, 5 * i)),
            view()->mapToGlobal(QPointF(a + QPoint(20 * i, 5 * i))), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
        QCoreApplication::sendEvent(view(), &move);
    }
    QTest::mouseRelease(view(), Qt::LeftButton, {}, a + QPoint(80, 20));
    QCOMPARE(view()->activeCell(), 1);
    const QVector3D camera = view()->cameraPosition();

    typeSeed(9);
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(m_window->styling().results()[0].seed, 9ULL);
    QCOMPARE(clock().time(), time);
    QCOMPARE(view()->activeCell(), 1);
    QVERIFY2((view()->cameraPosition() - camera).length() < 1e-4,
        qPrintable(QStringLiteral("camera moved by %1 m").arg((view()->cameraPosition() - camera).length())));

    // Playing: Space in the viewport starts it (the seed box keeps the focus after Enter, and a
    // space typed there is the box's), a restyle leaves it playing.
    m_window->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(m_window.get()));
    QTest::mouseClick(view(), Qt::LeftButton, {}, view()->cellRect(1).center());
    QTest::keyClick(m_window->windowHandle(), Qt::Key_Space);
    QVERIFY(clock().isPlaying());
    typeSeed(12);
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(m_window->styling().results()[0].seed, 12ULL);
    QVERIFY(clock().isPlaying());
    m_window->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(m_window.get()));
    QTest::mouseClick(view(), Qt::LeftButton, {}, view()->cellRect(1).center());
    QTest::keyClick(m_window->windowHandle(), Qt::Key_Space);
    QVERIFY(!clock().isPlaying());
}

// Defect 2: a result keeps its colour through a star, a re-roll of another sample and a restyle that
// comes back to it; no result takes the content's colour; every colour reads on the floor.
void TestStudioWorkbench::eachResultKeepsOneReadableColour()
{
    typeSeed(5);
    QVERIFY(ms::test::waitIdle(*m_window));
    const int content = colourOf(view()->clip(0)); // viewport 1 holds the content
    const int first = colourOf(m_window->styling().results()[0].clip.clip.get());
    const int second = colourOf(m_window->styling().results()[1].clip.clip.get());
    QVERIFY(first >= 0 && second >= 0);
    QVERIFY(ms::render::clipColour(first) != ms::render::clipColour(content));
    QVERIFY(ms::render::clipColour(second) != ms::render::clipColour(content));

    // Star sample 2: the favourite is drawn in sample 2's colour.
    button("favouriteButton_s1")->click();
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(int(m_window->styling().favouriteResults().size()), 1);
    QCOMPARE(ms::render::clipColour(colourOf(m_window->styling().favouriteResults()[0].clip.clip.get())),
        ms::render::clipColour(second));
    QCOMPARE(ms::render::clipColour(colourOf(m_window->styling().results()[1].clip.clip.get())),
        ms::render::clipColour(second));
    // Re-roll sample 1: sample 2 keeps its colour.
    button("rerollButton_s0")->click();
    QVERIFY(ms::test::waitIdle(*m_window));
    QVERIFY(m_window->styling().results()[0].seed != 5ULL);
    QCOMPARE(ms::render::clipColour(colourOf(m_window->styling().results()[1].clip.clip.get())),
        ms::render::clipColour(second));
    // Another seed and back: the same results, the same colours.
    QAction* undo = m_window->findChild<QAction*>(QStringLiteral("undoAction"));
    undo->trigger(); // the re-roll
    QVERIFY(ms::test::waitIdle(*m_window));
    undo->trigger(); // the star
    QVERIFY(ms::test::waitIdle(*m_window));
    typeSeed(30);
    QVERIFY(ms::test::waitIdle(*m_window));
    typeSeed(5);
    QVERIFY(ms::test::waitIdle(*m_window));
    QCOMPARE(ms::render::clipColour(colourOf(m_window->styling().results()[0].clip.clip.get())),
        ms::render::clipColour(first));
    QCOMPARE(ms::render::clipColour(colourOf(m_window->styling().results()[1].clip.clip.get())),
        ms::render::clipColour(second));

    // Every colour a clip can take against the floor as rendered: at least 3:1 against its darkest tone.
    ms::render::SceneView empty;
    empty.resize(640, 360);
    empty.setLabelsVisible(false); // the floor alone, not the scale bar drawn over it
    const QImage image = empty.renderImage();
    QColor darkest = Qt::white;
    for (int y = image.height() * 3 / 4; y < image.height(); y += 3)
        for (int x = 0; x < image.width(); x += 3) {
            const QColor c = image.pixelColor(x, y);
            if (luminance(c) < luminance(darkest))
                darkest = c;
        }
    QVERIFY2(luminance(darkest) > 0.4, qPrintable(darkest.name())); // the light floor
    for (int i = 0; i < 24; ++i)
        QVERIFY2(contrast(ms::render::clipColour(i), darkest) >= 3.0,
            qPrintable(QStringLiteral("colour %1 (%2) on %3: %4:1")
                           .arg(i)
                           .arg(ms::render::clipColour(i).name(), darkest.name())
                           .arg(contrast(ms::render::clipColour(i), darkest), 0, 'f', 2)));
}

// Defect 8: a picture dropped on the reference slot is refused as the content slot refuses it: the
// style, the results and their names stay, and the banner says why; the next success clears it.
void TestStudioWorkbench::referenceSlotRefusesAPicture()
{
    QVERIFY(ms::test::waitIdle(*m_window));
    const QString png = QString::fromStdString((m_dir / "clips" / "picture.png").string());
    QImage(16, 16, QImage::Format_RGB32).save(png);
    const ms::io::Clip* shown = m_window->styling().results()[0].clip.clip.get();
    ms::test::dropOn(*panel()->referenceSlot(), png);
    QTest::qWait(200);
    QVERIFY(panel()->references().isEmpty());
    QCOMPARE(panel()->source(), ms::widgets::StylePanel::Source::Label);
    QVERIFY(!panel()->referenceSlot()->text().contains("picture.png"));
    QVERIFY(!m_window->styling().restyling());
    QCOMPARE(m_window->styling().results()[0].clip.clip.get(), shown);
    QVERIFY(bar()->isVisible());
    QVERIFY2(bar()->text().contains("picture.png") && bar()->text().contains("not a motion clip"),
        qPrintable(bar()->text()));
    typeSeed(6);
    QVERIFY(ms::test::waitIdle(*m_window));
    QVERIFY(!bar()->isVisible());
}

// Defect 8, the banner: a restyle that fails (a damaged reference clip) shows it, and it goes once a
// later restyle succeeds.
void TestStudioWorkbench::failedRestyleBannerGoesAfterASuccess()
{
    const QString broken = QString::fromStdString((m_dir / "clips" / "broken.bvh").string());
    {
        QFile f(broken);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n");
    }
    QVERIFY(ms::test::dropOn(*panel()->referenceSlot(), broken));
    QVERIFY(QTest::qWaitFor([&] { return bar()->isVisible() && bar()->text().contains("Stylizing failed"); }, 300000));
    auto* source = panel()->findChild<QComboBox*>(QStringLiteral("styleSource"));
    source->setFocus();
    QTest::keyClick(source, Qt::Key_Down); // Reference -> Style label
    QCOMPARE(panel()->source(), ms::widgets::StylePanel::Source::Label);
    QVERIFY(ms::test::waitIdle(*m_window));
    QVERIFY(QTest::qWaitFor([&] { return !bar()->isVisible(); }, 5000));
}

// Defect 9: a favourite of a shown sample is the same result: Export writes it once and says how
// many files it wrote.
void TestStudioWorkbench::exportSaysWhatItWrote()
{
    QVERIFY(ms::test::waitIdle(*m_window));
    if (m_window->styling().favouriteResults().empty()) {
        button("favouriteButton_s0")->click();
        QVERIFY(ms::test::waitIdle(*m_window));
    }
    QCOMPARE(int(m_window->styling().exportableResults().size()), 3);
    const QString dir = QString::fromStdString((m_dir / "export").string());
    QDir(dir).removeRecursively();
    whenShown([](QWidget* w) { return w->objectName() == "exportDialog"; },
        [&](QWidget* w) {
            auto* dialog = qobject_cast<ms::widgets::ExportDialog*>(w);
            dialog->setFolder(dir);
            dialog->setExtension(".bvh");
            dialog->accept();
        });
    m_window->findChild<QAction*>(QStringLiteral("exportResultsAction"))->trigger();
    const QStringList files = QDir(dir).entryList(QDir::Files);
    QCOMPARE(files.size(), 2);
    for (const StylizeResult* r : m_window->styling().exportableResults())
        QVERIFY2(files.contains(r->fileStem + ".bvh"), qPrintable(r->fileStem));
    const QString said = m_window->statusBar()->currentMessage();
    QVERIFY2(said.startsWith("Wrote 2 file") && said.contains("written once"), qPrintable(said));
}

// Defect 6: File > Open with a result's viewport active loads the clip into a viewport of its own.
void TestStudioWorkbench::openNeverLoadsOverAResult()
{
    QVERIFY(ms::test::waitIdle(*m_window));
    const int grid = view()->gridSize();
    QTest::mouseClick(view(), Qt::LeftButton, {}, view()->cellRect(1).center());
    QCOMPARE(view()->activeCell(), 1);
    const QString walk = QString::fromStdString((ms::test::assimpModels() / "BVH" / "01_03.bvh").string());
    whenShown([](QWidget* w) { return qobject_cast<QFileDialog*>(w) != nullptr; },
        [&](QWidget* w) {
            auto* dialog = qobject_cast<QFileDialog*>(w);
            dialog->selectFile(walk);
            static_cast<QDialog*>(dialog)->accept(); // QFileDialog's own accept() is protected
        });
    QAction* open = nullptr;
    for (QAction* a : m_window->findChildren<QAction*>())
        if (a->shortcut() == QKeySequence(QKeySequence::Open))
            open = a;
    QVERIFY(open);
    open->trigger();
    QVERIFY(QTest::qWaitFor([&] { return m_window->pendingLoads() == 0 && view()->clipCount() == grid + 1; }, 60000));
    for (int c = 0; c < grid; ++c)
        QCOMPARE(view()->cellClipCount(c), 1);
    QCOMPARE(view()->gridSize(), grid + 1);
    QCOMPARE(view()->cellClipCount(grid), 1);
    QCOMPARE(QString::fromStdString(view()->clip(grid)->sourcePath.filename().string()), QString("01_03.bvh"));
    m_window->document().library().clearCell(grid);
}

// Defect 3: results of results (Use as Content, three times) keep names within 80 characters, and in
// a 3x3 grid every title still shows its result's seed.
void TestStudioWorkbench::titlesKeepStyleAndSeed()
{
    for (int chain = 0; chain < 3; ++chain) {
        QVERIFY(ms::test::waitIdle(*m_window));
        QToolButton* use = button("useAsContentButton_s0");
        QVERIFY(use);
        use->click();
        QVERIFY(
            QTest::qWaitFor([&] { return m_window->styling().restyling(); }, 5000) || ms::test::waitIdle(*m_window));
    }
    panel()->findChild<QSpinBox*>(QStringLiteral("styleSamples"))->setValue(8);
    QVERIFY(ms::test::waitIdle(*m_window));
    QVERIFY2(QFileInfo(m_window->styling().contentPath()).completeBaseName().size() > 60,
        qPrintable(m_window->styling().contentPath()));
    // Favourites' names are "★ " and their sample's name.
    for (const StylizeResult* r : m_window->styling().exportableResults()) {
        QVERIFY2(r->clip.path.size() <= 82, qPrintable(r->clip.path));
        QVERIFY2(r->fileStem.size() <= 80, qPrintable(r->fileStem));
        QVERIFY2(r->clip.path.endsWith(QStringLiteral("seed %1").arg(r->seed)), qPrintable(r->clip.path));
    }
    for (const StylizeResult& r : m_window->styling().results())
        QVERIFY2(r.clip.path.size() <= 80, qPrintable(r.clip.path));
    QVERIFY(view()->gridSize() >= 9);
    std::set<QString> titles;
    for (int i = 1; i < 9; ++i) {
        const QString title = view()->clipTitle(i);
        const StylizeResult& r = m_window->styling().results()[std::size_t(i - 1)];
        QVERIFY2(title.contains(QStringLiteral("seed %1").arg(r.seed)), qPrintable(title));
        titles.insert(title.section(QStringLiteral("   "), 0, 0));
    }
    QCOMPARE(int(titles.size()), 8);
    view()->grab().save(QString::fromStdString((m_dir / "titles.png").string()));
}

// Defect 4: comparing samples, each figure fills a good part of its viewport, and every viewport's
// scale bar measures the same length.
void TestStudioWorkbench::defaultFramingShowsTheFigures()
{
    QVERIFY(ms::test::waitIdle(*m_window));
    for (int i = 0; i < view()->clipCount(); ++i) {
        const QRectF figure = view()->clipScreenRect(i);
        const QRect cell = view()->cellRect(view()->clipCell(i));
        QVERIFY2(figure.height() >= 0.35 * cell.height() && QRectF(cell).contains(figure),
            qPrintable(
                QStringLiteral("clip %1: %2 px tall in a %3 px cell").arg(i).arg(figure.height()).arg(cell.height())));
    }
    const double metres = view()->scaleBarMetres(0);
    QVERIFY(metres > 0);
    for (int c = 1; c < view()->gridSize(); ++c)
        QCOMPARE(view()->scaleBarMetres(c), metres);
}

// Defect 7: with Link Cameras and Follow Root, scrubbing keeps every figure inside its viewport,
// figures that walk at other speeds too.
void TestStudioWorkbench::linkedFollowingCamerasKeepEveryFigure()
{
    ms::widgets::MainWindow window;
    window.resize(1280, 800);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    window.setGridSize(3);
    const fs::path bvh = ms::test::assimpModels() / "BVH";
    window.openFiles(
        { QString::fromStdString((bvh / "01_01.bvh").string()), QString::fromStdString((bvh / "01_03.bvh").string()),
            QString::fromStdString((bvh / "Boxing_Toes.bvh").string()) },
        /*distribute=*/true);
    QVERIFY(QTest::qWaitFor([&] { return window.pendingLoads() == 0 && window.sceneView()->clipCount() == 3; }, 60000));
    ms::render::SceneView* v = window.sceneView();
    auto* link = window.timeline()->findChild<QCheckBox*>(QStringLiteral("linkBox"));
    auto* follow = window.timeline()->findChild<QCheckBox*>(QStringLiteral("followBox"));
    QVERIFY(link && follow);
    QTest::mouseClick(link, Qt::LeftButton, {}, QPoint(6, link->height() / 2));
    QTest::mouseClick(follow, Qt::LeftButton, {}, QPoint(6, follow->height() / 2));
    QVERIFY(v->linkedCameras() && v->followRoot());
    ms::widgets::Scrubber* s = window.timeline()->scrubber();
    const double duration = window.document().clock().duration();
    QTest::mousePress(s, Qt::LeftButton, {}, QPoint(s->xForTime(0), 5));
    for (int step = 0; step <= 40; ++step) {
        const QPointF at(s->xForTime(duration * step / 40.0), 5);
        QMouseEvent move(QEvent::MouseMove, at, s->mapToGlobal(at), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
        QCoreApplication::sendEvent(s, &move);
        QTest::qWait(5);
        for (int k = 0; k < 3; ++k) {
            const QRectF figure = v->clipScreenRect(k);
            const QRectF cell(v->cellRect(v->clipCell(k)));
            QVERIFY2(!figure.isEmpty() && cell.contains(figure),
                qPrintable(QStringLiteral("t = %1 s: clip %2 at x %3-%4, y %5-%6 leaves its viewport x %7-%8")
                               .arg(window.document().clock().time())
                               .arg(k)
                               .arg(figure.left())
                               .arg(figure.right())
                               .arg(figure.top())
                               .arg(figure.bottom())
                               .arg(cell.left())
                               .arg(cell.right())));
        }
    }
    QTest::mouseRelease(s, Qt::LeftButton, {}, QPoint(s->xForTime(duration), 5));
    // Orbiting one viewport still turns them all alike.
    const QPoint a = v->cellRect(1).center();
    QTest::mousePress(v, Qt::LeftButton, {}, a);
    QMouseEvent move(QEvent::MouseMove, QPointF(a + QPoint(60, 0)), v->mapToGlobal(QPointF(a + QPoint(60, 0))),
        Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(v, &move);
    QTest::mouseRelease(v, Qt::LeftButton, {}, a + QPoint(60, 0));
    v->renderImage();
    v->setActiveCell(0);
    const QVector3D d0 = v->cameraPosition() - v->cameraFocalPoint();
    v->setActiveCell(2);
    const QVector3D d2 = v->cameraPosition() - v->cameraFocalPoint();
    QVERIFY2((d0 - d2).length() < 1e-3, qPrintable(QStringLiteral("%1").arg((d0 - d2).length())));
}

// Defect 5: with every dock open the window fits a 1366x768 screen, and the style map there is big
// enough to read.
void TestStudioWorkbench::fitsALaptopScreen()
{
    ms::widgets::MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    window.resize(1366, 768);
    QTest::qWait(100);
    QVERIFY2(window.width() <= 1366 && window.height() <= 768,
        qPrintable(QStringLiteral("%1x%2 (minimum %3x%4)")
                       .arg(window.width())
                       .arg(window.height())
                       .arg(window.minimumSizeHint().width())
                       .arg(window.minimumSizeHint().height())));
    for (QDockWidget* dock : window.findChildren<QDockWidget*>())
        QVERIFY2(!dock->isFloating() && dock->toggleViewAction()->isChecked(), qPrintable(dock->objectName()));
    auto* map = window.findChild<QWidget*>(QStringLiteral("styleMapView"));
    QVERIFY(map);
    window.findChild<QDockWidget*>(QStringLiteral("styleMapDock"))->raise();
    QTest::qWait(100);
    QVERIFY2(map->isVisible() && map->width() >= 320 && map->height() >= 260,
        qPrintable(QStringLiteral("the map is %1x%2").arg(map->width()).arg(map->height())));
    window.grab().save(QString::fromStdString((m_dir / "laptop.png").string()));
}

// Defect 10: a copy of some Bandai-Namco clips (each .bvh with its .json, no cfg folder) is mapped with
// the styles' names, not their indices, and a clip whose style index names no style is marked and
// listed as having no label.
void TestStudioWorkbench::styleNamesSurviveACopiedFolder()
{
    const fs::path data = ms::test::sharedData() / "bandai-namco" / "dataset-2";
    if (!fs::exists(data / "data") || !fs::exists(data / "cfg" / "style_label.txt"))
        QSKIP("no Bandai-Namco dataset-2 in the shared data folder");
    // The expected names: the data set's own cfg list, read here, indexed by each clip's JSON.
    QFile cfg(QString::fromStdString((data / "cfg" / "style_label.txt").string()));
    QVERIFY(cfg.open(QIODevice::ReadOnly));
    QStringList styleNames;
    for (const QString& line : QString::fromUtf8(cfg.readAll()).split('\n', Qt::SkipEmptyParts))
        styleNames << line.trimmed().section('_', 1);
    const QRegularExpression styleIndex(QStringLiteral("\"style\"\\s*:\\s*(\\d+)"));
    auto styleOf = [&](const fs::path& bvh) {
        QFile json(QString::fromStdString(fs::path(bvh).replace_extension(".json").string()));
        const QRegularExpressionMatch m = json.open(QIODevice::ReadOnly)
            ? styleIndex.match(QString::fromUtf8(json.readAll()))
            : QRegularExpressionMatch();
        const int i = m.hasMatch() ? m.captured(1).toInt() : -1;
        return i >= 0 && i < styleNames.size() ? styleNames[i] : QString();
    };

    // Four walks of each of three styles (the first by name), and a fifth elderly walk whose JSON has
    // a style index past the data set's last style.
    const fs::path copy = m_dir / "copied";
    fs::remove_all(copy);
    fs::create_directories(copy);
    const QStringList styles { "active", "elderly", "youthful" };
    std::map<QString, std::vector<fs::path>> walks;
    for (const auto& entry : fs::directory_iterator(data / "data"))
        for (const QString& style : styles)
            if (entry.path().extension() == ".bvh"
                && QString::fromStdString(entry.path().filename().string()).startsWith("dataset-2_walk_" + style + "_"))
                walks[style].push_back(entry.path());
    int copied = 0;
    fs::path outOfRange;
    for (const QString& style : styles) {
        std::vector<fs::path>& files = walks[style];
        std::sort(files.begin(), files.end());
        if (files.size() < 5)
            QSKIP(qPrintable("fewer than 5 walks labelled " + style + " in dataset-2"));
        for (std::size_t i = 0; i < 4; ++i) {
            QCOMPARE(styleOf(files[i]), style); // the data set names it so
            fs::copy_file(files[i], copy / files[i].filename());
            fs::copy_file(fs::path(files[i]).replace_extension(".json"),
                copy / fs::path(files[i].filename()).replace_extension(".json"));
            ++copied;
        }
        if (style == "elderly") {
            outOfRange = copy / files[4].filename();
            fs::copy_file(files[4], outOfRange);
            std::ofstream(fs::path(outOfRange).replace_extension(".json"))
                << "{\"content\": 0, \"style\": " << styleNames.size() << "}";
        }
    }
    QCOMPARE(copied, 12);
    QVERIFY(!fs::exists(copy / "cfg") && !fs::exists(m_dir / "cfg"));

    ms::widgets::MainWindow window;
    window.resize(1366, 768);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ms::widgets::StyleMapPanel* map = window.styleMapPanel();
    const QString folder = QString::fromStdString(copy.string());
    map->setInputs({ folder });
    QVERIFY(QTest::qWaitFor(
        [&] {
            return !map->isComputing() && map->view()->map() && map->view()->map()->inputs == QStringList { folder };
        },
        600000));
    QCOMPARE(map->view()->pointCount(), 13);

    const QStringList legend = map->view()->legendTexts();
    const QStringList expected { "active (4)", "elderly (4)", "youthful (4)", "no label (1)" };
    QVERIFY2(QSet<QString>(legend.begin(), legend.end()) == QSet<QString>(expected.begin(), expected.end()),
        qPrintable(legend.join(", ")));
    // Each point's tooltip names its clip's style; the out-of-range one says it has none.
    const QString unlabelledName = QString::fromStdString(outOfRange.stem().string());
    for (int i = 0; i < map->view()->pointCount(); ++i) {
        const QString tip = map->view()->toolTipFor(i);
        const QString name = tip.section('\n', 0, 0);
        const QString expectedLabel = name == unlabelledName ? QStringLiteral("none") : name.section('_', 2, 2);
        QVERIFY2(tip.contains("label: " + expectedLabel + "\n"), qPrintable(tip));
    }
    // The dock's status says how many clips have no style label, and which.
    const QString status = map->status();
    QVERIFY2(status.contains("1 clip without a style label") && status.contains(unlabelledName), qPrintable(status));
}

// Defect 11: started on a content clip (as `motionstyle-studio --content ... --label ...` starts),
// once the results show, the Results dock lists them and the status bar does not ask for a clip.
void TestStudioWorkbench::panelsAgreeWithTheViewAtStartUp()
{
    m_window.reset();
    ms::widgets::MainWindow window;
    ms::widgets::StyleController::Start start;
    start.content = m_content;
    start.label = "elderly";
    start.samples = 4;
    start.seed = 1;
    window.startStyling(start);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(ms::test::waitIdle(window));
    QTest::qWait(300);
    QCOMPARE(window.sceneView()->clipCount(), 5);
    QCOMPARE(window.resultsPanel()->sampleRows(), 4);
    for (QLabel* l : window.resultsPanel()->findChildren<QLabel*>())
        QVERIFY2(!(l->isVisible() && l->text().startsWith("No results")), qPrintable(l->text()));
    const QString status = window.statusBar()->currentMessage();
    QVERIFY2(!status.contains("Open or drop"), qPrintable(status));
    auto* said = window.stylePanel()->findChild<QLabel*>(QStringLiteral("styleStatus"));
    QVERIFY2(said && !said->text().contains("Drop a content"), qPrintable(said->text()));
}

int main(int argc, char** argv)
{
    if (!ms::test::prepareGuiTest("studio_workbench"))
        return ms::test::kNoDisplay;
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MotionStyleTest"));
    QApplication::setApplicationName(QStringLiteral("tst_studio_workbench"));
    TestStudioWorkbench test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "tst_studio_workbench.moc"
