// The stylizer evaluation: see model/evaluation.h for the protocol.

#include "model/evaluation.h"

#include "model/classifier.h"
#include "model/dataset.h"
#include "model/foot_cleanup.h"
#include "model/kinematic_judge.h"
#include "model/stylizer.h"

#include "io/clip_file.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

namespace ms::model {

namespace {

// Fewest frames of a content crop and of a style partner (the stylizer's training window).
constexpr int kMinContentCrop = 32;
constexpr int kMinPartnerFrames = 64;

struct TestClip {
    const ClipEntry* entry = nullptr;
    io::Clip clip;
};

// Frames [first, first + frames) of a clip.
io::Clip cropClip(const io::Clip& c, int first, int frames)
{
    io::Clip out;
    out.skeleton = c.skeleton;
    out.frameTime = c.frameTime;
    out.frameCount = frames;
    const std::size_t J = std::size_t(c.skeleton.size());
    out.translations.assign(c.translations.begin() + std::ptrdiff_t(first * J),
        c.translations.begin() + std::ptrdiff_t((first + frames) * J));
    out.rotations.assign(
        c.rotations.begin() + std::ptrdiff_t(first * J), c.rotations.begin() + std::ptrdiff_t((first + frames) * J));
    out.sourcePath = c.sourcePath;
    out.sourceFormat = c.sourceFormat;
    return out;
}

// A random crop of up to `length` frames (the whole clip when shorter).
io::Clip randomCrop(const io::Clip& c, int length, std::mt19937_64& rng)
{
    if (c.frameCount <= length)
        return c;
    const int first = std::uniform_int_distribution<int>(0, c.frameCount - length)(rng);
    return cropClip(c, first, length);
}

// Local joint rotations of feature rows (rows x 21), from the heading-free global 6D rotations.
std::vector<Eigen::Matrix3d> localRotations(const float* rows, int count)
{
    static const ModelSkeleton skeleton = bandaiSkeleton();
    std::vector<Eigen::Matrix3d> out(std::size_t(count) * kJoints);
    std::array<Eigen::Matrix3d, kJoints> global;
    for (int t = 0; t < count; ++t) {
        const float* row = rows + std::size_t(t) * kFeatureDim;
        for (int j = 0; j < kJoints; ++j)
            global[std::size_t(j)] = matrixFrom6d(row + FeatureLayout::rot + 6 * j);
        for (int j = 0; j < kJoints; ++j) {
            const int p = skeleton.parents[std::size_t(j)];
            out[std::size_t(t) * kJoints + std::size_t(j)]
                = p < 0 ? global[std::size_t(j)] : global[std::size_t(p)].transpose() * global[std::size_t(j)];
        }
    }
    return out;
}

double meanGeodesic(const std::vector<Eigen::Matrix3d>& a, const std::vector<Eigen::Matrix3d>& b)
{
    const std::size_t n = std::min(a.size(), b.size());
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i)
        sum += geodesicAngle(a[i], b[i]);
    return n ? sum / double(n) : 0;
}

// What one row gathers during one repeat.
struct RepeatTally {
    std::vector<int> stylePredicted, styleTarget, contentPredicted, contentTarget;
    // The kinematic judge's predictions, beside the classifier's (-1: no judge).
    std::vector<int> styleKinematic, contentKinematic;
    std::vector<Eigen::VectorXf> styleOut, styleRef, contentOut, contentRef;
    double geodesic = 0, skating = 0, diversity = 0;
    int geodesicCount = 0, skatingCount = 0, diversityCount = 0;
};

// A row's values over the repeats, per metric.
struct RowValues {
    std::map<std::string, std::vector<double>> values;
};

Eigen::MatrixXd stack(const std::vector<Eigen::VectorXf>& rows)
{
    Eigen::MatrixXd m(Eigen::Index(rows.size()), rows.empty() ? 0 : rows.front().size());
    for (std::size_t i = 0; i < rows.size(); ++i)
        m.row(Eigen::Index(i)) = rows[i].cast<double>().transpose();
    return m;
}

// The key of a per-action value in RowValues.
std::string perActionKey(const std::string& key, const std::string& action)
{
    return key + "@" + action;
}

// The accuracy of `predicted` on the items whose target is known (>= 0) and, when `only` >= 0, is
// `only`; nullopt without such items or without predictions (no judge).
std::optional<double> accuracyWhere(const std::vector<int>& predicted, const std::vector<int>& target, int only = -1)
{
    std::vector<int> p, t;
    for (std::size_t i = 0; i < target.size() && i < predicted.size(); ++i)
        if (target[i] >= 0 && (only < 0 || target[i] == only)) {
            p.push_back(predicted[i]);
            t.push_back(target[i]);
        }
    if (t.empty())
        return std::nullopt;
    return accuracy(p, t);
}

// The metrics of one repeat from its tally (only those with data). `actions`: the content labels.
void closeRepeat(const RepeatTally& t, const std::vector<std::string>& actions, RowValues& out)
{
    auto put = [&](const std::string& key, const std::optional<double>& v) {
        if (v)
            out.values[key].push_back(*v);
    };
    put("style_accuracy", accuracyWhere(t.stylePredicted, t.styleTarget));
    put("content_accuracy", accuracyWhere(t.contentPredicted, t.contentTarget));
    if (!t.styleKinematic.empty() && t.styleKinematic.front() >= 0)
        put("style_accuracy_kinematic", accuracyWhere(t.styleKinematic, t.styleTarget));
    const bool contentJudge = !t.contentKinematic.empty() && t.contentKinematic.front() >= 0;
    if (contentJudge)
        put("content_accuracy_kinematic", accuracyWhere(t.contentKinematic, t.contentTarget));
    for (std::size_t a = 0; a < actions.size(); ++a) {
        put(perActionKey("content_accuracy", actions[a]), accuracyWhere(t.contentPredicted, t.contentTarget, int(a)));
        if (contentJudge)
            put(perActionKey("content_accuracy_kinematic", actions[a]),
                accuracyWhere(t.contentKinematic, t.contentTarget, int(a)));
    }
    if (t.styleOut.size() >= 2 && t.styleRef.size() >= 2)
        out.values["style_fid"].push_back(frechetDistance(stack(t.styleRef), stack(t.styleOut)));
    if (t.contentOut.size() >= 2 && t.contentRef.size() >= 2)
        out.values["content_fid"].push_back(frechetDistance(stack(t.contentRef), stack(t.contentOut)));
    if (t.geodesicCount)
        out.values["geodesic"].push_back(t.geodesic / t.geodesicCount);
    if (t.skatingCount)
        out.values["foot_skating_cm_s"].push_back(t.skating / t.skatingCount);
    if (t.diversityCount)
        out.values["diversity"].push_back(t.diversity / t.diversityCount);
}

std::vector<std::string> splitBar(const std::string& s)
{
    std::vector<std::string> out;
    std::string item;
    std::istringstream in(s);
    while (std::getline(in, item, '|'))
        if (!item.empty())
            out.push_back(item);
    return out;
}

// One stylizer setting scored as a row (and its no-clean-up twin).
struct Setting {
    std::string name; // row name with the clean-up
    const Stylizer* model = nullptr;
    StyleSource::Kind kind = StyleSource::Kind::Label;
    bool diverse = false; // label- and prior-based: diversity is measured
    bool uncleanedRow = true; // also report the outputs before the clean-up
};

} // namespace

Result<EvaluationReport> evaluateStylizers(const EvaluationOptions& o, const LogFn& log)
{
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    if (o.repeats < 1 || o.crop < kMinContentCrop || o.diversitySamples < 2 || o.diversityEvery < 1)
        return makeError(Error::Kind::Usage,
            "evaluation needs at least one repeat, a crop of at least " + std::to_string(kMinContentCrop)
                + " frames and at least two diversity samples");
    const std::filesystem::path dir = o.models.empty() ? modelDirectory() : o.models;
    const int threads = std::max(1, o.threads);

    // The folder's stylizers, or the given files in their place.
    std::filesystem::path files[3]
        = { dir / kSupervisedStylizerFile, dir / kUnsupervisedStylizerFile, dir / kWithoutLatentStylizerFile };
    for (const std::filesystem::path& f : o.stylizers) {
        Result<ModelFile> header = loadModelFile(f);
        if (!header)
            return header.error();
        const bool features = header->get("stylizer.space") == "features";
        files[features ? 2 : header->get("stylizer.supervised") == "1" ? 0 : 1] = f;
    }
    auto load = [&](const std::filesystem::path& f) {
        return Stylizer::load(f, dir / kAutoencoderFile, dir / kRegressorFile, threads);
    };
    Result<Stylizer> supervised = load(files[0]);
    if (!supervised)
        return supervised.error();
    Result<Stylizer> unsupervised = load(files[1]);
    if (!unsupervised)
        return unsupervised.error();
    if (!supervised->supervised() || unsupervised->supervised())
        return makeError(Error::Kind::Usage, "the supervised and unsupervised stylizers are swapped");
    std::optional<Stylizer> withoutLatent;
    std::error_code ec;
    if (std::filesystem::exists(files[2], ec)) {
        Result<Stylizer> w = load(files[2]);
        if (!w)
            return w.error();
        withoutLatent = std::move(*w);
    } else {
        log("no " + files[2].string() + ": the without-latent rows are left out");
    }
    Result<MotionClassifier> styleCls = MotionClassifier::loadShipped(ClassifierTarget::Style, threads, dir);
    if (!styleCls)
        return styleCls.error();
    Result<MotionClassifier> contentCls = MotionClassifier::loadShipped(ClassifierTarget::Content, threads, dir);
    if (!contentCls)
        return contentCls.error();

    EvaluationReport report;
    report.repeats = o.repeats;
    report.models = { { "supervised", files[0].filename().string() }, { "unsupervised", files[1].filename().string() },
        { "style classifier", kStyleClassifierFile }, { "content classifier", kContentClassifierFile } };
    if (withoutLatent)
        report.models["without latent"] = files[2].filename().string();

    // The test clips, by domain. In-domain: the sources the supervised model was trained on.
    Result<std::vector<ClipEntry>> scanned = scanInputs(o.data);
    if (!scanned)
        return scanned.error();
    const std::vector<ClipEntry>& entries = *scanned;
    const std::vector<std::string> trainedOn = splitBar(supervised->file().get("train.sources"));
    const std::set<std::string> inDomain(trainedOn.begin(), trainedOn.end());

    // The kinematic judges, trained now on the in-domain training split (the classifiers' split rule,
    // features from the feature cache) with the classifiers' labels, and checked on its test split.
    std::optional<KinematicJudge> styleJudge, contentJudge;
    {
        std::vector<FeatureClip> features;
        std::vector<Split> splits;
        for (const ClipEntry& e : entries) {
            if (!inDomain.count(e.source) || e.split == Split::Val)
                continue;
            Result<FeatureClip> f = loadFeatures(e, defaultCacheDir());
            if (!f) {
                log("kinematic judges: skipped " + toDisplayString(f.error()));
                continue;
            }
            if (f->rows >= kMinClassifierRows)
                features.push_back(std::move(*f));
        }
        for (const MotionClassifier* neural : { &*styleCls, &*contentCls }) {
            const ClassifierTarget target = neural->target();
            std::vector<const FeatureClip*> train, test;
            for (const FeatureClip& f : features)
                if (neural->labelIndex(classifierLabel(*f.entry, target)) >= 0)
                    (f.entry->split == Split::Train ? train : test).push_back(&f);
            Result<KinematicJudge> judge = KinematicJudge::train(target, neural->labels(), train, test);
            if (!judge) {
                log(std::string("no kinematic ") + toString(target)
                    + " judge (its rows are left empty): " + toDisplayString(judge.error()));
                continue;
            }
            const KinematicJudgeReport& jr = judge->report();
            char line[200];
            std::snprintf(line, sizeof line,
                "kinematic %s judge: %d training windows (%.3f right), %d test windows %.3f right, %d iterations, "
                "%.1f s",
                toString(target), jr.trainWindows, jr.trainAccuracy, jr.testWindows, jr.testAccuracy, jr.iterations,
                jr.seconds);
            log(line);
            report.judges.push_back({ toString(target), jr.trainWindows, jr.testWindows, jr.trainAccuracy,
                jr.testAccuracy, jr.iterations, jr.seconds });
            (target == ClassifierTarget::Style ? styleJudge : contentJudge) = std::move(*judge);
        }
    }
    std::vector<TestClip> clips;
    for (const ClipEntry& e : entries) {
        if (e.split != Split::Test && !o.allSplits)
            continue;
        Result<io::Clip> c = io::readClip(e.file);
        if (!c) {
            log("skipped " + toDisplayString(c.error()));
            continue;
        }
        if (c->frameCount < kMinContentCrop)
            continue;
        clips.push_back({ &e, std::move(*c) });
    }
    // Partners: in-domain test clips long enough, with a style the supervised model knows.
    std::vector<int> partners;
    for (std::size_t i = 0; i < clips.size(); ++i) {
        const ClipEntry& e = *clips[i].entry;
        const auto& labels = supervised->labels();
        if (inDomain.count(e.source) && clips[i].clip.frameCount >= kMinPartnerFrames
            && std::find(labels.begin(), labels.end(), e.style) != labels.end() && styleCls->labelIndex(e.style) >= 0)
            partners.push_back(int(i));
    }
    std::set<std::string> partnerStyles;
    for (int p : partners)
        partnerStyles.insert(clips[std::size_t(p)].entry->style);
    if (partnerStyles.size() < 2)
        return makeError(Error::Kind::Usage,
            "the evaluation needs test clips of at least two styles from the supervised model's training data ("
                + supervised->file().get("train.sources", "none recorded") + ") in the data folders");

    // Domains: in-domain contents; other sources' contents split by whether the content classifier
    // knows their action.
    std::map<std::string, std::vector<int>> domains;
    std::vector<std::string> domainOrder;
    for (std::size_t i = 0; i < clips.size(); ++i) {
        const ClipEntry& e = *clips[i].entry;
        std::string d;
        if (inDomain.count(e.source))
            d = e.source + (o.allSplits ? "" : " test");
        else if (contentCls->labelIndex(e.content) >= 0)
            d = e.source + (o.allSplits ? "" : " test") + ", zero shot, actions the training data has";
        else
            d = e.source + (o.allSplits ? "" : " test") + ", zero shot, actions the training data never shows";
        if (!domains.count(d))
            domainOrder.push_back(d);
        auto& list = domains[d];
        if (o.maxContents <= 0 || int(list.size()) < o.maxContents)
            list.push_back(int(i));
    }
    std::stable_sort(domainOrder.begin(), domainOrder.end(), [&](const std::string& a, const std::string& b) {
        return (a.find("zero shot") == std::string::npos) > (b.find("zero shot") == std::string::npos);
    });
    for (const auto& [d, list] : domains)
        report.contents[d] = int(list.size());

    std::vector<Setting> settings = {
        { "ours motion-based supervised", &*supervised, StyleSource::Kind::Reference, false, true },
        { "ours label-based supervised", &*supervised, StyleSource::Kind::Label, true, true },
        { "ours motion-based unsupervised", &*unsupervised, StyleSource::Kind::Reference, false, true },
        { "ours prior-based unsupervised", &*unsupervised, StyleSource::Kind::Prior, true, true },
    };
    if (withoutLatent) {
        settings.push_back(
            { "without latent motion-based supervised", &*withoutLatent, StyleSource::Kind::Reference, false, false });
        settings.push_back(
            { "without latent label-based supervised", &*withoutLatent, StyleSource::Kind::Label, true, false });
    }
    std::vector<std::string> rowNames = { "real", "identity" };
    for (const Setting& s : settings) {
        rowNames.push_back(s.name);
        if (s.uncleanedRow)
            rowNames.push_back(s.name + ", no clean-up");
    }
    std::map<std::string, int> rowIndex;
    for (std::size_t i = 0; i < rowNames.size(); ++i)
        rowIndex[rowNames[i]] = int(i);

    std::map<std::string, std::vector<RowValues>> values; // domain -> per row
    for (const std::string& d : domainOrder)
        values[d].resize(rowNames.size());
    int totalContents = 0;
    for (const auto& [d, list] : domains)
        totalContents += int(list.size());
    {
        std::string line = "evaluating " + std::to_string(settings.size()) + " settings on "
            + std::to_string(totalContents) + " test contents (";
        for (std::size_t i = 0; i < domainOrder.size(); ++i)
            line += (i ? "; " : "") + domainOrder[i] + ": " + std::to_string(domains[domainOrder[i]].size());
        line += "), " + std::to_string(partners.size()) + " style partners, " + std::to_string(o.repeats)
            + " repeats, crops of " + std::to_string(o.crop) + " frames";
        log(line);
    }

    // Repeats run on `workers` threads (one torch thread each); each repeat has its own seed and its
    // own slot, so that the figures do not depend on the scheduling.
    std::vector<std::map<std::string, std::vector<RowValues>>> perRepeat(std::size_t(o.repeats));
    auto runRepeat = [&](int repeat) -> Status {
        if (o.stop && o.stop->load())
            return makeError(Error::Kind::Usage, "evaluation interrupted");
        std::map<std::string, std::vector<RowValues>>& slot = perRepeat[std::size_t(repeat)];
        for (const std::string& d : domainOrder)
            slot[d].resize(rowNames.size());
        std::mt19937_64 rng(o.seed * 1000003ULL + std::uint64_t(repeat));
        for (const std::string& domain : domainOrder) {
            std::vector<RepeatTally> tally(rowNames.size());
            const std::vector<int>& list = domains.at(domain);
            for (std::size_t k = 0; k < list.size(); ++k) {
                const TestClip& source = clips[std::size_t(list[k])];
                const io::Clip content = randomCrop(source.clip, o.crop, rng);
                const io::Clip contentAgain = randomCrop(source.clip, o.crop, rng);
                // A partner of another style, and a second one of that style (the real-motion floor).
                int p = partners[std::uniform_int_distribution<std::size_t>(0, partners.size() - 1)(rng)];
                for (int tries = 0; tries < 64 && clips[std::size_t(p)].entry->style == source.entry->style; ++tries)
                    p = partners[std::uniform_int_distribution<std::size_t>(0, partners.size() - 1)(rng)];
                const std::string target = clips[std::size_t(p)].entry->style;
                std::vector<int> sameStyle;
                for (int q : partners)
                    if (clips[std::size_t(q)].entry->style == target)
                        sameStyle.push_back(q);
                const int p2 = sameStyle[std::uniform_int_distribution<std::size_t>(0, sameStyle.size() - 1)(rng)];
                const io::Clip partner = randomCrop(clips[std::size_t(p)].clip, o.crop, rng);
                const io::Clip partnerAgain = randomCrop(clips[std::size_t(p2)].clip, o.crop, rng);
                const unsigned long long seed = rng();
                const bool measureDiversity = k % std::size_t(o.diversityEvery) == 0;

                Result<PoseFeatures> cf = computeFeatures(content);
                Result<PoseFeatures> cf2 = computeFeatures(contentAgain);
                Result<PoseFeatures> pf = computeFeatures(partner);
                Result<PoseFeatures> pf2 = computeFeatures(partnerAgain);
                if (!cf || !cf2 || !pf || !pf2)
                    return makeError(Error::Kind::Model,
                        "cannot compute features of " + source.entry->name + " or its partner "
                            + clips[std::size_t(p)].entry->name);
                Result<double> contentSkating = footSkating(content);
                if (!contentSkating)
                    return contentSkating.error();
                const std::vector<Eigen::Matrix3d> contentRot = localRotations(cf->rows.data(), int(cf->rows.rows()));
                const int contentLabel = contentCls->labelIndex(source.entry->content);
                const int targetLabel = styleCls->labelIndex(target);

                // Every output of this content: feature rows (owned), its clip for foot skating, its row.
                struct Output {
                    int row;
                    std::vector<float> rows;
                    int count;
                    double skating;
                    bool hasTarget; // a prior draw has no target style
                };
                std::vector<Output> outputs;
                auto addOutput = [&](int row, std::vector<float> rows, int count, const io::Clip& clip,
                                     bool hasTarget = true) -> Status {
                    Result<double> fs = footSkating(clip);
                    if (!fs)
                        return fs.error();
                    outputs.push_back({ row, std::move(rows), count, *fs, hasTarget });
                    return Ok {};
                };
                const int contentRows = int(cf->rows.rows());
                if (Status st = addOutput(rowIndex.at("identity"),
                        std::vector<float>(cf->rows.data(), cf->rows.data() + cf->rows.size()), contentRows, content);
                    !st)
                    return st.error();

                for (const Setting& s : settings) {
                    StyleSource src;
                    if (s.kind == StyleSource::Kind::Reference)
                        src = StyleSource::fromReferences({ partner },
                            s.model->supervised() ? std::vector<std::string> { target } : std::vector<std::string> {});
                    else if (s.kind == StyleSource::Kind::Label)
                        src = StyleSource::fromLabel(target);
                    StylizeOptions so;
                    so.seed = seed;
                    so.keepRaw = true;
                    Result<std::vector<StylizedClip>> out = s.model->stylize(content, src, so);
                    if (!out)
                        return makeError(Error::Kind::Model,
                            s.name + " failed on " + source.entry->name + ": " + toDisplayString(out.error()));
                    StylizedClip& r = out->front();
                    const bool hasTarget = s.kind != StyleSource::Kind::Prior;
                    Result<PoseFeatures> cleaned = computeFeatures(r.clip);
                    if (!cleaned)
                        return cleaned.error();
                    if (Status st = addOutput(rowIndex.at(s.name),
                            std::vector<float>(cleaned->rows.data(), cleaned->rows.data() + cleaned->rows.size()),
                            int(cleaned->rows.rows()), r.clip, hasTarget);
                        !st)
                        return st.error();
                    if (s.uncleanedRow)
                        if (Status st = addOutput(rowIndex.at(s.name + ", no clean-up"), std::move(r.features),
                                r.featureRows, r.raw, hasTarget);
                            !st)
                            return st.error();
                    if (s.diverse && measureDiversity) {
                        StylizeOptions many = so;
                        many.samples = o.diversitySamples;
                        many.cleanup = false;
                        Result<std::vector<StylizedClip>> samples = s.model->stylize(content, src, many);
                        if (!samples)
                            return samples.error();
                        std::vector<const float*> ptrs;
                        std::vector<int> counts;
                        for (const StylizedClip& c : *samples) {
                            ptrs.push_back(c.features.data());
                            counts.push_back(c.featureRows);
                        }
                        Result<ClassifierOutput> emb = styleCls->classify(ptrs, counts);
                        if (!emb)
                            return emb.error();
                        std::mt19937_64 pairRng(seed ^ 0xd1ce);
                        const double d = diversity(emb->embeddings, o.diversityPairs, pairRng);
                        for (int row :
                            { rowIndex.at(s.name), s.uncleanedRow ? rowIndex.at(s.name + ", no clean-up") : -1 })
                            if (row >= 0) {
                                tally[std::size_t(row)].diversity += d;
                                ++tally[std::size_t(row)].diversityCount;
                            }
                    }
                }

                // Classify everything of this content at once: outputs, then content, content
                // again, partner, partner again.
                std::vector<const float*> ptrs;
                std::vector<int> counts;
                for (const Output& out : outputs) {
                    ptrs.push_back(out.rows.data());
                    counts.push_back(out.count);
                }
                for (const PoseFeatures* f : { &*cf, &*cf2, &*pf, &*pf2 }) {
                    ptrs.push_back(f->rows.data());
                    counts.push_back(int(f->rows.rows()));
                }
                Result<ClassifierOutput> sc = styleCls->classify(ptrs, counts);
                if (!sc)
                    return sc.error();
                Result<ClassifierOutput> cc = contentCls->classify(ptrs, counts);
                if (!cc)
                    return cc.error();
                const Eigen::Index n = Eigen::Index(outputs.size());
                const Eigen::VectorXf contentEmb = cc->embeddings.row(n).transpose();
                const Eigen::VectorXf contentAgainEmb = cc->embeddings.row(n + 1).transpose();
                const Eigen::VectorXf partnerEmb = sc->embeddings.row(n + 2).transpose();
                const Eigen::VectorXf partnerAgainEmb = sc->embeddings.row(n + 3).transpose();
                for (Eigen::Index i = 0; i < n; ++i) {
                    const Output& out = outputs[std::size_t(i)];
                    RepeatTally& t = tally[std::size_t(out.row)];
                    if (out.hasTarget) {
                        t.stylePredicted.push_back(sc->predicted[std::size_t(i)]);
                        t.styleKinematic.push_back(styleJudge ? styleJudge->classify(out.rows.data(), out.count) : -1);
                        t.styleTarget.push_back(targetLabel);
                        t.styleOut.push_back(sc->embeddings.row(i).transpose());
                        t.styleRef.push_back(partnerEmb);
                    }
                    t.contentPredicted.push_back(cc->predicted[std::size_t(i)]);
                    const int kinematicContent = contentJudge ? contentJudge->classify(out.rows.data(), out.count) : -1;
                    t.contentKinematic.push_back(kinematicContent);
                    t.contentTarget.push_back(contentLabel);
                    t.contentOut.push_back(cc->embeddings.row(i).transpose());
                    t.contentRef.push_back(contentEmb);
                    t.geodesic += meanGeodesic(localRotations(out.rows.data(), out.count), contentRot);
                    ++t.geodesicCount;
                    t.skating += out.skating;
                    ++t.skatingCount;
                }
                // Real motions: the partners as outputs (style), the contents as themselves (content).
                RepeatTally& real = tally[std::size_t(rowIndex.at("real"))];
                real.stylePredicted.push_back(sc->predicted[std::size_t(n + 2)]);
                real.styleKinematic.push_back(
                    styleJudge ? styleJudge->classify(pf->rows.data(), int(pf->rows.rows())) : -1);
                real.styleTarget.push_back(targetLabel);
                real.styleOut.push_back(partnerEmb);
                real.styleRef.push_back(partnerAgainEmb);
                real.contentPredicted.push_back(cc->predicted[std::size_t(n)]);
                real.contentKinematic.push_back(
                    contentJudge ? contentJudge->classify(cf->rows.data(), int(cf->rows.rows())) : -1);
                real.contentTarget.push_back(contentLabel);
                real.contentOut.push_back(contentEmb);
                real.contentRef.push_back(contentAgainEmb);
                real.skating += *contentSkating;
                ++real.skatingCount;
            }
            for (std::size_t r = 0; r < rowNames.size(); ++r)
                closeRepeat(tally[r], contentCls->labels(), slot[domain][r]);
        }
        return Ok {};
    };
    std::atomic<int> next { 0 };
    int finished = 0;
    std::mutex mutex;
    std::optional<Error> failure;
    auto worker = [&] {
        for (;;) {
            const int repeat = next++;
            if (repeat >= o.repeats)
                return;
            {
                const std::lock_guard<std::mutex> lock(mutex);
                if (failure)
                    return;
            }
            Status st = runRepeat(repeat);
            const std::lock_guard<std::mutex> lock(mutex);
            if (!st) {
                if (!failure)
                    failure = st.error();
                return;
            }
            ++finished;
            const double done = elapsed();
            const double left = done / finished * (o.repeats - finished);
            log("repeat " + std::to_string(finished) + "/" + std::to_string(o.repeats) + " done, elapsed "
                + formatDuration(done) + ", about " + formatDuration(left) + " left");
        }
    };
    {
        std::vector<std::thread> pool;
        for (int w = 1; w < std::min(std::max(1, o.workers), o.repeats); ++w)
            pool.emplace_back(worker);
        worker();
        for (std::thread& t : pool)
            t.join();
    }
    if (failure)
        return *failure;
    for (const auto& one : perRepeat)
        for (const auto& [domain, rows] : one)
            for (std::size_t r = 0; r < rows.size(); ++r)
                for (const auto& [key, v] : rows[r].values)
                    values[domain][r].values[key].insert(values[domain][r].values[key].end(), v.begin(), v.end());

    for (const std::string& domain : domainOrder)
        for (std::size_t r = 0; r < rowNames.size(); ++r) {
            EvaluationRow row;
            row.name = rowNames[r];
            row.domain = domain;
            for (const char* key : kMetricKeys) {
                const auto it = values[domain][r].values.find(key);
                if (it != values[domain][r].values.end() && !it->second.empty())
                    row.metrics[key] = meanCi95(it->second);
                else
                    row.metrics[key] = std::nullopt;
            }
            for (const std::string& action : contentCls->labels())
                for (const char* key : kPerActionKeys) {
                    const auto it = values[domain][r].values.find(perActionKey(key, action));
                    if (it != values[domain][r].values.end() && !it->second.empty())
                        row.perAction[action][key] = meanCi95(it->second);
                }
            report.rows.push_back(std::move(row));
        }
    report.seconds = elapsed();
    return report;
}

} // namespace ms::model
