// Training loops of the autoencoder (AE / VAE) and the global motion regressor.

#include "model/distributed_impl.h"
#include "model/networks_impl.h"
#include "model/training_impl.h"
#include "model/training_loop.h"

#include <ATen/autocast_mode.h>

#include <cmath>
#include <random>

namespace ms::model {

using namespace detail;

namespace {

struct Pool {
    int window = 0;
    std::vector<int> clips; // indices into the normalised clip list
    std::vector<double> cumulative; // cumulative crop counts (rows - window + 1)
};

struct Losses {
    torch::Tensor total, rec, reg;
};

Losses computeLoss(
    Networks& n, const torch::Tensor& batch, const TrainOptions& o, bool training, bool bf16, std::mt19937_64* rng)
{
    Losses l;
    const AutocastScope autocast(bf16);
    if (n.kind == NetKind::Gmr) {
        torch::Tensor x = gmrInput(batch);
        if (training && rng && std::uniform_real_distribution<double>(0, 1)(*rng) < o.noiseProb) {
            const double scale = o.noiseScale * std::uniform_real_distribution<double>(0, 1)(*rng);
            x = x + shardedRandnLike(x) * scale;
        }
        torch::Tensor v = n.regressor->forward(x).to(torch::kFloat32);
        l.rec = sl1(v, batch.slice(1, 1, 3));
        l.reg = torch::zeros({});
        l.total = l.rec;
    } else {
        EncoderOut e = n.encoder->forward(aeInput(batch), training);
        torch::Tensor y = n.decoder->forward(e.z).to(torch::kFloat32);
        l.rec = sl1(y, batch);
        if (n.kind == NetKind::Vae) {
            torch::Tensor mu = e.mu.to(torch::kFloat32), lv = e.logvar.to(torch::kFloat32);
            l.reg = o.lambdaKld * (-0.5 * torch::mean(1 + lv - mu.pow(2) - lv.exp()));
        } else {
            torch::Tensor z = e.z.to(torch::kFloat32);
            l.reg = o.lambdaSparsity * z.abs().mean()
                + o.lambdaSmooth * sl1(z.slice(2, 1, z.size(2)), z.slice(2, 0, z.size(2) - 1));
        }
        l.total = l.rec + l.reg;
    }
    return l;
}

} // namespace

Result<TrainReport> train(const TrainingSet& data, const TrainOptions& o, const LogFn& log)
{
    try {
        at::set_num_threads(std::max(1, o.threads));
        if (data.train.empty())
            return makeError(Error::Kind::Usage, "no training clips");
        if (o.out.empty())
            return makeError(Error::Kind::Usage, "no output model path");
        if (o.windows.empty() || o.windows.size() != o.windowWeights.size())
            return makeError(Error::Kind::Usage, "window lengths and weights do not match");
        for (int w : o.windows)
            if (w < 8 || w % 4 != 0)
                return makeError(Error::Kind::Usage, "window lengths must be multiples of 4 and at least 8");
        ProcessGroup* const group = o.group.get();
        const Result<RankShare> share = shareBatch(o.batch, group, false, "the batch");
        if (!share)
            return share.error();

        torch::manual_seed(o.seed);
        Networks n(o.kind, o.sizes);
        n.mean = torch::from_blob(const_cast<float*>(data.norm.mean.data()), { kFeatureDim }, torch::kFloat32).clone();
        n.std = torch::from_blob(const_cast<float*>(data.norm.std.data()), { kFeatureDim }, torch::kFloat32).clone();
        const double lr = o.learningRate > 0 ? o.learningRate : (o.kind == NetKind::Gmr ? 2e-4 : 1e-4);
        torch::optim::Adam opt(n.parameters(), torch::optim::AdamOptions(lr));
        LoopSettings settings = settingsOf(o, *share);
        settings.learningRate = lr;
        TrainingLoop loop(settings, opt, n.parameters(), log);

        TrainReport report;
        report.parameters = n.parameterCount();
        const Status started = loop.start([&](const ModelFile& last) -> Status {
            if (last.get("net.kind") != toString(o.kind))
                return makeError(Error::Kind::Usage,
                    "the checkpoint is a '" + last.get("net.kind") + "' model, not '" + toString(o.kind) + "'",
                    o.out.string() + ".last.msm");
            Result<std::unique_ptr<Networks>> restored = readNetworks(last);
            if (!restored)
                return restored.error();
            copyParameters(n.namedParameters(), (*restored)->namedParameters());
            torch::NoGradGuard guard;
            n.mean.copy_((*restored)->mean);
            n.std.copy_((*restored)->std);
            return Ok {};
        });
        if (!started)
            return started.error();

        const std::vector<NormClip> trainClips = normalise(data.train, data.norm);
        const std::vector<NormClip> valClips = normalise(data.val, data.norm);
        std::vector<Pool> pools;
        for (int w : o.windows) {
            Pool p;
            p.window = w;
            double acc = 0;
            for (std::size_t i = 0; i < trainClips.size(); ++i)
                if (trainClips[i].rows >= w) {
                    p.clips.push_back(int(i));
                    acc += trainClips[i].rows - w + 1;
                    p.cumulative.push_back(acc);
                }
            if (p.clips.empty())
                return makeError(Error::Kind::Usage, "no training clip has " + std::to_string(w) + " feature rows");
            pools.push_back(std::move(p));
        }
        // Validation windows: consecutive non-overlapping windows of the longest length that fits.
        std::vector<std::pair<int, std::vector<std::pair<int, int>>>> valBatches; // (T, crops)
        {
            std::vector<int> lengths = o.windows;
            std::sort(lengths.rbegin(), lengths.rend());
            std::map<int, std::vector<std::pair<int, int>>> byT;
            for (std::size_t i = 0; i < valClips.size(); ++i) {
                for (int w : lengths) {
                    if (valClips[i].rows < w)
                        continue;
                    for (int s = 0; s + w <= valClips[i].rows; s += w)
                        byT[w].emplace_back(int(i), s);
                    break;
                }
            }
            for (auto& [T, crops] : byT)
                for (std::size_t b = 0; b < crops.size(); b += 64)
                    valBatches.emplace_back(T,
                        std::vector<std::pair<int, int>>(crops.begin() + std::ptrdiff_t(b),
                            crops.begin() + std::ptrdiff_t(std::min(crops.size(), b + 64))));
        }
        std::size_t valWindows = 0;
        for (auto& b : valBatches)
            valWindows += b.second.size();
        log(std::string("training ") + toString(o.kind) + ": " + std::to_string(report.parameters) + " parameters, "
            + std::to_string(data.train.size()) + " training clips (mirrors included), "
            + std::to_string(data.val.size()) + " validation clips (" + std::to_string(valWindows)
            + " windows), windows " + joinInts(o.windows) + ", batch " + std::to_string(o.batch) + ", lr "
            + std::to_string(lr) + ", threads " + std::to_string(at::get_num_threads())
            + (o.bf16 ? ", bf16 autocast" : ", fp32")
            + (group ? ", " + std::to_string(share->world) + " ranks of " + std::to_string(share->end - share->begin)
                        + " items"
                     : ""));

        ModelParts parts;
        std::discrete_distribution<int> pickWindow(o.windowWeights.begin(), o.windowWeights.end());
        parts.stepNames = { "loss", "rec" };
        torch::Tensor batch; // this rank's slice of the step's batch
        parts.nextBatch = [&](std::mt19937_64& rng) {
            const Pool& pool = pools[std::size_t(pickWindow(rng))];
            std::vector<std::pair<int, int>> crops;
            for (int b = 0; b < o.batch; ++b) {
                const double u = std::uniform_real_distribution<double>(0, pool.cumulative.back())(rng);
                const std::size_t k = std::size_t(
                    std::upper_bound(pool.cumulative.begin(), pool.cumulative.end(), u) - pool.cumulative.begin());
                const int clip = pool.clips[std::min(k, pool.clips.size() - 1)];
                const int maxStart = trainClips[std::size_t(clip)].rows - pool.window;
                crops.emplace_back(clip, std::uniform_int_distribution<int>(0, maxStart)(rng));
            }
            crops = std::vector<std::pair<int, int>>(crops.begin() + share->begin, crops.begin() + share->end);
            batch = makeBatch(trainClips, crops, pool.window);
        };
        parts.forward = [&](std::mt19937_64& rng) -> StepLoss {
            const Losses l = computeLoss(n, batch, o, true, o.bf16, &rng);
            return { l.total, { l.total.item<double>(), l.rec.item<double>() } };
        };
        parts.clipGradients = [&] {
            if (o.kind == NetKind::Gmr) {
                torch::nn::utils::clip_grad_norm_(n.regressor->parameters(), o.gradClip);
            } else {
                torch::nn::utils::clip_grad_norm_(n.encoder->parameters(), o.gradClip);
                torch::nn::utils::clip_grad_norm_(n.decoder->parameters(), o.gradClip);
            }
        };
        parts.validationBatches = valBatches.size();
        parts.validationSums = 2; // loss sum, windows
        parts.scoreValidationBatch = [&](std::size_t i) -> std::vector<double> {
            const auto& [T, crops] = valBatches[i];
            const Losses l = computeLoss(n, makeBatch(valClips, crops, T), o, false, false, nullptr);
            return { l.rec.item<double>() * double(crops.size()), double(crops.size()) };
        };
        parts.validationValues
            = [](const std::vector<double>& sums) -> std::vector<double> { return { sums[0] / sums[1] }; };
        parts.validationNames = { "rec" };
        parts.setTraining = [&](bool on) { n.train(on); };
        parts.record = [&](ModelFile& f, bool storeHalf) {
            f.skeleton = data.skeleton;
            f.contentLabels = data.contentLabels;
            f.styleLabels = data.styleLabels;
            writeNetworks(n, f, storeHalf);
            recordTrainingSet(f, data);
            f.header["train.windows"] = joinInts(o.windows);
            f.header["train.lambda"] = o.kind == NetKind::Vae ? "kld " + std::to_string(o.lambdaKld)
                : o.kind == NetKind::Ae
                ? "sparsity " + std::to_string(o.lambdaSparsity) + " smooth " + std::to_string(o.lambdaSmooth)
                : "noise " + std::to_string(o.noiseProb) + " x " + std::to_string(o.noiseScale);
        };

        Result<LoopReport> r = loop.run(parts);
        if (!r)
            return r.error();
        fillReport(report, *r);
        report.lastTrainLoss = r->lastStep.empty() ? 0.0 : r->lastStep[0];
        return report;
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("training failed: ") + e.what());
    }
}

namespace detail {

std::vector<NormClip> normalise(const std::vector<FeatureClip>& clips, const Normalisation& norm)
{
    std::vector<NormClip> out;
    out.reserve(clips.size());
    for (const FeatureClip& c : clips) {
        NormClip n;
        n.rows = c.rows;
        n.data.resize(c.data.size());
        for (int t = 0; t < c.rows; ++t)
            for (int d = 0; d < kFeatureDim; ++d) {
                const std::size_t i = std::size_t(t) * kFeatureDim + std::size_t(d);
                n.data[i] = (c.data[i] - norm.mean[std::size_t(d)]) / norm.std[std::size_t(d)];
            }
        out.push_back(std::move(n));
    }
    return out;
}

// (B, 260, T) from crops (clip, start).
torch::Tensor makeBatch(const std::vector<NormClip>& clips, const std::vector<std::pair<int, int>>& crops, int T)
{
    torch::Tensor b = torch::empty({ std::int64_t(crops.size()), T, kFeatureDim }, torch::kFloat32);
    float* dst = b.data_ptr<float>();
    for (std::size_t i = 0; i < crops.size(); ++i) {
        const NormClip& c = clips[std::size_t(crops[i].first)];
        std::memcpy(dst + i * std::size_t(T) * kFeatureDim, c.data.data() + std::size_t(crops[i].second) * kFeatureDim,
            std::size_t(T) * kFeatureDim * sizeof(float));
    }
    return b.transpose(1, 2).contiguous();
}

torch::Tensor sl1(const torch::Tensor& a, const torch::Tensor& b)
{
    return torch::smooth_l1_loss(a, b);
}

void copyParameters(const std::vector<std::pair<std::string, torch::Tensor>>& dst,
    const std::vector<std::pair<std::string, torch::Tensor>>& src)
{
    torch::NoGradGuard guard;
    for (std::size_t i = 0; i < dst.size(); ++i)
        dst[i].second.copy_(src[i].second);
}

std::string joinInts(const std::vector<int>& v)
{
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i)
        s += (i ? "," : "") + std::to_string(v[i]);
    return s;
}

AutocastScope::AutocastScope(bool on)
    : m_on(on)
{
    if (m_on) {
        at::autocast::set_cpu_enabled(true);
        at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
    }
}

AutocastScope::~AutocastScope()
{
    if (m_on) {
        at::autocast::set_cpu_enabled(false);
        at::autocast::clear_cache();
    }
}

} // namespace detail

std::string formatDuration(double s)
{
    if (!(s >= 0) || s > 1e7)
        return "?";
    const int t = int(s + 0.5);
    char buf[32];
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%dh%02dm", t / 3600, (t / 60) % 60);
    else
        std::snprintf(buf, sizeof buf, "%dm%02ds", t / 60, t % 60);
    return buf;
}

} // namespace ms::model
