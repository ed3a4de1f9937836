// The studio's workspace without a display: undo/redo of whole states (a drag is one step), the
// project file's round trip and its errors (file:line: what was expected), and the autosave a crashed
// process leaves behind (a real child process that exits without cleaning up).

#include "io/json.h"
#include "session/crash_with_autosave.h"
#include "test_utils.h"
#include "widgets/session/workspace.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QSignalSpy>
#include <QTest>

#include <cstdlib>
#include <filesystem>
#include <set>

using namespace ms::session;
using ms::Result;
using ms::toDisplayString;
namespace fs = std::filesystem;

namespace {

QString qs(const fs::path& p)
{
    return QString::fromStdString(p.string());
}

void writeFile(const QString& path, const QByteArray& text)
{
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(text);
}

} // namespace

class TestWorkspace : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void init();
    void undoRedoRestoresWholeStates();
    void consecutiveChangesOfOneParameterMerge();
    void modifiedFollowsTheSavedState();
    void rerollAndFavourites();
    void projectRoundTrip();
    void projectPathsFollowTheFolder();
    void malformedProjectsNameFileAndLine_data();
    void malformedProjectsNameFileAndLine();
    void autosaveWrittenAndRemoved();
    void crashLeavesAnAutosaveToRestore();
    void savingMovesScratchContentBesideTheProject();

private:
    // Everything away from the defaults.
    WorkspaceState richState() const
    {
        WorkspaceState s;
        s.content = qs(m_dir / "clips" / "walk.bvh");
        s.style.source = StyleSettings::Source::Reference;
        s.style.references = { qs(m_dir / "clips" / "proud.bvh"), qs(m_dir / "clips" / "folder") };
        s.style.label = QString::fromUtf8("\u00e9lderly \"quoted\"");
        s.style.samples = 3;
        s.style.seed = 41;
        s.style.strength = 0.35;
        s.style.cleanup = false;
        s.style.interpolate = true;
        s.style.towardsReferences = { qs(m_outside / "other.bvh") };
        s.style.towardsLabel = "angry";
        s.style.towardsSeed = 9;
        s.style.towardsWeight = 0.25;
        s.seeds = { 41, 2147483647ULL, 43 }; // ms::limits::kMaxSeed: kept exactly
        s.sampleAll = { false, true, false };
        Favourite f;
        f.style.source = StyleSettings::Source::Label;
        f.style.label = "elderly";
        f.style.samples = 1;
        f.seed = 7;
        s.favourites.push_back(f);
        f.style.source = StyleSettings::Source::Prior;
        f.seed = 12;
        f.sampleAll = true;
        s.favourites.push_back(f);
        s.mix.enabled = true;
        s.mix.upper = { ResultRef::Kind::Favourite, 1 };
        s.mix.lower = { ResultRef::Kind::Sample, 2 };
        return s;
    }

    fs::path m_dir, m_outside;
};

void TestWorkspace::initTestCase()
{
    m_dir = ms::test::outputDir("workspace") / "project";
    m_outside = ms::test::outputDir("workspace") / "elsewhere";
    fs::create_directories(m_dir / "clips");
    fs::create_directories(m_outside);
}

void TestWorkspace::init()
{
    fs::remove_all(ms::test::outputDir("workspace") / "autosave");
}

void TestWorkspace::undoRedoRestoresWholeStates()
{
    Workspace w;
    QSignalSpy changed(&w, &Workspace::changed);
    const WorkspaceState s0 = w.state();
    QVERIFY(!w.canUndo() && !w.canRedo());
    WorkspaceState s1 = s0;
    s1.style.label = "elderly";
    w.edit(s1, "style.label");
    WorkspaceState s2 = s1;
    s2.style.seed = 5;
    resetSeeds(s2);
    w.edit(s2, "style.seed");
    WorkspaceState s3 = s2;
    s3.content = "/clips/walk.bvh";
    w.edit(s3);
    QCOMPARE(changed.count(), 3);
    QCOMPARE(w.undoCount(), 3);
    QCOMPARE(w.state().seeds, (std::vector<unsigned long long> { 5, 6, 7, 8 }));

    w.undo();
    QVERIFY(w.state() == s2);
    w.undo();
    QVERIFY(w.state() == s1);
    QCOMPARE(w.state().seeds, (std::vector<unsigned long long> { 1, 2, 3, 4 }));
    w.undo();
    QVERIFY(w.state() == s0);
    QVERIFY(!w.canUndo());
    w.undo(); // nothing left: no change
    QCOMPARE(changed.count(), 6);
    w.redo();
    w.redo();
    QVERIFY(w.state() == s2);
    QCOMPARE(w.redoCount(), 1);

    // An edit after an undo drops what could be redone.
    WorkspaceState other = s2;
    other.style.strength = 0.5;
    w.edit(other, "style.strength");
    QVERIFY(!w.canRedo());
    QCOMPARE(w.undoCount(), 3);
    // An edit that changes nothing is no step.
    w.edit(other, "style.strength");
    w.edit(other);
    QCOMPARE(w.undoCount(), 3);
}

void TestWorkspace::consecutiveChangesOfOneParameterMerge()
{
    Workspace w;
    w.setMergeWindow(60000);
    const WorkspaceState s0 = w.state();
    WorkspaceState s = s0;
    for (double v : { 0.9, 0.8, 0.7, 0.6 }) { // a slider drag
        s.style.strength = v;
        w.edit(s, "style.strength");
    }
    QCOMPARE(w.undoCount(), 1);
    QCOMPARE(w.state().style.strength, 0.6);
    s.style.seed = 3; // another parameter: a step of its own
    w.edit(s, "style.seed");
    s.style.strength = 0.5; // the slider again, but not consecutively
    w.edit(s, "style.strength");
    QCOMPARE(w.undoCount(), 3);
    w.undo();
    w.undo();
    QCOMPARE(w.state().style.strength, 0.6);
    QCOMPARE(w.state().style.seed, 1ULL);
    // After an undo the same parameter starts a new step (it does not rewrite the one undone to).
    s = w.state();
    s.style.strength = 0.4;
    w.edit(s, "style.strength");
    QCOMPARE(w.undoCount(), 2);
    w.undo();
    QCOMPARE(w.state().style.strength, 0.6);
    w.undo();
    QVERIFY(w.state() == s0);

    // Unnamed edits never merge; named ones stop merging once the window has passed.
    Workspace v;
    v.setMergeWindow(40);
    WorkspaceState t = v.state();
    t.style.samples = 2;
    v.edit(t);
    t.style.samples = 3;
    v.edit(t);
    QCOMPARE(v.undoCount(), 2);
    t.style.strength = 0.1;
    v.edit(t, "style.strength");
    QTest::qWait(120);
    t.style.strength = 0.2;
    v.edit(t, "style.strength");
    QCOMPARE(v.undoCount(), 4);
}

void TestWorkspace::modifiedFollowsTheSavedState()
{
    Workspace w;
    QSignalSpy history(&w, &Workspace::historyChanged);
    QVERIFY(!w.isModified());
    QCOMPARE(w.projectName(), QString("Untitled"));
    WorkspaceState s = w.state();
    s.style.label = "elderly";
    w.edit(s, "style.label");
    QVERIFY(w.isModified());
    const QString path = qs(m_dir / "modified.msproj");
    QVERIFY(w.saveProject(path).ok());
    QVERIFY(!w.isModified());
    QCOMPARE(w.projectName(), QString("modified"));
    QCOMPARE(w.projectPath(), path);
    // A change right after saving is a step of its own, not merged into the saved one.
    s.style.label = "angry";
    w.edit(s, "style.label");
    QVERIFY(w.isModified());
    w.undo();
    QVERIFY(!w.isModified());
    w.undo();
    QVERIFY(w.isModified());
    w.redo();
    QVERIFY(!w.isModified());
    QVERIFY(history.count() >= 5);
    // Opening gives the file's state, unmodified, with no history.
    Workspace opened;
    QVERIFY(opened.openProject(path).ok());
    QVERIFY(!opened.isModified() && !opened.canUndo());
    QCOMPARE(opened.state().style.label, QString("elderly"));
}

void TestWorkspace::rerollAndFavourites()
{
    WorkspaceState s;
    s.style.seed = 10;
    resetSeeds(s); // 10 11 12 13
    Favourite kept;
    kept.seed = 20;
    s.favourites.push_back(kept);
    const WorkspaceState r = rerolled(s, 2);
    // Only sample 2 changed, to a seed nothing uses.
    QCOMPARE(r.seeds[0], 10ULL);
    QCOMPARE(r.seeds[1], 11ULL);
    QCOMPARE(r.seeds[3], 13ULL);
    const std::set<unsigned long long> used { 10, 11, 12, 13, 20 };
    QVERIFY(!used.count(r.seeds[2]));
    QVERIFY(!r.sampleAll[2]); // a label draws anyway
    const WorkspaceState again = rerolled(r, 2);
    QVERIFY(again.seeds[2] != r.seeds[2] && !used.count(again.seeds[2]));

    // Reference styles: the re-rolled sample draws from the spread instead of the mean.
    WorkspaceState ref = s;
    ref.style.source = StyleSettings::Source::Reference;
    ref.style.references = { "/clips/a.bvh" };
    QVERIFY(!drawsFromSpread(ref.style, 0, false));
    QVERIFY(drawsFromSpread(ref.style, 1, false));
    const WorkspaceState rr = rerolled(ref, 0);
    QVERIFY(rr.sampleAll[0]);
    QVERIFY(drawsFromSpread(rr.style, 0, rr.sampleAll[0]));

    // A favourite keeps style and seed; toggling twice drops it again.
    WorkspaceState f = withFavouriteToggled(rr, 0);
    QCOMPARE(int(f.favourites.size()), 2);
    QCOMPARE(f.favourites.back().seed, rr.seeds[0]);
    QVERIFY(f.favourites.back().sampleAll);
    QCOMPARE(f.favourites.back().style.references, ref.style.references);
    QCOMPARE(favouriteIndex(f, favouriteOf(f, 0)), 1);
    // The favourite does not depend on the style's other samples.
    WorkspaceState moreSamples = f;
    moreSamples.style.samples = 6;
    fitSeeds(moreSamples);
    QCOMPARE(favouriteIndex(moreSamples, favouriteOf(moreSamples, 0)), 1);
    QVERIFY(withFavouriteToggled(f, 0) == rr);
    // Sample 1 of the reference: the draw is kept as a flag, so it reproduces.
    QVERIFY(favouriteOf(ref, 1).sampleAll);
    QVERIFY(!favouriteOf(ref, 0).sampleAll);

    // Dropping a favourite re-points the mix.
    f.mix.upper = { ResultRef::Kind::Favourite, 1 };
    f.mix.lower = { ResultRef::Kind::Favourite, 0 };
    const WorkspaceState dropped = withoutFavourite(f, 0);
    QCOMPARE(int(dropped.favourites.size()), 1);
    QVERIFY(dropped.mix.upper == (ResultRef { ResultRef::Kind::Favourite, 0 }));
    QVERIFY(dropped.mix.lower == (ResultRef { ResultRef::Kind::Content, 0 }));
}

void TestWorkspace::projectRoundTrip()
{
    const WorkspaceState s = richState();
    const QString path = qs(m_dir / "rich.msproj");
    QVERIFY(writeProject(s, path).ok());
    Result<ProjectFile> read = readProject(path);
    QVERIFY2(read.ok(), read.ok() ? "" : toDisplayString(read.error()).c_str());
    QVERIFY(read->state == s);

    // What the file says, read with the plain JSON reader: paths inside the project folder are
    // relative, the one outside stays absolute; one value a line.
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray text = f.readAll();
    QVERIFY(text.count('\n') > 40);
    Result<ms::io::JsonValue> doc = ms::io::parseJson(text.toStdString());
    QVERIFY(doc.ok());
    QCOMPARE(doc->find("format")->text, std::string("motionstyle-project"));
    QCOMPARE(doc->find("version")->number, 1.0);
    QCOMPARE(doc->find("content")->text, std::string("clips/walk.bvh"));
    const ms::io::JsonValue* style = doc->find("style");
    QCOMPARE(style->find("references")->items[1].text, std::string("clips/folder"));
    QCOMPARE(style->find("towardsReferences")->items[0].text, (m_outside / "other.bvh").string());
    QCOMPARE(doc->find("seeds")->items[1].number, 2147483647.0);

    // Written again, the same bytes.
    const QString again = qs(m_dir / "rich_again.msproj");
    QVERIFY(writeProject(read->state, again).ok());
    QFile g(again);
    QVERIFY(g.open(QIODevice::ReadOnly));
    QCOMPARE(g.readAll(), text);
}

void TestWorkspace::projectPathsFollowTheFolder()
{
    const WorkspaceState s = richState();
    QVERIFY(writeProject(s, qs(m_dir / "moving.msproj")).ok());
    // The project folder moves (with its clips): the relative paths follow, the absolute one stays.
    const fs::path moved = ms::test::outputDir("workspace") / "moved";
    fs::remove_all(moved);
    fs::create_directories(moved);
    fs::copy_file(m_dir / "moving.msproj", moved / "moving.msproj");
    Result<ProjectFile> read = readProject(qs(moved / "moving.msproj"));
    QVERIFY(read.ok());
    QCOMPARE(read->state.content, qs(moved / "clips" / "walk.bvh"));
    QCOMPARE(read->state.style.references[0], qs(moved / "clips" / "proud.bvh"));
    QCOMPARE(read->state.style.towardsReferences[0], qs(m_outside / "other.bvh"));
}

void TestWorkspace::malformedProjectsNameFileAndLine_data()
{
    QTest::addColumn<QByteArray>("text");
    QTest::addColumn<int>("line");
    QTest::addColumn<QString>("expected");
    const QByteArray head = "{\n  \"format\": \"motionstyle-project\",\n  \"version\": 1,\n";
    QTest::newRow("syntax") << QByteArray("{\n  \"format\": \"motionstyle-project\"\n  \"version\": 1\n}\n") << 3
                            << "expected";
    QTest::newRow("not a project") << QByteArray("{\n  \"format\": \"motionstyle-joint-map\",\n  \"version\": 1\n}")
                                   << 2 << "\"format\": \"motionstyle-project\"";
    QTest::newRow("newer version") << QByteArray("{\n  \"format\": \"motionstyle-project\",\n  \"version\": 2\n}") << 3
                                   << "newer MotionStyle";
    QTest::newRow("no style") << head + "  \"content\": \"a.bvh\"\n}" << 1 << "\"style\"";
    QTest::newRow("samples out of range")
        << head + "  \"style\": {\n    \"source\": \"label\",\n    \"samples\": 12\n  }\n}" << 6
        << "whole number from 1 to 9";
    QTest::newRow("unknown source") << head + "  \"style\": {\n    \"source\": \"banana\"\n  }\n}" << 5
                                    << "\"reference\", \"label\" or \"prior\"";
    QTest::newRow("seed count") << head
            + "  \"style\": {\"source\": \"prior\", \"samples\": 2},\n  \"seeds\": [\n    1, 2, 3\n  ]\n}"
                                << 5 << "one seed per sample (2)";
    QTest::newRow("negative seed") << head
            + "  \"style\": {\"source\": \"prior\", \"samples\": 1},\n  \"seeds\": [\n    -4\n  ]\n}"
                                   << 6 << "whole number from 0";
    QTest::newRow("strength type") << head
            + "  \"style\": {\n    \"source\": \"prior\",\n    \"strength\": \"full\"\n  }\n}"
                                   << 6 << "number from 0 to 1";
    QTest::newRow("reference without clips")
        << head + "  \"style\": {\n    \"source\": \"reference\"\n  }\n}" << 4 << "at least one clip";
    QTest::newRow("favourite without seed") << head
            + "  \"style\": {\"source\": \"prior\"},\n  \"favourites\": [\n    {\"style\": {\"source\": \"prior\"}}\n  "
              "]\n}" << 6 << "\"seed\"";
    QTest::newRow("mix index") << head
            + "  \"style\": {\"source\": \"prior\", \"samples\": 2},\n  \"mix\": {\n    \"upper\": {\"kind\": "
              "\"sample\", \"index\": 5}\n  }\n}"
                               << 6 << "whole number from 0 to 1";
}

void TestWorkspace::malformedProjectsNameFileAndLine()
{
    QFETCH(QByteArray, text);
    QFETCH(int, line);
    QFETCH(QString, expected);
    const QString path = qs(m_dir / "bad.msproj");
    writeFile(path, text);
    Result<ProjectFile> read = readProject(path);
    QVERIFY(!read.ok());
    const QString shown = QString::fromStdString(toDisplayString(read.error()));
    QVERIFY2(shown.startsWith(path + ":" + QString::number(line) + ":"), qPrintable(shown));
    QVERIFY2(shown.contains(expected), qPrintable(shown));
    // The workspace refuses it and keeps what it had.
    Workspace w;
    WorkspaceState s = w.state();
    s.style.label = "elderly";
    w.edit(s);
    QVERIFY(!w.openProject(path).ok());
    QVERIFY(w.state() == s);
}

void TestWorkspace::autosaveWrittenAndRemoved()
{
    const fs::path folder = ms::test::outputDir("workspace") / "autosave";
    QCOMPARE(Workspace::autosaveFolder(), qs(folder));
    QString file;
    {
        Workspace w;
        w.setAutosaveEnabled(true, 50);
        QVERIFY(w.autosavePath().isEmpty()); // nothing changed: nothing written
        WorkspaceState s = richState();
        w.edit(s);
        QVERIFY(w.autosavePath().isEmpty()); // debounced
        QTRY_VERIFY(!w.autosavePath().isEmpty() && QFileInfo::exists(w.autosavePath()));
        file = w.autosavePath();
        QVERIFY(QFileInfo(file).absolutePath() == qs(folder));
        Result<ProjectFile> read = readProject(file);
        QVERIFY(read.ok());
        QVERIFY(read->state == s);
        QVERIFY(read->modified);
        // This process lives: its autosave is no leftover.
        QVERIFY(Workspace::leftoverAutosaves().empty());
        // Later changes rewrite it.
        s.style.seed = 99;
        w.edit(s);
        QTRY_COMPARE(readProject(file)->state.style.seed, 99ULL);
        // Saved as a project, nothing is unsaved: the autosave goes; the next change writes it again.
        QVERIFY(w.saveProject(qs(m_dir / "autosaved.msproj")).ok());
        QVERIFY(!QFileInfo::exists(file));
        s.style.seed = 100;
        w.edit(s);
        QTRY_VERIFY(!w.autosavePath().isEmpty() && QFileInfo::exists(w.autosavePath()));
        file = w.autosavePath();
        QCOMPARE(readProject(file)->project, qs(m_dir / "autosaved.msproj"));
    }
    // A clean end removes it, and its lock.
    QVERIFY(!QFileInfo::exists(file));
    QVERIFY(QDir(qs(folder)).entryList(QDir::Files).isEmpty());
}

void TestWorkspace::crashLeavesAnAutosaveToRestore()
{
    const WorkspaceState s = richState();
    const QString project = qs(m_dir / "crashing.msproj");
    QVERIFY(writeProject(s, project).ok());
    QProcess child;
    child.start(QCoreApplication::applicationFilePath(), { "--crash-with-autosave", project });
    QVERIFY(child.waitForFinished(60000));
    QCOMPARE(child.exitCode(), 0);
    const std::vector<Workspace::Leftover> leftovers = Workspace::leftoverAutosaves();
    QCOMPARE(int(leftovers.size()), 1);

    Workspace w;
    w.setAutosaveEnabled(true, 60000);
    QVERIFY(w.restoreAutosave(leftovers.front().path).ok());
    QVERIFY(w.state() == s);
    QVERIFY(w.isModified()); // restored work is unsaved until saved
    QVERIFY(!w.canUndo());
    QVERIFY(Workspace::leftoverAutosaves().empty());
    QVERIFY(!QFileInfo::exists(leftovers.front().path));
}

void TestWorkspace::savingMovesScratchContentBesideTheProject()
{
    Workspace w;
    const QString scratch = w.clipsFolder();
    QCOMPARE(scratch, Workspace::autosaveFolder() + "/clips");
    QDir().mkpath(scratch);
    writeFile(scratch + "/sent.bvh", "HIERARCHY\n");
    WorkspaceState s = w.state();
    s.content = scratch + "/sent.bvh";
    w.edit(s);
    const QString path = qs(m_dir / "sent.msproj");
    fs::remove_all(m_dir / "sent_clips");
    QVERIFY(w.saveProject(path).ok());
    const QString moved = qs(m_dir / "sent_clips" / "sent.bvh");
    QCOMPARE(w.state().content, moved);
    QVERIFY(QFileInfo::exists(moved));
    QCOMPARE(w.clipsFolder(), qs(m_dir / "sent_clips"));
    QCOMPARE(readProject(path)->state.content, moved);
    // The history too: undoing to the clip and redoing never names the scratch file again.
    w.undo();
    w.redo();
    QCOMPARE(w.state().content, moved);
}

int main(int argc, char** argv)
{
    qputenv("MS_AUTOSAVE_DIR", QByteArray::fromStdString((ms::test::outputDir("workspace") / "autosave").string()));
    if (argc == 3 && QByteArray(argv[1]) == "--crash-with-autosave") {
        QCoreApplication app(argc, argv);
        return ms::test::crashWithAutosave(QString::fromLocal8Bit(argv[2]));
    }
    QCoreApplication app(argc, argv);
    TestWorkspace test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "tst_workspace.moc"
