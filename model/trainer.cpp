// Training loops of the autoencoder (AE / VAE) and the global motion regressor.

#include "model/distributed_impl.h"
#include "model/networks_impl.h"
#include "model/training_impl.h"

#include <ATen/autocast_mode.h>

#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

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
        const bool leader = share->leader; // writes the files
        const int world = share->world;
        const int shardBegin = share->begin, shardEnd = share->end;

        const std::filesystem::path lastPath = o.out.string() + ".last.msm";
        const std::filesystem::path optPath = o.out.string() + ".opt.pt";
        torch::manual_seed(o.seed);
        std::mt19937_64 rng(o.seed);
        Networks n(o.kind, o.sizes);
        n.mean = torch::from_blob(const_cast<float*>(data.norm.mean.data()), { kFeatureDim }, torch::kFloat32).clone();
        n.std = torch::from_blob(const_cast<float*>(data.norm.std.data()), { kFeatureDim }, torch::kFloat32).clone();
        const double lr = o.learningRate > 0 ? o.learningRate : (o.kind == NetKind::Gmr ? 2e-4 : 1e-4);
        torch::optim::Adam opt(n.parameters(), torch::optim::AdamOptions(lr));

        TrainReport report;
        report.parameters = n.parameterCount();
        double previousSeconds = 0;
        int step = 0;
        report.bestValLoss = std::numeric_limits<double>::infinity();
        if (o.resume) {
            Result<ModelFile> last = loadModelFile(lastPath);
            if (!last)
                return last.error();
            if (last->get("net.kind") != toString(o.kind))
                return makeError(Error::Kind::Usage,
                    "the checkpoint is a '" + last->get("net.kind") + "' model, not '" + toString(o.kind) + "'",
                    lastPath);
            Result<std::unique_ptr<Networks>> restored = readNetworks(*last);
            if (!restored)
                return restored.error();
            {
                torch::NoGradGuard guard;
                auto dst = n.namedParameters();
                auto src = (*restored)->namedParameters();
                for (std::size_t i = 0; i < dst.size(); ++i)
                    dst[i].second.copy_(src[i].second);
                n.mean.copy_((*restored)->mean);
                n.std.copy_((*restored)->std);
            }
            torch::load(opt, optPath.string());
            step = last->getInt("train.steps");
            report.bestStep = last->getInt("train.best_step");
            report.bestValLoss = last->getDouble("train.best_val", report.bestValLoss);
            previousSeconds = last->getDouble("train.seconds_total");
            std::istringstream rs(last->get("train.rng"));
            rs >> rng;
            torch::manual_seed(o.seed + std::uint64_t(step));
            log("resumed from " + lastPath.string() + " at step " + std::to_string(step) + " (best val "
                + std::to_string(report.bestValLoss) + " at step " + std::to_string(report.bestStep) + ")");
        }

        if (group) // every rank steps from rank 0's weights (a resumed run's are the same file's anyway)
            broadcastFromRank0(*group, n.parameters());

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
            + (group ? ", " + std::to_string(world) + " ranks of " + std::to_string(shardEnd - shardBegin) + " items"
                     : ""));

        auto validate = [&]() -> double {
            if (valBatches.empty())
                return std::numeric_limits<double>::quiet_NaN();
            torch::NoGradGuard guard;
            n.train(false);
            // With a group, rank r scores batches r, r + W, ...; the sums are added up over the ranks.
            std::vector<double> sums { 0, 0 }; // loss sum, windows
            for (std::size_t i = std::size_t(group ? group->rank() : 0); i < valBatches.size();
                 i += std::size_t(world)) {
                const auto& [T, crops] = valBatches[i];
                torch::Tensor b = makeBatch(valClips, crops, T);
                Losses l = computeLoss(n, b, o, false, false, nullptr);
                sums[0] += l.rec.item<double>() * double(crops.size());
                sums[1] += double(crops.size());
            }
            if (group)
                group->allreduceSum(sums);
            n.train(true);
            return sums[0] / sums[1];
        };

        auto record = [&](ModelFile& f, int atStep, double seconds) {
            f.skeleton = data.skeleton;
            f.contentLabels = data.contentLabels;
            f.styleLabels = data.styleLabels;
            writeNetworks(n, f, o.storeHalf);
            std::string sources;
            for (std::size_t i = 0; i < data.sources.size(); ++i)
                sources += (i ? "|" : "") + data.sources[i];
            f.header["train.sources"] = sources;
            f.header["train.split_file"]
                = std::filesystem::path(data.splitFile).filename().string(); // no machine paths
            f.header["train.split_rule"] = "fnv1a64(stem) % 100: 0-79 train, 80-89 val, 90-99 test";
            f.header["train.clips_train"] = std::to_string(data.train.size());
            f.header["train.clips_val"] = std::to_string(data.val.size());
            f.header["train.windows"] = joinInts(o.windows);
            f.header["train.batch"] = std::to_string(o.batch);
            f.header["train.lr"] = std::to_string(lr);
            f.header["train.seed"] = std::to_string(o.seed);
            f.header["train.precision"] = o.bf16 ? "bf16-autocast" : "fp32";
            f.header["train.threads"] = std::to_string(at::get_num_threads());
            f.header["train.ranks"] = std::to_string(world);
            f.header["train.steps"] = std::to_string(atStep);
            f.header["train.best_step"] = std::to_string(report.bestStep);
            f.header["train.best_val"] = std::to_string(report.bestValLoss);
            f.header["train.seconds_total"] = std::to_string(seconds);
            f.header["train.lambda"] = o.kind == NetKind::Vae ? "kld " + std::to_string(o.lambdaKld)
                : o.kind == NetKind::Ae
                ? "sparsity " + std::to_string(o.lambdaSparsity) + " smooth " + std::to_string(o.lambdaSmooth)
                : "noise " + std::to_string(o.noiseProb) + " x " + std::to_string(o.noiseScale);
        };

        n.train(true);
        const auto start = std::chrono::steady_clock::now();
        auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
        auto lastLog = start;
        int lastLogStep = step;
        double lossSum = 0, recSum = 0;
        int lossCount = 0;
        std::discrete_distribution<int> pickWindow(o.windowWeights.begin(), o.windowWeights.end());

        auto checkpoint = [&](int atStep) -> Status {
            if (!leader)
                return Ok {};
            ModelFile last;
            record(last, atStep, previousSeconds + elapsed());
            std::ostringstream rs;
            rs << rng;
            last.header["train.rng"] = rs.str();
            Status st = saveModelFile(last, lastPath);
            if (!st)
                return st;
            torch::save(opt, optPath.string());
            return Ok {};
        };

        const BatchShardScope shardScope({ group ? group->rank() : 0, world });
        auto stopReason = [&] { return trainingStopReason(o, elapsed()); };
        bool groupStops = false; // agreed by the ranks in the last step's allreduce
        while (step < o.steps) {
            const char* why = stopReason();
            if (group ? groupStops : why != nullptr) {
                log("stopping at step " + std::to_string(step) + " (" + (why ? why : "another rank stopped") + ")");
                break;
            }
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
            // Every rank drew the whole global batch (the generator stays in step); it trains on its slice.
            crops = std::vector<std::pair<int, int>>(crops.begin() + shardBegin, crops.begin() + shardEnd);
            torch::Tensor batch = makeBatch(trainClips, crops, pool.window);
            Losses l = computeLoss(n, batch, o, true, o.bf16, &rng);
            opt.zero_grad();
            l.total.backward();
            double lt = l.total.item<double>(), rec = l.rec.item<double>();
            if (group) {
                std::vector<double> means { lt, rec, stopReason() ? 1.0 : 0.0 };
                averageGradients(*group, n.parameters(), means);
                lt = means[0];
                rec = means[1];
                groupStops = means[2] > 0;
            }
            if (o.kind == NetKind::Gmr) {
                torch::nn::utils::clip_grad_norm_(n.regressor->parameters(), o.gradClip);
            } else {
                torch::nn::utils::clip_grad_norm_(n.encoder->parameters(), o.gradClip);
                torch::nn::utils::clip_grad_norm_(n.decoder->parameters(), o.gradClip);
            }
            opt.step();
            ++step;
            if (!std::isfinite(lt))
                return makeError(Error::Kind::Model,
                    "the training loss became " + std::to_string(lt) + " at step " + std::to_string(step));
            lossSum += lt;
            recSum += rec;
            ++lossCount;
            report.lastTrainLoss = lt;

            if (step % o.logEvery == 0 || step == o.steps) {
                const auto now = std::chrono::steady_clock::now();
                const double dt = std::chrono::duration<double>(now - lastLog).count();
                const double rate = dt > 0 ? (step - lastLogStep) / dt : 0;
                char buf[320];
                std::snprintf(buf, sizeof buf, "step %d/%d  loss %.5f  rec %.5f  %.2f steps/s  elapsed %s  ETA %s%s",
                    step, o.steps, lossSum / lossCount, recSum / lossCount, rate,
                    formatDuration(previousSeconds + elapsed()).c_str(),
                    formatDuration(rate > 0 ? (o.steps - step) / rate : -1).c_str(),
                    collectiveNote(group, step - lastLogStep).c_str());
                log(buf);
                lastLog = now;
                lastLogStep = step;
                lossSum = recSum = 0;
                lossCount = 0;
            }
            if (step % o.validateEvery == 0 || step == o.steps) {
                const double v = validate();
                std::string line = "validation at step " + std::to_string(step) + ": " + std::to_string(v);
                if (std::isfinite(v) && v < report.bestValLoss) {
                    report.bestValLoss = v;
                    report.bestStep = step;
                    if (leader) {
                        ModelFile best;
                        record(best, step, previousSeconds + elapsed());
                        Status st = saveModelFile(best, o.out);
                        if (!st)
                            return st.error();
                    }
                    line += " (best, saved " + o.out.string() + ")";
                } else {
                    line += " (best " + std::to_string(report.bestValLoss) + " at step "
                        + std::to_string(report.bestStep) + ")";
                }
                log(line);
                Status st = checkpoint(step);
                if (!st)
                    return st.error();
            }
        }
        Status st = checkpoint(step);
        if (!st)
            return st.error();
        if (report.bestStep == 0 && leader) { // no validation happened (no val clips or very short run)
            ModelFile best;
            record(best, step, previousSeconds + elapsed());
            st = saveModelFile(best, o.out);
            if (!st)
                return st.error();
        }
        if (group) // the other ranks end when rank 0's files are written
            group->barrier();
        report.steps = step;
        report.seconds = elapsed();
        report.totalSeconds = previousSeconds + report.seconds;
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
