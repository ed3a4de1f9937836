// The studio under Xvfb: drag and drop loading, error reporting, and what the viewport renders.
// Run with: xvfb-run -a -s "-screen 0 1920x1080x24" ctest -L gui

#include "gui/gui_test_main.h"
#include "render/palette.h"
#include "render/scene_view.h"
#include "render/skeleton_geometry.h"
#include "test_utils.h"
#include "widgets/main_window.h"
#include "widgets/message_bar.h"
#include "widgets/session/clip_loader.h"

#include <QAbstractItemView>
#include <QApplication>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QFile>
#include <QMimeData>
#include <QMouseEvent>
#include <QSettings>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTest>
#include <QUrl>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <vector>

namespace {

// Sends what a file manager's drop sends; returns whether the window accepted enter and drop.
bool dropFile(QWidget& target, const QString& file)
{
    QMimeData mime;
    mime.setUrls({ QUrl::fromLocalFile(file) });
    QDragEnterEvent enter(QPoint(50, 50), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(&target, &enter);
    if (!enter.isAccepted())
        return false;
    QDropEvent drop(QPointF(50, 50), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(&target, &drop);
    return drop.isAccepted();
}

// Share of pixels where some channel differs by more than `tolerance`.
double differingFraction(const QImage& a, const QImage& b, int tolerance = 16)
{
    if (a.size() != b.size() || a.isNull())
        return 1.0;
    qint64 differing = 0;
    for (int y = 0; y < a.height(); ++y) {
        const auto* pa = reinterpret_cast<const QRgb*>(a.constScanLine(y));
        const auto* pb = reinterpret_cast<const QRgb*>(b.constScanLine(y));
        for (int x = 0; x < a.width(); ++x) {
            const int d = std::max({ std::abs(qRed(pa[x]) - qRed(pb[x])), std::abs(qGreen(pa[x]) - qGreen(pb[x])),
                std::abs(qBlue(pa[x]) - qBlue(pb[x])) });
            if (d > tolerance)
                ++differing;
        }
    }
    return double(differing) / (double(a.width()) * a.height());
}

// Pixels inside `region` with the hue of `colour` (lit or shaded), saturated enough not to be floor or sky.
int pixelsOfColour(const QImage& image, const QRect& region, const QColor& colour)
{
    const int hue = colour.hsvHue();
    int count = 0;
    for (int y = region.top(); y <= region.bottom(); ++y) {
        for (int x = region.left(); x <= region.right(); ++x) {
            const QColor c = QColor::fromRgb(image.pixel(x, y));
            const int dh = std::abs(c.hsvHue() - hue);
            if (c.hsvHue() >= 0 && std::min(dh, 360 - dh) <= 14 && c.hsvSaturationF() > 0.45 && c.valueF() > 0.25)
                ++count;
        }
    }
    return count;
}

QRect middleRegion(const QImage& image)
{
    return QRect(image.width() / 4, image.height() / 6, image.width() / 2, image.height() * 2 / 3);
}

} // namespace

class TestStudio : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void init();
    void cleanup();
    void skeletonGeometrySkipsReferenceLinks();
    void bandaiReferenceRootIsNotDrawn();
    void dropLoadsClip();
    void dropGarbageShowsErrorAndKeepsClip();
    void renderShowsSkeleton();
    void frameChangesImage();
    void dragOrbitsCamera();

private:
    ms::render::SceneView* view() const { return m_window->sceneView(); }
    // Loads 01_01.bvh into the fresh window and waits for it.
    bool loadClip();
    void saveOnFailure(const QImage& image, const char* name) const
    {
        image.save(QString::fromStdString((ms::test::outputDir("studio") / name).string()));
    }

    QString m_bvh;
    std::unique_ptr<ms::widgets::MainWindow> m_window;
    QImage m_empty;
};

void TestStudio::initTestCase()
{
    m_bvh = QString::fromStdString((ms::test::assimpModels() / "BVH" / "01_01.bvh").string());
    if (!QFile::exists(m_bvh))
        QSKIP("assimp-testmodels is not installed (no 01_01.bvh)");
}

// Every case starts from a fresh, empty window and loads what it needs.
void TestStudio::init()
{
    QSettings().clear();
    m_window = std::make_unique<ms::widgets::MainWindow>();
    m_window->resize(1000, 700);
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    if (m_empty.isNull()) {
        m_empty = view()->renderImage();
        QVERIFY(!m_empty.isNull());
        QCOMPARE(m_empty.size(), view()->size() * view()->devicePixelRatioF());
        // The empty scene (floor and sky) has no clip colour in it.
        QCOMPARE(pixelsOfColour(m_empty, middleRegion(m_empty), ms::render::clipColour(0)), 0);
    }
}

void TestStudio::cleanup()
{
    m_window.reset();
}

bool TestStudio::loadClip()
{
    m_window->openFile(m_bvh);
    return QTest::qWaitFor([&] { return m_window->pendingLoads() == 0; }, 30000) && m_window->clipCount() == 1;
}

// Which links are drawn, without GL: CMU's zero-length links and Bandai-Namco's static joint_Root link
// (which would draw a stick from the origin to the hips) are left out; units are guessed.
void TestStudio::skeletonGeometrySkipsReferenceLinks()
{
    auto cmu = ms::session::loadClip(m_bvh);
    QVERIFY(cmu.ok());
    const ms::render::SkeletonGeometry& cmuGeometry = *cmu->geometry;
    QVERIFY(cmuGeometry.scale().unit == ms::io::LengthUnit::CmuUnit);
    QVERIFY(cmuGeometry.scale().standingHeight > 1.4 && cmuGeometry.scale().standingHeight < 1.9);
    const ms::io::Skeleton& sk = cmu->clip->skeleton;
    for (const ms::render::Bone& b : cmuGeometry.bones()) {
        QVERIFY2(sk.joints[std::size_t(b.child)].name != "LHipJoint", "zero-length link drawn");
        QVERIFY(b.radius > 0.0 && b.radius <= ms::render::kMaxBoneRadius);
    }
    QVERIFY(cmuGeometry.bones().size() >= 20);
}

// Bandai-Namco's static joint_Root would draw a stick from the origin to the hips. Reads
// ../shared/data: runs as the ctest 'tst_studio_data' (label data).
void TestStudio::bandaiReferenceRootIsNotDrawn()
{
    if (!qEnvironmentVariableIsSet("MS_DATA_TESTS"))
        QSKIP("reads ../shared/data: run as the 'data' test tst_studio_data");
    const std::filesystem::path bandaiDir = ms::test::sharedData() / "bandai-namco" / "dataset-2" / "data";
    const std::filesystem::path bandai = bandaiDir / "dataset-2_run_normal_002.bvh";
    QVERIFY2(std::filesystem::exists(bandai), bandai.c_str());
    auto clip = ms::session::loadClip(QString::fromStdString(bandai.string()));
    QVERIFY2(clip.ok(), clip.ok() ? "" : ms::toDisplayString(clip.error()).c_str());
    const ms::render::SkeletonGeometry& geometry = *clip->geometry;
    QVERIFY(geometry.scale().unit == ms::io::LengthUnit::Centimetre);
    const int root = clip->clip->skeleton.find("joint_Root");
    QVERIFY(root >= 0);
    for (const ms::render::Bone& b : geometry.bones())
        QVERIFY2(b.parent != root, "the static reference root's link to the hips is drawn");
    QCOMPARE(geometry.centreJoint(), clip->clip->skeleton.find("Hips"));
    QCOMPARE(int(geometry.bones().size()), 20);
}

void TestStudio::dropLoadsClip()
{
    QVERIFY(dropFile(*m_window, m_bvh));
    QVERIFY(QTest::qWaitFor([&] { return m_window->pendingLoads() == 0; }, 30000));
    QCOMPARE(m_window->clipCount(), 1);
    auto* list = m_window->findChild<QAbstractItemView*>(QStringLiteral("clipList"));
    QVERIFY(list);
    QCOMPARE(list->model()->rowCount(), 1);
    QCOMPARE(list->model()->index(0, 0).data().toString(), QStringLiteral("01_01.bvh"));
    QVERIFY2(m_window->statusBar()->currentMessage().contains(QStringLiteral("01_01.bvh")),
        qPrintable(m_window->statusBar()->currentMessage()));
    QCOMPARE(m_window->document().library().at(0).unitName, QStringLiteral("CMU units"));
    QVERIFY(m_window->recentFiles().contains(m_bvh));
}

void TestStudio::dropGarbageShowsErrorAndKeepsClip()
{
    QVERIFY(loadClip());
    const std::filesystem::path garbage = ms::test::outputDir("studio") / "garbage.bvh";
    {
        QFile f(QString::fromStdString(garbage.string()));
        QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
        f.write("this is not a motion file\n\x01\x02\x03 MOTION?\n");
    }
    QVERIFY(dropFile(*m_window, QString::fromStdString(garbage.string())));
    QVERIFY(QTest::qWaitFor([&] { return m_window->pendingLoads() == 0; }, 30000));

    const QString status = m_window->statusBar()->currentMessage();
    QVERIFY2(status.contains(QStringLiteral("garbage.bvh")), qPrintable(status));
    // The reader's position (file:line:col) reaches the user.
    QVERIFY2(status.contains(QStringLiteral("garbage.bvh:1:")), qPrintable(status));
    auto* bar = m_window->findChild<ms::widgets::MessageBar*>(QStringLiteral("messageBar"));
    QVERIFY(bar);
    QVERIFY(bar->isVisible());
    QCOMPARE(bar->kind(), ms::widgets::MessageBar::Kind::Error);
    QVERIFY(bar->text().contains(QStringLiteral("garbage.bvh")));

    QCOMPARE(m_window->clipCount(), 1);
    QCOMPARE(view()->clipCount(), 1);
    QCOMPARE(m_window->findChild<QAbstractItemView*>(QStringLiteral("clipList"))->model()->rowCount(), 1);
}

void TestStudio::renderShowsSkeleton()
{
    QVERIFY(loadClip());
    QTRY_COMPARE(view()->size() * view()->devicePixelRatioF(), m_empty.size());

    m_window->document().clock().seekFrame(100);
    QCOMPARE(view()->clipFrame(0), 100);
    const QImage image = view()->renderImage();
    QCOMPARE(image.size(), m_empty.size());

    const double changed = differingFraction(image, m_empty);
    if (changed <= 0.02)
        saveOnFailure(image, "renderShowsSkeleton.png");
    QVERIFY2(changed > 0.02, qPrintable(QStringLiteral("only %1 % of pixels changed").arg(100 * changed)));

    const QRect middle = middleRegion(image);
    const int skeleton = pixelsOfColour(image, middle, ms::render::clipColour(0));
    const double share = double(skeleton) / (double(middle.width()) * middle.height());
    if (share <= 0.005)
        saveOnFailure(image, "renderShowsSkeleton.png");
    QVERIFY2(share > 0.005, qPrintable(QStringLiteral("clip colour covers %1 % of the middle").arg(100 * share)));
    // For a look at the whole window (not compared).
    m_window->grab().save(QString::fromStdString((ms::test::outputDir("studio") / "main_window.png").string()));
}

void TestStudio::frameChangesImage()
{
    QVERIFY(loadClip());
    ms::session::Clock& clock = m_window->document().clock();
    clock.seekFrame(0);
    const QImage first = view()->renderImage();
    clock.seekFrame(400);
    QCOMPARE(view()->clipFrame(0), 400);
    const QImage later = view()->renderImage();
    const double changed = differingFraction(first, later);
    QVERIFY2(changed > 0.002, qPrintable(QStringLiteral("frame 0 vs 400: %1 % changed").arg(100 * changed)));
    // Same frame again renders the same image (deterministic llvmpipe).
    clock.seekFrame(0);
    QVERIFY(differingFraction(first, view()->renderImage()) < 0.001);
}

void TestStudio::dragOrbitsCamera()
{
    QVERIFY(loadClip());
    const QVector3D before = view()->cameraPosition();
    const QPointF a(view()->width() / 2.0, view()->height() / 2.0), b = a + QPointF(120, 30);
    QMouseEvent press(
        QEvent::MouseButtonPress, a, view()->mapToGlobal(a), Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(view(), &press);
    QMouseEvent move(QEvent::MouseMove, b, view()->mapToGlobal(b), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(view(), &move);
    QMouseEvent release(
        QEvent::MouseButtonRelease, b, view()->mapToGlobal(b), Qt::LeftButton, Qt::NoButton, Qt::NoModifier);
    QCoreApplication::sendEvent(view(), &release);
    const QVector3D after = view()->cameraPosition();
    QVERIFY2((after - before).length() > 0.1, "a left drag should orbit the camera");
    // The orbit keeps the camera above the floor.
    QVERIFY(after.y() > 0.0f);
}

int main(int argc, char** argv)
{
    if (!ms::test::prepareGuiTest("studio"))
        return ms::test::kNoDisplay;
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MotionStyleTest"));
    QApplication::setApplicationName(QStringLiteral("tst_studio"));
    TestStudio test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "tst_studio.moc"
