// The style and content classifiers: the network, its training loop and inference.

#include "model/classifier.h"

#include "model/distributed_impl.h"
#include "model/networks_impl.h"
#include "model/stylizer.h"
#include "model/training_impl.h"
#include "model/training_loop.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <sstream>

namespace ms::model {

namespace F = torch::nn::functional;
using namespace detail;

const char* toString(ClassifierTarget t)
{
    return t == ClassifierTarget::Style ? "style" : "content";
}

const std::string& classifierLabel(const ClipEntry& entry, ClassifierTarget t)
{
    return t == ClassifierTarget::Style ? entry.style : entry.content;
}

std::string mirroredLabel(const std::string& label, const std::vector<std::string>& labels)
{
    std::string swapped;
    for (std::size_t i = 0; i < label.size();) {
        if (label.compare(i, 4, "left") == 0) {
            swapped += "right";
            i += 4;
        } else if (label.compare(i, 5, "right") == 0) {
            swapped += "left";
            i += 5;
        } else {
            swapped += label[i++];
        }
    }
    return std::find(labels.begin(), labels.end(), swapped) != labels.end() ? swapped : label;
}

namespace {

constexpr const char* kKind = "classifier";

int embeddingOf(const ClassifierSizes& s, ClassifierTarget t)
{
    return s.embedding > 0 ? s.embedding : (t == ClassifierTarget::Style ? 512 : 256);
}

struct ClassifierForward {
    torch::Tensor embedding, logits; // (B, E) unit length, (B, classes)
};

class ClassifierNetImpl : public torch::nn::Module
{
public:
    ClassifierNetImpl(const std::vector<int>& widths, int embedding, int classes, double dropout)
    {
        int in = kAeChannels;
        for (std::size_t i = 0; i < widths.size(); ++i) {
            convs.push_back(register_module("k" + std::to_string(i + 1), conv(in, widths[i], 3, 2)));
            in = widths[i];
        }
        dense = register_module("dense", torch::nn::Linear(in, embedding));
        fc = register_module("fc", torch::nn::Linear(torch::nn::LinearOptions(embedding, classes).bias(false)));
        m_dropout = dropout;
    }

    // x: (B, 256, T), T >= 16, normalised -> embedding and logits.
    ClassifierForward forward(const torch::Tensor& x)
    {
        torch::Tensor h = x;
        for (auto& c : convs)
            h = shardedDropout(lrelu(c(reflect1(h))), m_dropout, is_training());
        ClassifierForward out;
        out.embedding = F::normalize(dense(h.mean(2)), F::NormalizeFuncOptions().p(2).dim(1));
        out.logits = fc(out.embedding);
        return out;
    }

    std::vector<torch::nn::Conv1d> convs;
    torch::nn::Linear dense { nullptr }, fc { nullptr };
    double m_dropout = 0;
};
TORCH_MODULE(ClassifierNet);

// The network with its normalisation and labels.
struct ClassifierNets {
    ClassifierTarget target = ClassifierTarget::Style;
    ClassifierSizes sizes; // embedding resolved
    std::vector<std::string> labels;
    ClassifierNet net { nullptr };
    torch::Tensor mean, std; // (260)

    ClassifierNets(ClassifierTarget t, const ClassifierSizes& s, std::vector<std::string> l, double dropout = 0.2)
        : target(t)
        , sizes(s)
        , labels(std::move(l))
    {
        sizes.embedding = embeddingOf(s, t);
        net = ClassifierNet(sizes.widths, sizes.embedding, int(labels.size()), dropout);
        xavierInit(*net);
        mean = torch::zeros({ kFeatureDim });
        std = torch::ones({ kFeatureDim });
    }

    std::vector<std::pair<std::string, torch::Tensor>> namedParameters() const
    {
        std::vector<std::pair<std::string, torch::Tensor>> out;
        for (const auto& p : net->named_parameters())
            out.emplace_back("cls." + p.key(), p.value());
        return out;
    }
    long long parameterCount() const
    {
        long long n = 0;
        for (const auto& p : namedParameters())
            n += p.second.numel();
        return n;
    }
    // (B, 260, T) normalised -> network input.
    ClassifierForward forward(const torch::Tensor& x) { return net->forward(aeInput(x)); }
};

std::string joinWidths(const std::vector<int>& w)
{
    std::string s;
    for (std::size_t i = 0; i < w.size(); ++i)
        s += (i ? " " : "") + std::to_string(w[i]);
    return s;
}

void writeClassifier(const ClassifierNets& n, ModelFile& file, bool storeHalf)
{
    file.header["net.kind"] = kKind;
    file.header["classifier.target"] = toString(n.target);
    file.header["classifier.widths"] = joinWidths(n.sizes.widths);
    file.header["classifier.embedding"] = std::to_string(n.sizes.embedding);
    file.header["classifier.classes"] = std::to_string(n.labels.size());
    file.header["classifier.input"] = "features [0, 256), own normalisation";
    file.header["net.parameters"] = std::to_string(n.parameterCount());
    if (n.target == ClassifierTarget::Style) {
        file.styleLabels = n.labels;
        file.contentLabels.clear();
    } else {
        file.contentLabels = n.labels;
        file.styleLabels.clear();
    }
    file.tensors.clear();
    file.tensors.push_back(toNamedTensor("norm.mean", n.mean, false));
    file.tensors.push_back(toNamedTensor("norm.std", n.std, false));
    for (const auto& [name, t] : n.namedParameters())
        file.tensors.push_back(toNamedTensor(name, t, storeHalf));
}

Result<std::unique_ptr<ClassifierNets>> readClassifier(const ModelFile& file)
{
    const std::string kind = file.get("net.kind");
    if (kind != kKind)
        return makeError(Error::Kind::Model,
            "this is " + (kind.empty() ? std::string("no known model") : "a '" + kind + "' model")
                + ", not a classifier");
    const std::string target = file.get("classifier.target");
    if (target != "style" && target != "content")
        return makeError(Error::Kind::Model, "the classifier names no target ('" + target + "')");
    const ClassifierTarget t = target == "style" ? ClassifierTarget::Style : ClassifierTarget::Content;
    ClassifierSizes s;
    s.widths.clear();
    {
        std::istringstream in(file.get("classifier.widths"));
        int w = 0;
        while (in >> w)
            s.widths.push_back(w);
    }
    s.embedding = file.getInt("classifier.embedding");
    if (s.widths.empty() || s.embedding <= 0)
        return makeError(Error::Kind::Model, "the classifier's sizes are missing from the model file");
    std::vector<std::string> labels = t == ClassifierTarget::Style ? file.styleLabels : file.contentLabels;
    if (labels.size() < 2)
        return makeError(Error::Kind::Model, "the classifier's model file lists fewer than two labels");
    auto n = std::make_unique<ClassifierNets>(t, s, std::move(labels));
    torch::NoGradGuard guard;
    for (const char* name : { "norm.mean", "norm.std" })
        if (Status st = copyTensor(file, name, std::string(name) == "norm.mean" ? n->mean : n->std); !st)
            return st.error();
    for (auto& [name, p] : n->namedParameters()) {
        torch::Tensor dst = p;
        if (Status st = copyTensor(file, name, dst); !st)
            return st.error();
    }
    n->net->train(false);
    return n;
}

// Whole-batch statistics of one forward pass.
struct BatchScore {
    torch::Tensor loss; // mean cross entropy
    int correct = 0;
};

BatchScore score(ClassifierNets& n, const torch::Tensor& x, const torch::Tensor& y, bool bf16)
{
    const AutocastScope autocast(bf16);
    const torch::Tensor logits = n.forward(x).logits.to(torch::kFloat32);
    BatchScore s;
    s.loss = F::cross_entropy(logits, y);
    s.correct = int(logits.argmax(1).eq(y).sum().item<std::int64_t>());
    return s;
}

} // namespace

// --- Training -------------------------------------------------------------------------------------

Result<ClassifierTrainReport> trainClassifier(
    const TrainingSet& data, const ClassifierTrainOptions& o, const LogFn& log)
{
    try {
        at::set_num_threads(std::max(1, o.threads));
        const char* what = toString(o.target);
        if (o.out.empty())
            return makeError(Error::Kind::Usage, "no output model path");
        if (data.train.empty())
            return makeError(Error::Kind::Usage, "no training clips");
        if (o.batch < 1)
            return makeError(Error::Kind::Usage, "the batch must hold at least one clip");
        if (o.minWindow < kMinClassifierRows || o.minWindow % 8 != 0 || o.maxWindow % 8 != 0
            || o.maxWindow < o.minWindow)
            return makeError(Error::Kind::Usage,
                "the classifier's crop lengths must be multiples of 8, at least 16, the shortest first");
        if (o.sizes.widths.empty())
            return makeError(Error::Kind::Usage, "the classifier needs at least one convolution");
        ProcessGroup* const group = o.group.get();
        const Result<RankShare> share = shareBatch(o.batch, group, false, "the batch");
        if (!share)
            return share.error();

        // Labels: the data set's (sorted names) or those of the clips; every clip must carry one.
        std::vector<std::string> labels = o.target == ClassifierTarget::Style ? data.styleLabels : data.contentLabels;
        if (labels.empty()) {
            std::map<std::string, int> seen;
            for (const auto* set : { &data.train, &data.val })
                for (const FeatureClip& f : *set)
                    if (!classifierLabel(*f.entry, o.target).empty())
                        seen[classifierLabel(*f.entry, o.target)] = 0;
            for (const auto& kv : seen)
                labels.push_back(kv.first);
        }
        std::map<std::string, int> labelIndex;
        for (std::size_t i = 0; i < labels.size(); ++i)
            labelIndex[labels[i]] = int(i);
        for (const auto* set : { &data.train, &data.val })
            for (const FeatureClip& f : *set) {
                const std::string& l = classifierLabel(*f.entry, o.target);
                if (l.empty())
                    return makeError(Error::Kind::Usage,
                        f.entry->name + " has no " + what + " label: the " + what
                            + " classifier needs one on every clip (Bandai-Namco JSON labels or a manifest column)",
                        f.entry->file);
                if (!labelIndex.count(l))
                    return makeError(Error::Kind::Usage,
                        f.entry->name + " has the " + what + " label '" + l + "', which is not among the labels",
                        f.entry->file);
            }
        if (labels.size() < 2)
            return makeError(Error::Kind::Usage,
                std::string("the ") + what + " classifier needs clips of at least two " + what + " labels");

        Normalisation norm = data.norm;
        if (norm.mean.size() != std::size_t(kFeatureDim) || norm.std.size() != std::size_t(kFeatureDim)) {
            std::vector<const FeatureClip*> stat;
            for (const FeatureClip& f : data.train)
                stat.push_back(&f);
            norm = computeNormalisation(stat);
        }

        torch::manual_seed(o.seed);
        ClassifierNets n(o.target, o.sizes, labels, o.dropout);
        n.mean = torch::from_blob(norm.mean.data(), { kFeatureDim }, torch::kFloat32).clone();
        n.std = torch::from_blob(norm.std.data(), { kFeatureDim }, torch::kFloat32).clone();
        std::vector<torch::Tensor> params;
        for (auto& p : n.namedParameters())
            params.push_back(p.second);
        torch::optim::Adam opt(params, torch::optim::AdamOptions(o.learningRate));
        LoopSettings settings = settingsOf(o, *share);
        settings.bestKeys = { "train.best_val", "train.best_val_accuracy" };
        TrainingLoop loop(settings, opt, params, log);

        ClassifierTrainReport report;
        report.parameters = n.parameterCount();
        const Status started = loop.start([&](const ModelFile& last) -> Status {
            const std::filesystem::path lastPath = o.out.string() + ".last.msm";
            Result<std::unique_ptr<ClassifierNets>> restored = readClassifier(last);
            if (!restored) {
                Error e = restored.error();
                e.file = lastPath;
                return e;
            }
            const ClassifierNets& r = **restored;
            if (r.target != n.target || r.labels != n.labels || r.parameterCount() != n.parameterCount())
                return makeError(Error::Kind::Usage,
                    "the checkpoint is a different classifier (target, labels or sizes differ)", lastPath);
            copyParameters(n.namedParameters(), r.namedParameters());
            torch::NoGradGuard guard;
            n.mean.copy_(r.mean);
            n.std.copy_(r.std);
            norm.mean.assign(n.mean.data_ptr<float>(), n.mean.data_ptr<float>() + kFeatureDim);
            norm.std.assign(n.std.data_ptr<float>(), n.std.data_ptr<float>() + kFeatureDim);
            return Ok {};
        });
        if (!started)
            return started.error();

        const std::vector<NormClip> trainClips = normalise(data.train, norm);
        const std::vector<NormClip> valClips = normalise(data.val, norm);
        std::vector<int> trainLabel, valLabel;
        std::map<std::string, std::string> swaps; // mirrored copies of lateral actions change label
        auto labelOf = [&](const FeatureClip& f) {
            const std::string& l = classifierLabel(*f.entry, o.target);
            if (!f.mirrored)
                return labelIndex.at(l);
            const std::string m = mirroredLabel(l, labels);
            if (m != l)
                swaps[l] = m;
            return labelIndex.at(m);
        };
        for (const FeatureClip& f : data.train)
            trainLabel.push_back(labelOf(f));
        for (const FeatureClip& f : data.val)
            valLabel.push_back(labelOf(f));
        if (!swaps.empty()) {
            std::string list;
            for (const auto& [from, to] : swaps)
                list += (list.empty() ? "" : ", ") + from + " -> " + to;
            log("mirrored copies are labelled with left and right swapped: " + list);
        }

        // Crop lengths and, per length, the training clips long enough for it.
        std::vector<std::pair<int, std::vector<int>>> pools;
        for (int L = o.minWindow; L <= o.maxWindow; L += 8) {
            std::vector<int> clips;
            for (std::size_t i = 0; i < trainClips.size(); ++i)
                if (trainClips[i].rows >= L)
                    clips.push_back(int(i));
            if (!clips.empty())
                pools.emplace_back(L, std::move(clips));
        }
        if (pools.empty())
            return makeError(
                Error::Kind::Usage, "no training clip has " + std::to_string(o.minWindow) + " feature rows");

        // Validation: each clip once, its centre min(rows, maxWindow) rounded down to a multiple of 8,
        // batched by length.
        struct ValBatch {
            int T = 0;
            std::vector<std::pair<int, int>> crops;
            std::vector<std::int64_t> labels;
        };
        std::vector<ValBatch> valBatches;
        int valCount = 0;
        {
            std::map<int, ValBatch> byT;
            for (std::size_t i = 0; i < valClips.size(); ++i) {
                const int T = std::min(valClips[i].rows, o.maxWindow) / 8 * 8;
                if (T < kMinClassifierRows)
                    continue;
                ValBatch& b = byT[T];
                b.T = T;
                b.crops.emplace_back(int(i), (valClips[i].rows - T) / 2);
                b.labels.push_back(valLabel[i]);
                ++valCount;
            }
            for (auto& [T, b] : byT)
                for (std::size_t k = 0; k < b.crops.size(); k += 64) {
                    ValBatch part;
                    part.T = T;
                    const std::size_t e = std::min(b.crops.size(), k + 64);
                    part.crops.assign(b.crops.begin() + std::ptrdiff_t(k), b.crops.begin() + std::ptrdiff_t(e));
                    part.labels.assign(b.labels.begin() + std::ptrdiff_t(k), b.labels.begin() + std::ptrdiff_t(e));
                    valBatches.push_back(std::move(part));
                }
        }

        std::string labelList;
        for (std::size_t i = 0; i < labels.size(); ++i)
            labelList += (i ? ", " : "") + labels[i];
        log(std::string("training the ") + what + " classifier: " + std::to_string(labels.size()) + " classes ("
            + labelList + "), " + std::to_string(report.parameters) + " parameters, "
            + std::to_string(trainClips.size()) + " training clips (mirrors included), " + std::to_string(valCount)
            + " validation clips, crops " + std::to_string(o.minWindow) + "-" + std::to_string(o.maxWindow)
            + " rows, batch " + std::to_string(o.batch) + ", lr " + std::to_string(o.learningRate) + ", threads "
            + std::to_string(at::get_num_threads()) + (o.bf16 ? ", bf16 autocast" : ", fp32")
            + (group ? ", " + std::to_string(share->world) + " ranks of " + std::to_string(share->end - share->begin)
                        + " items"
                     : ""));

        ModelParts parts;
        parts.stepNames = { "loss", "accuracy" };
        torch::Tensor batch, batchLabels; // this rank's slice of the step's batch
        parts.nextBatch = [&](std::mt19937_64& rng) {
            const auto& [T, pool] = pools[std::uniform_int_distribution<std::size_t>(0, pools.size() - 1)(rng)];
            std::vector<std::pair<int, int>> crops;
            std::vector<std::int64_t> y;
            for (int b = 0; b < o.batch; ++b) {
                const int clip = pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)];
                crops.emplace_back(
                    clip, std::uniform_int_distribution<int>(0, trainClips[std::size_t(clip)].rows - T)(rng));
                y.push_back(trainLabel[std::size_t(clip)]);
            }
            crops = std::vector<std::pair<int, int>>(crops.begin() + share->begin, crops.begin() + share->end);
            y = std::vector<std::int64_t>(y.begin() + share->begin, y.begin() + share->end);
            batch = makeBatch(trainClips, crops, T);
            batchLabels = torch::tensor(y);
        };
        parts.forward = [&](std::mt19937_64&) -> StepLoss {
            const BatchScore s = score(n, batch, batchLabels, o.bf16);
            return { s.loss, { s.loss.item<double>(), double(s.correct) / double(batchLabels.size(0)) } };
        };
        parts.clipGradients = [&] { torch::nn::utils::clip_grad_norm_(params, o.gradClip); };
        parts.validationBatches = valBatches.size();
        parts.validationSums = 2; // loss sum, correct
        parts.scoreValidationBatch = [&](std::size_t i) -> std::vector<double> {
            const ValBatch& b = valBatches[i];
            const BatchScore s = score(n, makeBatch(valClips, b.crops, b.T), torch::tensor(b.labels), false);
            return { s.loss.item<double>() * double(b.crops.size()), double(s.correct) };
        };
        parts.validationValues = [&](const std::vector<double>& sums) -> std::vector<double> {
            return { sums[0] / valCount, sums[1] / valCount };
        };
        parts.validationNames = { "loss", "accuracy" };
        parts.setTraining = [&](bool on) { n.net->train(on); };
        parts.record = [&](ModelFile& f, bool storeHalf) {
            f.skeleton = data.skeleton;
            writeClassifier(n, f, storeHalf);
            recordTrainingSet(f, data);
            f.header["train.clips_val"] = std::to_string(valCount); // those long enough to classify
            f.header["train.windows"] = std::to_string(o.minWindow) + "-" + std::to_string(o.maxWindow);
            f.header["train.dropout"] = std::to_string(o.dropout);
        };

        Result<LoopReport> r = loop.run(parts);
        if (!r)
            return r.error();
        fillReport(report, *r);
        report.bestValAccuracy = r->best[1];
        return report;
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("classifier training failed: ") + e.what());
    }
}

// --- Inference ------------------------------------------------------------------------------------

struct MotionClassifier::Impl {
    std::unique_ptr<ClassifierNets> nets;
    ModelFile file; // without weights
    std::map<std::string, int> index;

    void finish()
    {
        nets->net->train(false);
        for (std::size_t i = 0; i < nets->labels.size(); ++i)
            index[nets->labels[i]] = int(i);
    }
};

MotionClassifier::MotionClassifier(std::unique_ptr<Impl> impl)
    : m_impl(std::move(impl))
{ }
MotionClassifier::MotionClassifier(MotionClassifier&&) noexcept = default;
MotionClassifier& MotionClassifier::operator=(MotionClassifier&&) noexcept = default;
MotionClassifier::~MotionClassifier() = default;

Result<MotionClassifier> MotionClassifier::load(const std::filesystem::path& path, int threads)
{
    Result<ModelFile> file = loadModelFile(path);
    if (!file)
        return file.error();
    try {
        if (threads > 0)
            at::set_num_threads(threads);
        Result<std::unique_ptr<ClassifierNets>> nets = readClassifier(*file);
        if (!nets) {
            Error e = nets.error();
            e.file = path;
            return e;
        }
        auto impl = std::make_unique<Impl>();
        impl->nets = std::move(*nets);
        impl->file = std::move(*file);
        impl->file.tensors.clear();
        impl->finish();
        return MotionClassifier(std::move(impl));
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("cannot build the classifier: ") + e.what(), path);
    }
}

Result<MotionClassifier> MotionClassifier::loadShipped(
    ClassifierTarget t, int threads, const std::filesystem::path& folder)
{
    const std::filesystem::path dir = folder.empty() ? modelDirectory() : folder;
    const std::filesystem::path path
        = dir / (t == ClassifierTarget::Style ? kStyleClassifierFile : kContentClassifierFile);
    Result<MotionClassifier> c = load(path, threads);
    if (c && c->target() != t)
        return makeError(Error::Kind::Model,
            std::string("this is a ") + toString(c->target()) + " classifier, not a " + toString(t) + " one", path);
    return c;
}

MotionClassifier MotionClassifier::create(
    ClassifierTarget t, const std::vector<std::string>& labels, const ClassifierSizes& sizes, unsigned long long seed)
{
    torch::manual_seed(seed);
    auto impl = std::make_unique<Impl>();
    impl->nets = std::make_unique<ClassifierNets>(t, sizes, labels);
    writeClassifier(*impl->nets, impl->file, false);
    impl->file.tensors.clear();
    impl->finish();
    return MotionClassifier(std::move(impl));
}

ClassifierTarget MotionClassifier::target() const
{
    return m_impl->nets->target;
}
const std::vector<std::string>& MotionClassifier::labels() const
{
    return m_impl->nets->labels;
}
int MotionClassifier::embeddingSize() const
{
    return m_impl->nets->sizes.embedding;
}
long long MotionClassifier::parameterCount() const
{
    return m_impl->nets->parameterCount();
}
const ModelFile& MotionClassifier::file() const
{
    return m_impl->file;
}
int MotionClassifier::labelIndex(const std::string& name) const
{
    auto it = m_impl->index.find(name);
    return it == m_impl->index.end() ? -1 : it->second;
}

ModelFile MotionClassifier::toFile(bool storeHalf) const
{
    ModelFile f = m_impl->file;
    writeClassifier(*m_impl->nets, f, storeHalf);
    return f;
}

Result<ClassifierOutput> MotionClassifier::classify(
    const std::vector<const float*>& clips, const std::vector<int>& rowCounts) const
{
    if (clips.size() != rowCounts.size())
        return makeError(Error::Kind::Usage,
            "classify got " + std::to_string(clips.size()) + " clips but " + std::to_string(rowCounts.size())
                + " row counts");
    for (std::size_t i = 0; i < clips.size(); ++i)
        if (rowCounts[i] < kMinClassifierRows || !clips[i])
            return makeError(Error::Kind::Usage,
                "clip " + std::to_string(i) + " has " + std::to_string(rowCounts[i])
                    + " feature rows; the classifier needs at least " + std::to_string(kMinClassifierRows));
    ClassifierNets& n = *m_impl->nets;
    const int N = int(clips.size());
    const int E = n.sizes.embedding, K = int(n.labels.size());
    ClassifierOutput out;
    out.predicted.assign(std::size_t(N), -1);
    out.probabilities.setZero(N, K);
    out.embeddings.setZero(N, E);
    try {
        c10::InferenceMode guard;
        std::map<int, std::vector<int>> byLength;
        for (int i = 0; i < N; ++i)
            byLength[rowCounts[std::size_t(i)]].push_back(i);
        for (const auto& [T, members] : byLength) {
            // Batches of about 16k rows at most, so that long clips do not take much memory.
            const std::size_t per = std::size_t(std::max(1, std::min(64, 16384 / T)));
            for (std::size_t k = 0; k < members.size(); k += per) {
                const std::size_t e = std::min(members.size(), k + per);
                const std::int64_t B = std::int64_t(e - k);
                torch::Tensor x = torch::empty({ B, T, kFeatureDim }, torch::kFloat32);
                for (std::size_t b = k; b < e; ++b)
                    std::memcpy(x.data_ptr<float>() + (b - k) * std::size_t(T) * kFeatureDim,
                        clips[std::size_t(members[b])], std::size_t(T) * kFeatureDim * sizeof(float));
                x = ((x - n.mean) / n.std).transpose(1, 2).contiguous();
                const ClassifierForward f = n.forward(x);
                const torch::Tensor p = torch::softmax(f.logits, 1).contiguous();
                const torch::Tensor emb = f.embedding.contiguous();
                const torch::Tensor arg = f.logits.argmax(1).contiguous();
                for (std::int64_t b = 0; b < B; ++b) {
                    const int i = members[k + std::size_t(b)];
                    out.predicted[std::size_t(i)] = int(arg[b].item<std::int64_t>());
                    for (int c = 0; c < K; ++c)
                        out.probabilities(i, c) = p.data_ptr<float>()[b * K + c];
                    for (int d = 0; d < E; ++d)
                        out.embeddings(i, d) = emb.data_ptr<float>()[b * E + d];
                }
            }
        }
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("the classifier failed: ") + e.what());
    }
    return out;
}

Result<ClassifierAccuracy> measureAccuracy(
    const MotionClassifier& classifier, const std::vector<const FeatureClip*>& clips, int crop, unsigned long long seed)
{
    std::mt19937_64 rng(seed);
    ClassifierAccuracy a;
    std::vector<const float*> rows;
    std::vector<int> counts, truth;
    for (const FeatureClip* f : clips) {
        if (f->rows < kMinClassifierRows)
            continue;
        const std::string l = f->mirrored
            ? mirroredLabel(classifierLabel(*f->entry, classifier.target()), classifier.labels())
            : classifierLabel(*f->entry, classifier.target());
        const int k = classifier.labelIndex(l);
        if (l.empty())
            return makeError(Error::Kind::Usage, f->entry->name + " has no " + toString(classifier.target()) + " label",
                f->entry->file);
        if (k < 0)
            return makeError(Error::Kind::Usage,
                f->entry->name + ": the " + toString(classifier.target()) + " classifier does not know the label '" + l
                    + "'",
                f->entry->file);
        int T = f->rows, first = 0;
        if (crop > 0 && T > crop) {
            first = std::uniform_int_distribution<int>(0, T - crop)(rng);
            T = crop;
            ++a.cropped;
        }
        rows.push_back(f->data.data() + std::size_t(first) * kFeatureDim);
        counts.push_back(T);
        truth.push_back(k);
    }
    const std::size_t K = classifier.labels().size();
    a.confusion.assign(K, std::vector<int>(K, 0));
    if (rows.empty())
        return a;
    Result<ClassifierOutput> out = classifier.classify(rows, counts);
    if (!out)
        return out.error();
    for (std::size_t i = 0; i < truth.size(); ++i) {
        ++a.confusion[std::size_t(truth[i])][std::size_t(out->predicted[i])];
        a.correct += out->predicted[i] == truth[i];
    }
    a.clips = int(truth.size());
    a.accuracy = double(a.correct) / a.clips;
    return a;
}

} // namespace ms::model
