// `motionstyle train` and `motionstyle evaluate` run as a user would: usage errors, a tiny end-to-end
// run on generated BVH clips (labelled by a CSV manifest), resume, and the evaluation JSON.
// With MS_DATA_TESTS=1 the shipped models are evaluated and must reproduce their model card numbers.

#include "io/bvh.h"
#include "../test_utils.h"
#include "generated_clip.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTest>

#include <fstream>

namespace {

struct Run {
    int code = -1;
    QString out, err;
};

Run motionstyle(const QStringList& args, int timeoutMs = 120000)
{
    QProcess p;
    p.start(MS_CLI, args);
    Run r;
    if (!p.waitForFinished(timeoutMs))
        return r;
    r.code = p.exitCode();
    r.out = QString::fromUtf8(p.readAllStandardOutput());
    r.err = QString::fromUtf8(p.readAllStandardError());
    return r;
}

QString q(const std::filesystem::path& p) { return QString::fromStdString(p.string()); }

} // namespace

class TestModelCli : public QObject
{
    Q_OBJECT
private slots:
    void usageErrors_data();
    void usageErrors();
    void missingModelFails();
    void trainResumeEvaluate();
    void shippedModelsReproduceTheCard();
};

void TestModelCli::usageErrors_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("messagePart");
    QTest::addRow("no kind") << QStringList{"train"} << "needs 'ae' or 'gmr'";
    QTest::addRow("unknown kind") << QStringList{"train", "stylizer", "--data", "x", "--out", "y"} << "not 'stylizer'";
    QTest::addRow("no data") << QStringList{"train", "ae", "--out", "y"} << "needs --data";
    QTest::addRow("vae with gmr") << QStringList{"train", "gmr", "--vae", "--data", "x", "--out", "y"} << "--vae";
    QTest::addRow("bad steps") << QStringList{"train", "ae", "--data", "x", "--out", "y", "--steps", "-3"} << "--steps";
    QTest::addRow("bad windows") << QStringList{"train", "ae", "--data", "x", "--out", "y", "--windows", "30"} << "multiples of 4";
    QTest::addRow("evaluate no model") << QStringList{"evaluate", "ae", "--data", "x"} << "needs --model";
    QTest::addRow("evaluate bad split") << QStringList{"evaluate", "ae", "--model", "m", "--data", "x", "--split", "dev"} << "--split";
}

void TestModelCli::usageErrors()
{
    QFETCH(QStringList, args);
    QFETCH(QString, messagePart);
    const Run r = motionstyle(args);
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains(messagePart), qPrintable(r.err));
    QVERIFY(r.err.startsWith("motionstyle: error: "));
    QCOMPARE(r.err.count('\n'), 1);
}

void TestModelCli::missingModelFails()
{
    const std::filesystem::path dir = test::outputDir("tst_model_cli");
    const Run r = motionstyle({"evaluate", "ae", "--model", q(dir / "nope.msm"), "--data", q(dir)});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains("nope.msm"), qPrintable(r.err));
}

void TestModelCli::trainResumeEvaluate()
{
    const std::filesystem::path dir = test::outputDir("tst_model_cli") / "e2e";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "clips");
    std::ofstream manifest(dir / "manifest.csv");
    manifest << "file,content,style\n";
    for (int i = 0; i < 24; ++i) {
        const std::string name = "gen_" + std::to_string(i);
        QVERIFY(io::writeBvh(generatedClip(40 + 3 * i, 0.01 * (i % 7) - 0.03, i % 5 == 0, unsigned(i)),
                             dir / "clips" / (name + ".bvh")).ok());
        manifest << "clips/" << name << ".bvh,walk," << (i % 2 ? "happy" : "sad") << "\n";
    }
    manifest.close();
    const QStringList common{"--data", q(dir / "manifest.csv"), "--cache", q(dir / "cache"), "--latent", "16",
                             "--hidden1", "32", "--hidden2", "32", "--windows", "32,16", "--validate-every", "10",
                             "--log-every", "5", "--threads", "1"};
    Run r = motionstyle(QStringList{"train", "ae", "--out", q(dir / "ae.msm"), "--steps", "20"} + common);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("step 20/20"));
    QVERIFY(r.out.contains("steps/s") && r.out.contains("ETA"));
    QVERIFY(std::filesystem::exists(dir / "ae.msm"));
    QVERIFY(std::filesystem::exists(dir / "ae.msm.split.csv"));
    QVERIFY(!std::filesystem::is_empty(dir / "cache"));
    r = motionstyle(QStringList{"train", "ae", "--out", q(dir / "ae.msm"), "--steps", "30", "--resume"} + common);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("resumed from"));
    QVERIFY(r.out.contains("step 30/30"));
    r = motionstyle(QStringList{"train", "gmr", "--out", q(dir / "gmr.msm"), "--steps", "20"} + common);
    QVERIFY2(r.code == 0, qPrintable(r.err));

    r = motionstyle({"evaluate", "ae", "--model", q(dir / "ae.msm"), "--data", q(dir / "manifest.csv"), "--cache",
                     q(dir / "cache"), "--split", "all", "--window", "16", "--json"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const QJsonObject o = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(o["modelSteps"].toInt(), 30);
    QVERIFY(o["gmr"].toString().endsWith("gmr.msm")); // found next to the model
    const QJsonArray sets = o["sets"].toArray();
    QCOMPARE(sets.size(), 1);
    QCOMPARE(sets[0].toObject()["clips"].toInt(), 24);
    QVERIFY(sets[0].toObject()["mpjpeMm"].toDouble() > 0);
    QVERIFY(sets[0].toObject()["rootErrorMm"].toDouble() >= 0);
    QVERIFY(sets[0].toObject()["rootWindows"].toInt() > 0);
}

void TestModelCli::shippedModelsReproduceTheCard()
{
    if (qgetenv("MS_DATA_TESTS") != "1")
        QSKIP("Bandai-Namco data test: run with MS_DATA_TESTS=1 (ctest -L data)");
    const std::filesystem::path models = MS_MODELS_DIR;
    QFile card(q(models / "metrics.json"));
    QVERIFY2(card.open(QIODevice::ReadOnly), "resources/models/metrics.json is missing");
    const QJsonObject expected = QJsonDocument::fromJson(card.readAll()).object();
    const std::filesystem::path data = test::sharedData() / "bandai-namco";
    for (const QString kind : {"ae", "vae"}) {
        if (!expected.contains(kind))
            continue;
        const Run r = motionstyle({"evaluate", "ae", "--model", q(models / (kind.toStdString() + ".msm")), "--gmr",
                                   q(models / "gmr.msm"), "--data", q(data / "dataset-2"), q(data / "dataset-1"),
                                   "--cache", q(test::outputDir("tst_model_cli") / "cache"), "--json"},
                                  600000);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        const QJsonArray got = QJsonDocument::fromJson(r.out.toUtf8()).object()["sets"].toArray();
        const QJsonArray want = expected[kind].toObject()["sets"].toArray();
        QCOMPARE(got.size(), want.size());
        for (int i = 0; i < got.size(); ++i) {
            const QJsonObject g = got[i].toObject(), w = want[i].toObject();
            QCOMPARE(g["source"].toString(), w["source"].toString());
            QCOMPARE(g["clips"].toInt(), w["clips"].toInt());
            QVERIFY(std::abs(g["mpjpeMm"].toDouble() - w["mpjpeMm"].toDouble()) < 0.01);
            QVERIFY(std::abs(g["rootErrorMm"].toDouble() - w["rootErrorMm"].toDouble()) < 0.01);
        }
    }
}

QTEST_GUILESS_MAIN(TestModelCli)
#include "tst_model_cli.moc"
