// The studio's timeline, grid, camera bindings, drag and drop and the defects a new user met, driven
// by real Qt events under Xvfb with real files. Every case starts from a fresh window and loads what it
// needs. Run with: .ci/with-xvfb ctest --test-dir build/dev -R tst_studio_ui

#include "gui/gui_test_main.h"
#include "render/scene_view.h"
#include "test_utils.h"
#include "widgets/main_window.h"
#include "widgets/message_bar.h"
#include "widgets/timeline.h"

#include <QAbstractItemView>
#include <QAction>
#include <QComboBox>
#include <QDialog>
#include <QElapsedTimer>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QTimer>

#include <QApplication>
#include <QCheckBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QLabel>
#include <QMimeData>
#include <QMouseEvent>
#include <QProcess>
#include <QScreen>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTest>
#include <QTextDocument>
#include <QUrl>
#include <QWheelEvent>

#include <cmath>
#include <cstdio>
#include <memory>

namespace {

// Sends what a drop sends (enter, then drop) at `pos` of `target`; returns whether the drop was accepted.
bool drop(QWidget& target, QMimeData& mime, QPoint pos)
{
    QDragEnterEvent enter(pos, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(&target, &enter);
    if (!enter.isAccepted())
        return false;
    QDropEvent d(QPointF(pos), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(&target, &d);
    return d.isAccepted();
}

bool dropFile(QWidget& target, const QString& file, QPoint pos)
{
    QMimeData mime;
    mime.setUrls({ QUrl::fromLocalFile(file) });
    return drop(target, mime, pos);
}

// A mouse drag with `button` and `mods` from the middle of the active cell.
void dragInView(ms::render::SceneView* view, Qt::MouseButton button, Qt::KeyboardModifiers mods, QPointF delta)
{
    const QRect r = view->cellRect(view->activeCell());
    const QPointF a = QPointF(r.center()), b = a + delta;
    QMouseEvent press(QEvent::MouseButtonPress, a, view->mapToGlobal(a), button, button, mods);
    QCoreApplication::sendEvent(view, &press);
    for (int i = 1; i <= 4; ++i) {
        const QPointF p = a + delta * (i / 4.0);
        QMouseEvent move(QEvent::MouseMove, p, view->mapToGlobal(p), Qt::NoButton, button, mods);
        QCoreApplication::sendEvent(view, &move);
    }
    QMouseEvent release(QEvent::MouseButtonRelease, b, view->mapToGlobal(b), button, Qt::NoButton, mods);
    QCoreApplication::sendEvent(view, &release);
}

} // namespace

class TestStudioUi : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void init();
    void cleanup();
    void dropOnViewportLoadsClip();
    void keysMoveTheFrame();
    void typedFrameSeeks();
    void spaceTogglesPlay();
    void spaceWorksAfterLibraryClick();
    void scrubberSeeks();
    void clipsOfDifferentRatesShareTheClock();
    void footContactsAreFound();
    void gridResizes();
    void gridShrinkAndGrowKeepsClips();
    void everyCharacterStaysInViewThroughPlayback();
    void dropOnGridCellAndDragFromLibrary();
    void loadErrorKeepsEverything();
    void bannerGoesAfterALaterSuccess();
    void removeClipFromLibrary();
    void cameraBindings();
    void togglesReachTheView();
    void speedMenuShowsTheSpeed();
    void shortcutListOpens();
    void aboutShowsVersionModelsAndLicence();
    void settingsPersistAndCommandLineWins();

private:
    ms::render::SceneView* view() const { return m_window->sceneView(); }
    ms::widgets::Timeline* timeline() const { return m_window->timeline(); }
    ms::session::Clock& clock() const { return m_window->document().clock(); }
    QAbstractItemView* library() const { return m_window->findChild<QAbstractItemView*>(QStringLiteral("clipList")); }
    // Opens files through the window and waits until they are loaded.
    bool load(const QStringList& files, bool distribute = false, int cell = -1)
    {
        const int before = m_window->clipCount();
        m_window->openFiles(files, distribute, cell);
        return QTest::qWaitFor([&] { return m_window->pendingLoads() == 0; }, 30000)
            && m_window->clipCount() == before + files.size();
    }
    bool waitLoaded() const
    {
        return QTest::qWaitFor([&] { return m_window->pendingLoads() == 0; }, 30000);
    }

    QString m_cmu, m_cmu3, m_boxing;
    std::unique_ptr<ms::widgets::MainWindow> m_window;
};

void TestStudioUi::initTestCase()
{
    const auto bvh = ms::test::assimpModels() / "BVH";
    m_cmu = QString::fromStdString((bvh / "01_01.bvh").string());
    m_cmu3 = QString::fromStdString((bvh / "01_03.bvh").string());
    m_boxing = QString::fromStdString((bvh / "Boxing_Toes.bvh").string());
    if (!QFile::exists(m_cmu) || !QFile::exists(m_cmu3) || !QFile::exists(m_boxing))
        QSKIP("assimp-testmodels is not installed");
}

void TestStudioUi::init()
{
    QSettings().clear();
    m_window = std::make_unique<ms::widgets::MainWindow>();
    m_window->resize(1100, 750);
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    // Keys go to the active window, as on a desktop (Xvfb has no window manager to activate it).
    m_window->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(m_window.get()));
}

void TestStudioUi::cleanup()
{
    m_window.reset();
}

void TestStudioUi::dropOnViewportLoadsClip()
{
    QCOMPARE(view()->gridSize(), 1);
    QVERIFY(dropFile(*view(), m_cmu, view()->rect().center()));
    QVERIFY(waitLoaded());
    QCOMPARE(m_window->clipCount(), 1);
    QCOMPARE(view()->cellClipCount(0), 1);
    QCOMPARE(clock().frameCount(), 2752); // 01_01.bvh: 2752 frames at 120 fps
    QVERIFY(std::abs(clock().frameTime() - 1.0 / 120.0) < 1e-6);
    // The properties dock shows the clip.
    auto* frames = m_window->findChild<QLabel*>(QStringLiteral("property_frames"));
    QVERIFY(frames);
    QCOMPARE(frames->text(), QStringLiteral("2752"));
    QVERIFY(m_window->findChild<QLabel*>(QStringLiteral("property_format"))->text().contains(QStringLiteral("BVH")));
    // For a look (not compared): the view as rendered and the whole window.
    const auto out = ms::test::outputDir("studio_ui");
    view()->renderImage().save(QString::fromStdString((out / "view.png").string()));
    QTest::qWait(200);
    m_window->screen()->grabWindow(m_window->winId()).save(QString::fromStdString((out / "window.png").string()));
}

void TestStudioUi::keysMoveTheFrame()
{
    QVERIFY(load({ m_cmu }));
    view()->setFocus();
    QCOMPARE(clock().frame(), 0);
    QTest::keyClick(view(), Qt::Key_Right);
    QCOMPARE(clock().frame(), 1);
    QCOMPARE(view()->clipFrame(0), 1);
    QTest::keyClick(view(), Qt::Key_Up);
    QCOMPARE(view()->clipFrame(0), 11);
    QTest::keyClick(view(), Qt::Key_Down);
    QCOMPARE(view()->clipFrame(0), 1);
    QTest::keyClick(view(), Qt::Key_Left);
    QCOMPARE(view()->clipFrame(0), 0);
    // Looping: one step back from frame 0 wraps to the last frame; without loop it stays.
    clock().setLoop(true);
    QTest::keyClick(m_window.get(), Qt::Key_Left);
    QCOMPARE(view()->clipFrame(0), 2751);
    QCOMPARE(clock().frame(), clock().frameCount() - 1);
    clock().setLoop(false);
    QTest::keyClick(m_window.get(), Qt::Key_Right);
    QCOMPARE(clock().frame(), clock().frameCount() - 1);
    QTest::keyClick(m_window.get(), Qt::Key_End);
    QCOMPARE(clock().frame(), 2751);
    clock().setLoop(true);
    clock().seek(0.0);
    QCOMPARE(view()->clipFrame(0), 0);
    // The frame box and label show frame and time; the view's stamp too.
    QTest::keyClick(view(), Qt::Key_Up);
    auto* label = timeline()->findChild<QLabel*>(QStringLiteral("frameLabel"));
    auto* box = timeline()->findChild<QSpinBox*>(QStringLiteral("frameBox"));
    QVERIFY(label && box);
    QCOMPARE(box->value(), 10);
    QVERIFY2(label->text().contains(QStringLiteral("/ 2751")), qPrintable(label->text()));
    QVERIFY2(label->text().contains(QStringLiteral("0.083 s")), qPrintable(label->text()));
    QVERIFY2(view()->stamp().contains(QStringLiteral("frame 10 / 2751")), qPrintable(view()->stamp()));
}

void TestStudioUi::typedFrameSeeks()
{
    QVERIFY(load({ m_cmu }));
    auto* box = timeline()->findChild<QSpinBox*>(QStringLiteral("frameBox"));
    QVERIFY(box && box->isEnabled());
    QTest::mouseClick(box, Qt::LeftButton);
    box->selectAll();
    QTest::keyClicks(box, QStringLiteral("1234"));
    QCOMPARE(clock().frame(), 0); // nothing until Enter
    QTest::keyClick(box, Qt::Key_Return);
    QCOMPARE(clock().frame(), 1234);
    QCOMPARE(view()->clipFrame(0), 1234);
    // Space typed into the box is not Play.
    QTest::keyClick(box, Qt::Key_Space);
    QVERIFY(!clock().isPlaying());
}

void TestStudioUi::spaceTogglesPlay()
{
    QVERIFY(load({ m_cmu }));
    QVERIFY(!clock().isPlaying());
    view()->setFocus();
    QTest::keyClick(m_window->windowHandle(), Qt::Key_Space);
    QVERIFY(clock().isPlaying());
    QVERIFY(view()->isPlaying()); // reduced-cost rendering while playing
    QTRY_VERIFY_WITH_TIMEOUT(clock().time() > 0.05, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(view()->clipFrame(0) > 0, 5000);
    QTest::keyClick(m_window->windowHandle(), Qt::Key_Space);
    QVERIFY(!clock().isPlaying());
    QVERIFY(!view()->isPlaying());
    const double stopped = clock().time();
    QTest::qWait(100);
    QCOMPARE(clock().time(), stopped);
}

void TestStudioUi::spaceWorksAfterLibraryClick()
{
    QVERIFY(load({ m_cmu, m_boxing }));
    QAbstractItemView* list = library();
    QVERIFY(list);
    const QModelIndex row = list->model()->index(1, 0);
    QTest::mouseClick(list->viewport(), Qt::LeftButton, Qt::NoModifier, list->visualRect(row).center());
    QCOMPARE(list->currentIndex().row(), 1);
    QTRY_VERIFY(list->hasFocus());
    QTest::keyClick(m_window->windowHandle(), Qt::Key_Space);
    QVERIFY(clock().isPlaying());
    QTest::keyClick(m_window->windowHandle(), Qt::Key_Space);
    QVERIFY(!clock().isPlaying());
    QCOMPARE(list->currentIndex().row(), 1); // the library's selection was not touched
}

void TestStudioUi::scrubberSeeks()
{
    QVERIFY(load({ m_cmu }));
    ms::widgets::Scrubber* s = timeline()->scrubber();
    QVERIFY(s->isVisible());
    const double duration = clock().duration();
    QTest::mouseClick(s, Qt::LeftButton, Qt::NoModifier, QPoint(s->xForTime(duration / 2), s->height() / 2));
    QVERIFY2(std::abs(clock().time() - duration / 2) < 0.01 * duration, qPrintable(QString::number(clock().time())));
    // Dragging keeps seeking.
    QTest::mousePress(s, Qt::LeftButton, Qt::NoModifier, QPoint(s->xForTime(duration / 4), 5));
    QMouseEvent move(QEvent::MouseMove, QPointF(s->xForTime(0.75 * duration), 5),
        s->mapToGlobal(QPointF(s->xForTime(0.75 * duration), 5)), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(s, &move);
    QTest::mouseRelease(s, Qt::LeftButton, Qt::NoModifier, QPoint(s->xForTime(0.75 * duration), 5));
    QVERIFY(std::abs(clock().time() - 0.75 * duration) < 0.01 * duration);
    QVERIFY(std::abs(view()->clipFrame(0) - 0.75 * 2751) < 0.01 * 2751);
    // Clicking at the far left goes to frame 0.
    QTest::mouseClick(s, Qt::LeftButton, Qt::NoModifier, QPoint(0, 5));
    QCOMPARE(clock().frame(), 0);
}

void TestStudioUi::clipsOfDifferentRatesShareTheClock()
{
    // Boxing_Toes is 100 fps, 01_01 120 fps: at t = 1 s they show frames 100 and 120.
    QVERIFY(load({ m_cmu, m_boxing }));
    QCOMPARE(view()->clipCount(), 2);
    clock().seek(1.0);
    QCOMPARE(view()->clipFrame(0), 120);
    QCOMPARE(view()->clipFrame(1), 100);
    // The timeline counts frames of the faster clip.
    QCOMPARE(clock().frame(), 120);
    // Past 01_01's end (22.9 s) it loops on its own while Boxing_Toes (30.7 s) goes on.
    clock().seek(25.0);
    QCOMPARE(view()->clipFrame(1), 2500);
    QCOMPARE(view()->clipFrame(0), 3000 - 2752);
}

void TestStudioUi::footContactsAreFound()
{
    QVERIFY(load({ m_cmu }));
    const ms::render::ClipAnalysis& a = *m_window->document().library().at(0).analysis;
    QCOMPARE(view()->clipAnalysis(0), &a); // the view draws the analysis the loader made
    QVERIFY(a.contacts.feet.size() >= 4); // ankles and toes of both sides
    auto share = [](const std::vector<bool>& v) {
        return double(std::count(v.begin(), v.end(), true)) / double(std::max<std::size_t>(1, v.size()));
    };
    // 01_01 (forward jumps, standing between them): feet are often, but not always, planted.
    QVERIFY2(share(a.leftContact()) > 0.2 && share(a.leftContact()) < 0.95,
        qPrintable(QString::number(share(a.leftContact()))));
    QVERIFY(share(a.rightContact()) > 0.2 && share(a.rightContact()) < 0.95);
    QCOMPARE(a.rootPath.size(), std::size_t(2752));
}

void TestStudioUi::gridResizes()
{
    QVERIFY(load({ m_cmu }));
    auto* gridBox = timeline()->findChild<QSpinBox*>(QStringLiteral("gridBox"));
    QVERIFY(gridBox);
    gridBox->setValue(4);
    QCOMPARE(view()->gridSize(), 4);
    QCOMPARE(view()->gridShape(), QSize(2, 2));
    const QRect last = view()->cellRect(3);
    QVERIFY(last.left() > view()->width() / 3 && last.top() > view()->height() / 3);
    QCOMPARE(view()->cellAt(last.center()), 3);
    QCOMPARE(view()->cellClipCount(0), 1); // cell 0 keeps its clip
    QTest::keyClick(m_window->windowHandle(), Qt::Key_9, Qt::ControlModifier);
    QCOMPARE(view()->gridShape(), QSize(3, 3));
    QCOMPARE(gridBox->value(), 9);
}

void TestStudioUi::gridShrinkAndGrowKeepsClips()
{
    m_window->setGridSize(4);
    QVERIFY(load({ m_cmu, m_cmu3, m_boxing, m_cmu }, /*distribute=*/true));
    for (int c = 0; c < 4; ++c)
        QCOMPARE(view()->cellClipCount(c), 1);
    auto* gridBox = timeline()->findChild<QSpinBox*>(QStringLiteral("gridBox"));
    gridBox->setValue(1);
    QCOMPARE(view()->gridSize(), 1);
    QCOMPARE(view()->clipCount(), 1);
    QCOMPARE(m_window->clipCount(), 4); // the library keeps every clip
    QVERIFY2(m_window->statusBar()->currentMessage().contains(QStringLiteral("kept")),
        qPrintable(m_window->statusBar()->currentMessage()));
    // The clock counts only what is shown: 01_01 alone.
    QCOMPARE(clock().frameCount(), 2752);
    gridBox->setValue(4);
    for (int c = 0; c < 4; ++c)
        QCOMPARE(view()->cellClipCount(c), 1);
    QCOMPARE(view()->clip(2), m_window->document().library().at(2).clip.get());
    QCOMPARE(view()->clip(3), m_window->document().library().at(3).clip.get());
}

void TestStudioUi::everyCharacterStaysInViewThroughPlayback()
{
    // 01_01 jumps about 4 m forward; 01_03 and Boxing_Toes move less; each loops on its own length.
    m_window->setGridSize(4);
    QVERIFY(load({ m_cmu, m_cmu3, m_boxing, m_cmu }, /*distribute=*/true));
    QCOMPARE(view()->clipCount(), 4);
    const int steps = 60;
    for (int i = 0; i <= steps; ++i) {
        clock().seek(clock().duration() * i / steps);
        for (int k = 0; k < view()->clipCount(); ++k) {
            const QRectF inView = view()->clipScreenRect(k);
            const QRectF cell = QRectF(view()->cellRect(view()->clipCell(k)));
            QVERIFY2(!inView.isEmpty() && cell.contains(inView),
                qPrintable(
                    QStringLiteral("t = %1 s: clip %2 at (%3, %4)-(%5, %6) leaves its viewport (%7, %8)-(%9, %10)")
                        .arg(clock().time())
                        .arg(k)
                        .arg(inView.left())
                        .arg(inView.top())
                        .arg(inView.right())
                        .arg(inView.bottom())
                        .arg(cell.left())
                        .arg(cell.top())
                        .arg(cell.right())
                        .arg(cell.bottom())));
        }
    }
    // And while really playing (fast).
    clock().seek(0.0);
    clock().setSpeed(4.0);
    clock().play();
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 1500) {
        QTest::qWait(50);
        for (int k = 0; k < view()->clipCount(); ++k)
            QVERIFY(QRectF(view()->cellRect(view()->clipCell(k))).contains(view()->clipScreenRect(k)));
    }
    clock().pause();
    QVERIFY(clock().time() > 0.0);
}

void TestStudioUi::dropOnGridCellAndDragFromLibrary()
{
    m_window->setGridSize(4);
    QVERIFY(load({ m_cmu, m_boxing }));
    // A file from a file manager onto the bottom-right cell.
    QVERIFY(dropFile(*view(), m_cmu3, view()->cellRect(3).center()));
    QVERIFY(waitLoaded());
    QCOMPARE(view()->cellClipCount(3), 1);
    QCOMPARE(view()->activeCell(), 3);
    QCOMPARE(m_window->clipCount(), 3);
    // A library clip (row 0, 01_01) onto cell 2: shown there, not loaded again.
    QMimeData mime;
    mime.setData(QString::fromLatin1(ms::widgets::MainWindow::kClipMimeType), "0");
    QVERIFY(drop(*view(), mime, view()->cellRect(2).center()));
    QCOMPARE(view()->cellClipCount(2), 1);
    QCOMPARE(m_window->clipCount(), 3);
    QCOMPARE(view()->clip(view()->clipCount() - 2), view()->clip(0)); // the same clip object
    // What the library puts into a drag: the row and the file's URL.
    QAbstractItemView* list = library();
    QVERIFY(list);
    QCOMPARE(list->defaultDropAction(), Qt::CopyAction); // a drop never removes the row
    std::unique_ptr<QMimeData> dragged(list->model()->mimeData({ list->model()->index(2, 0) }));
    QVERIFY(dragged);
    QCOMPARE(dragged->data(QString::fromLatin1(ms::widgets::MainWindow::kClipMimeType)), QByteArray("2"));
    QCOMPARE(dragged->urls().value(0).toLocalFile(), m_cmu3);
    // Two files at once onto cell 1.
    QMimeData two;
    two.setUrls({ QUrl::fromLocalFile(m_boxing), QUrl::fromLocalFile(m_cmu3) });
    QVERIFY(drop(*view(), two, view()->cellRect(1).center()));
    QVERIFY(waitLoaded());
    QCOMPARE(view()->cellClipCount(1), 2);
    QCOMPARE(m_window->clipCount(), 5);
}

void TestStudioUi::loadErrorKeepsEverything()
{
    QVERIFY(load({ m_cmu }));
    const std::filesystem::path garbage = ms::test::outputDir("studio_ui") / "garbage.bvh";
    {
        QFile f(QString::fromStdString(garbage.string()));
        QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
        static const char bytes[] = "HIERARCHY\nROOT \x01\xfe\xff\n{\n  OFFSET 0 0\n";
        f.write(bytes, sizeof bytes - 1);
    }
    QVERIFY(dropFile(*view(), QString::fromStdString(garbage.string()), view()->cellRect(0).center()));
    QVERIFY(waitLoaded());
    const QString status = m_window->statusBar()->currentMessage();
    QVERIFY2(status.contains(QStringLiteral("garbage.bvh:")), qPrintable(status));
    QVERIFY2(m_window->lastError().contains(QStringLiteral("garbage.bvh:")), qPrintable(m_window->lastError()));
    auto* bar = m_window->findChild<ms::widgets::MessageBar*>(QStringLiteral("messageBar"));
    QVERIFY(bar && bar->isVisible());
    // What is not printable in the file is escaped, never shown raw.
    for (QChar c : bar->text())
        QVERIFY2(c.isPrint() || c == QLatin1Char('\n'), qPrintable(bar->text()));
    QCOMPARE(view()->clipCount(), 1);
    QCOMPARE(m_window->clipCount(), 1);
}

void TestStudioUi::bannerGoesAfterALaterSuccess()
{
    const QString missing = QStringLiteral("/nonexistent/walk.bvh");
    // One batch: the failure stays visible although the other file of the batch loads.
    m_window->openFiles({ missing, m_cmu });
    QVERIFY(waitLoaded());
    auto* bar = m_window->findChild<ms::widgets::MessageBar*>(QStringLiteral("messageBar"));
    QVERIFY(bar->isVisible());
    QVERIFY(bar->text().contains(QStringLiteral("walk.bvh")));
    // A later, successful load: the banner goes.
    QVERIFY(load({ m_boxing }));
    QVERIFY(!bar->isVisible());
    QVERIFY(m_window->lastError().isEmpty());
}

void TestStudioUi::removeClipFromLibrary()
{
    QVERIFY(load({ m_cmu, m_boxing }));
    m_window->document().library().clearCell(0); // neither is shown now
    m_window->showClipInCell(1, 0); // Boxing_Toes is
    QAbstractItemView* list = library();
    // Not shown: Delete removes it at once.
    QTest::mouseClick(
        list->viewport(), Qt::LeftButton, Qt::NoModifier, list->visualRect(list->model()->index(0, 0)).center());
    QTest::keyClick(list, Qt::Key_Delete);
    QCOMPARE(m_window->clipCount(), 1);
    QCOMPARE(list->model()->index(0, 0).data().toString(), QStringLiteral("Boxing_Toes.bvh"));
    QCOMPARE(view()->clipCount(), 1);
    // Shown: the user is asked; Cancel keeps it, Yes removes it from the library and the view.
    auto answer = [](QMessageBox::StandardButton button) {
        QTimer::singleShot(100, [button] {
            auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
            QVERIFY(box && box->objectName() == QStringLiteral("removeClipQuestion"));
            box->button(button)->click();
        });
    };
    list->setCurrentIndex(list->model()->index(0, 0));
    answer(QMessageBox::Cancel);
    QTest::keyClick(list, Qt::Key_Delete);
    QCOMPARE(m_window->clipCount(), 1);
    QCOMPARE(view()->clipCount(), 1);
    answer(QMessageBox::Yes);
    QTest::keyClick(list, Qt::Key_Delete);
    QCOMPARE(m_window->clipCount(), 0);
    QCOMPARE(view()->clipCount(), 0);
    QCOMPARE(clock().duration(), 0.0);
}

void TestStudioUi::cameraBindings()
{
    QVERIFY(load({ m_cmu }));
    view()->setActiveCell(0);
    auto moved = [&](Qt::MouseButton b, Qt::KeyboardModifiers m, QPointF d) {
        const QVector3D p0 = view()->cameraPosition(), f0 = view()->cameraFocalPoint();
        dragInView(view(), b, m, d);
        return std::pair { view()->cameraPosition() - p0, view()->cameraFocalPoint() - f0 };
    };
    // Blender: middle = orbit (focal point stays), Shift+middle = pan (focal point moves).
    auto [orbitP, orbitF] = moved(Qt::MiddleButton, Qt::NoModifier, { 80, 0 });
    QVERIFY2(orbitP.length() > 0.1f && orbitF.length() < 1e-3f, "middle drag should orbit");
    auto [panP, panF] = moved(Qt::MiddleButton, Qt::ShiftModifier, { 40, 20 });
    QVERIFY2(panF.length() > 0.01f, "shift+middle drag should pan");
    // Maya: Alt+left orbit, Alt+middle pan, Alt+right zoom (distance changes, direction kept).
    auto [mOrbitP, mOrbitF] = moved(Qt::LeftButton, Qt::AltModifier, { 0, 40 });
    QVERIFY(mOrbitP.length() > 0.05f && mOrbitF.length() < 1e-3f);
    auto [mPanP, mPanF] = moved(Qt::MiddleButton, Qt::AltModifier, { 30, 0 });
    QVERIFY(mPanF.length() > 0.01f);
    const float d0 = (view()->cameraPosition() - view()->cameraFocalPoint()).length();
    moved(Qt::RightButton, Qt::AltModifier, { 0, -60 });
    const float d1 = (view()->cameraPosition() - view()->cameraFocalPoint()).length();
    QVERIFY2(std::abs(d1 - d0) > 0.05f, "alt+right drag should zoom");
    // Wheel zooms.
    const QPointF c = QPointF(view()->cellRect(0).center());
    QWheelEvent wheel(
        c, view()->mapToGlobal(c), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(view(), &wheel);
    const float d2 = (view()->cameraPosition() - view()->cameraFocalPoint()).length();
    QVERIFY(d2 < d1);
    // F frames all again: the camera looks at the clip (focal point near its hips height).
    QTest::keyClick(view(), Qt::Key_F);
    QVERIFY(view()->cameraFocalPoint().y() > 0.3f && view()->cameraFocalPoint().y() < 1.5f);
}

void TestStudioUi::togglesReachTheView()
{
    m_window->setGridSize(4);
    QVERIFY(load({ m_cmu }));
    timeline()->findChild<QCheckBox*>(QStringLiteral("inPlaceBox"))->click();
    QVERIFY(view()->inPlace());
    QVERIFY(m_window->findChild<QAction*>(QStringLiteral("inPlaceAction"))->isChecked());
    timeline()->findChild<QCheckBox*>(QStringLiteral("inPlaceBox"))->click();
    QVERIFY(!view()->inPlace());
    timeline()->findChild<QCheckBox*>(QStringLiteral("followBox"))->click();
    QVERIFY(view()->followRoot());
    // Following: the camera moves with the root as time passes.
    view()->setActiveCell(0);
    const QVector3D before = view()->cameraFocalPoint();
    clock().seek(0.6 * clock().duration());
    QVERIFY((view()->cameraFocalPoint() - before).length() > 0.05f);
    m_window->findChild<QAction*>(QStringLiteral("followAction"))->trigger(); // the menu, this time
    QVERIFY(!view()->followRoot());
    QVERIFY(!timeline()->findChild<QCheckBox*>(QStringLiteral("followBox"))->isChecked());
    // Linked cameras: every cell sees through cell 0's camera.
    timeline()->findChild<QCheckBox*>(QStringLiteral("linkBox"))->click();
    QVERIFY(view()->linkedCameras());
    view()->setActiveCell(0);
    const QVector3D a = view()->cameraPosition();
    view()->setActiveCell(3);
    QCOMPARE(view()->cameraPosition(), a);
    timeline()->findChild<QCheckBox*>(QStringLiteral("linkBox"))->click();
    QVERIFY(!view()->linkedCameras());
}

void TestStudioUi::speedMenuShowsTheSpeed()
{
    auto* menu = m_window->findChild<QMenu*>(QStringLiteral("speedMenu"));
    QVERIFY(menu);
    auto checked = [&] {
        QString out;
        for (QAction* a : menu->actions())
            if (a->isChecked())
                out += a->text();
        return out;
    };
    QCOMPARE(checked(), QStringLiteral("1x"));
    auto* box = timeline()->findChild<QComboBox*>(QStringLiteral("speedBox"));
    QVERIFY(box);
    menu->actions().at(3)->trigger(); // 2x
    QCOMPARE(clock().speed(), 2.0);
    QCOMPARE(checked(), QStringLiteral("2x"));
    QCOMPARE(box->currentText(), QStringLiteral("2x"));
    clock().setSpeed(0.25);
    QCOMPARE(checked(), QStringLiteral("0.25x"));
    QCOMPARE(box->currentText(), QStringLiteral("0.25x"));
}

void TestStudioUi::shortcutListOpens()
{
    QTest::keyClick(m_window->windowHandle(), Qt::Key_F1);
    QDialog* dialog = nullptr;
    QTRY_VERIFY((dialog = m_window->findChild<QDialog*>(QStringLiteral("shortcutsDialog"))) != nullptr);
    QTRY_VERIFY(dialog->isVisible());
    QString text;
    for (QLabel* l : dialog->findChildren<QLabel*>())
        text += l->text();
    for (const char* key : { "Space", "Left / Right", "End", "Ctrl+1", "Delete", "F1" })
        QVERIFY2(text.contains(QString::fromLatin1(key)), key);
    dialog->close();
}

void TestStudioUi::aboutShowsVersionModelsAndLicence()
{
    // The version as the studio program prints it, the licence as the repository holds it.
    QProcess studio;
    studio.start(QStringLiteral(MS_STUDIO), { QStringLiteral("--version") });
    QVERIFY(studio.waitForFinished(60000) && studio.exitCode() == 0);
    const QString versionLine = QString::fromUtf8(studio.readAllStandardOutput()).trimmed();
    QVERIFY2(versionLine.startsWith(QStringLiteral("motionstyle-studio ")), qPrintable(versionLine));
    const QString version = versionLine.section(' ', 1);
    QFile licenceFile(QStringLiteral(MS_SOURCE_DIR "/resources/licence-models.txt"));
    QVERIFY(licenceFile.open(QIODevice::ReadOnly));
    const QString licence = QString::fromUtf8(licenceFile.readAll()).simplified();
    QVERIFY(licence.contains(QStringLiteral("CC BY-NC 4.0")));

    // The models' folder shown is the one the models load from: here $MOTIONSTYLE_MODELS's.
    const QString models = QString::fromStdString(ms::test::outputDir("about-models").string());
    qputenv("MOTIONSTYLE_MODELS", models.toUtf8());
    QAction* about = m_window->findChild<QAction*>(QStringLiteral("aboutAction"));
    QVERIFY(about);
    bool inHelpMenu = false; // reachable from the menu bar's Help menu
    for (QAction* menu : m_window->menuBar()->actions())
        inHelpMenu
            |= menu->text() == QStringLiteral("&Help") && menu->menu() && menu->menu()->actions().contains(about);
    QVERIFY(inHelpMenu);
    about->trigger();
    qunsetenv("MOTIONSTYLE_MODELS");
    QDialog* dialog = nullptr;
    QTRY_VERIFY((dialog = m_window->findChild<QDialog*>(QStringLiteral("aboutDialog"))) != nullptr);
    QTRY_VERIFY(dialog->isVisible());
    auto shown = [dialog](const char* name) {
        QLabel* label = dialog->findChild<QLabel*>(QLatin1String(name));
        if (!label)
            return QString();
        QTextDocument doc;
        doc.setHtml(label->text());
        return doc.toPlainText().simplified();
    };
    QVERIFY2(shown("aboutTitle").startsWith(QStringLiteral("MotionStyle ") + version + ' '),
        qPrintable(shown("aboutTitle")));
    QVERIFY2(shown("aboutVersions").contains(QStringLiteral("Qt ") + QString::fromLatin1(qVersion())),
        qPrintable(shown("aboutVersions")));
    QVERIFY2(shown("aboutModels").endsWith(models), qPrintable(shown("aboutModels")));
    QCOMPARE(shown("aboutLicence"), licence);
    QVERIFY(dialog->findChild<QLabel*>(QStringLiteral("aboutLicence"))
                ->text()
                .contains(QStringLiteral("href=\"https://creativecommons.org/licenses/by-nc/4.0/\"")));
    dialog->close();
}

void TestStudioUi::settingsPersistAndCommandLineWins()
{
    m_window->setGridSize(4);
    clock().setLoop(false);
    clock().setSpeed(2.0);
    m_window->document().options().setFollowRoot(true);
    m_window->document().options().setLinkedCameras(true);
    QVERIFY(load({ m_cmu3 }));
    m_window->close(); // saves
    {
        // Kept: grid, loop. Started fresh: speed, Follow root, Link cameras.
        ms::widgets::MainWindow second;
        QCOMPARE(second.sceneView()->gridSize(), 4);
        QVERIFY(!second.document().clock().loop());
        QCOMPARE(second.document().clock().speed(), 1.0);
        QVERIFY(!second.document().options().followRoot());
        QVERIFY(!second.document().options().linkedCameras());
        QVERIFY(second.recentFiles().contains(m_cmu3));
        // Without --grid the saved grid stays, and the clips spread over it.
        second.start({ { m_cmu, m_boxing }, 0, 0 });
        QVERIFY(QTest::qWaitFor([&] { return second.pendingLoads() == 0; }, 30000));
        QCOMPARE(second.sceneView()->gridSize(), 4);
        QCOMPARE(second.sceneView()->cellClipCount(1), 1);
    }
    // --grid 1 wins over the saved 4; --frame is applied once the clips are in.
    ms::widgets::MainWindow third;
    QCOMPARE(third.sceneView()->gridSize(), 4);
    third.start({ { m_cmu, m_boxing }, 1, 240 });
    QCOMPARE(third.sceneView()->gridSize(), 1);
    QVERIFY(QTest::qWaitFor([&] { return third.pendingLoads() == 0; }, 30000));
    QTRY_COMPARE(third.document().clock().frame(), 240);
    QCOMPARE(third.sceneView()->cellClipCount(0), 2);
}

int main(int argc, char** argv)
{
    if (!ms::test::prepareGuiTest("studio_ui"))
        return ms::test::kNoDisplay;
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MotionStyleTest"));
    QApplication::setApplicationName(QStringLiteral("tst_studio_ui"));
    TestStudioUi test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "tst_studio_ui.moc"
