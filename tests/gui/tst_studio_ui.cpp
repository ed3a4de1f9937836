// The studio's timeline, grid, camera bindings and drag and drop, driven by real Qt events under Xvfb.
// Run with: xvfb-run -a -s "-screen 0 1920x1080x24" ctest -R tst_studio_ui

#include "render/scene_view.h"
#include "gui/gui_test_main.h"
#include "test_utils.h"
#include "widgets/main_window.h"
#include "widgets/message_bar.h"
#include "widgets/timeline.h"

#include <QApplication>
#include <QCheckBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QLabel>
#include <QListWidget>
#include <QMimeData>
#include <QMouseEvent>
#include <QScreen>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTest>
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
    void dropOnViewportLoadsClip();
    void keysMoveTheFrame();
    void spaceTogglesPlay();
    void scrubberSeeks();
    void clipsOfDifferentRatesShareTheClock();
    void footContactsAreFound();
    void gridResizes();
    void dropOnGridCellAndDragFromLibrary();
    void loadErrorKeepsEverything();
    void cameraBindings();
    void togglesReachTheView();
    void settingsPersist();
    void cleanupTestCase();

private:
    ms::render::SceneView* view() const { return m_window->sceneView(); }
    ms::widgets::Timeline* timeline() const { return m_window->timeline(); }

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
    QSettings().clear();
    m_window = std::make_unique<ms::widgets::MainWindow>();
    m_window->resize(1100, 750);
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
}

void TestStudioUi::dropOnViewportLoadsClip()
{
    QCOMPARE(view()->gridSize(), 1);
    QVERIFY(dropFile(*view(), m_cmu, view()->rect().center()));
    QCOMPARE(m_window->clipCount(), 1);
    QCOMPARE(view()->cellClipCount(0), 1);
    QCOMPARE(timeline()->frameCount(), 2752); // 01_01.bvh: 2752 frames at 120 fps
    QVERIFY(std::abs(timeline()->frameTime() - 1.0 / 120.0) < 1e-6);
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
    view()->setFocus();
    QCOMPARE(view()->frame(), 0);
    QTest::keyClick(view(), Qt::Key_Right);
    QCOMPARE(view()->frame(), 1);
    QCOMPARE(timeline()->frame(), 1);
    QTest::keyClick(view(), Qt::Key_Up);
    QCOMPARE(view()->frame(), 11);
    QTest::keyClick(view(), Qt::Key_Down);
    QCOMPARE(view()->frame(), 1);
    QTest::keyClick(view(), Qt::Key_Left);
    QCOMPARE(view()->frame(), 0);
    // Looping: one step back from frame 0 wraps to the last frame; without loop it stays.
    timeline()->setLoop(true);
    QTest::keyClick(m_window.get(), Qt::Key_Left);
    QCOMPARE(view()->frame(), view()->frameCount() - 1);
    timeline()->setLoop(false);
    QTest::keyClick(m_window.get(), Qt::Key_Right);
    QCOMPARE(view()->frame(), view()->frameCount() - 1);
    timeline()->setLoop(true);
    timeline()->seek(0.0);
    QCOMPARE(view()->frame(), 0);
    // The frame label shows frame and time.
    QTest::keyClick(view(), Qt::Key_Up);
    auto* label = timeline()->findChild<QLabel*>(QStringLiteral("frameLabel"));
    QVERIFY(label);
    QVERIFY2(label->text().contains(QStringLiteral("Frame 10 / 2751")), qPrintable(label->text()));
    QVERIFY2(label->text().contains(QStringLiteral("0.083 s")), qPrintable(label->text()));
}

void TestStudioUi::spaceTogglesPlay()
{
    timeline()->seek(0.0);
    timeline()->setSpeed(1.0);
    QVERIFY(!timeline()->isPlaying());
    QTest::keyClick(view(), Qt::Key_Space);
    QVERIFY(timeline()->isPlaying());
    QVERIFY(view()->isPlaying()); // reduced-cost rendering while playing
    QTRY_VERIFY_WITH_TIMEOUT(view()->time() > 0.05, 5000);
    QTest::keyClick(view(), Qt::Key_Space);
    QVERIFY(!timeline()->isPlaying());
    QVERIFY(!view()->isPlaying());
    const double stopped = view()->time();
    QTest::qWait(100);
    QCOMPARE(view()->time(), stopped);
    // Speed 4x covers about four times the clip time of 1x (generous bounds: a loaded machine).
    timeline()->seek(0.0);
    timeline()->setSpeed(4.0);
    QCOMPARE(timeline()->speed(), 4.0);
    timeline()->play();
    QTest::qWait(300);
    timeline()->pause();
    QVERIFY2(view()->time() > 0.4, qPrintable(QString::number(view()->time())));
    timeline()->setSpeed(1.0);
}

void TestStudioUi::scrubberSeeks()
{
    ms::widgets::Scrubber* s = timeline()->scrubber();
    QVERIFY(s->isVisible());
    const double duration = view()->duration();
    QTest::mouseClick(s, Qt::LeftButton, Qt::NoModifier, QPoint(s->xForTime(duration / 2), s->height() / 2));
    QVERIFY2(std::abs(view()->time() - duration / 2) < 0.01 * duration, qPrintable(QString::number(view()->time())));
    // Dragging keeps seeking.
    QTest::mousePress(s, Qt::LeftButton, Qt::NoModifier, QPoint(s->xForTime(duration / 4), 5));
    QMouseEvent move(QEvent::MouseMove, QPointF(s->xForTime(0.75 * duration), 5),
        s->mapToGlobal(QPointF(s->xForTime(0.75 * duration), 5)), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(s, &move);
    QTest::mouseRelease(s, Qt::LeftButton, Qt::NoModifier, QPoint(s->xForTime(0.75 * duration), 5));
    QVERIFY(std::abs(view()->time() - 0.75 * duration) < 0.01 * duration);
    // Clicking at the far left goes to frame 0.
    QTest::mouseClick(s, Qt::LeftButton, Qt::NoModifier, QPoint(0, 5));
    QCOMPARE(view()->frame(), 0);
}

void TestStudioUi::clipsOfDifferentRatesShareTheClock()
{
    // Boxing_Toes is 100 fps, 01_01 120 fps: at t = 1 s they show frames 100 and 120.
    QVERIFY(m_window->openFile(m_boxing));
    QCOMPARE(view()->clipCount(), 2);
    timeline()->seek(1.0);
    QCOMPARE(view()->clipFrame(0), 120);
    QCOMPARE(view()->clipFrame(1), 100);
    // The timeline counts frames of the faster clip.
    QCOMPARE(view()->frame(), 120);
    view()->removeClip(1);
    timeline()->seek(0.0);
}

void TestStudioUi::footContactsAreFound()
{
    const ms::render::ClipAnalysis& a = view()->clipAnalysis(0);
    QVERIFY(a.feet.size() >= 4); // ankles and toes of both sides
    auto share = [](const std::vector<bool>& v) {
        return double(std::count(v.begin(), v.end(), true)) / double(std::max<std::size_t>(1, v.size()));
    };
    // 01_01 (forward jumps, standing between them): feet are often, but not always, planted.
    QVERIFY2(
        share(a.leftContact) > 0.2 && share(a.leftContact) < 0.95, qPrintable(QString::number(share(a.leftContact))));
    QVERIFY(share(a.rightContact) > 0.2 && share(a.rightContact) < 0.95);
    QCOMPARE(a.rootPath.size(), std::size_t(2752));
}

void TestStudioUi::gridResizes()
{
    auto* gridBox = timeline()->findChild<QSpinBox*>(QStringLiteral("gridBox"));
    QVERIFY(gridBox);
    gridBox->setValue(4);
    QCOMPARE(view()->gridSize(), 4);
    QCOMPARE(view()->gridShape(), QSize(2, 2));
    const QRect last = view()->cellRect(3);
    QVERIFY(last.left() > view()->width() / 3 && last.top() > view()->height() / 3);
    QCOMPARE(view()->cellAt(last.center()), 3);
    QCOMPARE(view()->cellClipCount(0), 1); // cell 0 keeps its clip
    m_window->setGridSize(9);
    QCOMPARE(view()->gridShape(), QSize(3, 3));
    QCOMPARE(gridBox->value(), 9);
    m_window->setGridSize(4);
    QCOMPARE(view()->gridSize(), 4);
}

void TestStudioUi::dropOnGridCellAndDragFromLibrary()
{
    // A file from a file manager onto the bottom-right cell.
    QVERIFY(dropFile(*view(), m_cmu3, view()->cellRect(3).center()));
    QCOMPARE(view()->cellClipCount(3), 1);
    QCOMPARE(view()->activeCell(), 3);
    QCOMPARE(m_window->clipCount(), 3); // 01_01, Boxing_Toes (still in the library), 01_03
    // A library clip (row 0, 01_01) onto cell 2: shown there, not loaded again.
    QMimeData mime;
    mime.setData(QString::fromLatin1(ms::widgets::MainWindow::kClipMimeType), "0");
    QVERIFY(drop(*view(), mime, view()->cellRect(2).center()));
    QCOMPARE(view()->cellClipCount(2), 1);
    QCOMPARE(m_window->clipCount(), 3);
    QCOMPARE(&view()->clip(view()->clipCount() - 2), &view()->clip(0)); // the same clip object
    // What the library puts into a drag: the row and the file's URL.
    auto* list = m_window->findChild<QListWidget*>(QStringLiteral("clipList"));
    QVERIFY(list);
    QCOMPARE(list->defaultDropAction(), Qt::CopyAction); // a drop never removes the row
    std::unique_ptr<QMimeData> dragged(list->model()->mimeData({list->model()->index(2, 0)}));
    QVERIFY(dragged);
    QCOMPARE(dragged->data(QString::fromLatin1(ms::widgets::MainWindow::kClipMimeType)), QByteArray("2"));
    QCOMPARE(dragged->urls().value(0).toLocalFile(), m_cmu3);
    // Two files at once onto cell 1.
    QMimeData two;
    two.setUrls({ QUrl::fromLocalFile(m_boxing), QUrl::fromLocalFile(m_cmu3) });
    QVERIFY(drop(*view(), two, view()->cellRect(1).center()));
    QCOMPARE(view()->cellClipCount(1), 2);
    QCOMPARE(m_window->clipCount(), 5);
}

void TestStudioUi::loadErrorKeepsEverything()
{
    const std::filesystem::path garbage = ms::test::outputDir("studio_ui") / "garbage.bvh";
    {
        QFile f(QString::fromStdString(garbage.string()));
        QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
        f.write("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n");
    }
    const int clips = view()->clipCount(), library = m_window->clipCount();
    QVERIFY(dropFile(*view(), QString::fromStdString(garbage.string()), view()->cellRect(0).center()));
    const QString status = m_window->statusBar()->currentMessage();
    QVERIFY2(status.contains(QStringLiteral("garbage.bvh:")), qPrintable(status));
    QVERIFY2(m_window->lastError().contains(QStringLiteral("garbage.bvh:5:")), qPrintable(m_window->lastError()));
    auto* bar = m_window->findChild<ms::widgets::MessageBar*>(QStringLiteral("messageBar"));
    QVERIFY(bar && bar->isVisible());
    QCOMPARE(view()->clipCount(), clips);
    QCOMPARE(m_window->clipCount(), library);
    bar->hide();
}

void TestStudioUi::cameraBindings()
{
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
    timeline()->findChild<QCheckBox*>(QStringLiteral("inPlaceBox"))->click();
    QVERIFY(view()->inPlace());
    timeline()->findChild<QCheckBox*>(QStringLiteral("inPlaceBox"))->click();
    QVERIFY(!view()->inPlace());
    timeline()->findChild<QCheckBox*>(QStringLiteral("followBox"))->click();
    QVERIFY(view()->followRoot());
    // Following: the camera moves with the root as time passes.
    view()->setActiveCell(0);
    const QVector3D before = view()->cameraFocalPoint();
    timeline()->seek(0.6 * view()->duration());
    QVERIFY((view()->cameraFocalPoint() - before).length() > 0.05f);
    timeline()->findChild<QCheckBox*>(QStringLiteral("followBox"))->click();
    QVERIFY(!view()->followRoot());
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

void TestStudioUi::settingsPersist()
{
    timeline()->setSpeed(2.0);
    timeline()->setLoop(false);
    m_window->close(); // saves
    ms::widgets::MainWindow second;
    QCOMPARE(second.sceneView()->gridSize(), 4);
    QCOMPARE(second.timeline()->speed(), 2.0);
    QVERIFY(!second.timeline()->loop());
    QVERIFY(second.recentFiles().contains(m_cmu3));
}

void TestStudioUi::cleanupTestCase()
{
    m_window.reset();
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
