// The studio's document without a display: the clock's one time-to-frame rule and per-clip looping,
// the clip library and its viewport assignments (kept when the grid shrinks), loading off the GUI
// thread, the grid layout, and printable error messages.

#include "render/colour_index.h"
#include "render/grid_layout.h"
#include "test_utils.h"
#include "widgets/session/clip_loader.h"
#include "widgets/session/document.h"

#include <QCoreApplication>
#include <QFile>
#include <QMimeData>
#include <QSignalSpy>
#include <QTest>
#include <QUrl>

#include <set>

namespace doc = ms::session;

namespace {

QString cmu(const char* name)
{
    return QString::fromStdString((ms::test::assimpModels() / "BVH" / name).string());
}

} // namespace

class TestDocument : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void frameRuleRoundsToNearest();
    void eachClipLoopsOnItsOwnLength();
    void clockStepsWrapWhenLooping();
    void clockAdvancesBySpeed();
    void speedSnaps();
    void rangeFollowsTheVisibleClips();
    void shrinkingTheGridKeepsAssignments();
    void removingARowRenumbers();
    void mimeDataCarriesRowAndFile();
    void loaderKeepsOrderAndReportsFailures();
    void gridLayoutTilesTheView();
    void printableEscapesBinary();
    void resultColoursFollowIdentityAndSeed();

private:
    static doc::LibraryClip loaded(const QString& path)
    {
        auto r = doc::loadClip(path);
        if (!r)
            qFatal("%s", ms::toDisplayString(r.error()).c_str());
        return std::move(r).value();
    }
    doc::LibraryClip m_cmu; // 01_01: 2752 frames at 120 fps
    doc::LibraryClip m_boxing; // Boxing_Toes: 100 fps
};

// A result's colour is its identity's: the same identity the same colour in every run, never an
// opened clip's colour, and eight consecutive seeds of one content and style eight different colours.
void TestDocument::resultColoursFollowIdentityAndSeed()
{
    const QString origin = QStringLiteral("/clips/walk.bvh \u00b7 label elderly");
    QCOMPARE(ms::render::resultColourIndex(origin, 7), ms::render::resultColourIndex(origin, 7));
    for (unsigned long long first : { 1ULL, 5ULL, 2147483640ULL }) {
        std::set<int> colours;
        for (unsigned long long seed = first; seed < first + ms::render::kResultColours; ++seed) {
            const int c = ms::render::resultColourIndex(origin, seed);
            QVERIFY(c >= ms::render::kLoadedColours && c < ms::render::kPaletteSize);
            colours.insert(c);
        }
        QCOMPARE(int(colours.size()), ms::render::kResultColours);
    }
    // A mix (seed 0) also takes a result colour.
    const int mix = ms::render::resultColourIndex(QStringLiteral("/clips/walk.bvh \u00b7 mix"), 0);
    QVERIFY(mix >= ms::render::kLoadedColours && mix < ms::render::kPaletteSize);
}

void TestDocument::initTestCase()
{
    if (!QFile::exists(cmu("01_01.bvh")) || !QFile::exists(cmu("Boxing_Toes.bvh")))
        QSKIP("assimp-testmodels is not installed");
    m_cmu = loaded(cmu("01_01.bvh"));
    m_boxing = loaded(cmu("Boxing_Toes.bvh"));
    QCOMPARE(m_cmu.clip->frameCount, 2752);
    QCOMPARE(m_cmu.unitName, QStringLiteral("CMU units"));
}

void TestDocument::frameRuleRoundsToNearest()
{
    const double ft = 1.0 / 120.0;
    QCOMPARE(doc::Clock::frameAt(0.0, ft), 0);
    QCOMPARE(doc::Clock::frameAt(0.49 * ft, ft), 0);
    QCOMPARE(doc::Clock::frameAt(0.51 * ft, ft), 1);
    QCOMPARE(doc::Clock::frameAt(1.0, ft), 120);
    QCOMPARE(doc::Clock::frameAt(1.0, 1.0 / 100.0), 100);
    QCOMPARE(doc::Clock::frameAt(-1.0, ft), 0);
    QCOMPARE(doc::Clock::frameAt(1.0, 0.0), 0);
}

void TestDocument::eachClipLoopsOnItsOwnLength()
{
    // A 10-frame clip at 10 fps: at 1.2 s (frame 12) it shows frame 2 when looping, 9 when not.
    QCOMPARE(doc::Clock::clipFrameAt(1.2, 0.1, 10, true), 2);
    QCOMPARE(doc::Clock::clipFrameAt(1.2, 0.1, 10, false), 9);
    QCOMPARE(doc::Clock::clipFrameAt(0.9, 0.1, 10, true), 9);
    QCOMPARE(doc::Clock::clipFrameAt(1.0, 0.1, 10, true), 0);
    // In the document: Boxing_Toes (30.69 s) beside 01_01 (22.93 s); past 01_01's end, 01_01 starts
    // again while Boxing_Toes goes on.
    doc::Document d;
    d.options().setGridSize(2);
    const int a = d.library().add(m_cmu), b = d.library().add(m_boxing);
    d.library().show(a, 0);
    d.library().show(b, 1);
    QCOMPARE(d.clock().duration(), m_boxing.clip->duration());
    d.clock().seek(25.0);
    QCOMPARE(d.clipFrame(a), doc::Clock::frameAt(25.0, 1.0 / 120.0) % 2752);
    QVERIFY(d.clipFrame(a) < 300);
    QCOMPARE(d.clipFrame(b), 2500);
    d.clock().setLoop(false);
    QCOMPARE(d.clipFrame(a), 2751);
    QCOMPARE(d.clipFrame(7), -1);
}

void TestDocument::clockStepsWrapWhenLooping()
{
    doc::Clock c;
    c.setRange(1.0, 0.1); // frames 0..10
    QCOMPARE(c.frameCount(), 11);
    c.step(-1);
    QCOMPARE(c.frame(), 10);
    c.step(1);
    QCOMPARE(c.frame(), 0);
    c.setLoop(false);
    c.step(-1);
    QCOMPARE(c.frame(), 0);
    c.seekFrame(10);
    c.step(3);
    QCOMPARE(c.frame(), 10);
    c.seek(5.0);
    QCOMPARE(c.time(), 1.0); // clamped to the duration
}

void TestDocument::clockAdvancesBySpeed()
{
    doc::Clock c;
    c.setRange(10.0, 0.01);
    QSignalSpy times(&c, &doc::Clock::timeChanged);
    c.setSpeed(4.0);
    c.advance(0.25);
    QCOMPARE(c.time(), 1.0);
    c.setSpeed(0.25);
    c.advance(2.0);
    QCOMPARE(c.time(), 1.5);
    QCOMPARE(times.count(), 2);
    // Past the end: wraps when looping, stops at the end otherwise.
    c.setSpeed(1.0);
    c.advance(9.0);
    QVERIFY(std::abs(c.time() - 0.5) < 1e-9);
    c.setLoop(false);
    c.play();
    QVERIFY(c.isPlaying());
    c.advance(20.0);
    QCOMPARE(c.time(), 10.0);
    QVERIFY(!c.isPlaying());
}

void TestDocument::speedSnaps()
{
    doc::Clock c;
    QSignalSpy speeds(&c, &doc::Clock::speedChanged);
    c.setSpeed(3.0);
    QCOMPARE(c.speed(), 4.0);
    c.setSpeed(0.3);
    QCOMPARE(c.speed(), 0.25);
    c.setSpeed(0.25);
    QCOMPARE(speeds.count(), 2);
}

void TestDocument::rangeFollowsTheVisibleClips()
{
    doc::Document d;
    QCOMPARE(d.clock().duration(), 0.0);
    const int a = d.library().add(m_cmu), b = d.library().add(m_boxing);
    QCOMPARE(d.clock().duration(), 0.0); // in the library, shown nowhere
    d.library().show(a, 0);
    QCOMPARE(d.clock().duration(), m_cmu.clip->duration());
    QCOMPARE(d.clock().frameTime(), m_cmu.clip->frameTime);
    d.library().show(b, 3); // beyond the 1-viewport grid: not counted
    QCOMPARE(d.clock().duration(), m_cmu.clip->duration());
    d.options().setGridSize(4);
    QCOMPARE(d.clock().duration(), m_boxing.clip->duration());
    QCOMPARE(d.clock().frameTime(), m_cmu.clip->frameTime);
}

void TestDocument::shrinkingTheGridKeepsAssignments()
{
    doc::Document d;
    d.options().setGridSize(4);
    for (int cell = 0; cell < 4; ++cell)
        d.library().show(d.library().add(cell % 2 ? m_boxing : m_cmu), cell);
    QCOMPARE(d.visibleRows(), (std::vector<int> { 0, 1, 2, 3 }));
    d.options().setGridSize(1);
    QCOMPARE(d.visibleRows(), std::vector<int> { 0 });
    QCOMPARE(d.hiddenShowings(), 3);
    QCOMPARE(d.library().rowsIn(3), std::vector<int> { 3 });
    d.options().setGridSize(4);
    QCOMPARE(d.visibleRows(), (std::vector<int> { 0, 1, 2, 3 }));
    QCOMPARE(d.hiddenShowings(), 0);
    d.options().setGridSize(20);
    QCOMPARE(d.options().gridSize(), 12);
}

void TestDocument::removingARowRenumbers()
{
    doc::Document d;
    d.options().setGridSize(2);
    const int a = d.library().add(m_cmu), b = d.library().add(m_boxing), c = d.library().add(m_cmu);
    d.library().show(a, 0);
    d.library().show(c, 0);
    d.library().show(b, 1);
    d.library().show(c, 1);
    QSignalSpy cells(&d.library(), &doc::ClipLibrary::cellsChanged);
    QVERIFY(d.library().remove(b));
    QCOMPARE(cells.count(), 1);
    QCOMPARE(d.library().count(), 2);
    QCOMPARE(d.library().rowsIn(0), (std::vector<int> { 0, 1 }));
    QCOMPARE(d.library().rowsIn(1), std::vector<int> { 1 });
    QCOMPARE(d.library().cellsOf(1), (std::vector<int> { 0, 1 }));
    QVERIFY(!d.library().remove(5));
    // Colours stay with their clips, and a new clip takes the next one.
    QCOMPARE(d.library().at(1).colourIndex, 2);
    QCOMPARE(d.library().at(d.library().add(m_boxing)).colourIndex, 3);
}

void TestDocument::mimeDataCarriesRowAndFile()
{
    doc::ClipLibrary library;
    library.add(m_cmu);
    library.add(m_boxing);
    std::unique_ptr<QMimeData> mime(library.mimeData({ library.index(1) }));
    QVERIFY(mime);
    QCOMPARE(mime->data(QString::fromLatin1(doc::ClipLibrary::kMimeType)), QByteArray("1"));
    QCOMPARE(mime->urls().value(0).toLocalFile(), cmu("Boxing_Toes.bvh"));
    QCOMPARE(library.data(library.index(0)).toString(), QStringLiteral("01_01.bvh"));
    QCOMPARE(library.data(library.index(0), doc::ClipLibrary::FramesRole).toInt(), 2752);
}

void TestDocument::loaderKeepsOrderAndReportsFailures()
{
    const std::filesystem::path bad = ms::test::outputDir("document") / "binary.bvh";
    {
        QFile f(QString::fromStdString(bad.string()));
        QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
        f.write(QByteArray("HIERARCHY\nROOT \x01\x02\xff\xfe\n{\n", 22));
    }
    doc::ClipLoader loader;
    QStringList order;
    QString error;
    connect(&loader, &doc::ClipLoader::loaded, this, [&](const doc::LibraryClip& c, int cell, int batch) {
        order << QStringLiteral("%1@%2/%3").arg(QFileInfo(c.path).fileName()).arg(cell).arg(batch);
    });
    connect(&loader, &doc::ClipLoader::failed, this, [&](const QString& path, const QString& message, int, int) {
        order << QFileInfo(path).fileName();
        error = message;
    });
    QSignalSpy idle(&loader, &doc::ClipLoader::idle);
    loader.load(cmu("Boxing_Toes.bvh"), 2, 7);
    loader.load(QString::fromStdString(bad.string()), -1, 7);
    loader.load(cmu("01_01.bvh"), 0, 8);
    QCOMPARE(loader.pending(), 3);
    QVERIFY(order.isEmpty()); // nothing happens on the caller's thread until the event loop runs
    QTRY_COMPARE_WITH_TIMEOUT(idle.count(), 1, 30000);
    QCOMPARE(order,
        (QStringList {
            QStringLiteral("Boxing_Toes.bvh@2/7"), QStringLiteral("binary.bvh"), QStringLiteral("01_01.bvh@0/8") }));
    QCOMPARE(loader.pending(), 0);
    QVERIFY2(error.contains(QStringLiteral("binary.bvh:")), qPrintable(error));
    for (QChar ch : error)
        QVERIFY2(ch.isPrint() || ch == QLatin1Char('\n') || ch == QLatin1Char('\t'), qPrintable(error));
}

void TestDocument::gridLayoutTilesTheView()
{
    using namespace ms::render;
    QCOMPARE(gridShape(1), QSize(1, 1));
    QCOMPARE(gridShape(4), QSize(2, 2));
    QCOMPARE(gridShape(5), QSize(3, 2));
    QCOMPARE(gridShape(7), QSize(3, 3));
    QCOMPARE(gridShape(9), QSize(3, 3));
    QCOMPARE(gridShape(10), QSize(4, 3));
    QCOMPARE(gridShape(12), QSize(4, 3));
    const QSize size(900, 600);
    QCOMPARE(cellRect(size, 1, 0), QRect(0, 0, 900, 600));
    QCOMPARE(cellRect(size, 1, 1), QRect());
    // 4 cells: quarters less the gap, no overlap, every point of a cell maps back to it.
    for (int c = 0; c < 4; ++c) {
        const QRect r = cellRect(size, 4, c);
        QVERIFY(r.width() >= 900 / 2 - kCellGap && r.height() >= 600 / 2 - kCellGap);
        QCOMPARE(cellAt(size, 4, r.center()), c);
        QCOMPARE(cellAt(size, 4, r.topLeft()), c);
        QCOMPARE(cellAt(size, 4, r.bottomRight()), c);
        for (int o = 0; o < c; ++o)
            QVERIFY(!r.intersects(cellRect(size, 4, o)));
    }
    QCOMPARE(cellAt(size, 4, QPoint(450, 100)), -1); // in the gap
    // 5 cells in 3x2: the sixth place is filled with the gap colour.
    const std::vector<QRect> gaps = gapRects(size, 5);
    QCOMPARE(int(gaps.size()), 2 + 1 + 1);
    QVERIFY(gaps.back().contains(QPoint(750, 450)));
    QCOMPARE(cellAt(size, 5, QPoint(750, 450)), -1);
}

void TestDocument::printableEscapesBinary()
{
    QCOMPARE(doc::printable("a.bvh:2:6: expected '{'"), QStringLiteral("a.bvh:2:6: expected '{'"));
    QCOMPARE(doc::printable(std::string("got '\x01\xff'", 8)), QStringLiteral("got '\\x01\\xff'"));
    QCOMPARE(doc::printable("caf\xc3\xa9 \x7f"), QStringLiteral("caf\u00e9 \\x7f"));
    QCOMPARE(doc::printable(std::string("\xc3", 1)), QStringLiteral("\\xc3")); // cut sequence
    QCOMPARE(doc::printable(std::string("a\0b", 3)), QStringLiteral("a\\x00b"));
}

QTEST_GUILESS_MAIN(TestDocument)
#include "tst_document.moc"
