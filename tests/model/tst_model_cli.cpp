// `motionstyle train` and `motionstyle evaluate` run as a user would: usage errors, a tiny end-to-end
// run on generated BVH clips (labelled by a CSV manifest), resume, and the evaluation JSON.
// With MS_DATA_TESTS=1 the shipped models are evaluated and must reproduce their model card numbers.

#include "../test_utils.h"
#include "generated_clip.h"
#include "io/bvh.h"
#include "io/clip_file.h"
#include "io/joint_map.h"
#include "io/kinematics.h"

#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTest>

#include <cmath>
#include <fstream>
#include <regex>

#include <zlib.h>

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

QString q(const std::filesystem::path& p)
{
    return QString::fromStdString(p.string());
}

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
    void shippedStylizersOnABandaiWalk();
    void shippedEvaluationMatchesTheResults();
    void clipCommandsDoNotLoadTorch();
    void shippedStylizerOnACmuClip();
    void retargetRoundTripAndMaps();
    void styleMapOfALibrary();
    void styleMapOfDataset2();
};

void TestModelCli::usageErrors_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("messagePart");
    QTest::addRow("no kind") << QStringList { "train" } << "needs 'ae', 'gmr', 'stylizer' or 'classifier'";
    QTest::addRow("unknown kind") << QStringList { "train", "mood", "--data", "x", "--out", "y" } << "not 'mood'";
    QTest::addRow("classifier without target") << QStringList { "train", "classifier", "--data", "x", "--out", "y" }
                                               << "needs --target style or --target content";
    QTest::addRow("classifier bad target")
        << QStringList { "train", "classifier", "--target", "mood", "--data", "x", "--out", "y" } << "not 'mood'";
    QTest::addRow("target without classifier") << QStringList { "train", "ae", "--target", "style", "--data", "x",
        "--out", "y" } << "apply to 'train classifier' only";
    QTest::addRow("classifier crops") << QStringList { "train", "classifier", "--target", "style", "--min-window", "20",
        "--data", "x", "--out", "y" } << "multiples of 8";
    QTest::addRow("stylizer without ae") << QStringList { "train", "stylizer", "--data", "x", "--out", "y" }
                                         << "needs --ae";
    QTest::addRow("stylizer odd batch") << QStringList { "train", "stylizer", "--ae", "a", "--data", "x", "--out", "y",
        "--batch", "7" } << "even";
    QTest::addRow("stylizer window") << QStringList { "train", "stylizer", "--ae", "a", "--data", "x", "--out", "y",
        "--window", "60" } << "multiple of 8";
    QTest::addRow("no data") << QStringList { "train", "ae", "--out", "y" } << "needs --data";
    QTest::addRow("vae with gmr") << QStringList { "train", "gmr", "--vae", "--data", "x", "--out", "y" } << "--vae";
    QTest::addRow("bad steps") << QStringList { "train", "ae", "--data", "x", "--out", "y", "--steps", "-3" }
                               << "--steps";
    QTest::addRow("bad windows") << QStringList { "train", "ae", "--data", "x", "--out", "y", "--windows", "30" }
                                 << "multiples of 4";
    QTest::addRow("evaluate unknown kind") << QStringList { "evaluate", "classifier" } << "knows 'ae'";
    QTest::addRow("stylize no source") << QStringList { "stylize", "a.bvh", "-o", "out" } << "exactly one style source";
    QTest::addRow("stylize two sources") << QStringList { "stylize", "a.bvh", "--prior", "--label", "x", "-o", "out" }
                                         << "exactly one style source";
    QTest::addRow("stylize no out") << QStringList { "stylize", "a.bvh", "--prior" } << "needs -o OUTDIR";
    QTest::addRow("stylize bad samples") << QStringList { "stylize", "a.bvh", "--prior", "-o", "o", "--samples", "65" }
                                         << "--samples";
    QTest::addRow("stylize bad strength")
        << QStringList { "stylize", "a.bvh", "--prior", "-o", "o", "--strength", "2" } << "--strength";
    QTest::addRow("stylize mix alone") << QStringList { "stylize", "a.bvh", "--prior", "-o", "o", "--mix", "0.5" }
                                       << "--mix needs --towards";
    QTest::addRow("evaluate bad split") << QStringList { "evaluate", "ae", "--model", "m", "--data", "x", "--split",
        "dev" } << "--split";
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
    const Run r = motionstyle({ "evaluate", "ae", "--model", q(dir / "nope.msm"), "--data", q(dir) });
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
        QVERIFY(io::writeBvh(
            generatedClip(40 + 3 * i, 0.01 * (i % 7) - 0.03, i % 5 == 0, unsigned(i)), dir / "clips" / (name + ".bvh"))
                    .ok());
        manifest << "clips/" << name << ".bvh,walk," << (i % 2 ? "happy" : "sad") << "\n";
    }
    manifest.close();
    const QStringList common { "--data", q(dir / "manifest.csv"), "--cache", q(dir / "cache"), "--latent", "16",
        "--hidden1", "32", "--hidden2", "32", "--windows", "32,16", "--validate-every", "10", "--log-every", "5",
        "--threads", "1" };
    Run r = motionstyle(QStringList { "train", "ae", "--out", q(dir / "ae.msm"), "--steps", "20" } + common);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("step 20/20"));
    QVERIFY(r.out.contains("steps/s") && r.out.contains("ETA"));
    QVERIFY(std::filesystem::exists(dir / "ae.msm"));
    QVERIFY(std::filesystem::exists(dir / "ae.msm.split.csv"));
    QVERIFY(!std::filesystem::is_empty(dir / "cache"));
    r = motionstyle(QStringList { "train", "ae", "--out", q(dir / "ae.msm"), "--steps", "30", "--resume" } + common);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("resumed from"));
    QVERIFY(r.out.contains("step 30/30"));
    r = motionstyle(QStringList { "train", "gmr", "--out", q(dir / "gmr.msm"), "--steps", "20" } + common);
    QVERIFY2(r.code == 0, qPrintable(r.err));

    r = motionstyle({ "evaluate", "ae", "--model", q(dir / "ae.msm"), "--data", q(dir / "manifest.csv"), "--cache",
        q(dir / "cache"), "--split", "all", "--window", "16", "--json" });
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

    // The stylizers on the trained autoencoder, and stylize with that model folder.
    const std::filesystem::path models = dir / "models";
    std::filesystem::create_directories(models);
    std::filesystem::copy_file(dir / "ae.msm", models / "ae.msm");
    std::filesystem::copy_file(dir / "gmr.msm", models / "gmr.msm");
    const QStringList stylizerCommon { "--data", q(dir / "manifest.csv"), "--cache", q(dir / "cache"), "--hidden1",
        "16", "--window", "32", "--batch", "4", "--validate-every", "10", "--log-every", "5", "--threads", "1", "--ae",
        q(models / "ae.msm"), "--steps", "10" };
    r = motionstyle(
        QStringList { "train", "stylizer", "--out", q(models / "stylizer-supervised.msm") } + stylizerCommon);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("step 10/10") && r.out.contains("rec z") && r.out.contains("hsa")
            && r.out.contains("supervised, 2 styles"),
        qPrintable(r.out));
    r = motionstyle(
        QStringList { "train", "stylizer", "--unsupervised", "--out", q(models / "stylizer-unsupervised.msm") }
        + stylizerCommon);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("unsupervised"));
    const QString content = q(dir / "clips" / "gen_20.bvh");
    r = motionstyle({ "stylize", content, "--models", q(models), "--label", "happy", "--samples", "2", "-o",
        q(dir / "out"), "--json" });
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const QJsonArray files = QJsonDocument::fromJson(r.out.toUtf8()).object()["files"].toArray();
    QCOMPARE(files.size(), 2);
    QVERIFY(files[0].toString().endsWith("gen_20_label-happy_s1.bvh"));
    const QJsonObject info
        = QJsonDocument::fromJson(motionstyle({ "info", files[1].toString(), "--json" }).out.toUtf8()).object();
    QCOMPARE(info["frames"].toInt(), 40 + 3 * 20);
    r = motionstyle({ "stylize", content, "--models", q(models), "--label", "grumpy", "-o", q(dir / "out") });
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains("'grumpy'") && r.err.contains("happy, sad"), qPrintable(r.err));
    r = motionstyle(
        { "stylize", content, "--models", q(models), "--reference", q(dir / "clips"), "-o", q(dir / "out") });
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("refs-clips"));
    r = motionstyle({ "styles", "--models", q(models) });
    QCOMPARE(r.code, 0);
    QCOMPARE(r.out, QString("happy\nsad\n"));

    // The classifiers: style (two labels) trains, resumes and reports the test split; content cannot
    // (every clip is a walk).
    const QStringList classifierCommon { "--data", q(dir / "manifest.csv"), "--cache", q(dir / "cache"), "--widths",
        "16,16,16,16", "--min-window", "32", "--max-window", "32", "--batch", "4", "--validate-every", "5",
        "--log-every", "5", "--threads", "1" };
    r = motionstyle(
        QStringList { "train", "classifier", "--target", "style", "--out", q(dir / "cls.msm"), "--steps", "10" }
        + classifierCommon);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("step 10/10") && r.out.contains("accuracy") && r.out.contains("2 classes (happy, sad)")
            && r.out.contains("test split (whole clips)"),
        qPrintable(r.out));
    QVERIFY(std::filesystem::exists(dir / "cls.msm") && std::filesystem::exists(dir / "cls.msm.opt.pt"));
    r = motionstyle(QStringList { "train", "classifier", "--target", "style", "--out", q(dir / "cls.msm"), "--steps",
                        "15", "--resume" }
        + classifierCommon);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY(r.out.contains("resumed from") && r.out.contains("step 15/15"));
    r = motionstyle(
        QStringList { "train", "classifier", "--target", "content", "--out", q(dir / "content.msm"), "--steps", "10" }
        + classifierCommon);
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains("at least two content labels"), qPrintable(r.err));

    // The evaluation of all of them: the without-latent ablation and the two classifiers first.
    r = motionstyle(
        QStringList { "train", "stylizer", "--without-latent", "--out", q(models / "stylizer-without-latent.msm") }
        + stylizerCommon);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("without the latent space"), qPrintable(r.out));
    // Two actions in a second manifest of the same clips, so that a content classifier can be trained.
    // It has the first one's name (the source name the stylizers record), in a folder of its own.
    const std::filesystem::path actions = dir / "labelled" / "manifest.csv";
    {
        std::filesystem::create_directories(actions.parent_path());
        std::ofstream out(actions);
        out << "file,content,style\n";
        for (int i = 0; i < 24; ++i)
            out << "../clips/gen_" << i << ".bvh," << (i % 3 ? "walk" : "run") << "," << (i % 2 ? "happy" : "sad")
                << "\n";
    }
    for (const char* target : { "style", "content" }) {
        r = motionstyle(QStringList { "train", "classifier", "--target", target, "--out",
                            q(models / (std::string("classifier-") + target + ".msm")), "--steps", "10" }
            + classifierCommon.mid(2) + QStringList { "--data", q(actions) });
        QVERIFY2(r.code == 0, qPrintable(r.err));
    }
    r = motionstyle({ "evaluate", "stylizer", "--models", q(models), "--data", q(actions), "--all-splits", "--repeats",
                        "2", "--max-contents", "6", "--threads", "1", "--json", "--out", q(dir / "results.md"), "--csv",
                        q(dir / "results.csv") },
        600000);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(r.err.contains("repeat 2/2") && r.err.contains("left"), qPrintable(r.err));
    const QJsonArray rows = QJsonDocument::fromJson(r.out.toUtf8()).object()["rows"].toArray();
    const QStringList keys { "style_accuracy", "style_accuracy_kinematic", "content_accuracy",
        "content_accuracy_kinematic", "style_fid", "content_fid", "geodesic", "diversity", "foot_skating_cm_s" };
    QMap<QString, QJsonObject> byName;
    for (const auto& v : rows) {
        const QJsonObject row = v.toObject();
        byName[row["name"].toString()] = row;
        for (const QString& k : keys) {
            QVERIFY2(row.contains(k), qPrintable(row["name"].toString() + " has no " + k));
            if (row[k].isNull())
                continue;
            const QJsonObject m = row[k].toObject();
            QVERIFY2(m["mean"].isDouble() && m["ci95"].isDouble() && m["ci95"].toDouble() >= 0,
                qPrintable(row["name"].toString() + " " + k));
            if (k.endsWith("accuracy"))
                QVERIFY(m["mean"].toDouble() >= 0 && m["mean"].toDouble() <= 1);
        }
    }
    for (const char* name : { "real", "identity", "ours motion-based supervised", "ours label-based supervised",
             "ours motion-based unsupervised", "ours prior-based unsupervised",
             "ours motion-based supervised, no clean-up", "ours prior-based unsupervised, no clean-up",
             "without latent motion-based supervised", "without latent label-based supervised" })
        QVERIFY2(byName.contains(name), name);
    // What applies where: the real motions keep no content, a prior draw has no target style, only
    // sampled settings have a diversity, and the identity is the content itself.
    QVERIFY(byName["real"]["geodesic"].isNull() && byName["real"]["diversity"].isNull());
    QVERIFY(byName["real"]["style_accuracy"].isObject() && byName["real"]["foot_skating_cm_s"].isObject());
    QVERIFY(byName["ours prior-based unsupervised"]["style_accuracy"].isNull());
    QVERIFY(byName["ours prior-based unsupervised"]["style_fid"].isNull());
    QVERIFY(byName["ours prior-based unsupervised"]["diversity"].toObject()["mean"].toDouble() > 0);
    QVERIFY(byName["ours label-based supervised"]["diversity"].isObject());
    QVERIFY(byName["ours motion-based supervised"]["diversity"].isNull());
    QVERIFY(byName["identity"]["geodesic"].toObject()["mean"].toDouble() < 1e-6);
    QVERIFY(byName["identity"]["content_fid"].toObject()["mean"].toDouble() < 1e-6);
    QCOMPARE(byName["identity"]["foot_skating_cm_s"].toObject()["mean"].toDouble(),
        byName["real"]["foot_skating_cm_s"].toObject()["mean"].toDouble());
    QVERIFY(byName["ours motion-based supervised"]["geodesic"].toObject()["mean"].toDouble() > 1e-3);
    // The second judge: trained on the training split of the clips, both targets, reported per row and
    // per action; the real motions judged by it too.
    const QJsonArray judges = QJsonDocument::fromJson(r.out.toUtf8()).object()["kinematic_judges"].toArray();
    QCOMPARE(judges.size(), 2);
    QCOMPARE(judges[0].toObject()["target"].toString(), QString("style"));
    QVERIFY(judges[1].toObject()["train_windows"].toInt() > 0);
    QVERIFY(byName["real"]["style_accuracy_kinematic"].isObject());
    QVERIFY(byName["ours prior-based unsupervised"]["style_accuracy_kinematic"].isNull());
    const QJsonObject perAction = byName["real"]["per_action"].toObject();
    QVERIFY2(perAction.contains("walk") && perAction.contains("run"), qPrintable(QJsonDocument(perAction).toJson()));
    QVERIFY(perAction["walk"].toObject()["content_accuracy_kinematic"].isObject());
    std::ifstream md(dir / "results.md"), csvFile(dir / "results.csv");
    const std::string mdText((std::istreambuf_iterator<char>(md)), {});
    QVERIFY(mdText.find("| row | style acc | style acc, kinematic |") != std::string::npos);
    QVERIFY(mdText.find("Content accuracy per action, kinematic judge") != std::string::npos);
    QVERIFY(mdText.find("| ours prior-based unsupervised | – |") != std::string::npos);
    std::string csvHeader;
    std::getline(csvFile, csvHeader);
    QVERIFY2(csvHeader.rfind("domain,row,style_accuracy,style_accuracy_ci95", 0) == 0, csvHeader.c_str());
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
    QVERIFY(expected.contains("ae"));
    for (const QString& kind : expected.keys()) {
        if (kind == "classifiers")
            continue; // tst_classifier_data checks those
        const QJsonObject want = expected[kind].toObject();
        // The card names its model, regressor and clip list relative to the model folder; the clip
        // list pins the measured clips, so that more data in ../shared never changes the figures.
        QVERIFY2(!want["clips"].toString().isEmpty(), "the card must name its clip list");
        const Run r = motionstyle(
            { "evaluate", "--model", q(models / want["model"].toString().toStdString()), "--gmr",
                q(models / want["gmr"].toString().toStdString()), "--clips",
                q(models / want["clips"].toString().toStdString()), "--split", "test", "--data", q(data / "dataset-2"),
                q(data / "dataset-1"), "--cache", q(test::outputDir("tst_model_cli") / "cache"), "--json" },
            600000);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        const QJsonArray got = QJsonDocument::fromJson(r.out.toUtf8()).object()["sets"].toArray();
        const QJsonArray sets = want["sets"].toArray();
        QCOMPARE(got.size(), sets.size());
        for (int i = 0; i < got.size(); ++i) {
            const QJsonObject g = got[i].toObject(), w = sets[i].toObject();
            QCOMPARE(g["source"].toString(), w["source"].toString());
            QCOMPARE(g["clips"].toInt(), w["clips"].toInt());
            QVERIFY(std::abs(g["mpjpeMm"].toDouble() - w["mpjpeMm"].toDouble()) < 0.01);
            QVERIFY(std::abs(g["rootErrorMm"].toDouble() - w["rootErrorMm"].toDouble()) < 0.01);
        }
    }
}

void TestModelCli::shippedStylizersOnABandaiWalk()
{
    if (qgetenv("MS_DATA_TESTS") != "1")
        QSKIP("Bandai-Namco data test: run with MS_DATA_TESTS=1 (ctest -L data)");
    const std::filesystem::path data = test::sharedData() / "bandai-namco" / "dataset-2" / "data";
    const std::filesystem::path walk = data / "dataset-2_walk_normal_001.bvh";
    QVERIFY(std::filesystem::exists(walk));
    const std::filesystem::path dir = test::outputDir("tst_model_cli") / "stylize";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "refs");
    for (const char* r : { "dataset-2_walk_elderly_001", "dataset-2_walk_elderly_002", "dataset-2_run_elderly_001" })
        std::filesystem::copy_file(data / (std::string(r) + ".bvh"), dir / "refs" / (std::string(r) + ".bvh"));
    const int frames
        = QJsonDocument::fromJson(motionstyle({ "info", q(walk), "--json" }).out.toUtf8()).object()["frames"].toInt();
    QVERIFY(frames > 16);
    const QList<QStringList> sources { { "--label", "elderly" },
        { "--reference", q(data / "dataset-2_walk_elderly_001.bvh") }, { "--reference", q(dir / "refs") },
        { "--prior" } };
    for (const QStringList& source : sources) {
        const std::filesystem::path out = dir / source[0].mid(2).toStdString();
        Run r = motionstyle(
            QStringList { "stylize", q(walk) } + source + QStringList { "--samples", "3", "-o", q(out), "--json" });
        QVERIFY2(r.code == 0, qPrintable(r.err));
        const QJsonArray files = QJsonDocument::fromJson(r.out.toUtf8()).object()["files"].toArray();
        QCOMPARE(files.size(), 3);
        QSet<QByteArray> contents;
        for (const auto& f : files) {
            const Run info = motionstyle({ "info", f.toString(), "--json" });
            QVERIFY2(info.code == 0, qPrintable(info.err));
            QCOMPARE(QJsonDocument::fromJson(info.out.toUtf8()).object()["frames"].toInt(), frames);
            QFile file(f.toString());
            QVERIFY(file.open(QIODevice::ReadOnly));
            contents.insert(file.readAll().mid(2000)); // the motion lines
        }
        QCOMPARE(contents.size(), 3); // three different clips
        // The same command again refuses to overwrite; --force overwrites.
        r = motionstyle(QStringList { "stylize", q(walk) } + source + QStringList { "--samples", "3", "-o", q(out) });
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains("--force"), qPrintable(r.err));
    }
    Run bad = motionstyle({ "stylize", q(walk), "--label", "grumpy", "-o", q(dir / "bad") });
    QCOMPARE(bad.code, 1);
    QVERIFY2(bad.err.contains("elderly") && bad.err.contains("'grumpy'"), qPrintable(bad.err));
    const Run styles = motionstyle({ "styles" });
    QCOMPARE(styles.code, 0);
    QVERIFY(styles.out.contains("elderly") && styles.out.contains("youthful"));
}

void TestModelCli::shippedEvaluationMatchesTheResults()
{
    // docs/results.csv holds the 30-repeat evaluation of the shipped models. Repeat r draws with its
    // own seed, so a 2-repeat run scores the first two of those repeats again: every mean must lie
    // within four standard errors of two repeats (the spread comes from the CSV's own interval) of
    // the CSV's. A stale results file (models retrained, protocol changed) fails here.
    if (qgetenv("MS_DATA_TESTS") != "1")
        QSKIP("Bandai-Namco data test: run with MS_DATA_TESTS=1 (ctest -L data)");
    const std::filesystem::path data = test::sharedData() / "bandai-namco";
    QFile csv(q(std::filesystem::path(MS_SOURCE_DIR) / "docs" / "results.csv"));
    QVERIFY2(csv.open(QIODevice::ReadOnly | QIODevice::Text), "docs/results.csv is missing");
    const QStringList header = QString::fromUtf8(csv.readLine()).trimmed().split(',');
    QMap<QString, QStringList> expected; // "domain|row" -> cells
    while (!csv.atEnd()) {
        const QString line = QString::fromUtf8(csv.readLine()).trimmed();
        const int mid = line.indexOf("\",\"");
        QVERIFY(line.startsWith('"') && mid > 0);
        const int end = line.indexOf('"', mid + 3);
        expected[line.mid(1, mid - 1) + "|" + line.mid(mid + 3, end - mid - 3)] = line.mid(end + 2).split(',');
    }
    QVERIFY(expected.size() >= 10);
    const Run r = motionstyle(
        { "evaluate", "stylizer", "--data", q(data / "dataset-1"), q(data / "dataset-2"), "--repeats", "2", "--json" },
        1800000);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const QJsonArray rows = QJsonDocument::fromJson(r.out.toUtf8()).object()["rows"].toArray();
    QCOMPARE(rows.size(), expected.size());
    int compared = 0;
    for (const auto& v : rows) {
        const QJsonObject row = v.toObject();
        const QString id = row["domain"].toString() + "|" + row["name"].toString();
        QVERIFY2(expected.contains(id), qPrintable(id + " is not in docs/results.csv"));
        const QStringList cells = expected[id];
        for (int k = 2; k + 1 < header.size(); k += 2) {
            const QString key = header[k];
            const int at = k - 2;
            QCOMPARE(row[key].isNull(), cells[at].isEmpty());
            if (row[key].isNull())
                continue;
            const double mean30 = cells[at].toDouble(), ci30 = cells[at + 1].toDouble();
            const double sigma = ci30 * std::sqrt(30.0) / 1.96; // the spread of one repeat
            const double tolerance = 4 * sigma / std::sqrt(2.0) + 1e-3 * (1 + std::abs(mean30));
            const double mean2 = row[key].toObject()["mean"].toDouble();
            QVERIFY2(std::abs(mean2 - mean30) <= tolerance,
                qPrintable(id + " " + key + ": " + QString::number(mean2) + " now, " + QString::number(mean30)
                    + " in docs/results.csv"));
            ++compared;
        }
    }
    QVERIFY(compared > 50);
}

void TestModelCli::clipCommandsDoNotLoadTorch()
{
    // info and convert live in motionstyle, which must not link LibTorch (its start-up costs ~0.7 s);
    // the model commands run in motionstyle-model.
    QProcess p;
    p.start("readelf", { "-d", MS_CLI });
    QVERIFY(p.waitForFinished(30000));
    const QString dynamic = QString::fromUtf8(p.readAllStandardOutput());
    QVERIFY2(dynamic.contains("NEEDED"), qPrintable(dynamic));
    QVERIFY2(!dynamic.contains("torch") && !dynamic.contains("c10"), qPrintable(dynamic));
    const Run help = motionstyle({ "stylize", "--help" });
    QCOMPARE(help.code, 0);
    QVERIFY(help.out.contains("--reference"));
}

namespace {

const std::filesystem::path kCmuClip = "/usr/share/assimp/models/BVH/01_01.bvh"; // Debian's assimp-testmodels

// The same skeleton: joint names, parents, offsets and channel lists.
void compareSkeletons(const ms::io::Skeleton& a, const ms::io::Skeleton& b)
{
    QCOMPARE(a.size(), b.size());
    for (int j = 0; j < a.size(); ++j) {
        QCOMPARE(a.joints[std::size_t(j)].name, b.joints[std::size_t(j)].name);
        QCOMPARE(a.joints[std::size_t(j)].parent, b.joints[std::size_t(j)].parent);
        QVERIFY((a.joints[std::size_t(j)].offset - b.joints[std::size_t(j)].offset).norm() < 1e-5);
        QVERIFY(a.joints[std::size_t(j)].channels == b.joints[std::size_t(j)].channels);
    }
}

// Largest distance between the same joint of two clips over their common frames.
double maxJointDistance(const ms::io::Clip& a, const ms::io::Clip& b)
{
    double worst = 0;
    ms::io::GlobalPose pa, pb;
    for (int f = 0; f < std::min(a.frameCount, b.frameCount); ++f) {
        ms::io::forwardKinematics(a, f, pa);
        ms::io::forwardKinematics(b, f, pb);
        for (std::size_t j = 0; j < pa.positions.size(); ++j)
            worst = std::max(worst, (pa.positions[j] - pb.positions[j]).norm());
    }
    return worst;
}

} // namespace

void TestModelCli::shippedStylizerOnACmuClip()
{
    // A CMU clip (31 joints, 120 fps, CMU units) is retargeted onto the model, stylized and written
    // back on its own skeleton; its FBX version comes back as FBX.
    if (!std::filesystem::exists(kCmuClip))
        QSKIP("needs Debian's assimp-testmodels (/usr/share/assimp/models)");
    const std::filesystem::path dir = test::outputDir("tst_model_cli") / "cmu";
    std::filesystem::remove_all(dir);
    ms::Result<ms::io::Clip> content = ms::io::readClip(kCmuClip);
    QVERIFY(content);
    Run r = motionstyle(
        { "stylize", q(kCmuClip), "--label", "elderly", "--samples", "2", "-o", q(dir / "out"), "--json" }, 300000);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const QJsonArray files = QJsonDocument::fromJson(r.out.toUtf8()).object()["files"].toArray();
    QCOMPARE(files.size(), 2);
    std::vector<ms::io::Clip> results;
    for (const auto& f : files) {
        QVERIFY2(f.toString().endsWith(".bvh"), qPrintable(f.toString()));
        const Run info = motionstyle({ "info", f.toString(), "--json" });
        QVERIFY2(info.code == 0, qPrintable(info.err));
        const QJsonObject o = QJsonDocument::fromJson(info.out.toUtf8()).object();
        QCOMPARE(o["joints"].toInt(), 31);
        QCOMPARE(o["frames"].toInt(), content->frameCount);
        QVERIFY(std::abs(o["fps"].toDouble() - 120.0) < 0.01);
        ms::Result<ms::io::Clip> clip = ms::io::readClip(f.toString().toStdString());
        QVERIFY(clip);
        compareSkeletons(clip->skeleton, content->skeleton);
        QCOMPARE(clip->frameCount, content->frameCount);
        QVERIFY(std::abs(clip->frameTime - content->frameTime) < 1e-9);
        results.push_back(std::move(*clip));
    }
    // Restyled: the poses moved away from the content's, and the two samples differ. Heights are
    // about 30 units (1.7 m): a few centimetres is a fraction of a unit.
    QVERIFY2(maxJointDistance(results[0], *content) > 1.0, "the result is the content");
    QVERIFY2(maxJointDistance(results[0], results[1]) > 0.5, "the two samples are the same");

    // The FBX version of the same clip: results in FBX on the FBX's skeleton.
    Run c = motionstyle({ "convert", q(kCmuClip), q(dir / "01_01.fbx") });
    QVERIFY2(c.code == 0, qPrintable(c.err));
    r = motionstyle({ "stylize", q(dir / "01_01.fbx"), "--prior", "-o", q(dir / "fbx"), "--json" }, 300000);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const QString fbx = QJsonDocument::fromJson(r.out.toUtf8()).object()["files"].toArray()[0].toString();
    QVERIFY2(fbx.endsWith(".fbx"), qPrintable(fbx));
    ms::Result<ms::io::Clip> fromFbx = ms::io::readClip(dir / "01_01.fbx");
    ms::Result<ms::io::Clip> stylizedFbx = ms::io::readClip(fbx.toStdString());
    QVERIFY(fromFbx && stylizedFbx);
    QCOMPARE(stylizedFbx->skeleton.size(), fromFbx->skeleton.size());
    QCOMPARE(stylizedFbx->frameCount, fromFbx->frameCount);

    // A skeleton that is no human body is refused, naming what is missing.
    const std::filesystem::path bones = "/usr/share/assimp/models/FBX/huesitos.fbx";
    r = motionstyle({ "stylize", q(bones), "--prior", "-o", q(dir / "bad") });
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains("LeftHand") && r.err.contains("Hips"), qPrintable(r.err));
}

void TestModelCli::retargetRoundTripAndMaps()
{
    if (!std::filesystem::exists(kCmuClip))
        QSKIP("needs Debian's assimp-testmodels (/usr/share/assimp/models)");
    const std::filesystem::path dir = test::outputDir("tst_model_cli") / "retarget";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    // A Bandai-Namco clip -> the CMU skeleton -> back onto its own, two separate runs through files:
    // both runs pair the same two reference poses (the CMU rest pose, the model's standing pose), so
    // the body joints come back where they were.
    const std::filesystem::path bandai = dir / "bandai.bvh";
    QVERIFY(io::writeBvh(generatedClip(120, 0.02, true, 3), bandai));
    Run r = motionstyle({ "retarget", q(bandai), "--to", q(kCmuClip), "-o", q(dir / "on_cmu.bvh") });
    QVERIFY2(r.code == 0, qPrintable(r.err));
    ms::Result<ms::io::Clip> onCmu = ms::io::readClip(dir / "on_cmu.bvh");
    QVERIFY(onCmu);
    QCOMPARE(onCmu->skeleton.jointCountWithoutEndSites(), 31);
    r = motionstyle({ "retarget", q(dir / "on_cmu.bvh"), "--to", q(bandai), "-o", q(dir / "back.bvh") });
    QVERIFY2(r.code == 0, qPrintable(r.err));
    ms::Result<ms::io::Clip> original = ms::io::readClip(bandai);
    ms::Result<ms::io::Clip> back = ms::io::readClip(dir / "back.bvh");
    QVERIFY(original && back);
    compareSkeletons(back->skeleton, original->skeleton);
    QCOMPARE(back->frameCount, original->frameCount);
    ms::Result<ms::io::JointMap> map = ms::io::detectJointMap(original->skeleton);
    QVERIFY(map);
    double worst = 0;
    ms::io::GlobalPose a, b;
    for (int f = 0; f < original->frameCount; ++f) {
        ms::io::forwardKinematics(*original, f, a);
        ms::io::forwardKinematics(*back, f, b);
        for (int j : map->joints)
            worst = std::max(worst, (a.positions[std::size_t(j)] - b.positions[std::size_t(j)]).norm());
    }
    QVERIFY2(worst < 1e-3, qPrintable(QString::number(worst))); // cm: under 10 um (BVH text rounding)
    // Onto the model skeleton: its 21 joints.
    r = motionstyle({ "retarget", q(kCmuClip), "--to", "model", "-o", q(dir / "on_model.bvh") });
    QVERIFY2(r.code == 0, qPrintable(r.err));
    ms::Result<ms::io::Clip> onModel = ms::io::readClip(dir / "on_model.bvh");
    QVERIFY(onModel);
    QCOMPARE(onModel->skeleton.jointCountWithoutEndSites(), 21);
    QVERIFY(onModel->skeleton.find("UpperArm_L") >= 0);

    // --save-map writes the detected map; an edited copy swaps the hands and --map uses it.
    r = motionstyle({ "retarget", q(kCmuClip), "--save-map", q(dir / "map.json") });
    QVERIFY2(r.code == 0, qPrintable(r.err));
    std::ifstream in(dir / "map.json");
    std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    QVERIFY2(json.find("\"LeftHand\": \"LeftHand\"") != std::string::npos, json.c_str());
    const std::string broken
        = std::regex_replace(json, std::regex("\"LeftHand\": \"LeftHand\""), "\"LeftHand\": \"Nope\"");
    std::ofstream(dir / "broken.json") << broken;
    r = motionstyle(
        { "retarget", q(kCmuClip), "--to", "model", "--map", q(dir / "broken.json"), "-o", q(dir / "x.bvh") });
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains("broken.json:") && r.err.contains("'Nope'"), qPrintable(r.err));
    r = motionstyle({ "retarget", q(kCmuClip), "--to", "model", "--map", q(dir / "map.json"), "-o", q(dir / "y.bvh") });
    QVERIFY2(r.code == 0, qPrintable(r.err));
}

void TestModelCli::styleMapOfALibrary()
{
    const std::filesystem::path dir = test::outputDir("tst_model_cli") / "map";
    std::filesystem::remove_all(dir);
    // A Bandai-Namco layout: clips with X.json labels and a cfg folder above them, one subfolder deep.
    std::filesystem::create_directories(dir / "lib" / "cfg");
    std::filesystem::create_directories(dir / "lib" / "data" / "more");
    std::ofstream(dir / "lib" / "cfg" / "content_label.txt") << "dataset-9_walk\n";
    std::ofstream(dir / "lib" / "cfg" / "style_label.txt") << "dataset-9_happy\ndataset-9_sad\n";
    for (int i = 0; i < 8; ++i) {
        const std::filesystem::path folder = dir / "lib" / "data" / (i < 5 ? "" : "more");
        const std::string name = "gen_" + std::to_string(i);
        QVERIFY(
            io::writeBvh(generatedClip(64 + 8 * i, 0.01 * (i % 4), i % 2 == 0, unsigned(i)), folder / (name + ".bvh")));
        std::ofstream(folder / (name + ".json")) << "{\"content\": 0, \"style\": " << i % 2 << "}";
    }
    // Two clips that cannot be mapped: not BVH, and too short for a style code. A text file is no clip.
    std::ofstream(dir / "lib" / "data" / "broken.bvh") << "HIERARCHY\nnonsense\n";
    QVERIFY(io::writeBvh(generatedClip(12, 0.0, false, 1), dir / "lib" / "data" / "short.bvh"));
    std::ofstream(dir / "lib" / "data" / "notes.txt") << "not a clip\n";
    QStringList inputs { q(dir / "lib") };
    int expected = 8;
    if (std::filesystem::exists(kCmuClip)) { // another skeleton, retargeted onto the model's
        inputs << q(kCmuClip);
        ++expected;
    }

    const QStringList outputs { "-o", q(dir / "map.csv"), "--png", q(dir / "map.png"), "--codes-out",
        q(dir / "codes.csv"), "--threads", "1" };
    Run r = motionstyle(QStringList { "map" } + inputs + outputs + QStringList { "--json", "--labels" });
    QVERIFY2(r.code == 0, qPrintable(r.err));
    QVERIFY2(
        r.err.contains("skipped") && r.err.contains("broken.bvh") && r.err.contains("short.bvh"), qPrintable(r.err));
    QVERIFY2(r.err.contains("style codes") && r.err.contains("optimisation"), qPrintable(r.err));
    const QJsonObject summary = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(summary["clips"].toInt(), expected);
    QCOMPARE(summary["skipped"].toInt(), 2);
    QCOMPARE(summary["unlabelled"].toInt(), expected - 8); // the CMU clip, named with its reason
    QVERIFY2(expected == 8 || r.err.contains("1 clip without a style label: 01_01 (no label file 01_01.json)"),
        qPrintable(r.err));
    QCOMPARE(summary["dimensions"].toInt(), 512);
    QCOMPARE(summary["method"].toString(), QString("exact"));
    QVERIFY(summary["kl"].toDouble() >= 0);

    std::ifstream csv(dir / "map.csv");
    std::string line;
    QVERIFY(std::getline(csv, line));
    QCOMPARE(QString::fromStdString(line), QString("file,name,label,x,y"));
    int rows = 0, happy = 0, sad = 0, unlabelled = 0;
    while (std::getline(csv, line)) {
        const QStringList f = QString::fromStdString(line).split(',');
        QCOMPARE(f.size(), 5);
        QVERIFY(QFileInfo(f[0]).fileName().startsWith(f[1]));
        happy += f[2] == "happy";
        sad += f[2] == "sad";
        unlabelled += f[2].isEmpty();
        bool okX = false, okY = false;
        QVERIFY(std::isfinite(f[3].toDouble(&okX)) && std::isfinite(f[4].toDouble(&okY)));
        QVERIFY(okX && okY);
        ++rows;
    }
    QCOMPARE(rows, expected);
    QCOMPARE(happy, 4);
    QCOMPARE(sad, 4);
    QCOMPARE(unlabelled, expected - 8);

    std::ifstream codes(dir / "codes.csv");
    QVERIFY(std::getline(codes, line));
    QCOMPARE(QString::fromStdString(line).split(',').size(), 3 + 512);

    std::ifstream png(dir / "map.png", std::ios::binary);
    std::string head(24, '\0');
    png.read(head.data(), 24);
    QVERIFY(png);
    QCOMPARE(head.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    QCOMPARE(head.substr(12, 4), std::string("IHDR"));
    auto be32 = [&](int at) {
        return (unsigned(static_cast<unsigned char>(head[std::size_t(at)])) << 24)
            | (unsigned(static_cast<unsigned char>(head[std::size_t(at) + 1])) << 16)
            | (unsigned(static_cast<unsigned char>(head[std::size_t(at) + 2])) << 8)
            | unsigned(static_cast<unsigned char>(head[std::size_t(at) + 3]));
    };
    QCOMPARE(be32(16), 1100u); // width, height: the plot and its legend
    QCOMPARE(be32(20), 824u);
    // Every chunk's CRC is right and the image data inflates to 824 filtered rows of 1100 RGB pixels,
    // white in the corner and with both labels' colours somewhere.
    std::ifstream whole(dir / "map.png", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(whole)), std::istreambuf_iterator<char>());
    std::string idat;
    for (std::size_t at = 8; at + 12 <= bytes.size();) {
        const std::uint32_t len = (std::uint32_t(std::uint8_t(bytes[at])) << 24)
            | (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) | (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8)
            | std::uint32_t(std::uint8_t(bytes[at + 3]));
        QVERIFY(at + 12 + len <= bytes.size());
        const std::string body = bytes.substr(at + 4, 4 + len);
        const std::string crc = bytes.substr(at + 8 + len, 4);
        const uLong want = crc32(0L, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()));
        QCOMPARE(crc, std::string({ char(want >> 24), char(want >> 16), char(want >> 8), char(want) }));
        if (body.compare(0, 4, "IDAT") == 0)
            idat += body.substr(4);
        at += 12 + len;
    }
    uLongf rawSize = 824 * (1100 * 3 + 1);
    std::string raw(rawSize + 1, '\0');
    QCOMPARE(uncompress(reinterpret_cast<Bytef*>(raw.data()), &rawSize, reinterpret_cast<const Bytef*>(idat.data()),
                 uLong(idat.size())),
        Z_OK);
    QCOMPARE(rawSize, uLongf(824 * (1100 * 3 + 1)));
    QCOMPARE(raw.substr(0, 4), std::string("\0\xff\xff\xff", 4)); // filter byte, then a white pixel
    QVERIFY(raw.find("\x1f\x77\xb4") != std::string::npos); // the first label's blue
    QVERIFY(raw.find("\xff\x7f\x0e") != std::string::npos); // the second's orange (the legend)

    // The exported codes map again without the clips, to the same points (codes are written with
    // 9 significant digits, exact for float, and the t-SNE is deterministic).
    r = motionstyle({ "map", "--codes", q(dir / "codes.csv"), "-o", q(dir / "again.csv"), "--threads", "2" });
    QVERIFY2(r.code == 0, qPrintable(r.err));
    auto slurp = [](const std::filesystem::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    };
    QCOMPARE(slurp(dir / "again.csv"), slurp(dir / "map.csv"));
    std::ofstream(dir / "bad_codes.csv") << "file,name,label,c0\na.bvh,a,,0.5\nb.bvh,b,,x\n";
    r = motionstyle({ "map", "--codes", q(dir / "bad_codes.csv"), "-o", q(dir / "x.csv") });
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains("bad_codes.csv:3") && r.err.contains("'x' is not a number"), qPrintable(r.err));
    r = motionstyle({ "map", q(dir / "lib"), "--codes", q(dir / "codes.csv"), "-o", q(dir / "x.csv") });
    QCOMPARE(r.code, 2);

    // Outputs are not overwritten without --force; usage errors exit 2.
    r = motionstyle(QStringList { "map" } + inputs + outputs);
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains("--force"), qPrintable(r.err));
    r = motionstyle({ "map", q(dir / "lib") });
    QCOMPARE(r.code, 2);
    r = motionstyle({ "map", q(dir / "lib"), "-o", q(dir / "x.csv"), "--init", "spiral" });
    QCOMPARE(r.code, 2);
    r = motionstyle({ "map", q(dir / "nowhere"), "-o", q(dir / "x.csv") });
    QCOMPARE(r.code, 1);
    QVERIFY(!std::filesystem::exists(dir / "x.csv"));
}

// MS_DATA_TESTS=1 (tst_map_data): the map of all of dataset-2 (about 30 s on the shared machine).
void TestModelCli::styleMapOfDataset2()
{
    if (qgetenv("MS_DATA_TESTS") != "1")
        QSKIP("Bandai-Namco data test: run with MS_DATA_TESTS=1 (ctest -L data)");
    const std::filesystem::path data = test::sharedData() / "bandai-namco" / "dataset-2";
    if (!std::filesystem::exists(data))
        QSKIP("needs the Bandai-Namco data in ../shared/data");
    const std::filesystem::path dir = test::outputDir("tst_model_cli") / "map-data";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const Run r = motionstyle({ "map", q(data), "-o", q(dir / "map.csv"), "--json" }, 900000);
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const QJsonObject summary = QJsonDocument::fromJson(r.out.toUtf8()).object();
    // Every BVH file below the folder is mapped or skipped (a few are shorter than a style
    // reference's 32 frames); the count is the folder's own, not a number the data once had.
    int files = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(data))
        files += e.is_regular_file() && QString::fromStdString(e.path().extension().string()).toLower() == ".bvh";
    const int clips = summary["clips"].toInt();
    QVERIFY(files > 0);
    QCOMPARE(clips + summary["skipped"].toInt(), files);
    QVERIFY2(summary["skipped"].toInt() <= files / 100, qPrintable(r.out));
    QCOMPARE(summary["method"].toString(), QString("barnes-hut"));
    qInfo("t-SNE of dataset-2: %.2f s (target 10 s), KL %.4f", summary["tsne_seconds"].toDouble(),
        summary["kl"].toDouble());
    QVERIFY(summary["kl"].toDouble() > 0 && summary["kl"].toDouble() < 0.5);
    // The styles lie apart: each clip's nearest neighbour on the map has its style label (measured
    // 99.9 % of the 10 nearest).
    std::ifstream csv(dir / "map.csv");
    std::string line;
    std::getline(csv, line);
    std::vector<std::pair<double, double>> points;
    std::vector<QString> labels;
    while (std::getline(csv, line)) {
        const QStringList f = QString::fromStdString(line).split(',');
        labels.push_back(f[2]);
        points.push_back({ f[3].toDouble(), f[4].toDouble() });
    }
    QCOMPARE(int(points.size()), clips);
    int same = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        double best = 1e300;
        std::size_t nearest = i;
        for (std::size_t j = 0; j < points.size(); ++j) {
            const double dx = points[i].first - points[j].first, dy = points[i].second - points[j].second;
            if (j != i && dx * dx + dy * dy < best) {
                best = dx * dx + dy * dy;
                nearest = j;
            }
        }
        same += labels[nearest] == labels[i];
    }
    QVERIFY2(same >= clips * 0.98, qPrintable(QString::number(same)));
}

QTEST_GUILESS_MAIN(TestModelCli)
#include "tst_model_cli.moc"
