// `motionstyle stylize --batch` run as a user would: the same files as single-clip runs, list files,
// failed.csv, resume after a stop, --jobs and --shard, and the usage errors. Short clips cut from
// CMU's (assimp-testmodels), the shipped unsupervised model, one LibTorch thread.

#include "test_utils.h"

#include <QFile>
#include <QProcess>
#include <QTest>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>

#include <fstream>
#include <map>
#include <signal.h>
#include <sstream>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using Run = ms::test::ProcessRun;

Run motionstyle(const QStringList& args)
{
    return ms::test::runProcess(MS_CLI, args, 300000);
}

QString q(const fs::path& p)
{
    return QString::fromStdString(p.string());
}

std::string readAll(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeText(const fs::path& p, const std::string& text)
{
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
}

// The first `frames` frames of a BVH file, the header's count rewritten.
void cutBvh(const fs::path& from, int frames, const fs::path& to)
{
    std::istringstream in(readAll(from));
    std::string out, line;
    bool motion = false;
    int data = -1;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (data >= 0) {
            if (data++ < frames)
                out += line + "\n";
            continue;
        }
        if (motion && line.rfind("Frames:", 0) == 0)
            line = "Frames: " + std::to_string(frames);
        else if (motion && line.rfind("Frame Time:", 0) == 0)
            data = 0;
        motion = motion || line.rfind("MOTION", 0) == 0;
        out += line + "\n";
    }
    writeText(to, out);
}

// The files under `dir` (relative, generic form) and their bytes, failed*.csv left out.
std::map<std::string, std::string> filesOf(const fs::path& dir)
{
    std::map<std::string, std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file() && e.path().filename().string().rfind("failed", 0) != 0)
            out[e.path().lexically_relative(dir).generic_string()] = readAll(e.path());
    return out;
}

// RFC 4180 rows: quoted fields may hold commas, quotes (doubled) and line breaks.
std::vector<std::vector<std::string>> parseCsv(const std::string& text)
{
    std::vector<std::vector<std::string>> rows(1);
    std::string field;
    bool quoted = false, any = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (quoted) {
            if (c == '"' && i + 1 < text.size() && text[i + 1] == '"')
                field += text[++i];
            else if (c == '"')
                quoted = false;
            else
                field += c;
        } else if (c == '"') {
            quoted = any = true;
        } else if (c == ',') {
            rows.back().push_back(field);
            field.clear();
        } else if (c == '\n') {
            rows.back().push_back(field);
            field.clear();
            rows.emplace_back();
        } else {
            field += c;
            any = true;
        }
    }
    if (!field.empty() || !rows.back().empty())
        rows.back().push_back(field);
    if (rows.back().empty())
        rows.pop_back();
    return rows;
}

// A valid BVH with one joint: it parses but cannot be mapped onto a body.
std::string oneJointBvh()
{
    std::string s = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
                    "Zrotation Xrotation Yrotation\n  End Site\n  {\n    OFFSET 0 10 0\n  }\n}\nMOTION\nFrames: 90\n"
                    "Frame Time: 0.0333333\n";
    for (int i = 0; i < 90; ++i)
        s += std::to_string(i) + " 90 0 0 0 0\n";
    return s;
}

// `motionstyle ARGS` with the limits `modifier` sets in the child before it starts.
Run motionstyleLimited(const QStringList& args, const std::function<void()>& modifier)
{
    QProcess p;
    p.setChildProcessModifier(modifier);
    p.start(MS_CLI, args);
    if (!p.waitForFinished(300000))
        qFatal("motionstyle did not finish");
    return { p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
        p.readAllStandardError() };
}

// The names in `dir` (not recursive), sorted.
std::vector<std::string> namesIn(const fs::path& dir)
{
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

// A small tmpfs of `bytes` at `dir` (root only); false where mounting is not allowed.
bool mountTmpfs(const fs::path& dir, std::size_t bytes, bool readOnly = false)
{
    fs::create_directories(dir);
    const std::string options = "size=" + std::to_string(bytes);
    return ::mount("tmpfs", dir.c_str(), "tmpfs", readOnly ? MS_RDONLY : 0, options.c_str()) == 0;
}

const QStringList kStyle { "--prior", "--samples", "2", "--seed", "3", "--threads", "1" };

} // namespace

class TestStylizeBatch : public QObject
{
    Q_OBJECT
private slots:
    void initTestCase();
    void usageErrors_data();
    void usageErrors();
    void missingOrEmptyInput();
    void batchEqualsSingleClipRuns();
    void failuresResumeJobsAndShards();
    void hugeValueIsRefusedBeforeStylizing();
    void concurrentRunsNeverShareAFolder();
    void collidingNamesInABatchAreFailures();
    void seedsOfResultNamesAreAcceptedBack();
    void unwritableOutputIsFoundBeforeTheWork();
    void fullDiskLeavesNoPartialSet();
    void killedRunsTemporaryIsRemovedByTheNext();
    void shortReferenceIsBlamedNotTheContent();

private:
    fs::path m_dir, m_good; // m_good: two short clips of the same name in a/ and b/
};

void TestStylizeBatch::initTestCase()
{
    const fs::path cmu = ms::test::assimpModels() / "BVH";
    if (!fs::exists(cmu / "01_01.bvh") || !fs::exists(cmu / "01_03.bvh"))
        QSKIP("no CMU clips (assimp-testmodels)");
    m_dir = ms::test::outputDir("stylize_batch");
    fs::remove_all(m_dir);
    m_good = m_dir / "good";
    cutBvh(cmu / "01_01.bvh", 200, m_good / "a" / "01_01.bvh");
    cutBvh(cmu / "01_03.bvh", 200, m_good / "b" / "01_01.bvh");
}

void TestStylizeBatch::usageErrors_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("message");
    const QStringList batch { "stylize", "--batch", "somewhere", "--prior", "-o", "out" };
    QTest::addRow("shard K = M") << batch + QStringList { "--shard", "2/2" }
                                 << "K counts from 0, so it must be below M (2)";
    QTest::addRow("shard no M") << batch + QStringList { "--shard", "1" } << "--shard needs K/M";
    QTest::addRow("shard negative") << batch + QStringList { "--shard", "-1/2" } << "--shard needs K/M";
    QTest::addRow("shard M = 0") << batch + QStringList { "--shard", "0/0" } << "--shard needs K/M";
    QTest::addRow("shard words") << batch + QStringList { "--shard", "a/b" } << "--shard needs K/M";
    QTest::addRow("jobs 0") << batch + QStringList { "--jobs", "0" } << "--jobs needs a number";
    QTest::addRow("json") << batch + QStringList { "--json" } << "--json describes one clip";
    QTest::addRow("content and batch") << QStringList { "stylize", "--batch", "d", "x.bvh", "--prior", "-o", "o" }
                                       << "takes its clips from LIST_OR_DIR; unexpected 'x.bvh'";
    QTest::addRow("shard without batch") << QStringList { "stylize", "x.bvh", "--prior", "-o", "o", "--shard", "0/2" }
                                         << "--shard needs --batch";
    QTest::addRow("jobs without batch") << QStringList { "stylize", "x.bvh", "--prior", "-o", "o", "--jobs", "2" }
                                        << "--jobs needs --batch";
}

void TestStylizeBatch::usageErrors()
{
    QFETCH(QStringList, args);
    QFETCH(QString, message);
    const Run r = motionstyle(args);
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains(message.toUtf8()), r.err.constData());
}

void TestStylizeBatch::missingOrEmptyInput()
{
    Run r = motionstyle({ "stylize", "--batch", q(m_dir / "nothing-here"), "--prior", "-o", q(m_dir / "o") });
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("no such file or folder"), r.err.constData());
    fs::create_directories(m_dir / "empty");
    writeText(m_dir / "empty" / "notes.txt", "not a clip\n");
    r = motionstyle({ "stylize", "--batch", q(m_dir / "empty"), "--prior", "-o", q(m_dir / "o") });
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("no BVH, FBX, glTF or GLB clips"), r.err.constData());
}

void TestStylizeBatch::batchEqualsSingleClipRuns()
{
    // The folder: results under a/ and b/ (same clip name), as the single-clip command writes them.
    const fs::path out = m_dir / "batch";
    Run r = motionstyle(QStringList { "stylize", "--batch", q(m_good), "-o", q(out) } + kStyle);
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.err.contains("stylize: 2 clips in "), r.err.constData());
    QVERIFY2(r.err.contains("2 stylized, 0 already done, 0 failed"), r.err.constData());
    const std::map<std::string, std::string> batch = filesOf(out);
    std::map<std::string, std::string> single;
    for (const char* sub : { "a", "b" }) {
        r = motionstyle(
            QStringList { "stylize", q(m_good / sub / "01_01.bvh"), "-o", q(m_dir / "single" / sub) } + kStyle);
        QVERIFY2(r.exitCode == 0, r.err.constData());
    }
    single = filesOf(m_dir / "single");
    QCOMPARE(single.size(), std::size_t(4));
    for (const char* name :
        { "a/01_01_prior_s3.bvh", "a/01_01_prior_s4.bvh", "b/01_01_prior_s3.bvh", "b/01_01_prior_s4.bvh" })
        QVERIFY2(single.count(name), name);
    QVERIFY(batch == single);
    QVERIFY(single.at("a/01_01_prior_s3.bvh") != single.at("b/01_01_prior_s3.bvh")); // two clips, not one twice
    QCOMPARE(parseCsv(readAll(out / "failed.csv")), (std::vector<std::vector<std::string>> { { "path", "reason" } }));

    // A list file: paths relative to its folder, comments and blank lines skipped, repeats once.
    writeText(m_good / "clips.txt", "# two clips\n\nb/01_01.bvh\n  a/01_01.bvh  \na/../a/01_01.bvh\n");
    r = motionstyle(QStringList { "stylize", "--batch", q(m_good / "clips.txt"), "-o", q(m_dir / "list") } + kStyle);
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.err.contains("stylize: 2 clips in "), r.err.constData());
    QVERIFY(filesOf(m_dir / "list") == single);
}

void TestStylizeBatch::failuresResumeJobsAndShards()
{
    const fs::path in = m_dir / "mixed";
    fs::create_directories(in);
    fs::copy(m_good / "a", in / "a");
    fs::copy(m_good / "b", in / "b");
    const fs::path cmu = ms::test::assimpModels() / "BVH";
    cutBvh(cmu / "01_01.bvh", 8, in / "short.bvh"); // 8 frames at 120 fps: too short for the model
    writeText(in / "broken, \"quoted\".bvh", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n"); // parse error
    writeText(in / "one_joint.bvh", oneJointBvh()); // parses, maps onto no body
    const std::vector<std::string> bad { (in / "broken, \"quoted\".bvh").string(), (in / "one_joint.bvh").string(),
        (in / "short.bvh").string() }; // in path order
    const std::vector<std::string> why { "expected", "cannot map the skeleton", "at least 16 frames" };

    const fs::path out = m_dir / "mixed-out";
    Run r = motionstyle(QStringList { "stylize", "--batch", q(in), "-o", q(out) } + kStyle);
    QVERIFY2(r.exitCode == 3, r.err.constData());
    QVERIFY2(r.err.contains("5 clips in "), r.err.constData());
    QVERIFY2(r.err.contains("2 stylized, 0 already done, 3 failed"), r.err.constData());
    const auto rows = parseCsv(readAll(out / "failed.csv"));
    QCOMPARE(rows.size(), std::size_t(4));
    QCOMPARE(rows[0], (std::vector<std::string> { "path", "reason" }));
    for (std::size_t i = 0; i < bad.size(); ++i) {
        QCOMPARE(rows[i + 1].size(), std::size_t(2));
        QCOMPARE(rows[i + 1][0], bad[i]);
        QVERIFY2(rows[i + 1][1].find(bad[i]) != std::string::npos, rows[i + 1][1].c_str()); // names the file
        QVERIFY2(rows[i + 1][1].find(why[i]) != std::string::npos, rows[i + 1][1].c_str()); // and what is wrong
    }
    std::map<std::string, std::string> first = filesOf(out);
    QCOMPARE(first.size(), std::size_t(4));

    // Resume: one sample file gone and a half-written temporary left beside it, as a stopped run leaves.
    const fs::path gone = out / "a" / "01_01_prior_s4.bvh";
    const fs::path leftover = out / "a" / "01_01_prior_s4.bvh.tmp123456";
    fs::remove(gone);
    writeText(leftover, "HIERARCHY\nROOT");
    const auto bTime = fs::last_write_time(out / "b" / "01_01_prior_s3.bvh");
    const auto aTime = fs::last_write_time(out / "a" / "01_01_prior_s3.bvh");
    QTest::qWait(50);
    r = motionstyle(QStringList { "stylize", "--batch", q(in), "-o", q(out) } + kStyle);
    QVERIFY2(r.exitCode == 3, r.err.constData());
    QVERIFY2(r.err.contains("1 stylized, 1 already done, 3 failed"), r.err.constData());
    QVERIFY(!fs::exists(leftover));
    QVERIFY(filesOf(out) == first); // the missing file is back, the same bytes
    QVERIFY(fs::last_write_time(out / "b" / "01_01_prior_s3.bvh") == bTime); // b was not redone
    QVERIFY(fs::last_write_time(out / "a" / "01_01_prior_s3.bvh") != aTime); // a was, whole
    QCOMPARE(parseCsv(readAll(out / "failed.csv")), rows);

    // --jobs 2: the same files and the same failed.csv.
    const fs::path jobs = m_dir / "mixed-jobs";
    r = motionstyle(QStringList { "stylize", "--batch", q(in), "-o", q(jobs), "--jobs", "2" } + kStyle);
    QVERIFY2(r.exitCode == 3, r.err.constData());
    QVERIFY2(r.err.contains("2 workers"), r.err.constData());
    QVERIFY2(r.err.contains("2 stylized, 0 already done, 3 failed"), r.err.constData());
    QVERIFY(filesOf(jobs) == first);
    QCOMPARE(parseCsv(readAll(jobs / "failed.csv")), rows);

    // --shard 0/2 and 1/2 into one folder: indices 0 a/, 1 b/, 2 broken, 3 one_joint, 4 short.
    const fs::path shards = m_dir / "mixed-shards";
    for (const char* s : { "0/2", "1/2" }) {
        r = motionstyle(QStringList { "stylize", "--batch", q(in), "-o", q(shards), "--shard", s } + kStyle);
        QVERIFY2(r.exitCode == 3, r.err.constData());
    }
    QVERIFY(filesOf(shards) == first);
    const auto rows0 = parseCsv(readAll(shards / "failed-0.csv"));
    const auto rows1 = parseCsv(readAll(shards / "failed-1.csv"));
    QCOMPARE(rows0, (std::vector<std::vector<std::string>> { rows[0], rows[1], rows[3] })); // indices 2 and 4
    QCOMPARE(rows1, (std::vector<std::vector<std::string>> { rows[0], rows[2] })); // index 3
    QVERIFY(!fs::exists(shards / "failed.csv"));
}

void TestStylizeBatch::hugeValueIsRefusedBeforeStylizing()
{
    // A root 1e39 units away stylized to a BVH full of nan with exit status 0: the clip is refused when
    // read, naming the line, and nothing is written.
    std::string text = readAll(m_good / "a" / "01_01.bvh");
    const std::size_t frameTime = text.find("Frame Time:");
    const std::size_t firstFrame = text.find('\n', frameTime) + 1;
    const std::size_t fifth = [&] {
        std::size_t at = firstFrame;
        for (int i = 0; i < 4; ++i)
            at = text.find('\n', at) + 1;
        return at;
    }();
    text.replace(fifth, text.find(' ', fifth) - fifth, "1e39");
    const int line = int(std::count(text.begin(), text.begin() + std::ptrdiff_t(fifth), '\n')) + 1;
    const fs::path clip = m_dir / "huge" / "walk.bvh";
    writeText(clip, text);
    const fs::path out = m_dir / "huge" / "out";
    for (const char* format : { "bvh", "glb", "fbx" }) {
        const Run r = motionstyle(QStringList { "stylize", q(clip), "-o", q(out), "--format", format } + kStyle);
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains((clip.string() + ":" + std::to_string(line) + ":1:").c_str()), r.err.constData());
        QVERIFY2(r.err.contains("1e39"), r.err.constData());
        QVERIFY(namesIn(out).empty());
    }
}

void TestStylizeBatch::concurrentRunsNeverShareAFolder()
{
    // Two runs whose results have the same names (--no-cleanup changes the bytes, not the names), into
    // one folder at the same time: both passed the up-front check and both said they wrote their files,
    // but the folder held a mix. Final names are created exclusively: one run writes its whole set, the
    // other fails at its first file and leaves nothing of its own.
    const fs::path clip = m_good / "a" / "01_01.bvh";
    const QStringList style { "--prior", "--samples", "4", "--seed", "3", "--threads", "1" };
    std::map<std::string, std::string> alone[2];
    for (int k = 0; k < 2; ++k) {
        const fs::path dir = m_dir / "concurrent" / ("alone" + std::to_string(k));
        const Run r = motionstyle(QStringList { "stylize", q(clip), "-o", q(dir) } + style
            + (k ? QStringList { "--no-cleanup" } : QStringList {}));
        QVERIFY2(r.exitCode == 0, r.err.constData());
        alone[k] = filesOf(dir);
        QCOMPARE(alone[k].size(), std::size_t(4));
    }
    QVERIFY(alone[0] != alone[1]);
    const fs::path shared = m_dir / "concurrent" / "shared";
    for (int attempt = 0; attempt < 3; ++attempt) {
        fs::remove_all(shared);
        QProcess runs[2];
        for (int k = 0; k < 2; ++k)
            runs[k].start(MS_CLI,
                QStringList { "stylize", q(clip), "-o", q(shared) } + style
                    + (k ? QStringList { "--no-cleanup" } : QStringList {}));
        int exits[2];
        QByteArray errs[2];
        for (int k = 0; k < 2; ++k) {
            QVERIFY(runs[k].waitForFinished(300000));
            exits[k] = runs[k].exitCode();
            errs[k] = runs[k].readAllStandardError();
        }
        const std::map<std::string, std::string> files = filesOf(shared);
        QCOMPARE(namesIn(shared).size(), std::size_t(4)); // no temporaries either
        QVERIFY2(files == alone[0] || files == alone[1], "the folder mixes the two runs' files");
        if (exits[0] == 0 && exits[1] == 0)
            QFAIL("both runs said they wrote the same four files");
        QVERIFY(exits[0] == 0 || exits[1] == 0);
        const int loser = exits[0] == 0 ? 1 : 0;
        QCOMPARE(exits[loser], 1);
        QVERIFY2(errs[loser].contains("exists"), errs[loser].constData());
        QCOMPARE(files, alone[1 - loser]);
    }
}

void TestStylizeBatch::collidingNamesInABatchAreFailures()
{
    // clip.bvh, clip.fbx and clip.glb all give clip_prior_s3.bvh with --format bvh: one is stylized, the
    // two others are listed as failed with the reason (they were "already done").
    const fs::path in = m_dir / "collide";
    fs::remove_all(in);
    fs::create_directories(in);
    fs::copy_file(m_good / "a" / "01_01.bvh", in / "clip.bvh");
    for (const char* ext : { ".fbx", ".glb" }) {
        const Run c = motionstyle({ "convert", q(in / "clip.bvh"), q(in / ("clip" + std::string(ext))) });
        QVERIFY2(c.exitCode == 0, c.err.constData());
    }
    const fs::path out = m_dir / "collide_out";
    fs::remove_all(out);
    for (int run = 0; run < 2; ++run) { // the rerun says the same: the two still have no results
        const Run r
            = motionstyle(QStringList { "stylize", "--batch", q(in), "-o", q(out), "--format", "bvh" } + kStyle);
        QCOMPARE(r.exitCode, 3);
        QVERIFY2(
            r.err.contains(run == 0 ? "1 stylized, 0 already done, 2 failed" : "0 stylized, 1 already done, 2 failed"),
            r.err.constData());
        const auto rows = parseCsv(readAll(out / "failed.csv"));
        QCOMPARE(rows.size(), std::size_t(3));
        QCOMPARE(rows[1][0], (in / "clip.fbx").string());
        QCOMPARE(rows[2][0], (in / "clip.glb").string());
        for (int i = 1; i <= 2; ++i)
            QVERIFY2(rows[std::size_t(i)][1].find("same names as those of " + (in / "clip.bvh").string())
                    != std::string::npos,
                rows[std::size_t(i)][1].c_str());
    }
    QCOMPARE(namesIn(out), (std::vector<std::string> { "clip_prior_s3.bvh", "clip_prior_s4.bvh", "failed.csv" }));
}

void TestStylizeBatch::seedsOfResultNamesAreAcceptedBack()
{
    // Sample k uses seed + k. --seed 2147483647 --samples 3 wrote _s2147483648 and _s2147483649, which
    // --seed refused; now a run's seeds end at 2^31 - 1, and the seed in any result's name reproduces
    // that result alone.
    const fs::path clip = m_good / "a" / "01_01.bvh";
    const fs::path out = m_dir / "seeds";
    fs::remove_all(out);
    Run r = motionstyle({ "stylize", q(clip), "--prior", "--seed", "2147483647", "--samples", "3", "-o", q(out) });
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("--seed needs an integer from 0 to 2147483645 with 3 samples"), r.err.constData());
    for (const char* seed : { "2147483648", "-1", "1.5" }) {
        r = motionstyle({ "stylize", q(clip), "--prior", "--seed", seed, "-o", q(out) });
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("--seed needs an integer from 0 to 2147483647"), r.err.constData());
    }
    r = motionstyle({ "stylize", q(clip), "--prior", "--towards", "prior", "--towards-seed", "2147483647", "--samples",
        "2", "-o", q(out) });
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("--towards-seed needs an integer from 0 to 2147483646 with 2 samples"), r.err.constData());

    r = motionstyle({ "stylize", q(clip), "--prior", "--seed", "2147483645", "--samples", "3", "--threads", "1", "-o",
        q(out / "three") });
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const fs::path last = out / "three" / "01_01_prior_s2147483647.bvh";
    QVERIFY(fs::exists(last));
    r = motionstyle({ "stylize", q(clip), "--prior", "--seed", "2147483647", "--threads", "1", "-o", q(out / "one") });
    QVERIFY2(r.exitCode == 0, r.err.constData());
    // The same result: the same hierarchy and every channel value equal within the rounding of one
    // batched network call against another (three samples at once against one).
    const std::string alone = readAll(out / "one" / "01_01_prior_s2147483647.bvh"), inRun = readAll(last);
    const std::size_t motionA = alone.find("MOTION"), motionB = inRun.find("MOTION");
    QVERIFY(motionA != std::string::npos && motionB != std::string::npos);
    QCOMPARE(alone.substr(0, motionA), inRun.substr(0, motionB));
    std::istringstream a(alone.substr(motionA)), b(inRun.substr(motionB));
    std::string ta, tb;
    int numbers = 0;
    double worst = 0;
    while (a >> ta) {
        QVERIFY(b >> tb);
        char* endA = nullptr;
        char* endB = nullptr;
        const double va = std::strtod(ta.c_str(), &endA), vb = std::strtod(tb.c_str(), &endB);
        if (*endA || *endB || endA == ta.c_str()) {
            QCOMPARE(ta, tb);
            continue;
        }
        worst = std::max(worst, std::abs(va - vb));
        ++numbers;
    }
    QVERIFY(!(b >> tb));
    QVERIFY(numbers > 1000);
    QVERIFY2(worst < 1e-2, qPrintable(QString("largest difference %1").arg(worst)));
}

void TestStylizeBatch::unwritableOutputIsFoundBeforeTheWork()
{
    // An output folder that cannot be written was found only after stylizing. With a models folder that
    // does not exist, whichever check comes first speaks: it must be the output's.
    const fs::path clip = m_good / "a" / "01_01.bvh";
    writeText(m_dir / "a_file", "x");
    const QStringList noModels { "--prior", "--models", q(m_dir / "no_models_here") };
    Run r = motionstyle(QStringList { "stylize", q(clip), "-o", q(m_dir / "a_file" / "out") } + noModels);
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("a_file/out: cannot create the folder"), r.err.constData());
    r = motionstyle(QStringList { "stylize", "--batch", q(m_good), "-o", q(m_dir / "a_file" / "out") } + noModels);
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("a_file/out: cannot create the folder"), r.err.constData());

    // A read-only file system (root writes into a 0555 folder, so a read-only mount stands for it).
    const fs::path readOnly = m_dir / "read_only";
    if (!mountTmpfs(readOnly, 1 << 20, true))
        QSKIP("cannot mount a read-only tmpfs here (needs root)");
    r = motionstyle(QStringList { "stylize", q(clip), "-o", q(readOnly) } + noModels);
    const Run batch
        = motionstyle(QStringList { "stylize", "--batch", q(m_good), "-o", q(readOnly / "sub") } + noModels);
    ::umount(readOnly.c_str());
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(
        r.err.contains("cannot write into the folder") && r.err.contains("Read-only file system"), r.err.constData());
    QCOMPARE(batch.exitCode, 1);
    QVERIFY2(batch.err.contains("cannot create the folder") && batch.err.contains("Read-only file system"),
        batch.err.constData());
}

void TestStylizeBatch::fullDiskLeavesNoPartialSet()
{
    // A disk that fills up at the third of four samples left samples 1 and 2, and a plain rerun then
    // refused ("exists"). The samples this run wrote are removed with the error, so the rerun works.
    const fs::path clip = m_good / "a" / "01_01.bvh";
    const QStringList style { "--prior", "--samples", "4", "--seed", "3", "--threads", "1" };
    const fs::path probe = m_dir / "full_probe";
    fs::remove_all(probe);
    Run r = motionstyle(QStringList { "stylize", q(clip), "-o", q(probe) } + style);
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const std::uintmax_t size = fs::file_size(probe / "01_01_prior_s3.bvh");
    const fs::path disk = m_dir / "full_disk";
    if (!mountTmpfs(disk, std::size_t(2.5 * double(size)) + 4096))
        QSKIP("cannot mount a tmpfs here (needs root)");
    r = motionstyle(QStringList { "stylize", q(clip), "-o", q(disk / "out") } + style);
    const std::vector<std::string> left = namesIn(disk / "out");
    ::umount(disk.c_str());
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("No space left on device"), r.err.constData());
    QVERIFY2(r.err.contains("01_01_prior_s5.bvh"), r.err.constData()); // the third sample
    QVERIFY2(left.empty(), left.empty() ? "" : left.front().c_str());
}

void TestStylizeBatch::killedRunsTemporaryIsRemovedByTheNext()
{
    // A run killed while writing (here by SIGXFSZ, at the write past a 4 KB file-size limit) leaves its
    // temporary; the batch removed such files, the single-clip command did not.
    const fs::path clip = m_good / "a" / "01_01.bvh";
    const fs::path out = m_dir / "killed";
    fs::remove_all(out);
    const QStringList args = QStringList { "stylize", q(clip), "-o", q(out) } + kStyle;
    const Run killed = motionstyleLimited(args, [] {
        rlimit fileSize { 4096, 4096 };
        ::setrlimit(RLIMIT_FSIZE, &fileSize);
        rlimit core { 0, 0 };
        ::setrlimit(RLIMIT_CORE, &core);
    });
    QCOMPARE(killed.exitCode, -1); // killed by the signal
    std::vector<std::string> left = namesIn(out);
    QCOMPARE(left.size(), std::size_t(1));
    QVERIFY2(left[0].rfind("01_01_prior_s3.bvh.tmp", 0) == 0, left[0].c_str());
    const Run again = motionstyle(args);
    QVERIFY2(again.exitCode == 0, again.err.constData());
    QCOMPARE(namesIn(out), (std::vector<std::string> { "01_01_prior_s3.bvh", "01_01_prior_s4.bvh" }));
}

void TestStylizeBatch::shortReferenceIsBlamedNotTheContent()
{
    const fs::path cmu = ms::test::assimpModels() / "BVH";
    const fs::path reference = m_dir / "short_ref" / "short.bvh";
    cutBvh(cmu / "01_03.bvh", 31, reference); // 31 frames; a reference needs 32
    const fs::path content = m_good / "a" / "01_01.bvh";
    const Run r = motionstyle(
        { "stylize", q(content), "--reference", q(reference), "-o", q(m_dir / "short_ref" / "out"), "--threads", "1" });
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains((reference.string() + ": a style reference needs at least 32 frames").c_str()),
        r.err.constData());
    QVERIFY2(!r.err.contains(content.string().c_str()), r.err.constData());
}

QTEST_GUILESS_MAIN(TestStylizeBatch)
#include "tst_stylize_batch.moc"
