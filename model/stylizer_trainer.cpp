// The stylizer's training loop on the latent codes of a frozen autoencoder.
//
// Per batch item: M1, a window of a training clip; M2, a window at an independent offset of the same
// take (the clip or its mirrored copy: the same performance, so the same style). Items 2k and 2k+1
// come from different takes, and the swap that exchanges them supplies M3, "another clip". The
// frozen autoencoder runs in eval mode (no dropout) and gives its mean code, in training as at
// inference. The loss is the paper's: reconstruction of both inputs in latent and motion space
// (through the frozen decoder), swap and cycle reconstruction, KL of each style posterior to N(0, I),
// and the homo-style KL between the posteriors of M1 and M2. The best model is chosen on the
// validation split.

#include "model/classifier.h"
#include "model/distributed_impl.h"
#include "model/stylizer_impl.h"
#include "model/training_impl.h"
#include "model/training_loop.h"

#include <chrono>
#include <cmath>
#include <map>
#include <random>

namespace ms::model {

using namespace detail;

namespace {

struct LossTensors {
    torch::Tensor total, recLatent, recMotion, cycLatent, cycMotion, klPrior, homo, styleTarget, contentKeep;
};

torch::Tensor klToPrior(const StyleCode& s)
{
    return -0.5 * torch::mean(1 + s.logvar - s.mu.pow(2) - s.logvar.exp());
}

// KL(N(mu1, var1) || N(mu2, var2)), averaged per element.
torch::Tensor klBetween(const StyleCode& a, const StyleCode& b)
{
    return torch::mean(
        0.5 * (b.logvar - a.logvar) + (a.logvar.exp() + (a.mu - b.mu).pow(2)) / (2 * b.logvar.exp()) - 0.5);
}

// The exchange of items 2k and 2k+1.
torch::Tensor swapPairs(const torch::Tensor& t)
{
    const std::int64_t B = t.size(0);
    std::vector<std::int64_t> order(static_cast<std::size_t>(B));
    for (std::int64_t i = 0; i < B; ++i)
        order[std::size_t(i)] = i ^ 1;
    return t.index_select(0, torch::tensor(order, torch::kLong));
}

// One batch, ready for the loss: latents and normalised features of M1 and M2, the one-hot labels
// (supervised), and the swap's style target (the time mean and spread the restyled M1 should have,
// with a mask of the items that have one).
struct Batch {
    torch::Tensor z1, z2, m1, m2, label;
    torch::Tensor targetMean, targetStd, targetMask; // (B, 260), (B, 260), (B, 1)
};

// Per-channel SmoothL1 of the restyled windows' time mean and spread against their targets, over
// the items that have a target.
torch::Tensor styleTargetLoss(const torch::Tensor& decoded, const Batch& b)
{
    const torch::Tensor mask = b.targetMask;
    const torch::Tensor count = mask.sum().clamp_min(1.0) * decoded.size(1);
    const torch::Tensor mean = decoded.mean(2);
    const torch::Tensor sd = (decoded - mean.unsqueeze(2)).pow(2).mean(2).add(1e-6).sqrt();
    auto masked = [&](const torch::Tensor& a, const torch::Tensor& t) {
        return (torch::smooth_l1_loss(a, t, at::Reduction::None) * mask).sum() / count;
    };
    return masked(mean, b.targetMean) + masked(sd, b.targetStd);
}

// The loss of one batch. M1 (content) and M2 (a window of M1's style: another action where the
// labels tell, else the same take) give the reconstructions and the homo-style KL; the swap gives
// M1's content M3's style (M3: the pair partner's M1, another style where the labels tell). The
// swap, and in the supervised variant a prior draw with M3's label, are held to the style target
// (styleTargetLoss) and must keep M1's content code; a prior draw of the unsupervised variant must
// keep it too. The cycle brings the swap back to M1 and re-reads M3's style from it.
LossTensors stylizerLoss(
    StylizerNets& n, Networks& ae, const Batch& b, const StylizerLossWeights& w, bool sample, bool bf16)
{
    const AutocastScope autocast(bf16);
    const torch::Tensor& z1 = b.z1;
    const torch::Tensor& z2 = b.z2;
    const torch::Tensor& label = b.label;
    const torch::Tensor z3 = swapPairs(z1);
    const torch::Tensor l3 = label.defined() ? swapPairs(label) : label;
    auto draw = [&](const StyleCode& s) {
        return sample ? s.mu + shardedRandnLike(s.mu) * torch::exp(0.5 * s.logvar) : s.mu;
    };
    auto G = [&](const torch::Tensor& c, const torch::Tensor& code, const torch::Tensor& l) {
        return n.generator->forward(c, n.styleVector(code, l)).to(torch::kFloat32);
    };
    auto content = [&](const torch::Tensor& z) { return n.content->forward(z).to(torch::kFloat32); };

    const torch::Tensor c1 = content(z1), c2 = content(z2);
    const StyleCode s1 = n.style->forward(z1, label), s2 = n.style->forward(z2, label);
    const StyleCode s3 { swapPairs(s1.mu), swapPairs(s1.logvar) };

    const torch::Tensor zr1 = G(c1, draw(s1), label), zr2 = G(c2, draw(s2), label);
    const torch::Tensor zt = G(c1, draw(s3), l3); // content of M1, style of M3
    // A prior draw: with M3's label it is the label-based route; without labels, the prior route.
    const torch::Tensor zp = G(c1, sample ? shardedRandnLike(s1.mu) : torch::zeros_like(s1.mu), l3);
    const torch::Tensor ct = content(zt);
    const StyleCode st = n.style->forward(zt, l3);
    const torch::Tensor zc1 = G(ct, draw({ s1.mu.detach(), s1.logvar.detach() }), label); // back to M1
    const torch::Tensor zc3 = G(swapPairs(c1).detach(), draw(st), l3); // M3 again, its style read from zt

    LossTensors l;
    l.recLatent = sl1(zr1, z1) + sl1(zr2, z2);
    l.cycLatent = sl1(zc1, z1) + sl1(zc3, z3);
    l.contentKeep = sl1(ct, c1) + sl1(content(zp), c1);
    const bool labelled = n.supervised();
    if (n.featureSpace) { // latent and motion space are one: count each term once
        l.recMotion = torch::zeros({}, l.recLatent.options());
        l.cycMotion = torch::zeros({}, l.cycLatent.options());
        l.styleTarget = styleTargetLoss(zt, b) + (labelled ? styleTargetLoss(zp, b) : torch::zeros({}));
    } else { // one decoder call for every latent with a motion-space target
        const std::int64_t B = z1.size(0);
        const torch::Tensor decoded = ae.decoder->forward(torch::cat({ zr1, zr2, zc1, zt, zp }, 0)).to(torch::kFloat32);
        const auto p = decoded.split(B, 0);
        l.recMotion = sl1(p[0], b.m1) + sl1(p[1], b.m2);
        l.cycMotion = sl1(p[2], b.m1);
        l.styleTarget = styleTargetLoss(p[3], b) + (labelled ? styleTargetLoss(p[4], b) : torch::zeros({}));
    }
    l.klPrior = klToPrior(s1) + klToPrior(s2) + klToPrior(st);
    l.homo = klBetween(s1, s2);
    l.total = w.reconstruction * (l.recLatent + l.recMotion) + w.cycle * (l.cycLatent + l.cycMotion)
        + w.prior * l.klPrior + w.homoStyle * l.homo + w.styleTarget * l.styleTarget + w.contentKeep * l.contentKeep;
    return l;
}

StylizerLosses values(const LossTensors& t)
{
    StylizerLosses v;
    v.total = t.total.item<double>();
    v.recLatent = t.recLatent.item<double>();
    v.recMotion = t.recMotion.item<double>();
    v.cycLatent = t.cycLatent.item<double>();
    v.cycMotion = t.cycMotion.item<double>();
    v.klPrior = t.klPrior.item<double>();
    v.homoStyle = t.homo.item<double>();
    v.styleTarget = t.styleTarget.item<double>();
    v.contentKeep = t.contentKeep.item<double>();
    return v;
}

std::vector<double> toVector(const StylizerLosses& l)
{
    return { l.total, l.recLatent, l.recMotion, l.cycLatent, l.cycMotion, l.klPrior, l.homoStyle, l.styleTarget,
        l.contentKeep };
}

StylizerLosses fromVector(const std::vector<double>& v)
{
    StylizerLosses l;
    l.total = v[0];
    l.recLatent = v[1];
    l.recMotion = v[2];
    l.cycLatent = v[3];
    l.cycMotion = v[4];
    l.klPrior = v[5];
    l.homoStyle = v[6];
    l.styleTarget = v[7];
    l.contentKeep = v[8];
    return l;
}

void accumulate(StylizerLosses& sum, const StylizerLosses& v, double k)
{
    std::vector<double> a = toVector(sum);
    const std::vector<double> b = toVector(v);
    for (std::size_t i = 0; i < a.size(); ++i)
        a[i] += k * b[i];
    sum = fromVector(a);
}

// What the style target needs of a clip: its group (source, action and style; empty when it lacks a
// label) and the group it falls into under another style.
struct ClipLabels {
    std::string source, action, style; // action: the mirrored side for a mirrored copy
    bool labelled() const { return !action.empty() && !style.empty(); }
    std::string group() const { return source + '|' + action + '|' + style; }
    std::string groupAs(const std::string& otherStyle) const { return source + '|' + action + '|' + otherStyle; }
};

std::vector<ClipLabels> labelsOf(const std::vector<FeatureClip>& clips, const std::vector<std::string>& actions)
{
    std::vector<ClipLabels> out;
    out.reserve(clips.size());
    for (const FeatureClip& f : clips) {
        ClipLabels l { f.entry->source, f.entry->content, f.entry->style };
        if (f.mirrored && !l.action.empty())
            l.action = mirroredLabel(l.action, actions);
        out.push_back(std::move(l));
    }
    return out;
}

// The mean, over the clips of each group, of every channel's time mean and spread (normalised
// features): how the same action looks in each style. The style target of a window of group
// (a, p) restyled to q moves its own statistics by the difference between groups (a, q) and (a, p).
struct GroupStatistics {
    std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> groups; // mean, spread

    static GroupStatistics of(const std::vector<NormClip>& clips, const std::vector<ClipLabels>& labels)
    {
        GroupStatistics g;
        std::map<std::string, int> counts;
        for (std::size_t i = 0; i < clips.size(); ++i) {
            if (!labels[i].labelled() || clips[i].rows < 2)
                continue;
            auto& [mean, spread] = g.groups[labels[i].group()];
            mean.resize(kFeatureDim, 0.0);
            spread.resize(kFeatureDim, 0.0);
            const NormClip& c = clips[i];
            for (int ch = 0; ch < kFeatureDim; ++ch) {
                double m = 0, q = 0;
                for (int r = 0; r < c.rows; ++r)
                    m += c.data[std::size_t(r) * kFeatureDim + std::size_t(ch)];
                m /= c.rows;
                for (int r = 0; r < c.rows; ++r) {
                    const double d = c.data[std::size_t(r) * kFeatureDim + std::size_t(ch)] - m;
                    q += d * d;
                }
                mean[std::size_t(ch)] += m;
                spread[std::size_t(ch)] += std::sqrt(q / c.rows);
            }
            ++counts[labels[i].group()];
        }
        for (auto& [key, ms] : g.groups)
            for (int ch = 0; ch < kFeatureDim; ++ch) {
                ms.first[std::size_t(ch)] /= counts[key];
                ms.second[std::size_t(ch)] /= counts[key];
            }
        return g;
    }
};

// One batch: crops for M1 and M2 (clip, first row; rows a multiple of the latent's stride) and the
// style label index of each item.
struct BatchPlan {
    std::vector<std::pair<int, int>> first, second;
    std::vector<int> labels;
};

// Picks windows: clips weighted by how many windows they hold. Pair partners come from different
// takes and, where the labels tell, the same source and another style. M2 is a window of another
// action in M1's style (same source) where the labels tell, else of M1's take (the clip or its
// mirror), at an independent offset.
class Sampler
{
public:
    Sampler(const std::vector<FeatureClip>& clips, const std::vector<ClipLabels>& labels, int window, int stride)
        : m_clips(clips)
        , m_labels(labels)
        , m_window(window)
        , m_stride(stride)
    {
        double acc = 0;
        for (std::size_t i = 0; i < clips.size(); ++i) {
            if (clips[i].rows < window)
                continue;
            m_usable.push_back(int(i));
            acc += clips[i].rows - window + 1;
            m_cumulative.push_back(acc);
            m_takes[clips[i].entry].push_back(int(i));
            if (labels[i].labelled())
                m_byStyle[labels[i].source + '|' + labels[i].style].push_back(int(i));
        }
    }
    bool empty() const { return m_usable.empty(); }
    std::size_t takes() const { return m_takes.size(); }
    std::size_t usable() const { return m_usable.size(); }

    int pickClip(std::mt19937_64& rng) const
    {
        const double u = std::uniform_real_distribution<double>(0, m_cumulative.back())(rng);
        const std::size_t k
            = std::size_t(std::upper_bound(m_cumulative.begin(), m_cumulative.end(), u) - m_cumulative.begin());
        return m_usable[std::min(k, m_usable.size() - 1)];
    }
    int pickStart(int clip, std::mt19937_64& rng) const
    {
        const int last = (m_clips[std::size_t(clip)].rows - m_window) / m_stride;
        return m_stride * std::uniform_int_distribution<int>(0, last)(rng);
    }
    // M2 of clip c: another action of the same style (and source) when labelled, else the same take.
    int pickHomoStyle(int clip, std::mt19937_64& rng) const
    {
        const ClipLabels& l = m_labels[std::size_t(clip)];
        if (l.labelled()) {
            const std::vector<int>& same = m_byStyle.at(l.source + '|' + l.style);
            for (int tries = 0; tries < 32; ++tries) {
                const int k = same[std::uniform_int_distribution<std::size_t>(0, same.size() - 1)(rng)];
                if (m_labels[std::size_t(k)].action != l.action)
                    return k;
            }
        }
        const std::vector<int>& copies = m_takes.at(m_clips[std::size_t(clip)].entry);
        return copies[std::uniform_int_distribution<std::size_t>(0, copies.size() - 1)(rng)];
    }
    bool goodPartner(int a, int b) const
    {
        if (m_clips[std::size_t(b)].entry == m_clips[std::size_t(a)].entry)
            return false;
        const ClipLabels &la = m_labels[std::size_t(a)], &lb = m_labels[std::size_t(b)];
        if (!la.labelled() || !lb.labelled())
            return true;
        return la.source == lb.source && la.style != lb.style;
    }

    BatchPlan plan(int batch, std::mt19937_64& rng, const std::map<std::string, int>& labelIndex) const
    {
        BatchPlan p;
        for (int k = 0; k < batch / 2; ++k) {
            const int a = pickClip(rng);
            int b = pickClip(rng);
            for (int tries = 0; tries < 64 && !goodPartner(a, b); ++tries)
                b = pickClip(rng);
            for (int c : { a, b }) {
                p.first.emplace_back(c, pickStart(c, rng));
                const int same = pickHomoStyle(c, rng);
                p.second.emplace_back(same, pickStart(same, rng));
                auto it = labelIndex.find(m_clips[std::size_t(c)].entry->style);
                p.labels.push_back(it == labelIndex.end() ? -1 : it->second);
            }
        }
        return p;
    }

private:
    const std::vector<FeatureClip>& m_clips;
    const std::vector<ClipLabels>& m_labels;
    int m_window, m_stride;
    std::vector<int> m_usable;
    std::vector<double> m_cumulative;
    std::map<const ClipEntry*, std::vector<int>> m_takes;
    std::map<std::string, std::vector<int>> m_byStyle;
};

torch::Tensor oneHot(const std::vector<int>& labels, int count)
{
    if (count == 0)
        return {};
    torch::Tensor t = torch::zeros({ std::int64_t(labels.size()), count }, torch::kFloat32);
    for (std::size_t i = 0; i < labels.size(); ++i)
        t[std::int64_t(i)][labels[i]] = 1.0f;
    return t;
}

// The frozen autoencoder's codes of whole clips, computed once: a window's codes are then a slice
// (windows start on a multiple of the autoencoder's stride). The clip is padded to that stride by
// repeating its last row, as at inference.
std::vector<torch::Tensor> latentsOf(Networks& ae, const std::vector<NormClip>& clips, int stride, bool bf16)
{
    torch::NoGradGuard frozen;
    const AutocastScope autocast(bf16);
    std::vector<torch::Tensor> out;
    out.reserve(clips.size());
    for (const NormClip& c : clips) {
        const int rows = (c.rows + stride - 1) / stride * stride;
        torch::Tensor x = torch::from_blob(const_cast<float*>(c.data.data()), { c.rows, kFeatureDim }).t().unsqueeze(0);
        if (rows > c.rows)
            x = torch::cat({ x, x.slice(2, c.rows - 1, c.rows).expand({ 1, kFeatureDim, rows - c.rows }) }, 2);
        out.push_back(ae.encoder->forward(aeInput(x.contiguous()), false).z.to(torch::kFloat32)[0].contiguous());
    }
    return out;
}

} // namespace

Result<StylizerTrainReport> trainStylizer(const TrainingSet& data, const StylizerTrainOptions& o, const LogFn& log)
{
    try {
        at::set_num_threads(std::max(1, o.threads));
        if (o.out.empty())
            return makeError(Error::Kind::Usage, "no output model path");
        if (o.batch < 2 || o.batch % 2 != 0)
            return makeError(Error::Kind::Usage, "the stylizer's batch must be even (items are swapped in pairs)");
        if (o.window < 16 || o.window % 8 != 0)
            return makeError(Error::Kind::Usage, "the stylizer's window must be a multiple of 8, at least 16");
        ProcessGroup* const group = o.group.get();
        const Result<RankShare> share = shareBatch(o.batch, group, true, "the stylizer's batch");
        if (!share)
            return share.error();

        Result<ModelFile> aeFile = loadModelFile(o.autoencoder);
        if (!aeFile)
            return aeFile.error();
        Result<std::unique_ptr<Networks>> aeNets = readNetworks(*aeFile);
        if (!aeNets)
            return aeNets.error();
        Networks& ae = **aeNets;
        if (ae.kind == NetKind::Gmr)
            return makeError(
                Error::Kind::Usage, "the stylizer needs an autoencoder, this is a regressor", o.autoencoder);
        ae.train(false);
        for (auto& p : ae.parameters())
            p.set_requires_grad(false);
        Normalisation norm;
        norm.mean.assign(ae.mean.data_ptr<float>(), ae.mean.data_ptr<float>() + kFeatureDim);
        norm.std.assign(ae.std.data_ptr<float>(), ae.std.data_ptr<float>() + kFeatureDim);

        std::vector<std::string> labels;
        std::map<std::string, int> labelIndex;
        if (o.supervised) {
            labels = data.styleLabels;
            if (labels.size() < 2)
                return makeError(Error::Kind::Usage, "supervised training needs clips of at least two style labels");
            for (std::size_t i = 0; i < labels.size(); ++i)
                labelIndex[labels[i]] = int(i);
            for (const FeatureClip& f : data.train)
                if (!labelIndex.count(f.entry->style))
                    return makeError(Error::Kind::Usage,
                        f.entry->name
                            + " has no style label: supervised training "
                              "needs one on every clip (or use --unsupervised)");
        }
        const StylizerLossWeights w = o.weights ? *o.weights
            : o.supervised                      ? supervisedWeights()
                                                : unsupervisedWeights();
        StylizerSizes sizes = o.sizes;
        sizes.latent = o.featureSpace ? kFeatureDim : ae.sizes.latent;

        torch::manual_seed(o.seed);
        StylizerNets n(sizes, labels, o.design);
        n.featureSpace = o.featureSpace;
        std::vector<torch::Tensor> params;
        for (auto& p : n.namedParameters())
            params.push_back(p.second);
        torch::optim::Adam opt(params, torch::optim::AdamOptions(o.learningRate));
        TrainingLoop loop(settingsOf(o, *share), opt, params, log);

        StylizerTrainReport report;
        report.parameters = n.parameterCount();
        const Status started = loop.start([&](const ModelFile& last) -> Status {
            Result<std::unique_ptr<StylizerNets>> restored = readStylizer(last);
            if (!restored)
                return restored.error();
            if ((*restored)->supervised() != n.supervised() || (*restored)->featureSpace != n.featureSpace
                || (*restored)->design != n.design || (*restored)->parameterCount() != n.parameterCount())
                return makeError(Error::Kind::Usage, "the checkpoint is a different stylizer (labels or sizes differ)",
                    o.out.string() + ".last.msm");
            copyParameters(n.namedParameters(), (*restored)->namedParameters());
            return Ok {};
        });
        if (!started)
            return started.error();

        const std::vector<NormClip> trainClips = normalise(data.train, norm);
        const std::vector<NormClip> valClips = normalise(data.val, norm);
        const int stride = o.featureSpace ? 1 : 4; // feature rows per latent frame
        const std::vector<ClipLabels> trainLabels = labelsOf(data.train, data.contentLabels);
        const std::vector<ClipLabels> valLabels = labelsOf(data.val, data.contentLabels);
        // The style target's statistics come from the training clips only, for validation too.
        const GroupStatistics groups = GroupStatistics::of(trainClips, trainLabels);
        const auto latentStart = std::chrono::steady_clock::now();
        std::vector<torch::Tensor> trainLatents, valLatents;
        if (!o.featureSpace) {
            trainLatents = latentsOf(ae, trainClips, stride, o.bf16);
            valLatents = latentsOf(ae, valClips, stride, o.bf16);
            log("autoencoder codes of " + std::to_string(trainClips.size() + valClips.size()) + " clips cached in "
                + formatDuration(std::chrono::duration<double>(std::chrono::steady_clock::now() - latentStart).count())
                + "; " + std::to_string(groups.groups.size()) + " action-and-style groups for the style target");
        }
        const Sampler sampler(data.train, trainLabels, o.window, stride);
        if (sampler.empty())
            return makeError(Error::Kind::Usage, "no training clip has " + std::to_string(o.window) + " feature rows");
        if (sampler.takes() < 2)
            return makeError(Error::Kind::Usage, "the stylizer needs at least two different training clips");

        // Validation: a fixed set of batches drawn once with its own seed, scored with the style means.
        std::vector<BatchPlan> valPlans;
        const Sampler valSampler(data.val, valLabels, o.window, stride);
        if (!valSampler.empty() && valSampler.takes() >= 2) {
            std::mt19937_64 valRng(o.seed ^ 0x5eedULL);
            const std::size_t windows = std::max<std::size_t>(valSampler.usable(), std::size_t(o.batch));
            for (std::size_t done = 0; done < windows; done += std::size_t(o.batch))
                valPlans.push_back(valSampler.plan(o.batch, valRng, labelIndex));
        }
        log(std::string("training stylizer (")
            + (o.supervised ? "supervised, " + std::to_string(labels.size()) + " styles" : "unsupervised")
            + (o.featureSpace ? ", on pose features without the latent space" : "")
            + "): " + std::to_string(report.parameters) + " parameters, " + std::to_string(sampler.usable())
            + " training clips of " + std::to_string(o.window) + "+ rows (mirrors included), "
            + std::to_string(valPlans.size() * std::size_t(o.batch)) + " validation windows, batch "
            + std::to_string(o.batch) + ", lr " + std::to_string(o.learningRate) + ", threads "
            + std::to_string(at::get_num_threads()) + (o.bf16 ? ", bf16 autocast" : ", fp32")
            + (group ? ", " + std::to_string(share->world) + " ranks of " + std::to_string(share->end - share->begin)
                        + " items"
                     : "")
            + "; design " + toString(o.design) + "; weights rec " + std::to_string(w.reconstruction) + " hsa "
            + std::to_string(w.homoStyle) + " cyc " + std::to_string(w.cycle) + " kl " + std::to_string(w.prior)
            + " target " + std::to_string(w.styleTarget) + " keep " + std::to_string(w.contentKeep));

        // The style each item is restyled to in the swap: its pair partner's.
        auto batchOf = [&](const std::vector<NormClip>& clips, const std::vector<torch::Tensor>& latents,
                           const std::vector<ClipLabels>& clipLabels, const BatchPlan& p) {
            Batch b;
            b.m1 = makeBatch(clips, p.first, o.window);
            b.m2 = makeBatch(clips, p.second, o.window);
            b.label = oneHot(p.labels, int(labels.size()));
            auto slices = [&](const std::vector<std::pair<int, int>>& crops) {
                std::vector<torch::Tensor> z;
                for (const auto& [clip, row] : crops)
                    z.push_back(latents[std::size_t(clip)].slice(1, row / stride, (row + o.window) / stride));
                return torch::stack(z);
            };
            b.z1 = o.featureSpace ? b.m1 : slices(p.first);
            b.z2 = o.featureSpace ? b.m2 : slices(p.second);
            const std::int64_t B = std::int64_t(p.first.size());
            b.targetMean = torch::zeros({ B, kFeatureDim });
            b.targetStd = torch::zeros({ B, kFeatureDim });
            b.targetMask = torch::zeros({ B, 1 });
            const torch::Tensor ownMean = b.m1.mean(2);
            const torch::Tensor ownStd = (b.m1 - ownMean.unsqueeze(2)).pow(2).mean(2).add(1e-6).sqrt();
            for (std::int64_t i = 0; i < B; ++i) {
                const ClipLabels& self = clipLabels[std::size_t(p.first[std::size_t(i)].first)];
                const ClipLabels& partner = clipLabels[std::size_t(p.first[std::size_t(i ^ 1)].first)];
                if (!self.labelled() || !partner.labelled() || partner.style == self.style)
                    continue;
                const auto from = groups.groups.find(self.group());
                const auto to = groups.groups.find(self.groupAs(partner.style));
                if (from == groups.groups.end() || to == groups.groups.end())
                    continue;
                torch::Tensor shift = torch::empty({ kFeatureDim }), ratio = torch::empty({ kFeatureDim });
                for (int ch = 0; ch < kFeatureDim; ++ch) {
                    shift[ch] = float(to->second.first[std::size_t(ch)] - from->second.first[std::size_t(ch)]);
                    const double a = from->second.second[std::size_t(ch)], c = to->second.second[std::size_t(ch)];
                    ratio[ch] = float(std::clamp(a > 1e-4 ? c / a : 1.0, 0.25, 4.0));
                }
                b.targetMean[i] = ownMean[i] + shift;
                b.targetStd[i] = ownStd[i] * ratio;
                b.targetMask[i][0] = 1.0f;
            }
            return b;
        };
        ModelParts parts;
        parts.stepNames = { "loss", "rec z", "rec m", "cyc z", "cyc m", "kl", "hsa", "target", "keep" };
        Batch batch; // this rank's slice of the step's batch
        parts.nextBatch = [&](std::mt19937_64& rng) {
            BatchPlan plan = sampler.plan(o.batch, rng, labelIndex);
            if (group) { // every rank drew the whole global batch (the generator stays in step): its slice
                auto slice = [&](auto& v) { v.assign(v.begin() + share->begin, v.begin() + share->end); };
                slice(plan.first);
                slice(plan.second);
                slice(plan.labels);
            }
            batch = batchOf(trainClips, trainLatents, trainLabels, plan);
        };
        parts.forward = [&](std::mt19937_64&) -> StepLoss {
            const LossTensors loss = stylizerLoss(n, ae, batch, w, true, o.bf16);
            return { loss.total, toVector(values(loss)) };
        };
        parts.clipGradients = [&] {
            torch::nn::utils::clip_grad_norm_(n.content->parameters(), o.gradClip);
            torch::nn::utils::clip_grad_norm_(n.style->parameters(), o.gradClip);
            torch::nn::utils::clip_grad_norm_(n.generator->parameters(), o.gradClip);
        };
        // The validation values are the means over the plans: each plan's share is added up.
        parts.validationBatches = valPlans.size();
        parts.validationSums = parts.stepNames.size();
        parts.scoreValidationBatch = [&](std::size_t i) {
            const Batch b = batchOf(valClips, valLatents, valLabels, valPlans[i]);
            StylizerLosses part;
            accumulate(part, values(stylizerLoss(n, ae, b, w, false, false)), 1.0 / double(valPlans.size()));
            return toVector(part);
        };
        parts.validationValues = [](const std::vector<double>& sums) { return sums; };
        parts.validationNames = parts.stepNames;
        parts.setTraining = [&](bool on) { n.train(on); };
        const std::string aeFingerprint = weightsFingerprint(ae);
        parts.record = [&](ModelFile& f, bool storeHalf) {
            f.skeleton = aeFile->skeleton;
            f.contentLabels = data.contentLabels;
            writeStylizer(n, f, storeHalf);
            recordTrainingSet(f, data);
            f.header["stylizer.ae_fingerprint"] = aeFingerprint;
            f.header["stylizer.ae_file"] = o.autoencoder.filename().string();
            f.header["train.windows"] = std::to_string(o.window);
            f.header["train.lambda"] = "rec " + std::to_string(w.reconstruction) + " hsa " + std::to_string(w.homoStyle)
                + " cyc " + std::to_string(w.cycle) + " kl " + std::to_string(w.prior) + " target "
                + std::to_string(w.styleTarget) + " keep " + std::to_string(w.contentKeep);
        };

        Result<LoopReport> r = loop.run(parts);
        if (!r)
            return r.error();
        fillReport(report, *r);
        if (!r->firstInterval.empty()) {
            report.first = fromVector(r->firstInterval);
            report.last = fromVector(r->lastInterval);
        }
        return report;
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("stylizer training failed: ") + e.what());
    }
}

} // namespace ms::model
