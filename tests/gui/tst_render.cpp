// Render tests against baseline images, following F3D's protocol: fixed size, device pixel ratio 1, a
// tolerance; a missing baseline writes the output and fails; a mismatch saves the output and a
// difference image. Baselines live in tests/baselines/ (review a new one by eye before adding it).
//
// Tolerance: a pixel matches when every channel differs by at most kChannelTolerance. An image
// matches when at least kMatchingShare of all its pixels do AND at least kFigureMatchingShare of the
// figure's pixels do (saturated in the baseline or the output: skeletons, trajectories, markers),
// because the figure covers only a few per cent of the image: a whole-image share alone would let a
// missing limb pass. Every image must also not be blank (enough pixels far from the background).

#include "gui/gui_test_main.h"
#include "io/bvh.h"
#include "render/palette.h"
#include "render/scene_view.h"
#include "render/skeleton_geometry.h"
#include "test_utils.h"
#include "widgets/session/clip_loader.h"
#include "widgets/session/document.h"

#include <QApplication>
#include <QFile>
#include <QImage>
#include <QSurfaceFormat>
#include <QTest>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace {

constexpr int kChannelTolerance = 8;
constexpr double kMatchingShare = 0.999;
constexpr double kFigureMatchingShare = 0.99;

std::filesystem::path baselineDir()
{
    return MS_BASELINE_DIR;
}

// Shows `files` in cells 0, 1, ... of `view` at timeline frame `frame`, by the document's rules.
bool show(ms::render::SceneView& view, const std::vector<std::filesystem::path>& files, int frame)
{
    ms::session::Document doc;
    doc.options().setGridSize(view.gridSize());
    for (std::size_t i = 0; i < files.size(); ++i) {
        auto clip = ms::session::loadClip(QString::fromStdString(files[i].string()));
        if (!clip)
            return false;
        doc.library().show(doc.library().add(std::move(clip).value()), int(i) % view.gridSize());
    }
    doc.clock().seekFrame(frame);
    std::vector<int> frames;
    for (int row : doc.visibleRows()) {
        const ms::session::LibraryClip& c = doc.library().at(row);
        view.addClipToCell(
            doc.library().cellsOf(row).front(), c.geometry, c.analysis, ms::render::clipColour(c.colourIndex));
        frames.push_back(doc.clipFrame(row));
    }
    view.setClipFrames(frames);
    return true;
}

bool isSaturated(QRgb c)
{
    return QColor::fromRgb(c).hsvSaturationF() > 0.35;
}

// Share of pixels clearly off the floor and sky (saturated: a skeleton, a trajectory, a marker).
double saturatedShare(const QImage& image)
{
    qint64 n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            if (isSaturated(image.pixel(x, y)))
                ++n;
    return double(n) / (double(image.width()) * image.height());
}

} // namespace

class TestRender : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void singleClip();
    void inPlace();
    void grid4();
    void declaredUnitWinsOverTheGuess();

private:
    // Renders `view` and compares it with baseline `name`.png.
    void compare(ms::render::SceneView& view, const QString& name);
    std::filesystem::path m_bvh;
};

void TestRender::initTestCase()
{
    m_bvh = ms::test::assimpModels() / "BVH";
    if (!std::filesystem::exists(m_bvh / "01_01.bvh"))
        QSKIP("assimp-testmodels is not installed");
}

void TestRender::compare(ms::render::SceneView& view, const QString& name)
{
    QCOMPARE(view.devicePixelRatioF(), 1.0);
    const QImage image = view.renderImage().convertToFormat(QImage::Format_RGB32);
    QCOMPARE(image.size(), view.size());
    const std::filesystem::path outDir = ms::test::outputDir("render");
    const QString outPath = QString::fromStdString((outDir / (name.toStdString() + ".png")).string());
    const QString basePath = QString::fromStdString((baselineDir() / (name.toStdString() + ".png")).string());

    const double saturated = saturatedShare(image);
    if (saturated < 0.003)
        image.save(outPath);
    QVERIFY2(saturated >= 0.003,
        qPrintable(QStringLiteral("blank render (%1 % coloured), saved %2").arg(100 * saturated).arg(outPath)));

    if (!QFile::exists(basePath)) {
        image.save(outPath);
        QFAIL(qPrintable(QStringLiteral("no baseline %1; wrote the output to %2 (look at it, then copy it there)")
                             .arg(basePath, outPath)));
    }
    const QImage baseline = QImage(basePath).convertToFormat(QImage::Format_RGB32);
    if (baseline.size() != image.size()) {
        image.save(outPath);
        QFAIL(qPrintable(QStringLiteral("baseline %1 is %2x%3, output %4x%5 (saved %6)")
                             .arg(basePath)
                             .arg(baseline.width())
                             .arg(baseline.height())
                             .arg(image.width())
                             .arg(image.height())
                             .arg(outPath)));
    }
    QImage diff(image.size(), QImage::Format_RGB32);
    qint64 matching = 0, figure = 0, figureMatching = 0;
    int worst = 0;
    for (int y = 0; y < image.height(); ++y) {
        const auto* a = reinterpret_cast<const QRgb*>(image.constScanLine(y));
        const auto* b = reinterpret_cast<const QRgb*>(baseline.constScanLine(y));
        auto* d = reinterpret_cast<QRgb*>(diff.scanLine(y));
        for (int x = 0; x < image.width(); ++x) {
            const int dr = std::abs(qRed(a[x]) - qRed(b[x])), dg = std::abs(qGreen(a[x]) - qGreen(b[x])),
                      db = std::abs(qBlue(a[x]) - qBlue(b[x]));
            const int m = std::max({ dr, dg, db });
            worst = std::max(worst, m);
            if (m <= kChannelTolerance)
                ++matching;
            if (isSaturated(a[x]) || isSaturated(b[x])) {
                ++figure;
                if (m <= kChannelTolerance)
                    ++figureMatching;
            }
            d[x] = qRgb(std::min(255, dr * 8), std::min(255, dg * 8), std::min(255, db * 8));
        }
    }
    const double share = double(matching) / (double(image.width()) * image.height());
    const double figureShare = figure > 0 ? double(figureMatching) / double(figure) : 1.0;
    if (share < kMatchingShare || figureShare < kFigureMatchingShare) {
        image.save(outPath);
        const QString diffPath = QString::fromStdString((outDir / (name.toStdString() + ".diff.png")).string());
        diff.save(diffPath);
        QFAIL(qPrintable(QStringLiteral("%1: %2 % of pixels within +-%3 (need %4 %), %5 % of the figure's (need %6 "
                                        "%), worst %7; output %8, difference %9")
                             .arg(name)
                             .arg(100 * share, 0, 'f', 2)
                             .arg(kChannelTolerance)
                             .arg(100 * kMatchingShare)
                             .arg(100 * figureShare, 0, 'f', 2)
                             .arg(100 * kFigureMatchingShare)
                             .arg(worst)
                             .arg(outPath, diffPath)));
    }
}

void TestRender::singleClip()
{
    ms::render::SceneView view;
    view.resize(320, 240);
    view.setLabelsVisible(false); // fonts are not what these tests check
    QVERIFY(show(view, { m_bvh / "01_01.bvh" }, 100));
    view.frameAll();
    compare(view, QStringLiteral("single_01_01_f100"));
}

void TestRender::inPlace()
{
    ms::render::SceneView view;
    view.resize(320, 240);
    view.setLabelsVisible(false);
    view.setInPlace(true);
    QVERIFY(show(view, { m_bvh / "01_01.bvh" }, 1200));
    view.frameAll();
    compare(view, QStringLiteral("inplace_01_01_f1200"));
}

void TestRender::grid4()
{
    ms::render::SceneView view;
    view.resize(400, 300);
    view.setLabelsVisible(false);
    view.setActiveCellFrameVisible(false);
    view.setGridSize(4);
    QVERIFY(
        show(view, { m_bvh / "01_01.bvh", m_bvh / "01_03.bvh", m_bvh / "Boxing_Toes.bvh", m_bvh / "01_01.bvh" }, 100));
    view.frameAll();
    compare(view, QStringLiteral("grid4_f100"));
}

int main(int argc, char** argv)
{
    // Device pixel ratio 1 whatever the environment says (F3D's protocol: fixed pixels).
    qputenv("QT_ENABLE_HIGHDPI_SCALING", "0");
    qputenv("QT_SCALE_FACTOR", "1");
    qunsetenv("QT_SCREEN_SCALE_FACTORS");
    if (!ms::test::prepareGuiTest("render"))
        return ms::test::kNoDisplay;
    QApplication app(argc, argv);
    TestRender test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

void TestRender::declaredUnitWinsOverTheGuess()
{
    // 01_01 is in CMU units by its height; a file that declares centimetres (an FBX UnitScaleFactor)
    // is drawn in centimetres, unnormalised, whatever its height.
    ms::Result<ms::io::Clip> clip = ms::io::readBvh(m_bvh / "01_01.bvh");
    QVERIFY(clip.ok());
    const ms::render::SkeletonGeometry guessed(std::make_shared<ms::io::Clip>(*clip));
    QCOMPARE(int(guessed.scale().unit), int(ms::io::LengthUnit::CmuUnit));
    ms::io::Clip declared = *clip;
    declared.declaredMetresPerUnit = 0.01;
    const ms::render::SkeletonGeometry g(std::make_shared<ms::io::Clip>(declared));
    QCOMPARE(int(g.scale().unit), int(ms::io::LengthUnit::Centimetre));
    QCOMPARE(g.scale().metresPerUnit, 0.01);
    QVERIFY(std::abs(g.scale().standingHeight - guessed.scale().standingHeight / guessed.scale().metresPerUnit * 0.01)
        < 1e-9);
}

#include "tst_render.moc"
