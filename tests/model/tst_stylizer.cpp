// The stylizer: network sizes, training on generated clips, inference contracts (seeds, lengths,
// errors), the fp16 model file, and the foot clean-up's IK. Small random-weight networks on
// generated clips: no data files needed.

#include "model/foot_cleanup.h"
#include "model/stylizer.h"

#include "../test_utils.h"
#include "generated_clip.h"
#include "io/bvh.h"
#include "io/kinematics.h"
#include "model_weights.h"

#include <QTest>

#include <fstream>
#include <sstream>

namespace {

// Small networks: widths of 32 everywhere (the paper's are 512 to 1024).
StylizerSizes tinySizes()
{
    StylizerSizes s;
    s.mid1 = s.mid2 = s.style1 = s.style2 = s.style = s.gen1 = s.gen2 = s.gen3 = 32;
    return s;
}

NetSizes tinyAe()
{
    NetSizes s;
    s.hidden1 = s.hidden2 = s.latent = 32;
    s.gmr1 = s.gmr2 = s.gmr3 = 16;
    return s;
}

// Two "styles" that differ in how much the joints swing, several takes each (with mirrors); 10
// takes train, 2 validate.
const TrainingSet& twoStyles()
{
    static const TrainingSet set = [] {
        static std::vector<ClipEntry> entries(12);
        TrainingSet t;
        for (int i = 0; i < 12; ++i) {
            ClipEntry& e = entries[std::size_t(i)];
            e.name = "gen" + std::to_string(i);
            e.style = i % 2 ? "big" : "small";
            io::Clip c = generatedClip(96 + 4 * i, 0.01 * (i % 3), false, unsigned(i + 1));
            if (i % 2 == 0)
                for (auto& q : c.rotations)
                    q = Eigen::Quaterniond::Identity().slerp(0.4, q);
            Result<PoseFeatures> f = computeFeatures(c);
            if (!f)
                qFatal("%s", toDisplayString(f.error()).c_str());
            FeatureClip fc;
            fc.entry = &e;
            fc.rows = int(f->rows.rows());
            fc.data.assign(f->rows.data(), f->rows.data() + f->rows.size());
            (i < 10 ? t.train : t.val).push_back(fc);
            if (i < 10) {
                mirrorFeatures(fc.data.data(), fc.rows);
                fc.mirrored = true;
                t.train.push_back(fc);
            }
        }
        t.styleLabels = { "big", "small" };
        t.sources = { "generated" };
        return t;
    }();
    return set;
}

// A random autoencoder normalised for `set`, so that every loss term starts near 1.
ModelFile normalisedAe(const TrainingSet& set)
{
    std::vector<const FeatureClip*> stats;
    for (const FeatureClip& f : set.train)
        stats.push_back(&f);
    const Normalisation norm = computeNormalisation(stats);
    ModelFile ae = MotionModel::create(NetKind::Ae, tinyAe(), 3).toFile();
    for (NamedTensor& t : ae.tensors)
        if (t.name == "norm.mean" || t.name == "norm.std")
            t.values = t.name == "norm.mean" ? norm.mean : norm.std;
    return ae;
}

// A folder with a random-weight autoencoder, regressor and both stylizers.
std::filesystem::path tinyModels()
{
    static const std::filesystem::path dir = [] {
        const std::filesystem::path d = test::outputDir("tst_stylizer") / "models";
        std::filesystem::create_directories(d);
        auto save = [](const ModelFile& f, const std::filesystem::path& p) {
            if (!saveModelFile(f, p))
                qFatal("cannot write %s", p.c_str());
        };
        save(MotionModel::create(NetKind::Ae, tinyAe(), 3).toFile(), d / kAutoencoderFile);
        save(MotionModel::create(NetKind::Gmr, tinyAe(), 4).toFile(), d / kRegressorFile);
        save(*createStylizerFile(tinySizes(), { "happy", "normal", "sad" }, d / kAutoencoderFile, 5),
            d / kSupervisedStylizerFile);
        save(*createStylizerFile(tinySizes(), {}, d / kAutoencoderFile, 6), d / kUnsupervisedStylizerFile);
        return d;
    }();
    return dir;
}

Stylizer load(bool supervised)
{
    Result<Stylizer> s = Stylizer::loadShipped(supervised, 1, tinyModels());
    if (!s)
        qFatal("%s", toDisplayString(s.error()).c_str());
    return std::move(*s);
}

double maxDifference(const io::Clip& a, const io::Clip& b)
{
    double d = 0;
    for (int f = 0; f < std::min(a.frameCount, b.frameCount); ++f)
        for (int j = 0; j < a.skeleton.size(); ++j) {
            d = std::max(d, (a.translation(f, j) - b.translation(f, j)).norm());
            d = std::max(d, a.rotation(f, j).angularDistance(b.rotation(f, j)));
        }
    return d;
}

} // namespace

class TestStylizer : public QObject
{
    Q_OBJECT
private slots:
    void paperSizesHaveThePapersParameterCounts();
    void tinyTrainingLowersEveryLoss();
    void interruptedRunResumesExactly();
    void fixedSeedGivesIdenticalOutputs();
    void referenceMeanIsDeterministic();
    void outputLengthEqualsInputLength_data();
    void outputLengthEqualsInputLength();
    void tenMinuteClipKeepsItsLength();
    void strengthZeroAndOneDiffer();
    void fp16ModelFileRoundTrip();
    void clearErrors();
    void rootAnchorStopsAPlantedFootSliding();
    void rootAnchorKeepsATravellingPath();
    void rootAnchorLiftsAFootBelowTheFloor();
    void ikLocksAPlantedAnkle();
};

void TestStylizer::paperSizesHaveThePapersParameterCounts()
{
    // The official networks' counts at 512-D latents: content encoder 1,836,800; style encoder
    // 4,692,992 with 16 labels (4,656,128 without); generator 9,003,008 (8,921,088 without).
    const std::filesystem::path dir = test::outputDir("tst_stylizer");
    NetSizes ae;
    const std::filesystem::path aeFile = dir / "paper-ae.msm";
    QVERIFY(saveModelFile(MotionModel::create(NetKind::Ae, ae, 1).toFile(), aeFile).ok());
    std::vector<std::string> sixteen;
    for (int i = 0; i < 16; ++i)
        sixteen.push_back("style" + std::to_string(i));
    Result<ModelFile> sup = createStylizerFile(StylizerSizes {}, sixteen, aeFile, 1);
    QVERIFY(sup.ok());
    QCOMPARE(QString::fromStdString(sup->get("stylizer.parameters")), QString("1836800 4692992 9003008"));
    Result<ModelFile> uns = createStylizerFile(StylizerSizes {}, {}, aeFile, 1);
    QVERIFY(uns.ok());
    QCOMPARE(QString::fromStdString(uns->get("stylizer.parameters")), QString("1836800 4656128 8921088"));
}

void TestStylizer::tinyTrainingLowersEveryLoss()
{
    const std::filesystem::path dir = test::outputDir("tst_stylizer") / "train";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const TrainingSet& set = twoStyles();
    QVERIFY(saveModelFile(normalisedAe(set), dir / "ae.msm").ok());
    StylizerTrainOptions o;
    o.supervised = true;
    o.sizes = tinySizes();
    o.autoencoder = dir / "ae.msm";
    // Every term at weight 1: at the paper's weights the prior KL starts near 0 (small random
    // posteriors) and rightly grows while the style encoder learns.
    o.weights = StylizerLossWeights { 1.0, 1.0, 1.0, 1.0 };
    o.steps = 120;
    o.batch = 8;
    o.learningRate = 1e-3;
    o.window = 32;
    o.validateEvery = 60;
    o.logEvery = 20;
    o.threads = 1;
    o.out = dir / "stylizer.msm";
    std::vector<std::string> lines;
    Result<StylizerTrainReport> r = trainStylizer(set, o, [&](const std::string& l) { lines.push_back(l); });
    QVERIFY2(r.ok(), r ? "" : r.error().message.c_str());
    QCOMPARE(r->steps, 120);
    QVERIFY(std::filesystem::exists(o.out));
    QVERIFY(std::filesystem::exists(dir / "stylizer.msm.last.msm"));
    const StylizerLosses& a = r->first;
    const StylizerLosses& b = r->last;
    const std::string both = "first " + std::to_string(a.total) + " last " + std::to_string(b.total);
    QVERIFY2(b.total < a.total, both.c_str());
    QVERIFY2(b.recLatent < a.recLatent, both.c_str());
    QVERIFY2(b.recMotion < a.recMotion, (std::to_string(a.recMotion) + " -> " + std::to_string(b.recMotion)).c_str());
    QVERIFY2(b.cycLatent < a.cycLatent, both.c_str());
    QVERIFY2(b.cycMotion < a.cycMotion, (std::to_string(a.cycMotion) + " -> " + std::to_string(b.cycMotion)).c_str());
    QVERIFY2(b.klPrior < a.klPrior, (std::to_string(a.klPrior) + " -> " + std::to_string(b.klPrior)).c_str());
    QVERIFY2(b.homoStyle < a.homoStyle, (std::to_string(a.homoStyle) + " -> " + std::to_string(b.homoStyle)).c_str());
    bool progress = false;
    for (const std::string& l : lines)
        progress |= l.find("step 120/120") != std::string::npos && l.find("steps/s") != std::string::npos
            && l.find("ETA") != std::string::npos;
    QVERIFY(progress);

    // Resume continues the count from the checkpoint.
    o.resume = true;
    o.steps = 140;
    lines.clear();
    r = trainStylizer(set, o, [&](const std::string& l) { lines.push_back(l); });
    QVERIFY2(r.ok(), r ? "" : r.error().message.c_str());
    QCOMPARE(r->steps, 140);
    QVERIFY(lines.size() > 1 && lines[0].find("resumed from") != std::string::npos);
    QVERIFY2(lines[0].find("(best val ") != std::string::npos, lines[0].c_str()); // the best so far goes on
}

// A run interrupted between two validations and resumed from its checkpoint ends with the weights,
// the best step and the best model of the same run without the interrupt: the checkpoint carries the
// float32 weights, the optimiser, both generators (the batches' and torch's, which draws the style
// samples) and the best so far.
void TestStylizer::interruptedRunResumesExactly()
{
    const std::filesystem::path dir = test::outputDir("tst_stylizer") / "interrupt";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const TrainingSet& set = twoStyles();
    QVERIFY(saveModelFile(normalisedAe(set), dir / "ae.msm").ok());
    StylizerTrainOptions o;
    o.sizes = tinySizes();
    o.autoencoder = dir / "ae.msm";
    o.steps = 24;
    o.batch = 8;
    o.learningRate = 1e-3;
    o.window = 32;
    o.validateEvery = 8;
    o.logEvery = 4;
    o.threads = 1;
    const auto trial = test::interruptAndResume(o, dir / "runs", 12,
        [&](const StylizerTrainOptions& options, const LogFn& log) { return trainStylizer(set, options, log); });
    MS_VERIFY_RESUMED_EXACTLY(trial, 12);
}

void TestStylizer::fixedSeedGivesIdenticalOutputs()
{
    const Stylizer s = load(true);
    const io::Clip content = generatedClip(120, 0.01, false);
    StylizeOptions o;
    o.samples = 3;
    o.seed = 42;
    auto a = s.stylize(content, StyleSource::fromLabel("sad"), o);
    auto b = s.stylize(content, StyleSource::fromLabel("sad"), o);
    QVERIFY(a.ok() && b.ok());
    QCOMPARE(int(a->size()), 3);
    for (int i = 0; i < 3; ++i) {
        QCOMPARE(maxDifference((*a)[std::size_t(i)].clip, (*b)[std::size_t(i)].clip), 0.0);
        QCOMPARE((*a)[std::size_t(i)].seed, 42ull + unsigned(i));
    }
    // The samples differ from each other, and another seed gives other samples.
    QVERIFY(maxDifference((*a)[0].clip, (*a)[1].clip) > 1e-4);
    o.seed = 43;
    auto c = s.stylize(content, StyleSource::fromLabel("sad"), o);
    QVERIFY(c.ok());
    QCOMPARE(maxDifference((*a)[1].clip, (*c)[0].clip), 0.0); // seed 43 is sample 1 of seed 42
    QVERIFY(maxDifference((*a)[0].clip, (*c)[0].clip) > 1e-4);

    const Stylizer u = load(false);
    auto p1 = u.stylize(content, StyleSource::prior(), o);
    auto p2 = u.stylize(content, StyleSource::prior(), o);
    QVERIFY(p1.ok() && p2.ok());
    QCOMPARE(maxDifference((*p1)[0].clip, (*p2)[0].clip), 0.0);
    QVERIFY(maxDifference((*p1)[0].clip, (*p1)[1].clip) > 1e-4);
}

void TestStylizer::referenceMeanIsDeterministic()
{
    const Stylizer u = load(false);
    const io::Clip content = generatedClip(100, 0.0, false, 3);
    const io::Clip ref = generatedClip(80, 0.02, false, 9);
    StylizeOptions o;
    o.samples = 2;
    o.seed = 1;
    auto a = u.stylize(content, StyleSource::fromReferences({ ref }), o);
    o.seed = 99; // the mean does not depend on the seed
    auto b = u.stylize(content, StyleSource::fromReferences({ ref }), o);
    QVERIFY(a.ok() && b.ok());
    QCOMPARE(maxDifference((*a)[0].clip, (*b)[0].clip), 0.0);
    QVERIFY(maxDifference((*a)[0].clip, (*a)[1].clip) > 0); // sample 2 draws around the mean
    // Several references: their mean style.
    auto m = u.stylize(content, StyleSource::fromReferences({ ref, generatedClip(64, 0.0, false, 12) }), o);
    QVERIFY(m.ok());
    QVERIFY(maxDifference((*a)[0].clip, (*m)[0].clip) > 1e-6);
}

void TestStylizer::outputLengthEqualsInputLength_data()
{
    QTest::addColumn<int>("frames");
    for (int f : { 16, 17, 23, 31, 64, 161, 193, 257, 500 })
        QTest::addRow("%d", f) << f;
}

void TestStylizer::outputLengthEqualsInputLength()
{
    QFETCH(int, frames);
    static const Stylizer s = load(true);
    const io::Clip content = generatedClip(frames, 0.01, false);
    auto r = s.stylize(content, StyleSource::fromLabel("happy"), {});
    QVERIFY2(r.ok(), r ? "" : r.error().message.c_str());
    QCOMPARE((*r)[0].clip.frameCount, frames);
    QCOMPARE((*r)[0].clip.skeleton.jointCountWithoutEndSites(), kJoints);
    QCOMPARE((*r)[0].clip.skeleton.size(), kJoints + 1); // the content's end site is kept
    QCOMPARE((*r)[0].clip.frameTime, content.frameTime);
}

void TestStylizer::tenMinuteClipKeepsItsLength()
{
    const Stylizer s = load(false);
    const io::Clip content = generatedClip(18000, 0.003, false);
    auto r = s.stylize(content, StyleSource::prior(), {});
    QVERIFY2(r.ok(), r ? "" : r.error().message.c_str());
    QCOMPARE((*r)[0].clip.frameCount, 18000);
    // A 60 fps clip comes back at 60 fps with its own frame count.
    const io::Clip fast = io::resample(generatedClip(200, 0.01, false), 60.0);
    auto f = s.stylize(fast, StyleSource::prior(), {});
    QVERIFY(f.ok());
    QCOMPARE((*f)[0].clip.frameCount, fast.frameCount);
    QCOMPARE((*f)[0].clip.frameTime, fast.frameTime);
}

void TestStylizer::strengthZeroAndOneDiffer()
{
    const Stylizer u = load(false);
    const io::Clip content = generatedClip(90, 0.0, false, 5);
    StylizeOptions o;
    o.cleanup = false;
    o.strength = 0.0;
    auto own = u.stylize(content, StyleSource::prior(), o);
    o.seed = 77;
    auto own2 = u.stylize(content, StyleSource::prior(), o);
    o.strength = 1.0;
    auto full = u.stylize(content, StyleSource::prior(), o);
    o.strength = 0.5;
    auto half = u.stylize(content, StyleSource::prior(), o);
    QVERIFY(own.ok() && own2.ok() && full.ok() && half.ok());
    QCOMPARE(maxDifference((*own)[0].clip, (*own2)[0].clip), 0.0); // strength 0 ignores the draw
    const double dFull = maxDifference((*own)[0].clip, (*full)[0].clip);
    QVERIFY(dFull > 1e-4);
    QVERIFY(maxDifference((*own)[0].clip, (*half)[0].clip) > 1e-6);
    // Interpolating all the way to a second source gives that source.
    StylizeOptions t;
    t.cleanup = false;
    t.towards = StyleSource::fromReferences({ content });
    t.towardsWeight = 1.0;
    StylizeOptions r;
    r.cleanup = false;
    auto towards = u.stylize(content, StyleSource::prior(), t);
    auto ref = u.stylize(content, StyleSource::fromReferences({ content }), r);
    QVERIFY(towards.ok() && ref.ok());
    QVERIFY(maxDifference((*towards)[0].clip, (*ref)[0].clip) < 1e-3);
}

void TestStylizer::fp16ModelFileRoundTrip()
{
    const std::filesystem::path dir = test::outputDir("tst_stylizer") / "half";
    std::filesystem::create_directories(dir);
    for (const char* f : { kAutoencoderFile, kRegressorFile })
        std::filesystem::copy_file(tinyModels() / f, dir / f, std::filesystem::copy_options::overwrite_existing);
    Result<ModelFile> full = loadModelFile(tinyModels() / kUnsupervisedStylizerFile);
    QVERIFY(full.ok());
    ModelFile half = *full;
    for (NamedTensor& t : half.tensors)
        t.storeHalf = true;
    QVERIFY(saveModelFile(half, dir / kUnsupervisedStylizerFile).ok());
    QVERIFY(std::filesystem::file_size(dir / kUnsupervisedStylizerFile)
        < std::filesystem::file_size(tinyModels() / kUnsupervisedStylizerFile) * 6 / 10);
    Result<ModelFile> back = loadModelFile(dir / kUnsupervisedStylizerFile);
    QVERIFY(back.ok());
    for (std::size_t i = 0; i < full->tensors.size(); ++i)
        for (std::size_t k = 0; k < full->tensors[i].values.size(); ++k) {
            const float a = full->tensors[i].values[k], b = back->tensors[i].values[k];
            QVERIFY(std::abs(a - b) <= 1e-3f * std::max(1.0f, std::abs(a))); // float16: 11 significant bits
        }
    Result<Stylizer> h = Stylizer::loadShipped(false, 1, dir);
    QVERIFY(h.ok());
    const io::Clip content = generatedClip(80, 0.0, false);
    auto a = load(false).stylize(content, StyleSource::prior(), {});
    auto b = h->stylize(content, StyleSource::prior(), {});
    QVERIFY(a.ok() && b.ok());
    QVERIFY(maxDifference((*a)[0].clip, (*b)[0].clip) < 0.5); // cm / radians, random weights
}

void TestStylizer::clearErrors()
{
    const Stylizer s = load(true);
    const io::Clip content = generatedClip(60, 0.0, false);
    auto bad = s.stylize(content, StyleSource::fromLabel("grumpy"), {});
    QVERIFY(!bad.ok());
    QVERIFY2(bad.error().message.find("'grumpy'") != std::string::npos
            && bad.error().message.find("happy, normal, sad") != std::string::npos,
        bad.error().message.c_str());
    auto shortClip = s.stylize(generatedClip(15, 0.0, false), StyleSource::fromLabel("sad"), {});
    QVERIFY(!shortClip.ok());
    QVERIFY2(
        shortClip.error().message.find("at least 16 frames") != std::string::npos, shortClip.error().message.c_str());
    auto prior = s.stylize(content, StyleSource::prior(), {});
    QVERIFY(!prior.ok() && prior.error().message.find("unsupervised") != std::string::npos);
    auto noLabel = s.stylize(content, StyleSource::fromReferences({ content }), {});
    QVERIFY(!noLabel.ok() && noLabel.error().message.find("style label") != std::string::npos);
    auto shortRef = load(false).stylize(content, StyleSource::fromReferences({ generatedClip(20, 0.0, false) }), {});
    QVERIFY(!shortRef.ok() && shortRef.error().message.find("at least 32 frames") != std::string::npos);

    // A clip on another skeleton.
    Result<io::Clip> cmu = io::readBvh(std::filesystem::path(MS_ASSIMP_MODELS) / "BVH" / "01_01.bvh");
    QVERIFY2(cmu.ok(), "assimp-testmodels' 01_01.bvh is needed (installed by .ci/install-deps)");
    {
        auto other = s.stylize(*cmu, StyleSource::fromLabel("sad"), {});
        QVERIFY(!other.ok());
        QVERIFY2(other.error().message.find("not on the model's skeleton") != std::string::npos
                && other.error().message.find("retargeting") != std::string::npos,
            other.error().message.c_str());
    }

    // A damaged model file names the file; an autoencoder it was not trained on is refused.
    const std::filesystem::path dir = test::outputDir("tst_stylizer") / "bad";
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(
        tinyModels() / kSupervisedStylizerFile, dir / "broken.msm", std::filesystem::copy_options::overwrite_existing);
    {
        std::fstream f(dir / "broken.msm", std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(200);
        f.put('\x7f');
    }
    Result<Stylizer> broken
        = Stylizer::load(dir / "broken.msm", tinyModels() / kAutoencoderFile, tinyModels() / kRegressorFile, 1);
    QVERIFY(!broken.ok());
    QVERIFY2(toDisplayString(broken.error()).find("broken.msm") != std::string::npos, broken.error().message.c_str());
    QVERIFY(saveModelFile(MotionModel::create(NetKind::Ae, tinyAe(), 99).toFile(), dir / "other-ae.msm").ok());
    Result<Stylizer> mismatch = Stylizer::load(
        tinyModels() / kSupervisedStylizerFile, dir / "other-ae.msm", tinyModels() / kRegressorFile, 1);
    QVERIFY(!mismatch.ok() && mismatch.error().message.find("different autoencoder") != std::string::npos);
}

namespace {
// A clip on the model skeleton walking in place (generatedClip's joint rotations; rigid: frame 0's
// pose held throughout) whose root moves by `drift` per frame.
io::Clip driftingClip(int frames, const Eigen::Vector3d& drift, bool rigid = false, double height = 90)
{
    io::Clip clip;
    const ModelSkeleton ms = bandaiSkeleton();
    for (int j = 0; j < kJoints; ++j) {
        io::Joint joint;
        joint.name = ms.names[std::size_t(j)];
        joint.parent = ms.parents[std::size_t(j)];
        joint.offset = ms.offsets[std::size_t(j)];
        clip.skeleton.joints.push_back(joint);
    }
    clip.resetTransforms(frames);
    const io::Clip walk = generatedClip(frames, 0.0, false, 4);
    for (int f = 0; f < frames; ++f) {
        for (int j = 0; j < kJoints; ++j)
            clip.rotation(f, j) = walk.rotation(rigid ? 0 : f, j + 1);
        clip.translation(f, 0) = Eigen::Vector3d(0, height, 0) + double(f) * drift;
    }
    return clip;
}
} // namespace

void TestStylizer::rootAnchorStopsAPlantedFootSliding()
{
    // A standing body (its root creeps 0.1 cm per frame, 3 cm/s at 30 fps: below the 10 cm/s of
    // travel) whose left foot is planted in frames 10-29: the root takes the slide back, so the
    // planted ankle's x and z stay where they were at frame 10; no joint angle may change, and
    // outside the contact (and its 5 blend frames) the body keeps its own per-frame motion.
    io::Clip clip = driftingClip(40, Eigen::Vector3d(0.1, 0, 0), true);
    clip.frameTime = 1.0 / 30;
    FootContacts contacts;
    contacts.planted.assign(40, { false, false });
    for (int f = 10; f < 30; ++f)
        contacts.planted[std::size_t(f)][0] = true;
    const io::Clip before = clip;
    anchorRootToFeet(clip, contacts);
    const Eigen::Vector3d held = io::forwardKinematics(clip, 10).positions[3];
    for (int f = 10; f < 30; ++f) {
        const Eigen::Vector3d a = io::forwardKinematics(clip, f).positions[3];
        QVERIFY2(std::hypot(a.x() - held.x(), a.z() - held.z()) < 1e-9, qPrintable(QString("frame %1").arg(f)));
    }
    for (int f = 0; f < 40; ++f)
        for (int j = 0; j < kJoints; ++j)
            QVERIFY(clip.rotation(f, j).angularDistance(before.rotation(f, j)) < 1e-12);
    for (int f : { 1, 2, 3, 36, 37, 38, 39 }) { // 0.1 cm per frame sideways, as before
        const Eigen::Vector3d step = clip.translation(f, 0) - clip.translation(f - 1, 0);
        QVERIFY2(std::hypot(step.x() - 0.1, step.z()) < 1e-9, qPrintable(QString("frame %1").arg(f)));
    }
}

void TestStylizer::rootAnchorKeepsATravellingPath()
{
    // A body travelling 1 cm per frame (30 cm/s) diagonally whose left foot is planted in frames
    // 10-29, restyled from a content that travelled 1 cm per frame too: the root may slow down for
    // the foot but keeps its direction, and its step stays at kPaceRange[0] (0.6) of the content's;
    // without the content's steps it keeps its own pace.
    const Eigen::Vector3d drift = Eigen::Vector3d(0.8, 0, 0.6); // 1 cm per frame
    io::Clip clip = driftingClip(40, drift, true);
    clip.frameTime = 1.0 / 30;
    FootContacts contacts;
    contacts.planted.assign(40, { false, false });
    for (int f = 10; f < 30; ++f)
        contacts.planted[std::size_t(f)][0] = true;
    const io::Clip before = clip;
    const std::vector<double> contentSteps(40, 1.0);
    anchorRootToFeet(clip, contacts, kModelLegs, &contentSteps);
    io::Clip own = before;
    anchorRootToFeet(own, contacts);
    for (int f = 1; f < 40; ++f) {
        Eigen::Vector3d step = own.translation(f, 0) - own.translation(f - 1, 0);
        step.y() = 0;
        QVERIFY2((step - drift).norm() < 1e-9, qPrintable(QString("frame %1").arg(f)));
    }
    for (int f = 11; f < 30; ++f) {
        Eigen::Vector3d step = clip.translation(f, 0) - clip.translation(f - 1, 0);
        step.y() = 0;
        QVERIFY2((step - 0.6 * drift).norm() < 1e-9,
            qPrintable(QString("frame %1: %2 %3").arg(f).arg(step.x()).arg(step.z())));
    }
}

void TestStylizer::rootAnchorLiftsAFootBelowTheFloor()
{
    // A body standing on a floor at 0 (both feet planted at the start and the end) dips smoothly by
    // up to 4 cm in frames 15-30 while its feet are in the air: the root is lifted so that no foot
    // joint goes below the floor, and the root's height then changes by well under the dip's own
    // per-frame rate (4 pi / 15 = 0.84 cm per frame at its steepest) plus the lift's 5-frame ramps.
    io::Clip clip = driftingClip(50, Eigen::Vector3d::Zero());
    auto lowestFoot = [](const io::Clip& c, int f) {
        const io::GlobalPose g = io::forwardKinematics(c, f);
        double low = 1e9;
        for (int j : { 3, 4, 7, 8 })
            low = std::min(low, g.positions[std::size_t(j)].y());
        return low;
    };
    for (int f = 0; f < 50; ++f) // stand the clip on y = 0 first
        clip.translation(f, 0).y() -= lowestFoot(clip, f);
    FootContacts contacts;
    contacts.planted.assign(50, { false, false });
    for (int f = 0; f < 50; ++f)
        contacts.planted[std::size_t(f)] = { f < 15 || f > 30, f < 15 || f > 30 };
    for (int f = 15; f <= 30; ++f)
        clip.translation(f, 0).y() -= 4.0 * std::sin(3.14159265358979 * (f - 15) / 15.0);
    QVERIFY(lowestFoot(clip, 22) < -3.9);
    const io::Clip before = clip;
    anchorRootToFeet(clip, contacts);
    auto lift = [&](int f) { return clip.translation(f, 0).y() - before.translation(f, 0).y(); };
    for (int f = 0; f < 50; ++f)
        QVERIFY2(lowestFoot(clip, f) > -1e-9, qPrintable(QString("frame %1: %2").arg(f).arg(lowestFoot(clip, f))));
    for (int f = 1; f < 50; ++f)
        QVERIFY2(std::abs(lift(f) - lift(f - 1)) < 4.0 * 3.14159265358979 / 15.0 + 4.0 / 11.0 + 1e-9,
            qPrintable(QString("frame %1").arg(f)));
    QCOMPARE(lift(0), 0.0); // nothing sinks at the start and the end
    QCOMPARE(lift(49), 0.0);
}

void TestStylizer::ikLocksAPlantedAnkle()
{
    // A clip on the model skeleton whose left foot is planted for frames 10-29 while the whole body
    // drifts 1 cm per frame: after clean-up the ankle must stay at its frame-10 position, the hip must
    // not move, bone lengths must hold, and the ankle's world orientation must be unchanged.
    io::Clip clip = driftingClip(40, Eigen::Vector3d(1, 0, 0));
    FootContacts contacts;
    contacts.planted.assign(40, { false, false });
    for (int f = 10; f < 30; ++f)
        contacts.planted[std::size_t(f)][0] = true;
    const io::Clip before = clip;
    lockPlantedAnkles(clip, contacts);
    const io::GlobalPose lock = io::forwardKinematics(before, 10);
    int reachable = 0;
    for (int f = 10; f < 30; ++f) {
        const io::GlobalPose a = io::forwardKinematics(before, f), b = io::forwardKinematics(clip, f);
        const Eigen::Vector3d target(lock.positions[3].x(), 0, lock.positions[3].z());
        const double reach
            = (b.positions[1] - Eigen::Vector3d(lock.positions[3].x(), b.positions[3].y(), lock.positions[3].z()))
                  .norm();
        const double legLength = (a.positions[2] - a.positions[1]).norm() + (a.positions[3] - a.positions[2]).norm();
        if (reach < legLength - 0.01) {
            QVERIFY2(std::hypot(b.positions[3].x() - target.x(), b.positions[3].z() - target.z()) < 1e-6,
                qPrintable(QString("frame %1").arg(f)));
            ++reachable;
        }
        QVERIFY((b.positions[1] - a.positions[1]).norm() < 1e-9);
        QVERIFY(std::abs((b.positions[2] - b.positions[1]).norm() - (a.positions[2] - a.positions[1]).norm()) < 1e-9);
        QVERIFY(std::abs((b.positions[3] - b.positions[2]).norm() - (a.positions[3] - a.positions[2]).norm()) < 1e-9);
        QVERIFY(b.rotations[3].angularDistance(a.rotations[3]) < 1e-9);
        // The right leg is not touched.
        QVERIFY((b.positions[7] - a.positions[7]).norm() < 1e-9);
    }
    QVERIFY2(reachable >= 10, qPrintable(QString("only %1 of 20 planted frames could reach the lock").arg(reachable)));
    // Far from any contact nothing changes.
    QCOMPARE(maxDifference(io::Clip(before), clip) > 0, true);
    for (int f : { 0, 3, 36, 39 })
        QVERIFY((io::forwardKinematics(clip, f).positions[3] - io::forwardKinematics(before, f).positions[3]).norm()
            < 1e-12);
}

QTEST_GUILESS_MAIN(TestStylizer)
#include "tst_stylizer.moc"
