// `motionstyle stylize --batch` run as a user would: the same files as single-clip runs, list files,
// failed.csv, resume after a stop, --jobs and --shard, and the usage errors. Short clips cut from
// CMU's (assimp-testmodels), the shipped unsupervised model, one LibTorch thread.

#include "test_utils.h"

#include <QFile>
#include <QProcess>
#include <QTest>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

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

QTEST_GUILESS_MAIN(TestStylizeBatch)
#include "tst_stylize_batch.moc"
