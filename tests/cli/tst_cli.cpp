// `motionstyle info` and `convert` run as a separate process.

#include "io/bvh.h"
#include "test_utils.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTest>

#include <filesystem>

namespace {

struct Run {
    int exitCode = -1;
    QByteArray out, err;
};

Run motionstyle(const QStringList& args)
{
    QProcess p;
    p.start(MS_CLI, args);
    if (!p.waitForFinished(120000))
        qFatal("motionstyle %s did not finish", qPrintable(args.join(' ')));
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(), p.readAllStandardError()};
}

QString model(const char* relative) { return QString::fromStdString((ms::test::assimpModels() / relative).string()); }
QString output(const char* name) { return QString::fromStdString((ms::test::outputDir("cli") / name).string()); }

QJsonObject infoJson(const QString& file)
{
    const Run r = motionstyle({"info", file, "--json"});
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
    void bandaiClipInfo();
    void bandaiConvertRoundTrip();
};

void TestCli::badUsage_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("messagePart");
    QTest::addRow("no command") << QStringList{} << "usage: motionstyle";
    QTest::addRow("unknown command") << QStringList{"frobnicate"} << "unknown command 'frobnicate'";
    QTest::addRow("info without clip") << QStringList{"info"} << "info takes one clip";
    QTest::addRow("unknown option") << QStringList{"info", "x.bvh", "--colour"} << "unknown option '--colour'";
    QTest::addRow("fps without value") << QStringList{"convert", "a.bvh", "b.bvh", "--fps"} << "--fps needs a value";
    QTest::addRow("fps not a number") << QStringList{"convert", "a.bvh", "b.bvh", "--fps", "fast"} << "--fps needs a positive number";
    QTest::addRow("fps zero") << QStringList{"convert", "a.bvh", "b.bvh", "--fps=0"} << "--fps needs a positive number";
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
    const Run missing = motionstyle({"info", "/nonexistent/walk.bvh"});
    QCOMPARE(missing.exitCode, 1);
    QVERIFY2(missing.err.startsWith("motionstyle: error: /nonexistent/walk.bvh"), missing.err.constData());
    QCOMPARE(missing.err.count('\n'), 1); // one clear line

    const QString broken = output("broken.bvh");
    QFile f(broken);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Zrotation Xrotation Yrotation\n\tEnd Site\n\t{\n"
            "\t\tOFFSET 0 1 0\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n4 5\n");
    f.close();
    const Run malformed = motionstyle({"info", broken});
    QCOMPARE(malformed.exitCode, 1);
    QVERIFY2(malformed.err.contains("broken.bvh:15:4: frame 2 (line 15) has 2 values, expected 3"), malformed.err.constData());
    const Run convert = motionstyle({"convert", broken, output("never.bvh")});
    QCOMPARE(convert.exitCode, 1);
    QVERIFY(!QFile::exists(output("never.bvh")));
}

void TestCli::everyCommandHasHelp()
{
    for (const char* command : {"info", "convert"}) {
        const Run r = motionstyle({command, "--help"});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.startsWith("usage: motionstyle " + QByteArray(command)));
    }
    const Run top = motionstyle({"--help"});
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
    const Run text = motionstyle({"info", model("BVH/01_01.bvh")});
    QCOMPARE(text.exitCode, 0);
    QVERIFY(text.out.contains("joints:     31"));
    QVERIFY(text.out.contains("fps:        120"));
}

void TestCli::infoOnFbxSample()
{
    const Run r = motionstyle({"info", model("FBX/animation_with_skeleton.fbx"), "--json"});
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
    const Run r = motionstyle({"convert", model("BVH/01_01.bvh"), out});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const auto a = ms::io::readBvh(model("BVH/01_01.bvh").toStdString());
    const auto b = ms::io::readBvh(out.toStdString());
    QVERIFY(a.ok() && b.ok());
    QCOMPARE((a->sourceChannels - b->sourceChannels).cwiseAbs().maxCoeff(), 0.0);
}

void TestCli::convertResamplesAndMirrors()
{
    const QString out = output("01_01_30fps_mirrored.bvh");
    const Run r = motionstyle({"convert", model("BVH/01_01.bvh"), out, "--fps", "30", "--mirror"});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const QJsonObject info = infoJson(out);
    QCOMPARE(info["frames"].toInt(), 688);
    QVERIFY(std::abs(info["fps"].toDouble() - 30.0) < 1e-6);
    QCOMPARE(info["joints"].toInt(), 31);
}

void TestCli::convertRefusesUnknownFormats()
{
    const Run r = motionstyle({"convert", model("BVH/01_01.bvh"), output("x.obj")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("use .bvh, .gltf, .glb or .fbx"));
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
    QCOMPARE(motionstyle({"convert", QString::fromStdString(clip.string()), out}).exitCode, 0);
    QCOMPARE(motionstyle({"convert", out, back}).exitCode, 0);
    const auto a = ms::io::readBvh(clip), b = ms::io::readBvh(back.toStdString());
    QVERIFY(a.ok() && b.ok());
    QVERIFY((a->sourceChannels - b->sourceChannels).cwiseAbs().maxCoeff() <= 1e-4);
}

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
