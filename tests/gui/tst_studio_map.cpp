// The Style Map dock under Xvfb, in a real window with the shipped models, on a generated library of
// labelled clips: its map equals what `motionstyle map` writes for the same folder (the CSV export,
// byte for byte); hovering a point shows its clip, clicking it makes that clip the style reference
// and restyles; the results are then marked on the map without moving the library's points; a newer
// folder supersedes the running map; `motionstyle-studio --map DIR --screenshot` renders the map.

#include "gui/gui_test_main.h"
#include "io/bvh.h"
#include "model/synthetic_clip.h"
#include "test_utils.h"
#include "widgets/main_window.h"
#include "widgets/style_map_view.h"
#include "widgets/style_panel.h"

#include <QApplication>
#include <QImage>
#include <QMouseEvent>
#include <QProcess>
#include <QTest>
#include <QToolTip>

#include <filesystem>
#include <fstream>
#include <memory>

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

QString q(const fs::path& p)
{
    return QString::fromStdString(p.string());
}

struct CsvRow {
    QString file, name, label;
    double x = 0, y = 0;
};

// The rows of a map CSV (no quoted fields in these files).
std::vector<CsvRow> readRows(const std::string& text)
{
    std::vector<CsvRow> rows;
    const QStringList lines = QString::fromStdString(text).split('\n', Qt::SkipEmptyParts);
    for (int i = 1; i < lines.size(); ++i) {
        const QStringList f = lines[i].split(',');
        if (f.size() == 5)
            rows.push_back({ f[0], f[1], f[2], f[3].toDouble(), f[4].toDouble() });
    }
    return rows;
}

// Pixels of exactly `c`.
int countColour(const QImage& image, const QColor& c)
{
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            n += image.pixelColor(x, y).rgb() == c.rgb();
    return n;
}

} // namespace

class TestStudioMap : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void cleanupTestCase();
    void mapOfAFolderEqualsTheCommandLine();
    void hoverShowsTheClipAndClickMakesItTheReference();
    void resultsAreMarkedWithoutMovingTheLibrary();
    void newerFolderSupersedesTheRunningMap();
    void headlessCommandRendersTheMap();
    void headlessMapOfDataset2();

private:
    ms::widgets::StyleMapPanel* panel() const { return m_window->styleMapPanel(); }
    ms::widgets::StyleMapView* view() const { return panel()->view(); }
    bool waitForMap(const QStringList& inputs, int extras = 0)
    {
        return QTest::qWaitFor(
            [&] {
                const auto map = view()->map();
                return !panel()->isComputing() && map && map->inputs == inputs && int(map->extras.size()) == extras;
            },
            600000);
    }

    fs::path m_dir;
    QString m_lib, m_other, m_content;
    std::string m_cliCsv;
    std::vector<CsvRow> m_cliRows;
    QString m_clicked; // the clip the click made the reference
    std::unique_ptr<ms::widgets::MainWindow> m_window;
};

void TestStudioMap::initTestCase()
{
    m_dir = ms::test::outputDir("studio_map");
    fs::remove_all(m_dir / "lib");
    fs::remove_all(m_dir / "other");
    // A Bandai-Namco layout: clips with X.json style labels and a cfg folder naming them.
    fs::create_directories(m_dir / "lib" / "cfg");
    fs::create_directories(m_dir / "lib" / "data");
    fs::create_directories(m_dir / "other");
    std::ofstream(m_dir / "lib" / "cfg" / "content_label.txt") << "dataset-9_walk\n";
    std::ofstream(m_dir / "lib" / "cfg" / "style_label.txt") << "dataset-9_happy\ndataset-9_sad\n";
    for (int i = 0; i < 12; ++i) {
        const std::string name = "gen_" + std::to_string(i);
        const ms::io::Clip clip = ms::model::syntheticBandaiClip(64 + 8 * i, 0.01 * (i % 4), i % 2 == 0, unsigned(i));
        QVERIFY(ms::io::writeBvh(clip, m_dir / "lib" / "data" / (name + ".bvh")).ok());
        std::ofstream(m_dir / "lib" / "data" / (name + ".json")) << "{\"content\": 0, \"style\": " << i % 2 << "}";
        if (i < 4)
            QVERIFY(ms::io::writeBvh(clip, m_dir / "other" / (name + ".bvh")).ok());
    }
    m_lib = q(m_dir / "lib");
    m_other = q(m_dir / "other");
    m_content = q(m_dir / "generated_walk.bvh");
    QVERIFY(ms::io::writeBvh(ms::model::syntheticBandaiClip(90), m_content.toStdString()).ok());

    QProcess cli;
    cli.start(MS_CLI, { "map", m_lib, "-o", q(m_dir / "cli.csv"), "--force", "--threads", "1" });
    QVERIFY(cli.waitForFinished(600000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    m_cliCsv = slurp(m_dir / "cli.csv");
    m_cliRows = readRows(m_cliCsv);
    QCOMPARE(int(m_cliRows.size()), 12);

    m_window = std::make_unique<ms::widgets::MainWindow>();
    m_window->resize(1600, 1000);
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
}

void TestStudioMap::cleanupTestCase()
{
    m_window.reset();
}

void TestStudioMap::mapOfAFolderEqualsTheCommandLine()
{
    int codes = 0, iterations = 0;
    const auto c = connect(panel()->runner(), &ms::session::StyleMapRunner::progress, this,
        [&](int, int stage, int, int) { ++(stage == 0 ? codes : iterations); });
    QCOMPARE(view()->pointCount(), 0);
    panel()->setInputs({ m_lib });
    QVERIFY(panel()->isComputing());
    QVERIFY(panel()->findChild<QWidget*>("styleMapProgress")->isVisible());
    QVERIFY(waitForMap({ m_lib }));
    disconnect(c);
    QVERIFY(!panel()->findChild<QWidget*>("styleMapProgress")->isVisible());
    QVERIFY(codes >= 1 && iterations >= 1); // the bar followed both stages
    QCOMPARE(view()->pointCount(), 12);
    QVERIFY2(panel()->status().contains("12 clips of 12 files"), qPrintable(panel()->status()));

    const fs::path csv = m_dir / "studio.csv";
    fs::remove(csv);
    QVERIFY(panel()->exportCsv(q(csv)));
    QCOMPARE(slurp(csv), m_cliCsv);
    // Two labels, two colours; the legend's colours are the points'.
    QVERIFY(view()->labelColour("happy") != view()->labelColour("sad"));
}

void TestStudioMap::hoverShowsTheClipAndClickMakesItTheReference()
{
    QVERIFY(view()->pointCount() == 12);
    // A point no other covers, so that the pointer picks it.
    int pick = -1;
    for (int i = 0; i < view()->pointCount() && pick < 0; ++i)
        if (view()->pointAt(view()->pointPosition(i)) == i)
            pick = i;
    QVERIFY(pick >= 0);
    const QPoint at = view()->pointPosition(pick).toPoint();
    QVERIFY(view()->rect().contains(at));
    // The move as the window system delivers it to the view (QTest::mouseMove moves the cursor, which
    // Xvfb does not report without a button held).
    QMouseEvent move(
        QEvent::MouseMove, QPointF(at), view()->mapToGlobal(QPointF(at)), Qt::NoButton, Qt::NoButton, Qt::NoModifier);
    QCoreApplication::sendEvent(view(), &move);
    QTRY_COMPARE(view()->hoveredPoint(), pick);
    const CsvRow& row = m_cliRows[std::size_t(pick)];
    QTRY_VERIFY2(QToolTip::isVisible() && QToolTip::text().contains(row.name), qPrintable(QToolTip::text()));
    QVERIFY(QToolTip::text().contains(row.label));

    ms::widgets::StylePanel* style = m_window->stylePanel();
    style->setSource(ms::widgets::StylePanel::Source::Prior);
    QTest::mouseClick(view(), Qt::LeftButton, {}, at);
    QCOMPARE(style->source(), ms::widgets::StylePanel::Source::Reference);
    QCOMPARE(style->references(), QStringList { row.file });
    m_clicked = row.file;
    // A point-free spot changes nothing.
    QTest::mouseClick(view(), Qt::LeftButton, {}, QPoint(2, 2));
    QCOMPARE(style->references(), QStringList { row.file });
}

void TestStudioMap::resultsAreMarkedWithoutMovingTheLibrary()
{
    QVERIFY(!m_clicked.isEmpty());
    // A content clip restyled with the clicked reference, as dropping it on the content slot does.
    ms::widgets::StyleController::Start start;
    start.content = m_content;
    start.references = { m_clicked };
    start.samples = 2;
    start.seed = 3;
    m_window->startStyling(start);
    QVERIFY(QTest::qWaitFor(
        [&] {
            const auto& r = m_window->styling().results();
            return !m_window->styling().runner()->busy() && r.size() == 2 && r.front().seed == 3;
        },
        600000));
    const QString refName = QFileInfo(m_clicked).completeBaseName();
    // Named by the reference, as `motionstyle stylize --reference` names its files.
    QVERIFY2(m_window->styling().results()[0].fileStem.contains("ref-" + refName),
        qPrintable(m_window->styling().results()[0].fileStem));
    QVERIFY(waitForMap({ m_lib }, 2));

    const auto map = view()->map();
    for (int i = 0; i < 2; ++i)
        QCOMPARE(map->extras[std::size_t(i)].name, m_window->styling().results()[std::size_t(i)].clip.path);
    // The library's points did not move: its rows are still the command line's.
    QCOMPARE(map->csv(false), m_cliCsv);
    // Each result lies among the library's points (a weighted mean of some of them).
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const CsvRow& r : m_cliRows) {
        x0 = std::min(x0, r.x);
        x1 = std::max(x1, r.x);
        y0 = std::min(y0, r.y);
        y1 = std::max(y1, r.y);
    }
    for (const auto& e : map->extras) {
        QVERIFY2(e.x >= x0 - 1e-9 && e.x <= x1 + 1e-9 && e.y >= y0 - 1e-9 && e.y <= y1 + 1e-9,
            qPrintable(QString("%1 %2").arg(e.x).arg(e.y)));
        QVERIFY(view()->rect().contains(view()->extraPosition(int(&e - map->extras.data())).toPoint()));
    }

    // The CSV export: the library's rows, then the results with an empty file field.
    const fs::path csv = m_dir / "studio_results.csv";
    QVERIFY(panel()->exportCsv(q(csv)));
    const std::string text = slurp(csv);
    QCOMPARE(text.substr(0, m_cliCsv.size()), m_cliCsv);
    const QStringList extra = QString::fromStdString(text.substr(m_cliCsv.size())).split('\n', Qt::SkipEmptyParts);
    QCOMPARE(extra.size(), 2);
    for (int i = 0; i < 2; ++i)
        QVERIFY2(extra[i].startsWith(",," + m_window->styling().results()[std::size_t(i)].clip.path + ","),
            qPrintable(extra[i]));

    // The PNG export: both labels' colours (legend swatches) and the results' yellow stars.
    const fs::path png = m_dir / "studio.png";
    QVERIFY(panel()->exportPng(q(png), QSize(1100, 800)));
    const QImage image(q(png));
    QCOMPARE(image.size(), QSize(1100, 800));
    QVERIFY(countColour(image, view()->labelColour("happy")) > 20);
    QVERIFY(countColour(image, view()->labelColour("sad")) > 20);
    QVERIFY(countColour(image, QColor(255, 214, 0)) > 3 * 20); // two stars and the legend's
}

void TestStudioMap::newerFolderSupersedesTheRunningMap()
{
    QStringList delivered;
    const auto c = connect(panel()->runner(), &ms::session::StyleMapRunner::finished, this,
        [&](int, std::shared_ptr<const ms::session::StyleMapData> map) { delivered << map->inputs.join('|'); });
    panel()->setResults({});
    panel()->setInputs({ m_other });
    panel()->setInputs({ m_lib });
    QVERIFY(waitForMap({ m_lib }));
    QTest::qWait(200); // anything stale would have arrived by now
    disconnect(c);
    QCOMPARE(delivered, QStringList { m_lib });
    QCOMPARE(view()->map()->csv(), m_cliCsv);
    // And the other folder on its own: its 4 clips.
    panel()->setInputs({ m_other });
    QVERIFY(waitForMap({ m_other }));
    QCOMPARE(view()->pointCount(), 4);
}

void TestStudioMap::headlessCommandRendersTheMap()
{
    const fs::path out = m_dir / "headless.png";
    fs::remove(out);
    QProcess studio;
    studio.start(MS_STUDIO, { "--map", m_lib, "--screenshot", q(out) });
    QVERIFY(studio.waitForFinished(600000));
    const QByteArray err = studio.readAllStandardError();
    QVERIFY2(studio.exitCode() == 0, err.constData());
    QVERIFY2(err.contains("12 clips of 12 files"), err.constData());
    const QImage image(q(out));
    QCOMPARE(image.size(), QSize(1200, 860));
    // Coloured by label: the first two colours of the palette, happy and sad in name order.
    QVERIFY(countColour(image, QColor(31, 119, 180)) > 20);
    QVERIFY(countColour(image, QColor(255, 127, 14)) > 20);
    QCOMPARE(countColour(image, QColor(255, 214, 0)), 0); // no results without --content
}

// MS_DATA_TESTS=1 (tst_studio_map_data): the headless map of all of dataset-2 (about a minute on the
// shared machine) shows each of the dataset's style labels (cfg/style_label.txt) in its own colour:
// Tableau 10's first colours in the labels' name order, as `motionstyle map --png` colours them.
void TestStudioMap::headlessMapOfDataset2()
{
    if (qgetenv("MS_DATA_TESTS") != "1")
        QSKIP("Bandai-Namco data test: run with MS_DATA_TESTS=1 (ctest -L data)");
    const fs::path data = ms::test::sharedData() / "bandai-namco" / "dataset-2";
    if (!fs::exists(data / "cfg" / "style_label.txt"))
        QSKIP("needs the Bandai-Namco data in ../shared/data");
    std::ifstream labelFile(data / "cfg" / "style_label.txt");
    int labels = 0;
    for (std::string line; std::getline(labelFile, line);)
        labels += !line.empty();
    const QColor tableau[] = { QColor(31, 119, 180), QColor(255, 127, 14), QColor(44, 160, 44), QColor(214, 39, 40),
        QColor(148, 103, 189), QColor(140, 86, 75), QColor(227, 119, 194), QColor(188, 189, 34), QColor(23, 190, 207) };
    QVERIFY(labels >= 2 && labels <= 9);

    const fs::path out = m_dir / "dataset-2.png";
    fs::remove(out);
    QProcess studio;
    studio.start(MS_STUDIO, { "--map", q(data), "--screenshot", q(out) });
    QVERIFY(studio.waitForFinished(900000));
    const QByteArray err = studio.readAllStandardError();
    QVERIFY2(studio.exitCode() == 0, err.constData());
    QVERIFY2(err.contains("style map:") && err.contains("Barnes-Hut"), err.constData());
    qInfo("%s", err.mid(err.indexOf("style map:")).trimmed().constData());
    const QImage image(q(out));
    QCOMPARE(image.size(), QSize(1200, 860));
    for (int k = 0; k < labels; ++k)
        QVERIFY2(countColour(image, tableau[k]) > 20, qPrintable(QString("label %1's colour").arg(k)));
}

int main(int argc, char** argv)
{
    if (!ms::test::prepareGuiTest("studio_map"))
        return ms::test::kNoDisplay;
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("MotionStyleTest"));
    QApplication::setApplicationName(QStringLiteral("tst_studio_map"));
    TestStudioMap test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "tst_studio_map.moc"
