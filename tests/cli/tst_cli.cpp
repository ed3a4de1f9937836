// `motionstyle info` and `convert` run as a separate process.

#include "io/bvh.h"
#include "test_utils.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QStringDecoder>
#include <QTest>

#include <filesystem>
#include <fstream>
#include <functional>

#include <signal.h>
#include <sys/resource.h>

namespace {

using Run = ms::test::ProcessRun;

Run motionstyle(const QStringList& args)
{
    return ms::test::runProcess(MS_CLI, args, 120000);
}

QString model(const char* relative)
{
    return QString::fromStdString((ms::test::assimpModels() / relative).string());
}
QString output(const char* name)
{
    return QString::fromStdString((ms::test::outputDir("cli") / name).string());
}

QJsonObject infoJson(const QString& file)
{
    const Run r = motionstyle({ "info", file, "--json" });
    if (r.exitCode != 0)
        qFatal("info failed: %s", r.err.constData());
    QJsonParseError error;
    const QJsonDocument doc = QJsonDocument::fromJson(r.out, &error);
    if (!doc.isObject())
        qFatal("not one JSON object: %s", qPrintable(error.errorString()));
    return doc.object();
}

std::filesystem::path firstBandaiClip()
{
    const auto dir = ms::test::sharedData() / "bandai-namco/dataset-2/data";
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".bvh")
            files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files.empty() ? std::filesystem::path() : files.front();
}

// The first `frames` frames of CMU 01_01 with its Frame Time line replaced; `edit` may change any data
// line (0-based frame, the line's text) before it is written. Returns the file's line of frame 0.
int writeCmuCut(const std::filesystem::path& to, int frames, const std::string& frameTime,
    const std::function<void(int, std::string&)>& edit = {})
{
    QFile in(model("BVH/01_01.bvh"));
    if (!in.open(QIODevice::ReadOnly))
        qFatal("cannot read 01_01.bvh");
    const QList<QByteArray> lines = in.readAll().split('\n');
    std::string out;
    int line = 0, data = -1, firstDataLine = 0;
    for (QByteArray l : lines) {
        if (l.endsWith('\r'))
            l.chop(1);
        std::string text = l.toStdString();
        if (data >= 0) {
            if (data >= frames)
                break;
            if (edit)
                edit(data, text);
            ++data;
        } else if (text.rfind("Frames:", 0) == 0) {
            text = "Frames: " + std::to_string(frames);
        } else if (text.rfind("Frame Time:", 0) == 0) {
            text = "Frame Time: " + frameTime;
            data = 0;
            firstDataLine = line + 2;
        }
        out += text + "\n";
        ++line;
    }
    std::ofstream(to, std::ios::binary) << out;
    return firstDataLine;
}

std::string readBytes(const QString& file)
{
    QFile f(file);
    return f.open(QIODevice::ReadOnly) ? f.readAll().toStdString() : std::string();
}

} // namespace

class TestCli : public QObject
{
    Q_OBJECT
private slots:
    void badUsage_data();
    void badUsage();
    void missingAndMalformedFiles();
    void everyCommandHasHelp();
    void infoOnCmuClip();
    void infoOnFbxSample();
    void convertRoundTripIsExact();
    void convertResamplesAndMirrors();
    void convertRefusesUnknownFormats();
    void convertRefusesResamplingPastTheClipCap();
    void repeatedOptionIsRefused();
    void shortHelpAndHelpCommand();
    void emptyFileNameIsNamed();
    void failedOutputWriteIsAnError();
    void jsonIsValidUtf8ForWindows1252Names();
    void formatsWithoutSkeletalAnimationAreRefused();
    void convertWritesThroughSymlinksAndKeepsTheMode();
    void failedFileWriteSaysWhy();
    void assimpAssertionIsAnErrorNotAnAbort();
    void fbxUnitIsTheFilesNotAGuess();
    void infoLoadsNeitherLibTorchNorQt5();
    void versionIsTheProjects();
    void gltfKeepsEveryFrameOfARoundedFrameTime_data();
    void gltfKeepsEveryFrameOfARoundedFrameTime();
    void valuesNoMotionHoldsAreRefusedAtTheirLine();
    void convertNeverOverwritesWithoutForce();
    void convertRefusesToRewriteItsInput();
    void folderIsNamedAsAFolder();
    void bodyMapSchemeIsSaidOnce();
    void rootJumpIsWarned();
    void infoOnAHugeSkeletonIsShort();
    void bandaiClipInfo();
    void bandaiConvertRoundTrip();
    void bandaiHeightIsTheSkeletons();
};

void TestCli::badUsage_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("messagePart");
    QTest::addRow("no command") << QStringList {} << "Usage: motionstyle";
    QTest::addRow("unknown command") << QStringList { "frobnicate" } << "unknown command 'frobnicate'";
    QTest::addRow("info without clip") << QStringList { "info" } << "info takes one clip";
    QTest::addRow("unknown option") << QStringList { "info", "x.bvh", "--colour" } << "unknown option '--colour'";
    QTest::addRow("fps without value") << QStringList { "convert", "a.bvh", "b.bvh", "--fps" } << "--fps needs a value";
    QTest::addRow("fps not a number") << QStringList { "convert", "a.bvh", "b.bvh", "--fps", "fast" }
                                      << "--fps needs a positive number";
    QTest::addRow("fps zero") << QStringList { "convert", "a.bvh", "b.bvh", "--fps=0" }
                              << "--fps needs a positive number";
}

void TestCli::badUsage()
{
    QFETCH(QStringList, args);
    QFETCH(QString, messagePart);
    const Run r = motionstyle(args);
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(QString(r.err).contains(messagePart), r.err.constData());
    QVERIFY(r.out.isEmpty());
}

void TestCli::missingAndMalformedFiles()
{
    const Run missing = motionstyle({ "info", "/nonexistent/walk.bvh" });
    QCOMPARE(missing.exitCode, 1);
    QVERIFY2(missing.err.startsWith("motionstyle: error: /nonexistent/walk.bvh"), missing.err.constData());
    QCOMPARE(missing.err.count('\n'), 1); // one clear line

    const QString broken = output("broken.bvh");
    QFile f(broken);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Zrotation Xrotation Yrotation\n\tEnd Site\n\t{\n"
            "\t\tOFFSET 0 1 0\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n4 5\n");
    f.close();
    const Run malformed = motionstyle({ "info", broken });
    QCOMPARE(malformed.exitCode, 1);
    QVERIFY2(malformed.err.contains("broken.bvh:15:4: frame 2 (line 15) has 2 values, expected 3"),
        malformed.err.constData());
    const Run convert = motionstyle({ "convert", broken, output("never.bvh") });
    QCOMPARE(convert.exitCode, 1);
    QVERIFY(!QFile::exists(output("never.bvh")));
}

void TestCli::everyCommandHasHelp()
{
    for (const char* command : { "info", "convert" }) {
        const Run r = motionstyle({ command, "--help" });
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.startsWith("usage: motionstyle " + QByteArray(command)));
    }
    const Run top = motionstyle({ "--help" });
    QCOMPARE(top.exitCode, 0);
    QVERIFY(top.out.contains("info") && top.out.contains("convert"));
}

void TestCli::infoOnCmuClip()
{
    const QJsonObject info = infoJson(model("BVH/01_01.bvh"));
    QCOMPARE(info["format"].toString(), QString("BVH"));
    QCOMPARE(info["joints"].toInt(), 31);
    QCOMPARE(info["frames"].toInt(), 2752);
    QVERIFY(std::abs(info["fps"].toDouble() - 120.0) < 0.01);
    QCOMPARE(info["roots"].toArray().first().toString(), QString("Hips"));
    QCOMPARE(info["jointNames"].toArray().size(), 31);
    QCOMPARE(info["unit"].toString(), QString("CMU units"));
    QCOMPARE(info["rotationOrders"].toObject()["ZYX"].toInt(), 31);
    const Run text = motionstyle({ "info", model("BVH/01_01.bvh") });
    QCOMPARE(text.exitCode, 0);
    QVERIFY(text.out.contains("joints:     31"));
    QVERIFY(text.out.contains("fps:        120"));
}

void TestCli::infoOnFbxSample()
{
    const Run r = motionstyle({ "info", model("FBX/animation_with_skeleton.fbx"), "--json" });
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const QJsonObject info = QJsonDocument::fromJson(r.out).object();
    QCOMPARE(info["format"].toString(), QString("FBX"));
    QVERIFY(info["joints"].toInt() >= 10);
    QVERIFY(info["frames"].toInt() > 1);
    for (const QJsonValue& name : info["jointNames"].toArray())
        QVERIFY2(!name.toString().contains("$AssimpFbx$"), qPrintable(name.toString()));
}

void TestCli::convertRoundTripIsExact()
{
    const QString out = output("01_01.bvh");
    const Run r = motionstyle({ "convert", model("BVH/01_01.bvh"), out, "--force" });
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const auto a = ms::io::readBvh(model("BVH/01_01.bvh").toStdString());
    const auto b = ms::io::readBvh(out.toStdString());
    QVERIFY(a.ok() && b.ok());
    QCOMPARE((a->sourceChannels - b->sourceChannels).cwiseAbs().maxCoeff(), 0.0);
}

void TestCli::convertResamplesAndMirrors()
{
    const QString out = output("01_01_30fps_mirrored.bvh");
    const Run r = motionstyle({ "convert", model("BVH/01_01.bvh"), out, "--fps", "30", "--mirror", "--force" });
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const QJsonObject info = infoJson(out);
    QCOMPARE(info["frames"].toInt(), 688);
    QVERIFY(std::abs(info["fps"].toDouble() - 30.0) < 1e-6);
    QCOMPARE(info["joints"].toInt(), 31);
}

void TestCli::convertRefusesUnknownFormats()
{
    const Run r = motionstyle({ "convert", model("BVH/01_01.bvh"), output("x.obj") });
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("use .bvh, .gltf, .glb or .fbx"));
}

void TestCli::convertRefusesResamplingPastTheClipCap()
{
    // 01_01.bvh: 2,752 frames at 120 fps = 22.925 s, 38 joints with end sites. At 100,000 fps that is
    // 2,292,501 frames x 38 = 87 million transforms, and at 1e9 fps 23 billion frames: both are over
    // the 10 million a clip may hold, and both must end in one clear line, not an abort.
    for (const char* fps : { "100000", "1e9", "1e300" }) {
        const QString out = output("too_many_frames.bvh");
        QFile::remove(out);
        const Run r = motionstyle({ "convert", model("BVH/01_01.bvh"), out, "--fps", fps });
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.startsWith("motionstyle: error: "), r.err.constData());
        QVERIFY2(r.err.contains("more than a clip may hold"), r.err.constData());
        QCOMPARE(r.err.count('\n'), 1);
        QVERIFY(!QFile::exists(out));
    }
    // A Frame Time in milliseconds is refused when read, so it never reaches the resampler.
    const QString ms = output("milliseconds.bvh");
    QFile f(ms);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Zrotation Xrotation Yrotation\n\tEnd Site\n\t{\n"
            "\t\tOFFSET 0 1 0\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 8.3333\n1 2 3\n4 5 6\n");
    f.close();
    const Run r = motionstyle({ "convert", ms, output("milliseconds_30.bvh"), "--fps", "30" });
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("milliseconds.bvh:13:13: Frame Time 8.3333 s is longer than 1 s"), r.err.constData());
}

void TestCli::repeatedOptionIsRefused()
{
    const Run r = motionstyle({ "convert", model("BVH/01_01.bvh"), output("twice.bvh"), "--fps", "30", "--fps", "60" });
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("--fps is given twice"), r.err.constData());
    const Run json = motionstyle({ "info", model("BVH/01_01.bvh"), "--json", "--json" });
    QCOMPARE(json.exitCode, 0); // a repeated switch means the same thing
}

void TestCli::shortHelpAndHelpCommand()
{
    for (const char* command : { "info", "convert" }) {
        const Run r = motionstyle({ command, "-h" });
        QVERIFY2(r.exitCode == 0, r.err.constData());
        QVERIFY(r.out.startsWith("usage: motionstyle " + QByteArray(command)));
        const Run help = motionstyle({ "help", command });
        QVERIFY2(help.exitCode == 0, help.err.constData());
        QCOMPARE(help.out, r.out);
    }
    const Run unknown = motionstyle({ "help", "frobnicate" });
    QCOMPARE(unknown.exitCode, 2);
    QVERIFY(unknown.err.contains("unknown command 'frobnicate'"));
}

void TestCli::emptyFileNameIsNamed()
{
    const Run r = motionstyle({ "info", "" });
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("the file name is empty"), r.err.constData());
}

void TestCli::failedOutputWriteIsAnError()
{
    QProcess p;
    p.setStandardOutputFile("/dev/full");
    p.start(MS_CLI, { "info", model("BVH/01_01.bvh") });
    QVERIFY(p.waitForFinished(120000));
    QCOMPARE(p.exitStatus(), QProcess::NormalExit);
    QCOMPARE(p.exitCode(), 1);
    QVERIFY2(p.readAllStandardError().contains("cannot write the output"), "no message");
}

void TestCli::jsonIsValidUtf8ForWindows1252Names()
{
    // A name saved by a Windows-1252 editor: E4 is a-umlaut, 96 an en dash there; as UTF-8 they are
    // invalid. The JSON must still be UTF-8, with those two characters as Windows-1252 means them.
    const QString file = output("cp1252.bvh");
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("HIERARCHY\nROOT H\xe4\x96"
            "fte\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
            "\tEnd Site\n\t{\n\t\tOFFSET 0 1 0\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n");
    f.close();
    const Run r = motionstyle({ "info", file, "--json" });
    QVERIFY2(r.exitCode == 0, r.err.constData());
    auto decoder = QStringDecoder(QStringDecoder::Utf8);
    const QString decoded = decoder(r.out);
    QVERIFY2(!decoder.hasError(), r.out.constData());
    QJsonParseError error;
    const QJsonDocument doc = QJsonDocument::fromJson(r.out, &error);
    QVERIFY2(doc.isObject(), qPrintable(error.errorString()));
    QCOMPARE(doc.object()["jointNames"].toArray().first().toString(), QString::fromUtf8("H\u00e4\u2013fte"));
}

void TestCli::formatsWithoutSkeletalAnimationAreRefused()
{
    // OutOfMemory.off is 309 bytes whose header promises billions of vertices: Assimp's OFF reader
    // allocated 15.9 GB on it. OFF (like STL, PLY, OBJ) cannot hold a skeleton, so it is refused by
    // its extension before Assimp sees it; the message lists what is read.
    const Run off = motionstyle({ "info", model("invalid/OutOfMemory.off") });
    QCOMPARE(off.exitCode, 1);
    QVERIFY2(off.err.contains("OutOfMemory.off: '.off' files cannot hold skeletal animation"), off.err.constData());
    QVERIFY2(off.err.contains(".bvh, .fbx, .gltf, .glb, .dae"), off.err.constData());
    const Run obj = motionstyle({ "convert", model("OBJ/box.obj"), output("box.bvh") });
    QCOMPARE(obj.exitCode, 1);
    QVERIFY2(obj.err.contains("'.obj' files cannot hold skeletal animation"), obj.err.constData());
}

void TestCli::convertWritesThroughSymlinksAndKeepsTheMode()
{
    namespace fs = std::filesystem;
    const fs::path dir = ms::test::outputDir("cli") / "links";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path target = dir / "target.bvh", link = dir / "link.bvh";
    {
        QFile f(QString::fromStdString(target.string()));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("old");
    }
    fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    fs::create_symlink("target.bvh", link);
    const Run r = motionstyle({ "convert", model("BVH/01_01.bvh"), QString::fromStdString(link.string()), "--force" });
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY(fs::is_symlink(link)); // still a link
    const auto written = ms::io::readBvh(target); // the link's target holds the converted clip
    QVERIFY(written.ok());
    QCOMPARE(written->frameCount, 2752);
    QCOMPARE(int(fs::status(target).permissions() & fs::perms::all), 0640);
    QCOMPARE(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2L); // no temporary left
    // The same for a plain file with a mode of its own.
    const fs::path plain = dir / "plain.bvh";
    {
        QFile f(QString::fromStdString(plain.string()));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("old");
    }
    fs::permissions(plain, fs::perms::owner_read | fs::perms::owner_write);
    QCOMPARE(
        motionstyle({ "convert", model("BVH/01_01.bvh"), QString::fromStdString(plain.string()), "--force" }).exitCode,
        0);
    QCOMPARE(int(fs::status(plain).permissions() & fs::perms::all), 0600);
}

void TestCli::failedFileWriteSaysWhy()
{
    // A file-size limit of 64 KB in the child stands in for a full disk: the 2 MB BVH cannot be
    // written, and the one line says why (errno's words, once), and nothing is left behind.
    const QString out = output("too_large.bvh");
    QFile::remove(out);
    QProcess p;
    p.setChildProcessModifier([] {
        ::signal(SIGXFSZ, SIG_IGN); // a write past the limit then fails with EFBIG
        rlimit limit { 64 * 1024, 64 * 1024 };
        ::setrlimit(RLIMIT_FSIZE, &limit);
    });
    p.start(MS_CLI, { "convert", model("BVH/01_01.bvh"), out });
    QVERIFY(p.waitForFinished(120000));
    const QByteArray err = p.readAllStandardError();
    QCOMPARE(p.exitCode(), 1);
    QVERIFY2(err.contains("too_large.bvh: cannot write: File too large"), err.constData());
    QVERIFY2(!err.contains("cannot write: cannot write"), err.constData());
    QCOMPARE(err.count('\n'), 1);
    QVERIFY(!QFile::exists(out));
    const QDir dir(QString::fromStdString(ms::test::outputDir("cli").string()));
    QVERIFY(dir.entryList({ "too_large.bvh*" }, QDir::Files).isEmpty()); // no temporary either
}

void TestCli::assimpAssertionIsAnErrorNotAnAbort()
{
    // huesitos.fbx with five bytes changed (found by fuzz_assimp): Assimp's FBX converter fails its
    // internal check "out_idx != nullptr", and Debian's Assimp aborts the process on a failed check.
    // The command must say the file cannot be read, with exit status 1.
    QFile in(model("FBX/huesitos.fbx"));
    QVERIFY(in.open(QIODevice::ReadOnly));
    QByteArray bytes = in.readAll();
    const std::pair<int, unsigned char> patch[]
        = { { 40045, 239 }, { 45749, 1 }, { 45752, 0 }, { 47453, 161 }, { 51795, 88 } };
    for (const auto& [offset, value] : patch) {
        QVERIFY(offset < bytes.size());
        bytes[offset] = char(value);
    }
    const QString damaged = output("damaged_huesitos.fbx");
    QFile out(damaged);
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(bytes);
    out.close();
    const Run r = motionstyle({ "info", damaged });
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("damaged_huesitos.fbx: Assimp cannot read it"), r.err.constData());
    QVERIFY2(r.err.contains("out_idx != nullptr"), r.err.constData());
}

void TestCli::bandaiClipInfo()
{
    if (!qEnvironmentVariableIsSet("MS_DATA_TESTS"))
        QSKIP("reads ../shared/data: run as the 'data' test tst_cli_data");
    const auto clip = firstBandaiClip();
    QVERIFY(!clip.empty());
    const QJsonObject info = infoJson(QString::fromStdString(clip.string()));
    QCOMPARE(info["joints"].toInt(), 22);
    QVERIFY(std::abs(info["fps"].toDouble() - 30.0) < 0.01);
    QCOMPARE(info["unit"].toString(), QString("cm"));
    QCOMPARE(info["channelsPerJoint"].toObject()["6"].toInt(), 22);
    QCOMPARE(info["rotationOrders"].toObject()["ZXY"].toInt(), 22);
}

void TestCli::bandaiConvertRoundTrip()
{
    if (!qEnvironmentVariableIsSet("MS_DATA_TESTS"))
        QSKIP("reads ../shared/data: run as the 'data' test tst_cli_data");
    const auto clip = firstBandaiClip();
    const QString out = output("bandai.bvh"), back = output("bandai_back.bvh");
    QCOMPARE(motionstyle({ "convert", QString::fromStdString(clip.string()), out, "--force" }).exitCode, 0);
    QCOMPARE(motionstyle({ "convert", out, back, "--force" }).exitCode, 0);
    const auto a = ms::io::readBvh(clip), b = ms::io::readBvh(back.toStdString());
    QVERIFY(a.ok() && b.ok());
    QVERIFY((a->sourceChannels - b->sourceChannels).cwiseAbs().maxCoeff() <= 1e-4);
}

void TestCli::bandaiHeightIsTheSkeletons()
{
    if (!qEnvironmentVariableIsSet("MS_DATA_TESTS"))
        QSKIP("reads ../shared/data: run as the 'data' test tst_cli_data");
    // Every dataset-2 clip has the same 22-joint skeleton with the same offsets, so the first and the
    // last clip (by name: different contents and styles) must report the same height; the motion-based
    // figure read 1.25 to 1.60 m across them.
    const auto dir = ms::test::sharedData() / "bandai-namco/dataset-2/data";
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".bvh")
            files.push_back(e.path());
    std::sort(files.begin(), files.end());
    QVERIFY(files.size() >= 2);
    const QJsonObject a = infoJson(QString::fromStdString(files.front().string()));
    const QJsonObject b = infoJson(QString::fromStdString(files.back().string()));
    QCOMPARE(a["heightFrom"].toString(), QString("skeleton"));
    QCOMPARE(a["standingHeight"].toDouble(), b["standingHeight"].toDouble());
    QCOMPARE(a["unit"].toString(), QString("cm"));
}

void TestCli::fbxUnitIsTheFilesNotAGuess()
{
    // A rig 800 units tall: no human height in any unit, so BVH reads "unit unknown". Written as FBX it
    // says its unit (UnitScaleFactor 1: centimetres, Assimp's default for a clip of unknown unit), and
    // info takes it from the file: 8 m, not "unknown" (issue 13).
    const QString bvh = output("giant.bvh");
    {
        QFile f(bvh);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation "
                "Xrotation Yrotation\n JOINT LeftLeg\n {\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
                "  End Site\n  {\n   OFFSET 0 -400 0\n  }\n }\n JOINT RightLeg\n {\n  OFFSET 0 0 0\n  CHANNELS 3 "
                "Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 -400 0\n  }\n }\n JOINT Spine\n {\n"
                "  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 400 0\n  }\n"
                " }\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n0 400 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
                "1 400 0 0 0 0 0 0 0 0 0 0 0 0 0\n");
    }
    const QJsonObject fromBvh = infoJson(bvh);
    QCOMPARE(fromBvh["standingHeight"].toDouble(), 800.0); // leg 400 + spine 400
    QCOMPARE(fromBvh["unit"].toString(), QString("unknown"));
    const QString fbx = output("giant.fbx");
    const Run c = motionstyle({ "convert", bvh, fbx, "--force" });
    QVERIFY2(c.exitCode == 0, c.err.constData());
    const QJsonObject info = infoJson(fbx);
    QCOMPARE(info["unit"].toString(), QString("cm"));
    QCOMPARE(info["unitFrom"].toString(), QString("file"));
    QCOMPARE(info["metresPerUnit"].toDouble(), 0.01);
    QVERIFY(std::abs(info["standingHeightMetres"].toDouble() - 8.0) < 1e-3);
    const Run text = motionstyle({ "info", fbx });
    QVERIFY2(text.out.contains("= 8.00 m (unit declared by the file)"), text.out.constData());
}

// Both programs print the project's version (CMakeLists.txt's project()); the studio without an X
// display, like --help.
void TestCli::versionIsTheProjects()
{
    QProcess p;
    p.start(MS_CLI, { "--version" });
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 0);
    QCOMPARE(QString::fromUtf8(p.readAllStandardOutput()), QStringLiteral("motionstyle " MS_PROJECT_VERSION "\n"));
#ifdef MS_STUDIO
    QProcess studio;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove("DISPLAY");
    studio.setProcessEnvironment(env);
    studio.start(MS_STUDIO, { "--version" });
    QVERIFY(studio.waitForFinished(60000));
    QCOMPARE(studio.exitCode(), 0);
    QCOMPARE(QString::fromUtf8(studio.readAllStandardOutput()),
        QStringLiteral("motionstyle-studio " MS_PROJECT_VERSION "\n"));
#endif
}

void TestCli::infoLoadsNeitherLibTorchNorQt5()
{
    // Every command paid ~0.75 s at start for 290 shared libraries, LibTorch and Qt 5 through it (issue
    // 13). motionstyle itself (info, convert, --help) must not load them; the model commands run in
    // motionstyle-model. The dynamic loader lists what it would load and exits (LD_TRACE_LOADED_OBJECTS).
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("LD_TRACE_LOADED_OBJECTS", "1");
    p.setProcessEnvironment(env);
    p.start(MS_CLI, { "--version" });
    QVERIFY(p.waitForFinished(60000));
    const QByteArray libs = p.readAllStandardOutput();
    QVERIFY2(libs.contains("libassimp"), libs.constData()); // the listing is real
    QVERIFY2(!libs.contains("libtorch"), libs.constData());
    QVERIFY2(!libs.contains("libQt5"), libs.constData());
    QVERIFY2(libs.count('\n') < 150, qPrintable(QString::number(libs.count('\n'))));
}

void TestCli::gltfKeepsEveryFrameOfARoundedFrameTime_data()
{
    QTest::addColumn<int>("frames");
    QTest::addColumn<QString>("frameTime");
    // CMU's Frame Time rounded to 0.008333 s (120.0048 fps) and 0.016667 s (59.9988 fps): the GLB holds
    // every key, and Blender reads them all; the rate read back is the file's, not 120 or 60.
    QTest::addRow("140 at 0.008333") << 140 << "0.008333";
    QTest::addRow("150 at 0.008333") << 150 << "0.008333";
    QTest::addRow("189 at 0.008333") << 189 << "0.008333";
    QTest::addRow("140 at 0.016667") << 140 << "0.016667";
}

void TestCli::gltfKeepsEveryFrameOfARoundedFrameTime()
{
    QFETCH(int, frames);
    QFETCH(QString, frameTime);
    const std::string stem = "rounded_" + std::to_string(frames) + "_" + frameTime.toStdString();
    const QString bvh = output((stem + ".bvh").c_str()), glb = output((stem + ".glb").c_str());
    writeCmuCut(bvh.toStdString(), frames, frameTime.toStdString());
    QFile::remove(glb);
    const Run c = motionstyle({ "convert", bvh, glb });
    QVERIFY2(c.exitCode == 0, c.err.constData());
    const QJsonObject info = infoJson(glb);
    QCOMPARE(info["frames"].toInt(), frames);
    const double fps = 1 / frameTime.toDouble();
    QVERIFY2(std::abs(info["fps"].toDouble() / fps - 1) < 1e-6, QByteArray::number(info["fps"].toDouble(), 'g', 10));
}

void TestCli::valuesNoMotionHoldsAreRefusedAtTheirLine()
{
    // A finite number that no motion holds (a root 1e39 units away overflows the stylizer's floats, 1e300
    // overflows its squares) is refused when read, naming its line, by every command.
    for (const char* value : { "1e39", "-1e300", "3e9" }) {
        const QString bvh = output("huge_value.bvh");
        const int firstLine = writeCmuCut(bvh.toStdString(), 40, "0.008333", [&](int frame, std::string& text) {
            if (frame == 7)
                text = value + text.substr(text.find(' ')); // the root's Xposition
        });
        const std::string where = bvh.toStdString() + ":" + std::to_string(firstLine + 7) + ":1:";
        const Run info = motionstyle({ "info", bvh });
        QCOMPARE(info.exitCode, 1);
        QVERIFY2(info.err.contains(where.c_str()) && info.err.contains(value), info.err.constData());
        for (const char* ext : { ".bvh", ".glb", ".fbx" }) {
            const QString out = output((std::string("huge_value_out") + ext).c_str());
            QFile::remove(out);
            const Run convert = motionstyle({ "convert", bvh, out });
            QCOMPARE(convert.exitCode, 1);
            QVERIFY2(convert.err.contains(where.c_str()), convert.err.constData());
            QVERIFY(!QFile::exists(out));
        }
    }
    // The same for an OFFSET.
    const QString offset = output("huge_offset.bvh");
    QFile f(offset);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Zrotation Xrotation Yrotation\n\tEnd Site\n\t{\n"
            "\t\tOFFSET 0 1e200 0\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n");
    f.close();
    const Run r = motionstyle({ "info", offset });
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("huge_offset.bvh:8:"), r.err.constData());
}

void TestCli::convertNeverOverwritesWithoutForce()
{
    const QString in = model("BVH/01_01.bvh");
    for (const char* name : { "kept.bvh", "kept.glb", "kept.fbx" }) {
        const QString out = output(name);
        QFile::remove(out);
        QFile f(out);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("precious");
        f.close();
        const Run refused = motionstyle({ "convert", in, out });
        QCOMPARE(refused.exitCode, 1);
        QVERIFY2(refused.err.contains("exists; pass --force to overwrite it"), refused.err.constData());
        QCOMPARE(readBytes(out), std::string("precious"));
        const Run forced = motionstyle({ "convert", in, out, "--force" });
        QVERIFY2(forced.exitCode == 0, forced.err.constData());
        QVERIFY(readBytes(out) != "precious");
        QVERIFY(QFile::remove(out));
    }
    // A dangling symbolic link is a name that exists too.
    const std::filesystem::path link = ms::test::outputDir("cli") / "dangling.bvh";
    std::filesystem::remove(link);
    std::filesystem::create_symlink("no_such_target.bvh", link);
    const Run r = motionstyle({ "convert", in, QString::fromStdString(link.string()) });
    QCOMPARE(r.exitCode, 1);
    QVERIFY(std::filesystem::is_symlink(link));
    std::filesystem::remove(link);
}

void TestCli::convertRefusesToRewriteItsInput()
{
    const QString clip = output("own_input.bvh");
    QFile::remove(clip);
    QVERIFY(QFile::copy(model("BVH/01_01.bvh"), clip));
    const std::string before = readBytes(clip);
    const std::filesystem::path dir = ms::test::outputDir("cli");
    const std::filesystem::path alias = dir / "own_input_link.bvh";
    std::filesystem::remove(alias);
    std::filesystem::create_symlink("own_input.bvh", alias);
    for (const QString& out : { clip, QString::fromStdString((dir / ".." / "cli" / "own_input.bvh").string()),
             QString::fromStdString(alias.string()) }) {
        for (const bool force : { false, true }) {
            QStringList args { "convert", clip, out, "--fps", "30" };
            if (force)
                args << "--force";
            const Run r = motionstyle(args);
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains("is the input"), r.err.constData());
            QCOMPARE(readBytes(clip), before);
        }
    }
    std::filesystem::remove(alias);
}

void TestCli::folderIsNamedAsAFolder()
{
    const QString dir = QString::fromStdString(ms::test::outputDir("cli").string());
    for (const QString& folder : { dir, dir + "/" }) {
        const Run r = motionstyle({ "info", folder });
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("is a folder"), r.err.constData());
        QVERIFY2(!r.err.contains("extension"), r.err.constData());
    }
}

void TestCli::bodyMapSchemeIsSaidOnce()
{
    // Plain names of no rig family: the body map says it was found by names, once ("names names").
    const QString file = output("plain_names.bvh");
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    std::string s = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation "
                    "Xrotation Yrotation\n";
    const auto chain = [&](const std::vector<std::pair<std::string, std::string>>& joints) {
        for (const auto& [name, offset] : joints)
            s += " JOINT " + name + "\n {\n OFFSET " + offset + "\n CHANNELS 3 Zrotation Xrotation Yrotation\n";
        s += " End Site\n {\n OFFSET 0 -1 0\n }\n";
        for (std::size_t i = 0; i < joints.size(); ++i)
            s += " }\n";
    };
    chain({ { "Left_Thigh", "10 0 0" }, { "Left_Shin", "0 -40 0" }, { "Left_Foot", "0 -40 0" } });
    chain({ { "Right_Thigh", "-10 0 0" }, { "Right_Shin", "0 -40 0" }, { "Right_Foot", "0 -40 0" } });
    s += " JOINT Spine\n {\n OFFSET 0 10 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n";
    s += " JOINT Chest\n {\n OFFSET 0 20 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n";
    chain({ { "Neck", "0 20 0" }, { "Head", "0 10 0" } });
    chain({ { "Left_Arm", "15 15 0" }, { "Left_Forearm", "25 0 0" }, { "Left_Hand", "25 0 0" } });
    chain({ { "Right_Arm", "-15 15 0" }, { "Right_Forearm", "-25 0 0" }, { "Right_Hand", "-25 0 0" } });
    s += " }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.0333333\n";
    for (int c = 0; c < 6 + 3 * 16; ++c)
        s += c == 1 ? "90 " : "0 ";
    s += "\n";
    f.write(s.c_str());
    f.close();
    const Run r = motionstyle({ "info", file });
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.out.contains("body map:   by joint names, 17 of 21 body slots"), r.out.constData());
    QVERIFY2(!r.out.contains("names names"), r.out.constData());
}

void TestCli::rootJumpIsWarned()
{
    // 01_01 is in CMU units (the ASF unit, 1/0.45 inch = 0.05644 m): 900 units are 50.8 m, added to the
    // root's Xposition from frame 21 on (1-based), one jump between frames 20 and 21 that no body makes.
    const QString bvh = output("root_jump.bvh");
    writeCmuCut(bvh.toStdString(), 60, "0.008333", [](int frame, std::string& text) {
        if (frame < 20)
            return;
        const std::size_t space = text.find(' ');
        text = QByteArray::number(std::stod(text.substr(0, space)) + 900, 'g', 10).toStdString() + text.substr(space);
    });
    const Run r = motionstyle({ "info", bvh });
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.out.contains("warning:    the root jumps 50.8 m between frames 20 and 21"), r.out.constData());
    const Run plain = motionstyle({ "info", model("BVH/01_01.bvh") });
    QVERIFY2(!plain.out.contains("jumps"), plain.out.constData());
}

void TestCli::infoOnAHugeSkeletonIsShort()
{
    // About 60,000 joints: a body with legs, a spine and a head, and 300 chains of 200 joints off its
    // chest (BVH nesting stops at 256), named so that only the geometry can map it. The body-map search
    // walked every joint for every branch of the spine (8 s), and the joint names were one 400 KB line:
    // the list is shortened with a count.
    const QString file = output("huge_skeleton.bvh");
    std::string s = "HIERARCHY\nROOT r\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation "
                    "Xrotation Yrotation\n";
    int joints = 1;
    const auto chain = [&](const std::string& prefix, const std::vector<std::string>& offsets, bool close) {
        for (std::size_t i = 0; i < offsets.size(); ++i, ++joints)
            s += "JOINT " + prefix + std::to_string(i) + "\n{\nOFFSET " + offsets[i] + "\n";
        s += "End Site\n{\nOFFSET 0 -1 1\n}\n";
        for (std::size_t i = 0; close && i < offsets.size(); ++i)
            s += "}\n";
    };
    chain("a", { "10 0 0", "0 -40 0", "0 -40 0" }, true);
    chain("b", { "-10 0 0", "0 -40 0", "0 -40 0" }, true);
    s += "JOINT s0\n{\nOFFSET 0 10 0\nJOINT s1\n{\nOFFSET 0 20 0\n";
    joints += 2;
    chain("n", { "0 20 0", "0 10 0" }, true);
    for (int c = 0; c < 300; ++c)
        chain("c" + std::to_string(c) + "_", std::vector<std::string>(200, c % 2 ? "1 0 0" : "-1 0 0"), true);
    s += "}\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n0 90 0 0 0 0\n1 90 0 0 0 0\n";
    std::ofstream(file.toStdString(), std::ios::binary) << s;
    QVERIFY(joints > 60000);
    const Run r = motionstyle({ "info", file });
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.out.size() < 4000, QByteArray::number(r.out.size()));
    QVERIFY2(r.out.contains("joint names: r a0 a1 a2 b0"), r.out.left(300).constData());
    QVERIFY2(r.out.contains(("(" + std::to_string(joints) + " in all)").c_str()), r.out.right(2000).constData());
    const Run json = motionstyle({ "info", file, "--json" }); // JSON keeps every name
    QCOMPARE(json.exitCode, 0);
    QCOMPARE(QJsonDocument::fromJson(json.out).object()["jointNames"].toArray().size(), joints);
}

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
