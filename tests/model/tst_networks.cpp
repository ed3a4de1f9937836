// The networks, the model file and training: shapes, padding, file round trip and errors, and a
// tiny training run that must lower the loss within seconds.

#include "model/model_file.h"
#include "model/motion_model.h"

#include "../test_utils.h"
#include "model_weights.h"

#include <QTest>

#include <cmath>
#include <fstream>
#include <random>

using namespace ms;
using namespace ms::model;

namespace {

// Smooth random raw features: sinusoids per channel, so that they are learnable.
FeatureClip syntheticClip(int rows, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1, 1);
    FeatureClip c;
    c.rows = rows;
    c.data.resize(std::size_t(rows) * kFeatureDim);
    std::vector<float> amp(kFeatureDim), freq(kFeatureDim), phase(kFeatureDim);
    for (int d = 0; d < kFeatureDim; ++d) {
        amp[std::size_t(d)] = 2 * u(rng);
        freq[std::size_t(d)] = 0.05f + 0.1f * std::abs(u(rng));
        phase[std::size_t(d)] = 3 * u(rng);
    }
    for (int t = 0; t < rows; ++t)
        for (int d = 0; d < kFeatureDim; ++d)
            c.data[std::size_t(t) * kFeatureDim + std::size_t(d)]
                = amp[std::size_t(d)] * std::sin(freq[std::size_t(d)] * float(t) + phase[std::size_t(d)]);
    return c;
}

// Training clips of `trainRows` rows (clip i seeded i) and validation clips of (rows, seed),
// normalised on the training clips.
TrainingSet syntheticSet(const std::vector<int>& trainRows, const std::vector<std::pair<int, unsigned>>& val = {})
{
    TrainingSet set;
    for (std::size_t i = 0; i < trainRows.size(); ++i)
        set.train.push_back(syntheticClip(trainRows[i], unsigned(i)));
    for (const auto& [rows, seed] : val)
        set.val.push_back(syntheticClip(rows, seed));
    std::vector<const FeatureClip*> ptrs;
    for (const FeatureClip& c : set.train)
        ptrs.push_back(&c);
    set.norm = computeNormalisation(ptrs);
    return set;
}

NetSizes tinySizes()
{
    NetSizes s;
    s.hidden1 = 32;
    s.hidden2 = 32;
    s.latent = 16;
    s.gmr1 = 32;
    s.gmr2 = 16;
    s.gmr3 = 16;
    return s;
}

std::string readLog(const std::vector<std::string>& lines, const std::string& prefix)
{
    for (const std::string& l : lines)
        if (l.rfind(prefix, 0) == 0)
            return l;
    return {};
}

} // namespace

class TestNetworks : public QObject
{
    Q_OBJECT
private slots:
    void modelFileRejectsBadInput_data();
    void modelFileRejectsBadInput();
    void modelFileRoundTrip();
    void anyLengthIsPaddedAndTrimmed_data();
    void anyLengthIsPaddedAndTrimmed();
    void paperSizes();
    void tinyTrainingLowersTheLoss_data();
    void tinyTrainingLowersTheLoss();
    void resumeContinuesTheRun();
    void interruptedRunResumesExactly_data();
    void interruptedRunResumesExactly();
    void withoutValidationTheLastStepIsTheModel();
};

void TestNetworks::modelFileRejectsBadInput_data()
{
    QTest::addColumn<int>("damage");
    QTest::addColumn<QString>("messagePart");
    QTest::addRow("not a model file") << 0 << "no MSMODEL signature";
    QTest::addRow("other format version") << 1 << "format version 7; this build reads version 1";
    QTest::addRow("flipped byte") << 2 << "damaged: checksum mismatch";
    QTest::addRow("truncated") << 3 << "damaged";
}

void TestNetworks::modelFileRejectsBadInput()
{
    QFETCH(int, damage);
    QFETCH(QString, messagePart);
    MotionModel m = MotionModel::create(NetKind::Ae, tinySizes(), 1);
    std::string bytes = encodeModelFile(m.toFile());
    switch (damage) {
    case 0: bytes = "BVH HIERARCHY ROOT"; break;
    case 1: bytes[8] = 7; break;
    case 2: bytes[bytes.size() / 2] ^= 0x40; break;
    case 3: bytes.resize(bytes.size() - 100); break;
    }
    const std::filesystem::path file = test::outputDir("tst_networks") / "bad.msm";
    std::ofstream(file, std::ios::binary) << bytes;
    Result<MotionModel> loaded = MotionModel::load(file, 1);
    QVERIFY(!loaded);
    const std::string text = toDisplayString(loaded.error());
    QVERIFY2(text.find(messagePart.toStdString()) != std::string::npos, text.c_str());
    QVERIFY2(text.find("bad.msm") != std::string::npos, text.c_str());
}

void TestNetworks::modelFileRoundTrip()
{
    for (NetKind kind : { NetKind::Ae, NetKind::Vae, NetKind::Gmr }) {
        MotionModel m = MotionModel::create(kind, tinySizes(), 3);
        ModelFile f = m.toFile();
        f.contentLabels = { "walk", "run" };
        f.styleLabels = { "normal", "old age" };
        f.header["train.sources"] = "dataset-2";
        f.skeleton.offsets[3] = Eigen::Vector3d(1.5, -2.25, 0.125);
        const std::filesystem::path file = test::outputDir("tst_networks") / (std::string(toString(kind)) + ".msm");
        QVERIFY(saveModelFile(f, file).ok());
        Result<MotionModel> back = MotionModel::load(file, 1);
        QVERIFY2(back.ok(), back ? "" : toDisplayString(back.error()).c_str());
        QCOMPARE(int(back->kind()), int(kind));
        QCOMPARE(back->parameterCount(), m.parameterCount());
        QCOMPARE(back->file().contentLabels, f.contentLabels);
        QCOMPARE(back->file().styleLabels, f.styleLabels);
        QCOMPARE(back->file().get("train.sources"), std::string("dataset-2"));
        QCOMPARE(back->file().skeleton.names, f.skeleton.names);
        QCOMPARE(back->file().skeleton.parents, f.skeleton.parents);
        QVERIFY(back->file().skeleton.offsets[3] == f.skeleton.offsets[3]);
        // The header alone: the same record and labels, no tensors; a file cut inside it is refused.
        Result<ModelFile> header = loadModelHeader(file);
        QVERIFY2(header.ok(), header ? "" : toDisplayString(header.error()).c_str());
        QVERIFY(header->header == back->file().header);
        QCOMPARE(header->styleLabels, f.styleLabels);
        QVERIFY(header->tensors.empty());
        const std::string whole = encodeModelFile(f);
        const std::filesystem::path cut = test::outputDir("tst_networks") / "cut.msm";
        std::ofstream(cut, std::ios::binary) << whole.substr(0, 200);
        Result<ModelFile> cutHeader = loadModelHeader(cut);
        QVERIFY(!cutHeader);
        QVERIFY2(toDisplayString(cutHeader.error()).find("the header is truncated") != std::string::npos,
            toDisplayString(cutHeader.error()).c_str());
        // Same outputs bit for bit.
        const FeatureClip c = syntheticClip(37, 5);
        if (kind == NetKind::Gmr) {
            QCOMPARE(*back->predictRootVelocity(c.data.data(), c.rows), *m.predictRootVelocity(c.data.data(), c.rows));
        } else {
            QCOMPARE(*back->reconstruct(c.data.data(), c.rows), *m.reconstruct(c.data.data(), c.rows));
        }
        // float16 storage: same shapes, values within half precision.
        for (NamedTensor& t : f.tensors)
            t.storeHalf = t.name.rfind("norm.", 0) != 0;
        const std::string half = encodeModelFile(f);
        QVERIFY(half.size() < encodeModelFile(m.toFile()).size() * 6 / 10);
        Result<ModelFile> h = decodeModelFile(half, "half.msm");
        QVERIFY(h.ok());
        for (std::size_t i = 0; i < f.tensors.size(); ++i)
            for (std::size_t k = 0; k < f.tensors[i].values.size(); ++k)
                QVERIFY(std::abs(h->tensors[i].values[k] - f.tensors[i].values[k])
                    <= 1e-3f * (1 + std::abs(f.tensors[i].values[k])));
        // int8 storage: a quarter of float32's size; each value within half a step of its slice's
        // scale (the slice's largest magnitude / 127), and the largest magnitude kept exactly.
        for (NamedTensor& t : f.tensors) {
            t.storeHalf = false;
            t.storeInt8 = t.name.rfind("norm.", 0) != 0;
        }
        const std::string q = encodeModelFile(f);
        QVERIFY(q.size() < encodeModelFile(m.toFile()).size() * 3 / 10);
        Result<ModelFile> b = decodeModelFile(q, "int8.msm");
        QVERIFY2(b.ok(), b ? "" : toDisplayString(b.error()).c_str());
        for (std::size_t i = 0; i < f.tensors.size(); ++i) {
            const NamedTensor& t = f.tensors[i];
            QCOMPARE(b->tensors[i].shape, t.shape);
            const std::size_t slices = t.shape.empty() ? 1 : std::size_t(t.shape[0]);
            const std::size_t per = t.values.size() / slices;
            for (std::size_t s = 0; s < slices; ++s) {
                float largest = 0;
                for (std::size_t k = 0; k < per; ++k)
                    largest = std::max(largest, std::abs(t.values[s * per + k]));
                const float step = t.storeInt8 ? largest / 127.0f : 0.0f;
                for (std::size_t k = 0; k < per; ++k) {
                    const float err = std::abs(b->tensors[i].values[s * per + k] - t.values[s * per + k]);
                    QVERIFY2(err <= 0.5f * step + 1e-6f * largest, t.name.c_str());
                }
            }
        }
    }
}

void TestNetworks::anyLengthIsPaddedAndTrimmed_data()
{
    QTest::addColumn<int>("rows");
    for (int r : { 1, 2, 3, 4, 5, 7, 8, 9, 31, 64, 65, 117 })
        QTest::addRow("%d rows", r) << r;
}

void TestNetworks::anyLengthIsPaddedAndTrimmed()
{
    QFETCH(int, rows);
    QCOMPARE(paddedLength(rows) % 4, 0);
    QVERIFY(paddedLength(rows) >= std::max(rows, 8));
    QVERIFY(paddedLength(rows) < std::max(rows, 8) + 4);
    const MotionModel ae = MotionModel::create(NetKind::Ae, tinySizes(), 1);
    const MotionModel gmr = MotionModel::create(NetKind::Gmr, tinySizes(), 1);
    const FeatureClip c = syntheticClip(rows, 2);
    Result<std::vector<float>> y = ae.reconstruct(c.data.data(), rows);
    QVERIFY(y.ok());
    QCOMPARE(int(y->size()), rows * kFeatureDim);
    for (float v : *y)
        QVERIFY(std::isfinite(v));
    int latentFrames = 0;
    Result<std::vector<float>> z = ae.encode(c.data.data(), rows, &latentFrames);
    QVERIFY(z.ok());
    QCOMPARE(latentFrames, paddedLength(rows) / 4);
    QCOMPARE(int(z->size()), 16 * latentFrames);
    Result<std::vector<float>> v = gmr.predictRootVelocity(c.data.data(), rows);
    QVERIFY(v.ok());
    QCOMPARE(int(v->size()), rows * 2);
    // The wrong network for the call is an error, not a crash.
    QVERIFY(!gmr.reconstruct(c.data.data(), rows));
    QVERIFY(!ae.predictRootVelocity(c.data.data(), rows));
}

void TestNetworks::paperSizes()
{
    // The official implementation's counts: encoder 1,148,288 (AE) / 1,410,944 (VAE), decoder 2,264,196,
    // regressor 882,816.
    QCOMPARE(MotionModel::create(NetKind::Ae, NetSizes {}, 1).parameterCount(), 1148288LL + 2264196LL);
    QCOMPARE(MotionModel::create(NetKind::Vae, NetSizes {}, 1).parameterCount(), 1410944LL + 2264196LL);
    QCOMPARE(MotionModel::create(NetKind::Gmr, NetSizes {}, 1).parameterCount(), 882816LL);
}

void TestNetworks::tinyTrainingLowersTheLoss_data()
{
    QTest::addColumn<int>("kind");
    QTest::addRow("ae") << int(NetKind::Ae);
    QTest::addRow("vae") << int(NetKind::Vae);
    QTest::addRow("gmr") << int(NetKind::Gmr);
}

void TestNetworks::tinyTrainingLowersTheLoss()
{
    QFETCH(int, kind);
    const TrainingSet set = syntheticSet({ 40, 47, 54, 61, 68, 75 }, { { 50, 99 } });
    TrainOptions o;
    o.kind = NetKind(kind);
    o.sizes = tinySizes();
    o.steps = 150;
    o.batch = 8;
    o.learningRate = 2e-3;
    o.windows = { 32, 16 };
    o.windowWeights = { 0.75, 0.25 };
    o.validateEvery = 50;
    o.logEvery = 10;
    o.threads = 1;
    o.out = test::outputDir("tst_networks") / (std::string("tiny-") + toString(o.kind) + ".msm");
    std::vector<std::string> lines;
    Result<TrainReport> r = train(set, o, [&](const std::string& l) { lines.push_back(l); });
    QVERIFY2(r.ok(), r ? "" : r.error().message.c_str());
    QCOMPARE(r->steps, 150);
    // Progress lines carry step, loss, steps/s and ETA.
    const std::string first = readLog(lines, "step 10/150");
    const std::string last = readLog(lines, "step 150/150");
    QVERIFY2(!first.empty() && !last.empty(), "no progress lines");
    QVERIFY(first.find("steps/s") != std::string::npos && first.find("ETA") != std::string::npos);
    const double lossFirst = std::stod(first.substr(first.find("loss ") + 5));
    const double lossLast = std::stod(last.substr(last.find("loss ") + 5));
    QVERIFY2(lossLast < 0.7 * lossFirst, qPrintable(QString("loss %1 -> %2").arg(lossFirst).arg(lossLast)));
    // The best checkpoint exists and loads.
    Result<MotionModel> best = MotionModel::load(o.out, 1);
    QVERIFY(best.ok());
    QCOMPARE(best->file().getInt("train.best_step"), r->bestStep);
    QVERIFY(std::filesystem::exists(o.out.string() + ".last.msm"));
    QVERIFY(std::filesystem::exists(o.out.string() + ".opt.pt"));
    // The run ends with where its time went: every step's phases, the 3 validations (steps 50, 100,
    // 150), the checkpoints at 50, 100, 150 and the end and at least the first best model.
    const StepProfile& p = r->profile;
    QCOMPARE(p.steps, 150);
    QCOMPARE(p.validations, 3);
    QVERIFY2(p.writes >= 5, qPrintable(QString::number(p.writes)));
    for (double phase : { p.batch, p.forward, p.backward, p.optimizer, p.validation, p.files })
        QVERIFY(phase > 0);
    QCOMPARE(p.allreduce, 0.0); // one process
    QVERIFY(p.batch + p.forward + p.backward + p.optimizer + p.validation + p.files <= p.wall);
    QVERIFY(p.wall <= r->seconds && p.cpu > 0);
    QVERIFY2(lines.back().rfind("time per step over 150 steps: batch ", 0) == 0, lines.back().c_str());
}

void TestNetworks::resumeContinuesTheRun()
{
    const TrainingSet set = syntheticSet({ 48, 48, 48, 48 }, { { 40, 42 } });
    TrainOptions o;
    o.sizes = tinySizes();
    o.steps = 40;
    o.batch = 4;
    o.windows = { 32 };
    o.windowWeights = { 1.0 };
    o.validateEvery = 20;
    o.logEvery = 20;
    o.threads = 1;
    o.out = test::outputDir("tst_networks") / "resume.msm";
    Result<TrainReport> a = train(set, o, [](const std::string&) {});
    QVERIFY(a.ok());
    o.steps = 80;
    o.resume = true;
    std::vector<std::string> lines;
    Result<TrainReport> b = train(set, o, [&](const std::string& l) { lines.push_back(l); });
    QVERIFY2(b.ok(), b ? "" : b.error().message.c_str());
    QCOMPARE(b->steps, 80);
    QVERIFY(!readLog(lines, "resumed from").empty());
    QVERIFY(!readLog(lines, "step 60/80").empty());
    QVERIFY(readLog(lines, "step 20/80").empty()); // it did not start over
    // Resuming a different kind is refused.
    o.kind = NetKind::Gmr;
    Result<TrainReport> c = train(set, o, [](const std::string&) {});
    QVERIFY(!c.ok());
    // A checkpoint without its optimiser's state is refused with the missing file's name.
    o.kind = NetKind::Ae;
    const std::filesystem::path opt = o.out.string() + ".opt.pt";
    std::filesystem::remove(opt);
    c = train(set, o, [](const std::string&) {});
    QVERIFY(!c.ok());
    QVERIFY2(c.error().message.find("optimiser's state is missing") != std::string::npos, c.error().message.c_str());
    QCOMPARE(c.error().file, opt);
}

void TestNetworks::interruptedRunResumesExactly_data()
{
    QTest::addColumn<int>("kind");
    QTest::addRow("ae") << int(NetKind::Ae);
    QTest::addRow("vae") << int(NetKind::Vae); // torch draws the codes
    QTest::addRow("gmr") << int(NetKind::Gmr); // the batch generator and torch draw the input noise
}

// A run interrupted between two validations and resumed from its checkpoint ends with the weights
// and the best step of the same run without the interrupt.
void TestNetworks::interruptedRunResumesExactly()
{
    QFETCH(int, kind);
    const std::filesystem::path dir
        = test::outputDir("tst_networks") / (std::string("interrupt-") + toString(NetKind(kind)));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const TrainingSet set = syntheticSet({ 48, 56, 64, 72 }, { { 40, 42 } });
    TrainOptions o;
    o.kind = NetKind(kind);
    o.sizes = tinySizes();
    o.steps = 30;
    o.batch = 4;
    o.learningRate = 2e-3;
    o.windows = { 32, 16 };
    o.windowWeights = { 0.5, 0.5 };
    o.validateEvery = 10;
    o.logEvery = 5;
    o.threads = 1;
    const auto trial = test::interruptAndResume(
        o, dir, 15, [&](const TrainOptions& options, const LogFn& log) { return train(set, options, log); });
    MS_VERIFY_RESUMED_EXACTLY(trial, 15);
    QCOMPARE(trial.resumed.lastTrainLoss, trial.whole.lastTrainLoss);
}

// Without validation clips there is nothing to choose by: no validation lines, the last step's
// weights are the model, and the checkpoint is written at the last step.
void TestNetworks::withoutValidationTheLastStepIsTheModel()
{
    const TrainingSet set = syntheticSet({ 48, 48, 48 });
    TrainOptions o;
    o.sizes = tinySizes();
    o.steps = 12;
    o.batch = 4;
    o.windows = { 32 };
    o.windowWeights = { 1.0 };
    o.validateEvery = 5;
    o.logEvery = 5;
    o.threads = 1;
    o.out = test::outputDir("tst_networks") / "no-validation.msm";
    std::vector<std::string> lines;
    Result<TrainReport> r = train(set, o, [&](const std::string& l) { lines.push_back(l); });
    QVERIFY2(r.ok(), r ? "" : r.error().message.c_str());
    QCOMPARE(r->steps, 12);
    QCOMPARE(r->bestStep, 0);
    for (const std::string& l : lines)
        QVERIFY2(l.find("validation at step") == std::string::npos, l.c_str());
    Result<ModelFile> best = loadModelFile(o.out), last = loadModelFile(o.out.string() + ".last.msm");
    QVERIFY(best.ok() && last.ok());
    QCOMPARE(best->getInt("train.steps"), 12);
    QCOMPARE(best->getInt("train.best_step"), 0);
    QCOMPARE(last->getInt("train.steps"), 12);
    QVERIFY(!last->get("train.rng").empty());
    // The training record keeps its keys (those of the shipped autoencoder, and the rank count).
    std::vector<std::string> keys;
    for (const auto& [key, value] : best->header)
        if (key.rfind("train.", 0) == 0)
            keys.push_back(key);
    const std::vector<std::string> expected { "train.batch", "train.best_step", "train.best_val", "train.clips_train",
        "train.clips_val", "train.lambda", "train.lr", "train.precision", "train.ranks", "train.seconds_total",
        "train.seed", "train.sources", "train.split_file", "train.split_rule", "train.steps", "train.threads",
        "train.windows" };
    std::string written;
    for (const std::string& k : keys)
        written += k + " ";
    QVERIFY2(keys == expected, written.c_str());
}

QTEST_GUILESS_MAIN(TestNetworks)
#include "tst_networks.moc"
