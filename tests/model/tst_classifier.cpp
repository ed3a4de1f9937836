// The style and content classifiers: a tiny classifier trained on generated gaits that are clearly
// different must tell held-out clips apart; unit embeddings, any length, batching, the model file's
// round trip and kind checks, errors. With MS_DATA_TESTS=1 the shipped classifiers must reach, on
// dataset-2's test split, most of the accuracy their model card states.

#include "model/classifier.h"

#include "../test_utils.h"
#include "generated_clip.h"
#include "model_weights.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTest>

#include <deque>

namespace {

// Three gaits: small joint swings walking straight, big swings walking straight, big swings turning.
const std::vector<std::string> kGaits { "big", "small", "turning" };

struct GeneratedSet {
    std::deque<ClipEntry> entries; // stable addresses for FeatureClip::entry
    std::vector<FeatureClip> clips;
};

FeatureClip generatedGait(std::deque<ClipEntry>& entries, int gait, int frames, unsigned seed)
{
    ClipEntry& e = entries.emplace_back();
    e.name = kGaits[std::size_t(gait)] + "_" + std::to_string(seed);
    e.style = kGaits[std::size_t(gait)];
    io::Clip c = generatedClip(frames, gait == 2 ? 0.1 : 0.0, false, seed);
    if (gait == 1)
        for (auto& q : c.rotations)
            q = Eigen::Quaterniond::Identity().slerp(0.4, q);
    Result<PoseFeatures> f = computeFeatures(c);
    if (!f)
        qFatal("%s", toDisplayString(f.error()).c_str());
    FeatureClip fc;
    fc.entry = &e;
    fc.rows = int(f->rows.rows());
    fc.data.assign(f->rows.data(), f->rows.data() + f->rows.size());
    return fc;
}

ClassifierSizes tinySizes()
{
    ClassifierSizes s;
    s.widths = { 32, 32, 32, 32 };
    s.embedding = 16;
    return s;
}

// Trained once for the whole suite: 8 takes per gait (and their mirrors), 2 for validation.
const std::filesystem::path& trainedModel()
{
    static const std::filesystem::path file = [] {
        const std::filesystem::path dir = test::outputDir("tst_classifier") / "train";
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        static std::deque<ClipEntry> entries;
        TrainingSet set;
        for (int gait = 0; gait < 3; ++gait)
            for (int take = 0; take < 10; ++take) {
                FeatureClip fc = generatedGait(entries, gait, 80 + 8 * take, unsigned(100 + 10 * take + gait));
                if (take >= 8) {
                    set.val.push_back(fc);
                    continue;
                }
                set.train.push_back(fc);
                mirrorFeatures(fc.data.data(), fc.rows);
                fc.mirrored = true;
                set.train.push_back(fc);
            }
        set.styleLabels = kGaits;
        set.sources = { "generated" };
        ClassifierTrainOptions o;
        o.target = ClassifierTarget::Style;
        o.sizes = tinySizes();
        o.steps = 300;
        o.batch = 16;
        o.learningRate = 2e-3;
        o.minWindow = 32;
        o.maxWindow = 64;
        o.validateEvery = 100;
        o.logEvery = 50;
        o.threads = 1;
        o.out = dir / "classifier.msm";
        std::vector<std::string> lines;
        Result<ClassifierTrainReport> r = trainClassifier(set, o, [&](const std::string& l) { lines.push_back(l); });
        if (!r)
            qFatal("%s", toDisplayString(r.error()).c_str());
        bool progress = false;
        for (const std::string& l : lines)
            progress |= l.find("step 300/300") != std::string::npos && l.find("accuracy") != std::string::npos
                && l.find("steps/s") != std::string::npos && l.find("ETA") != std::string::npos;
        if (!progress || r->steps != 300 || r->bestStep == 0)
            qFatal("the training log lacks its progress lines");
        return o.out;
    }();
    return file;
}

MotionClassifier loaded(const std::filesystem::path& file)
{
    Result<MotionClassifier> c = MotionClassifier::load(file, 1);
    if (!c)
        qFatal("%s", toDisplayString(c.error()).c_str());
    return std::move(*c);
}

ClassifierOutput classifyAll(const MotionClassifier& c, const std::vector<FeatureClip>& clips)
{
    std::vector<const float*> rows;
    std::vector<int> counts;
    for (const FeatureClip& f : clips) {
        rows.push_back(f.data.data());
        counts.push_back(f.rows);
    }
    Result<ClassifierOutput> out = c.classify(rows, counts);
    if (!out)
        qFatal("%s", toDisplayString(out.error()).c_str());
    return std::move(*out);
}

} // namespace

class TestClassifier : public QObject
{
    Q_OBJECT
private slots:
    void namesAndSizes();
    void classifiesHeldOutGaits();
    void anyLengthAndBatching();
    void modelFileRoundTrip();
    void refusesOtherKinds();
    void errors();
    void resumeContinues();
    void interruptedRunResumesExactly();
    void shippedClassifiersOnTheTestSplit();
};

void TestClassifier::namesAndSizes()
{
    QCOMPARE(QString(toString(ClassifierTarget::Style)), QString("style"));
    QCOMPARE(QString(toString(ClassifierTarget::Content)), QString("content"));
    const MotionClassifier style = MotionClassifier::create(ClassifierTarget::Style, { "a", "b", "c" });
    QCOMPARE(style.embeddingSize(), 512); // the reference's style feature
    QCOMPARE(style.labelIndex("b"), 1);
    QCOMPARE(style.labelIndex("zzz"), -1);
    // 4 convs 256 wide (k3), dense 256 -> 512, linear 512 -> 3 without bias.
    QCOMPARE(style.parameterCount(), 4LL * (256 * 256 * 3 + 256) + 256 * 512 + 512 + 512 * 3);
    const MotionClassifier content = MotionClassifier::create(ClassifierTarget::Content, { "walk", "run" });
    QCOMPARE(content.embeddingSize(), 256);
    QCOMPARE(content.target(), ClassifierTarget::Content);
    QCOMPARE(QString::fromStdString(content.file().get("net.kind")), QString("classifier"));
    // Mirrored copies of lateral actions swap left and right; other labels stay.
    const std::vector<std::string> actions { "walk", "walk-turn-left", "walk-turn-right", "wave-left-hand",
        "wave-right-hand", "raise-up-left-hand" };
    QCOMPARE(mirroredLabel("walk-turn-left", actions), std::string("walk-turn-right"));
    QCOMPARE(mirroredLabel("wave-right-hand", actions), std::string("wave-left-hand"));
    QCOMPARE(mirroredLabel("walk", actions), std::string("walk"));
    QCOMPARE(mirroredLabel("raise-up-left-hand", actions), std::string("raise-up-left-hand")); // no right one
    QCOMPARE(mirroredLabel("elderly", { "elderly", "normal" }), std::string("elderly"));
}

void TestClassifier::classifiesHeldOutGaits()
{
    const MotionClassifier c = loaded(trainedModel());
    QCOMPARE(c.labels(), kGaits);
    QCOMPARE(QString::fromStdString(c.file().get("classifier.target")), QString("style"));
    std::deque<ClipEntry> entries;
    std::vector<FeatureClip> held;
    std::vector<int> truth;
    for (int gait = 0; gait < 3; ++gait)
        for (int k = 0; k < 4; ++k) {
            held.push_back(generatedGait(entries, gait, 50 + 37 * k, unsigned(900 + 7 * k + gait)));
            truth.push_back(gait);
        }
    const ClassifierOutput out = classifyAll(c, held);
    QCOMPARE(int(out.predicted.size()), int(held.size()));
    QCOMPARE(int(out.probabilities.rows()), int(held.size()));
    QCOMPARE(int(out.probabilities.cols()), 3);
    QCOMPARE(int(out.embeddings.cols()), 16);
    int correct = 0;
    for (std::size_t i = 0; i < held.size(); ++i) {
        correct += out.predicted[i] == truth[i];
        QVERIFY(std::abs(out.embeddings.row(Eigen::Index(i)).norm() - 1.0f) < 1e-5f);
        QVERIFY(std::abs(out.probabilities.row(Eigen::Index(i)).sum() - 1.0f) < 1e-5f);
        Eigen::Index arg = 0;
        out.probabilities.row(Eigen::Index(i)).maxCoeff(&arg);
        QCOMPARE(int(arg), out.predicted[i]);
    }
    QString got;
    for (std::size_t i = 0; i < held.size(); ++i)
        got += QString(" %1->%2").arg(truth[i]).arg(out.predicted[i]);
    QVERIFY2(
        correct >= int(held.size()) - 1, qPrintable(QString("%1 of %2 correct:").arg(correct).arg(held.size()) + got));

    // measureAccuracy on the same clips, whole and cropped.
    std::vector<const FeatureClip*> ptrs;
    for (const FeatureClip& f : held)
        ptrs.push_back(&f);
    Result<ClassifierAccuracy> whole = measureAccuracy(c, ptrs);
    QVERIFY(whole.ok());
    QCOMPARE(whole->clips, int(held.size()));
    QCOMPARE(whole->correct, correct);
    Result<ClassifierAccuracy> crops = measureAccuracy(c, ptrs, 48, 3);
    QVERIFY(crops.ok());
    QVERIFY2(crops->accuracy >= 0.9, qPrintable(QString::number(crops->accuracy)));
    int total = 0;
    for (const auto& row : crops->confusion)
        for (int n : row)
            total += n;
    QCOMPARE(total, int(held.size()));
}

void TestClassifier::anyLengthAndBatching()
{
    const MotionClassifier c = loaded(trainedModel());
    std::deque<ClipEntry> entries;
    const FeatureClip longClip = generatedGait(entries, 0, 601, 77);
    // Clips of 16, 17, 100, 600 rows (the first three are prefixes of the long one), and 100 again.
    const std::vector<int> counts { 16, 17, 100, 600, 100 };
    std::vector<const float*> rows(counts.size(), longClip.data.data());
    Result<ClassifierOutput> all = c.classify(rows, counts);
    QVERIFY2(all.ok(), all ? "" : all.error().message.c_str());
    // The same clip alone gives the same answer as in a batch.
    for (std::size_t i = 0; i < counts.size(); ++i) {
        Result<ClassifierOutput> one = c.classify({ rows[i] }, { counts[i] });
        QVERIFY(one.ok());
        QCOMPARE(one->predicted[0], all->predicted[i]);
        QVERIFY((one->embeddings.row(0) - all->embeddings.row(Eigen::Index(i))).cwiseAbs().maxCoeff() < 1e-5f);
        QVERIFY(std::abs(all->embeddings.row(Eigen::Index(i)).norm() - 1.0f) < 1e-5f);
    }
    QVERIFY((all->embeddings.row(2) - all->embeddings.row(4)).cwiseAbs().maxCoeff() == 0.0f);
    Result<ClassifierOutput> none = c.classify({}, {});
    QVERIFY(none.ok());
    QCOMPARE(int(none->predicted.size()), 0);
}

void TestClassifier::modelFileRoundTrip()
{
    const MotionClassifier c = loaded(trainedModel());
    // The trainer stores float16 weights.
    const Result<ModelFile> raw = loadModelFile(trainedModel());
    QVERIFY(raw.ok());
    const NamedTensor* w = raw->find("cls.k1.weight");
    QVERIFY(w && w->storeHalf);
    QVERIFY(raw->find("norm.mean") && raw->find("norm.std"));
    QCOMPARE(raw->styleLabels, kGaits);

    const std::filesystem::path dir = test::outputDir("tst_classifier") / "roundtrip";
    std::filesystem::create_directories(dir);
    std::deque<ClipEntry> entries;
    std::vector<FeatureClip> clips { generatedGait(entries, 2, 90, 5), generatedGait(entries, 1, 150, 6) };
    const ClassifierOutput before = classifyAll(c, clips);
    for (bool half : { false, true }) {
        const std::filesystem::path file = dir / (half ? "half.msm" : "full.msm");
        QVERIFY(saveModelFile(c.toFile(half), file).ok());
        const MotionClassifier again = loaded(file);
        QCOMPARE(again.labels(), c.labels());
        QCOMPARE(again.parameterCount(), c.parameterCount());
        const ClassifierOutput after = classifyAll(again, clips);
        QCOMPARE(after.predicted, before.predicted);
        QVERIFY(after.embeddings == before.embeddings); // weights were float16 values already: exact
        QVERIFY(after.probabilities == before.probabilities);
    }
    // loadShipped finds the file by its target's name.
    std::filesystem::copy_file(
        trainedModel(), dir / kStyleClassifierFile, std::filesystem::copy_options::overwrite_existing);
    Result<MotionClassifier> shipped = MotionClassifier::loadShipped(ClassifierTarget::Style, 1, dir);
    QVERIFY(shipped.ok());
    QCOMPARE(classifyAll(*shipped, clips).predicted, before.predicted);
}

void TestClassifier::refusesOtherKinds()
{
    const std::filesystem::path dir = test::outputDir("tst_classifier") / "kinds";
    std::filesystem::create_directories(dir);
    // A classifier is not an autoencoder ...
    Result<MotionModel> asAe = MotionModel::load(trainedModel(), 1);
    QVERIFY(!asAe.ok());
    QVERIFY2(asAe.error().message.find("classifier") != std::string::npos, asAe.error().message.c_str());
    // ... an autoencoder is not a classifier ...
    NetSizes tiny;
    tiny.hidden1 = tiny.hidden2 = tiny.latent = 16;
    QVERIFY(saveModelFile(MotionModel::create(NetKind::Ae, tiny, 1).toFile(), dir / "ae.msm").ok());
    Result<MotionClassifier> asCls = MotionClassifier::load(dir / "ae.msm", 1);
    QVERIFY(!asCls.ok());
    QVERIFY2(asCls.error().message.find("not a classifier") != std::string::npos, asCls.error().message.c_str());
    QCOMPARE(asCls.error().file, dir / "ae.msm");
    // ... and a style classifier is not the content one.
    std::filesystem::copy_file(
        trainedModel(), dir / kContentClassifierFile, std::filesystem::copy_options::overwrite_existing);
    Result<MotionClassifier> wrong = MotionClassifier::loadShipped(ClassifierTarget::Content, 1, dir);
    QVERIFY(!wrong.ok());
    QVERIFY2(wrong.error().message.find("style classifier, not a content") != std::string::npos,
        wrong.error().message.c_str());
    Result<MotionClassifier> missing = MotionClassifier::loadShipped(ClassifierTarget::Style, 1, dir / "nowhere");
    QVERIFY(!missing.ok());
}

void TestClassifier::errors()
{
    const MotionClassifier c = loaded(trainedModel());
    std::deque<ClipEntry> entries;
    const FeatureClip f = generatedGait(entries, 0, 40, 9);
    Result<ClassifierOutput> shortClip = c.classify({ f.data.data(), f.data.data() }, { 39, 15 });
    QVERIFY(!shortClip.ok());
    QVERIFY2(shortClip.error().message.find("clip 1 has 15 feature rows") != std::string::npos
            && shortClip.error().message.find("at least 16") != std::string::npos,
        shortClip.error().message.c_str());
    Result<ClassifierOutput> mismatch = c.classify({ f.data.data() }, { 20, 20 });
    QVERIFY(!mismatch.ok());

    // Training refuses clips without the label it learns, naming the clip.
    TrainingSet set;
    set.train.push_back(generatedGait(entries, 0, 60, 1));
    set.train.push_back(generatedGait(entries, 1, 60, 2));
    ClipEntry& bare = entries.emplace_back();
    bare.name = "unlabelled_take";
    FeatureClip unlabelled = set.train.back();
    unlabelled.entry = &bare;
    set.train.push_back(unlabelled);
    ClassifierTrainOptions o;
    o.target = ClassifierTarget::Content;
    o.steps = 1;
    o.out = test::outputDir("tst_classifier") / "bad.msm";
    Result<ClassifierTrainReport> r = trainClassifier(set, o, [](const std::string&) {});
    QVERIFY(!r.ok());
    QVERIFY2(r.error().message.find("has no content label") != std::string::npos, r.error().message.c_str());
    o.target = ClassifierTarget::Style;
    r = trainClassifier(set, o, [](const std::string&) {});
    QVERIFY(!r.ok());
    QVERIFY2(
        r.error().message.find("unlabelled_take has no style label") != std::string::npos, r.error().message.c_str());
    set.train.pop_back();
    o.minWindow = 20;
    r = trainClassifier(set, o, [](const std::string&) {});
    QVERIFY(!r.ok());
    QVERIFY2(r.error().message.find("multiples of 8") != std::string::npos, r.error().message.c_str());
}

void TestClassifier::resumeContinues()
{
    const std::filesystem::path dir = test::outputDir("tst_classifier") / "resume";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::deque<ClipEntry> entries;
    TrainingSet set;
    for (int gait = 0; gait < 2; ++gait)
        for (int take = 0; take < 3; ++take)
            (take == 2 ? set.val : set.train).push_back(generatedGait(entries, gait, 70, unsigned(take * 2 + gait)));
    ClassifierTrainOptions o;
    o.sizes = tinySizes();
    o.steps = 20;
    o.batch = 4;
    o.minWindow = 32;
    o.maxWindow = 48;
    o.validateEvery = 10;
    o.logEvery = 10;
    o.threads = 1;
    o.out = dir / "c.msm";
    Result<ClassifierTrainReport> r = trainClassifier(set, o, [](const std::string&) {});
    QVERIFY2(r.ok(), r ? "" : r.error().message.c_str());
    QCOMPARE(r->steps, 20);
    QVERIFY(std::filesystem::exists(dir / "c.msm.last.msm") && std::filesystem::exists(dir / "c.msm.opt.pt"));
    o.resume = true;
    o.steps = 30;
    std::vector<std::string> lines;
    r = trainClassifier(set, o, [&](const std::string& l) { lines.push_back(l); });
    QVERIFY2(r.ok(), r ? "" : r.error().message.c_str());
    QCOMPARE(r->steps, 30);
    QVERIFY(!lines.empty() && lines[0].find("resumed from") != std::string::npos);
    QCOMPARE(loaded(dir / "c.msm.last.msm").file().getInt("train.steps"), 30);
}

// A run interrupted between two validations and resumed ends as the same run without the interrupt:
// the same last weights (the checkpoint keeps float32 weights although the model is stored as
// float16, and torch's generator, which draws the dropout masks), best step, best loss and accuracy.
void TestClassifier::interruptedRunResumesExactly()
{
    const std::filesystem::path dir = test::outputDir("tst_classifier") / "interrupt";
    std::deque<ClipEntry> entries;
    TrainingSet set;
    for (int gait = 0; gait < 3; ++gait)
        for (int take = 0; take < 3; ++take)
            (take == 2 ? set.val : set.train).push_back(generatedGait(entries, gait, 72, unsigned(take * 3 + gait)));
    ClassifierTrainOptions o;
    o.sizes = tinySizes();
    o.steps = 30;
    o.batch = 6;
    o.learningRate = 2e-3;
    o.minWindow = 32;
    o.maxWindow = 48;
    o.validateEvery = 10;
    o.logEvery = 5;
    o.threads = 1;
    QVERIFY(o.storeHalf && o.dropout > 0); // the defaults this test is about
    const auto trial = test::interruptAndResume(o, dir, 15,
        [&](const ClassifierTrainOptions& options, const LogFn& log) { return trainClassifier(set, options, log); });
    MS_VERIFY_RESUMED_EXACTLY(trial, 15);
    QCOMPARE(trial.resumed.bestValAccuracy, trial.whole.bestValAccuracy);
}

void TestClassifier::shippedClassifiersOnTheTestSplit()
{
    if (qgetenv("MS_DATA_TESTS") != "1")
        QSKIP("Bandai-Namco data test: run with MS_DATA_TESTS=1 (ctest -L data)");
    const std::filesystem::path models = MS_MODELS_DIR;
    const std::filesystem::path data = test::sharedData() / "bandai-namco" / "dataset-2";
    if (!std::filesystem::exists(data))
        QSKIP("no dataset-2 in the shared data folder");
    QFile card(QString::fromStdString((models / "metrics.json").string()));
    QVERIFY2(card.open(QIODevice::ReadOnly), "resources/models/metrics.json is missing");
    const QJsonObject classifiers = QJsonDocument::fromJson(card.readAll()).object()["classifiers"].toObject();
    QVERIFY2(!classifiers.isEmpty(), "metrics.json has no \"classifiers\" entry");

    // The test clips of the shipped split that exist here.
    Result<std::map<std::string, std::string>> split = readSplitFile(models / "split.csv");
    QVERIFY2(split.ok(), split ? "" : split.error().message.c_str());
    Result<std::vector<ClipEntry>> entries = scanInputs({ data });
    QVERIFY2(entries.ok(), entries ? "" : entries.error().message.c_str());
    std::vector<FeatureClip> features;
    features.reserve(entries->size());
    for (const ClipEntry& e : *entries) {
        auto it = split->find(e.name);
        if (it == split->end() || it->second != "test")
            continue;
        Result<FeatureClip> f = loadFeatures(e, defaultCacheDir());
        QVERIFY2(f.ok(), f ? "" : toDisplayString(f.error()).c_str());
        features.push_back(std::move(*f));
    }
    QVERIFY2(features.size() > 50, "too few dataset-2 test clips");
    std::vector<const FeatureClip*> clips;
    for (const FeatureClip& f : features)
        clips.push_back(&f);

    for (ClassifierTarget t : { ClassifierTarget::Style, ClassifierTarget::Content }) {
        const QJsonObject want = classifiers[toString(t)].toObject();
        QVERIFY2(!want.isEmpty(), toString(t));
        Result<MotionClassifier> c = MotionClassifier::loadShipped(t, 2, models);
        QVERIFY2(c.ok(), c ? "" : toDisplayString(c.error()).c_str());
        QCOMPARE(QString::fromStdString(c->file().get("classifier.target")), QString(toString(t)));
        Result<ClassifierAccuracy> whole = measureAccuracy(*c, clips);
        QVERIFY2(whole.ok(), whole ? "" : whole.error().message.c_str());
        Result<ClassifierAccuracy> crops = measureAccuracy(*c, clips, 160, 1);
        QVERIFY(crops.ok());
        qInfo("%s classifier: %d test clips, accuracy %.4f whole, %.4f on 160-row crops (%d clips cropped; card: "
              "%.4f, %.4f)",
            toString(t), whole->clips, whole->accuracy, crops->accuracy, crops->cropped, want["accuracy"].toDouble(),
            want["crop160Accuracy"].toDouble());
        for (std::size_t i = 0; i < whole->confusion.size(); ++i)
            for (std::size_t j = 0; j < whole->confusion.size(); ++j)
                if (i != j && whole->confusion[i][j])
                    qInfo("  %d %s clip(s) taken for %s", whole->confusion[i][j], c->labels()[i].c_str(),
                        c->labels()[j].c_str());
        QVERIFY(whole->accuracy >= 0.8 * want["accuracy"].toDouble());
        QVERIFY(crops->accuracy >= 0.8 * want["crop160Accuracy"].toDouble());
    }
}

QTEST_GUILESS_MAIN(TestClassifier)
#include "tst_classifier.moc"
