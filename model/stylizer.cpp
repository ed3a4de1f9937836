// Stylizer inference: content and style codes, generation, decoding, global motion, clean-up.

#include "model/foot_cleanup.h"
#include "model/live_stylizer.h"
#include "model/stylizer_impl.h"

#include "io/kinematics.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <functional>
#include <mutex>
#include <random>
#include <thread>
#include <unistd.h>

#if !defined(MS_MODELS_FROM_BIN) || !defined(MS_MODELS_FROM_HELPER)
#error "the models' folders relative to the programs come from CMake (model/CMakeLists.txt)"
#endif

namespace ms::model {

namespace {

// The root's velocity of a result (S, 2, T: x and z in each frame's heading, cm per row): the
// content's own direction of travel at every frame, at the pace the regressor reads from the
// generated pose. The pace is the ratio of the two speeds, each averaged over about a second, and
// is held within kPaceRange of the content's: a style changes how fast a walk goes, not where it
// goes, and a regressor's sideways drift cannot turn a straight walk into a loop. Where the content
// hardly travels (below 10 cm/s) the ratio fades to 1, so that standing stays standing.
torch::Tensor keepContentPath(const torch::Tensor& content, const torch::Tensor& regressed)
{
    constexpr double kSigmaRows = 15; // half a second at 30 fps
    constexpr double kStillCmPerRow = 10.0 / kModelFps;
    const std::int64_t T = content.size(2);
    const int radius = int(std::min<std::int64_t>(3 * std::int64_t(kSigmaRows), std::max<std::int64_t>(T - 1, 0)));
    torch::Tensor kernel = torch::empty({ 2 * radius + 1 });
    for (int k = -radius; k <= radius; ++k)
        kernel[k + radius] = std::exp(-0.5 * k * k / (kSigmaRows * kSigmaRows));
    kernel = (kernel / kernel.sum()).view({ 1, 1, -1 });
    auto smoothSpeed = [&](const torch::Tensor& v) { // (N, 2, T) -> (N, 1, T), edges replicated
        torch::Tensor speed = v.pow(2).sum(1, /*keepdim=*/true).sqrt();
        if (radius == 0)
            return speed;
        speed = torch::cat({ speed.slice(2, 0, 1).expand({ -1, -1, radius }), speed,
                               speed.slice(2, T - 1, T).expand({ -1, -1, radius }) },
            2);
        return torch::conv1d(speed, kernel);
    };
    const torch::Tensor own = smoothSpeed(content);
    const torch::Tensor pace = (smoothSpeed(regressed) / own.clamp_min(1e-6)).clamp(kPaceRange[0], kPaceRange[1]);
    const torch::Tensor moving = (own / kStillCmPerRow).clamp(0.0, 1.0);
    const torch::Tensor fade = moving * moving * (3 - 2 * moving); // smoothstep
    return content * (1 + fade * (pace - 1));
}

} // namespace

using namespace detail;

namespace {

namespace F = torch::nn::functional;

// Long clips run through the content encoder and the generator in overlapping windows, so that
// instance-norm statistics stay close to training's (64-frame windows). Lengths in feature rows:
// clips up to kWholeRows are taken whole.
constexpr int kWholeRows = 192;
constexpr int kWindowRows = 128;
constexpr int kHopRows = 96; // 32 rows of crossfade

double msSince(std::chrono::steady_clock::time_point t)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// A seeded standard-normal vector, independent of LibTorch's global generator.
torch::Tensor normalVector(int size, unsigned long long seed)
{
    std::mt19937_64 rng(seed);
    std::normal_distribution<float> n(0.0f, 1.0f);
    torch::Tensor t = torch::empty({ size }, torch::kFloat32);
    float* p = t.data_ptr<float>();
    for (int i = 0; i < size; ++i)
        p[i] = n(rng);
    return t;
}

// The content's end sites (head top, finger and toe tips) on the result, so that viewers draw the
// skeleton as they draw the source file.
void addEndSites(io::Clip& out, const io::Skeleton& source)
{
    const int joints = out.skeleton.size();
    io::Clip c = out;
    for (const io::Joint& j : source.joints) {
        if (!j.isEndSite || j.parent < 0)
            continue;
        const int parent = c.skeleton.find(source.joints[std::size_t(j.parent)].name);
        if (parent < 0 || c.skeleton.joints[std::size_t(parent)].isEndSite)
            continue;
        io::Joint e = j;
        e.parent = parent;
        c.skeleton.joints.push_back(e);
    }
    if (c.skeleton.size() == joints)
        return;
    c.resetTransforms(out.frameCount);
    for (int f = 0; f < out.frameCount; ++f)
        for (int j = 0; j < joints; ++j) {
            c.translation(f, j) = out.translation(f, j);
            c.rotation(f, j) = out.rotation(f, j);
        }
    out = std::move(c);
}

// fn(0) ... fn(n - 1), on up to two threads (the calling one and one more).
void forEachSample(int n, const std::function<void(int)>& fn)
{
    if (n < 2) {
        for (int i = 0; i < n; ++i)
            fn(i);
        return;
    }
    std::atomic<int> next { 0 };
    std::exception_ptr error;
    std::mutex errorMutex;
    auto work = [&] {
        for (int i = next++; i < n; i = next++) {
            try {
                fn(i);
            } catch (...) {
                const std::lock_guard lock(errorMutex);
                error = std::current_exception();
            }
        }
    };
    std::thread helper(work);
    work();
    helper.join();
    if (error)
        std::rethrow_exception(error);
}

std::filesystem::path executableDir()
{
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::filesystem::path() : exe.parent_path();
}

} // namespace

std::filesystem::path modelDirectory()
{
    if (const char* env = std::getenv("MOTIONSTYLE_MODELS"); env && *env)
        return env;
    const std::filesystem::path exe = executableDir();
    std::error_code ec;
    const std::filesystem::path fromHelper = (exe / MS_MODELS_FROM_HELPER).lexically_normal();
    if (std::filesystem::exists(fromHelper / kAutoencoderFile, ec))
        return fromHelper;
    return (exe / MS_MODELS_FROM_BIN).lexically_normal();
}

StyleSource StyleSource::fromReferences(std::vector<io::Clip> clips, std::vector<std::string> labels)
{
    StyleSource s;
    s.kind = Kind::Reference;
    s.references = std::move(clips);
    s.referenceLabels = std::move(labels);
    return s;
}

StyleSource StyleSource::fromLabel(std::string name)
{
    StyleSource s;
    s.kind = Kind::Label;
    s.label = std::move(name);
    return s;
}

StyleSource StyleSource::prior()
{
    return {};
}

struct Stylizer::Impl {
    std::unique_ptr<Networks> ae, gmr;
    std::unique_ptr<StylizerNets> nets;
    ModelFile file;
    bool bf16 = false;

    // Content features normalised for the autoencoder, padded, and encoded.
    struct Prepared {
        PoseFeatures features;
        int rows = 0; // feature rows of the content
        torch::Tensor z; // (1, dz, Tz), Tz even
        double sourceFps = kModelFps;
        int sourceFrames = 0;
    };

    torch::Tensor normalisedRows(const PoseFeatures& f, int minRows) const
    {
        const int rows = int(f.rows.rows());
        torch::Tensor x = torch::from_blob(const_cast<float*>(f.rows.data()), { rows, kFeatureDim }, torch::kFloat32);
        x = ((x - ae->mean) / ae->std).transpose(0, 1).unsqueeze(0).contiguous();
        // Replicate the last row up to a multiple of 8 rows (the stylizer halves the latent length).
        const int padded = std::max(minRows, (rows + 7) / 8 * 8);
        if (padded > rows)
            x = F::pad(x, F::PadFuncOptions({ 0, padded - rows }).mode(torch::kReplicate));
        return x;
    }

    // Feature rows per code frame: the autoencoder's codes are 4 rows long; the feature-space
    // ("without latent") stylizer works on the rows themselves.
    int rowsPerCode() const { return nets->featureSpace ? 1 : 4; }

    torch::Tensor encode(const torch::Tensor& x) const
    {
        if (nets->featureSpace)
            return x;
        const AutocastScope autocast(bf16);
        return ae->encoder->forward(aeInput(x), false).z.to(torch::kFloat32);
    }

    torch::Tensor decode(const torch::Tensor& z) const
    {
        if (nets->featureSpace)
            return z;
        const AutocastScope autocast(bf16);
        return ae->decoder->forward(z).to(torch::kFloat32);
    }

    StyleCode styleOf(const torch::Tensor& z, int label) const
    {
        const AutocastScope autocast(bf16);
        torch::Tensor oneHot;
        if (nets->supervised()) {
            oneHot = torch::zeros({ z.size(0), std::int64_t(nets->labels.size()) });
            oneHot.select(1, label).fill_(1.0f);
        }
        return nets->style->forward(z, oneHot);
    }

    // The content encoder's codes of content latents z (1, dz, Tz): whole, or in overlapping windows
    // (they do not depend on the style, so a live update reuses them).
    struct ContentCodes {
        torch::Tensor c; // the generator's first block on them (1 or W, gen1, window / 2)
        std::vector<std::int64_t> starts; // window starts in code frames; empty: whole
        std::int64_t Tz = 0, dz = 0, window = 0, hop = 0;
        std::vector<torch::Tensor> ramps; // each window's blend weights (window)
        torch::Tensor weight; // their sum per code frame (Tz)
    };

    ContentCodes contentCodes(const torch::Tensor& z) const
    {
        const AutocastScope autocast(bf16);
        ContentCodes cc;
        cc.Tz = z.size(2);
        cc.dz = z.size(1);
        const std::int64_t whole = kWholeRows / rowsPerCode();
        cc.window = kWindowRows / rowsPerCode();
        cc.hop = kHopRows / rowsPerCode();
        if (cc.Tz <= whole) {
            cc.c = nets->generator->contentPart(nets->content->forward(z));
            return cc;
        }
        for (std::int64_t s = 0;; s += cc.hop) {
            if (s + cc.window >= cc.Tz) {
                cc.starts.push_back(cc.Tz - cc.window); // Tz and the window are even: so is the start
                break;
            }
            cc.starts.push_back(s);
        }
        std::vector<torch::Tensor> windows;
        for (std::int64_t s : cc.starts)
            windows.push_back(z.slice(2, s, s + cc.window));
        cc.c = nets->generator->contentPart(nets->content->forward(torch::cat(windows, 0))); // (W, gen1, win/2)
        const std::int64_t W = std::int64_t(cc.starts.size()), overlap = cc.window - cc.hop;
        cc.weight = torch::zeros({ cc.Tz });
        for (std::int64_t i = 0; i < W; ++i) {
            torch::Tensor ramp = torch::ones({ cc.window });
            for (std::int64_t k = 0; k < overlap; ++k) {
                const float r = float(k + 1) / float(overlap + 1);
                if (i > 0)
                    ramp[k] = r;
                if (i + 1 < W)
                    ramp[cc.window - 1 - k] = std::min(ramp[cc.window - 1 - k].item<float>(), r);
            }
            const std::int64_t s = cc.starts[std::size_t(i)];
            cc.weight.slice(0, s, s + cc.window) += ramp;
            cc.ramps.push_back(ramp);
        }
        return cc;
    }

    // The generator's output for content codes and style vectors w (S, W): (S, dz, Tz). Windows are
    // batched and blended with linear ramps over the overlaps.
    torch::Tensor generate(const ContentCodes& cc, const torch::Tensor& w) const
    {
        const AutocastScope autocast(bf16);
        const std::int64_t S = w.size(0);
        if (cc.starts.empty())
            return nets->generator->forwardFrom(cc.c.expand({ S, -1, -1 }), w).to(torch::kFloat32);
        const torch::Tensor& c = cc.c;
        const std::int64_t W = std::int64_t(cc.starts.size()), window = cc.window;
        const torch::Tensor cs = c.unsqueeze(0).expand({ S, -1, -1, -1 }).reshape({ S * W, c.size(1), c.size(2) });
        const torch::Tensor ws = w.unsqueeze(1).expand({ -1, W, -1 }).reshape({ S * W, w.size(1) });
        const torch::Tensor out
            = nets->generator->forwardFrom(cs, ws).to(torch::kFloat32).reshape({ S, W, cc.dz, window });
        torch::Tensor acc = torch::zeros({ S, cc.dz, cc.Tz });
        for (std::int64_t i = 0; i < W; ++i) {
            const std::int64_t s = cc.starts[std::size_t(i)];
            acc.slice(2, s, s + window) += out.select(1, i) * cc.ramps[std::size_t(i)];
        }
        return acc / cc.weight;
    }

    Result<Prepared> prepare(const io::Clip& clip, int minFrames, const char* what) const
    {
        if (clip.frameCount < minFrames)
            return makeError(Error::Kind::Usage,
                std::string("a ") + what + " needs at least " + std::to_string(minFrames) + " frames; this one has "
                    + std::to_string(clip.frameCount));
        Result<PoseFeatures> f = computeFeatures(clip);
        if (!f) {
            Error e = f.error();
            e.message = "the " + std::string(what) + " is not on the model's skeleton (" + e.message
                + "); clips on other skeletons need retargeting, which is not supported yet";
            return e;
        }
        Prepared p;
        p.rows = int(f->rows.rows());
        if (p.rows < minFrames - 1)
            return makeError(Error::Kind::Usage,
                std::string("a ") + what + " needs at least " + std::to_string(minFrames) + " frames at 30 fps");
        p.sourceFps = clip.fps();
        p.sourceFrames = clip.frameCount;
        // The style encoder halves the latent length three times: give it at least 8 latent frames.
        p.z = encode(normalisedRows(*f, 32));
        p.features = std::move(*f);
        return p;
    }

    Result<std::unique_ptr<StylizePlan>> plan(const io::Clip& content, const StyleSource& style,
        const StylizeOptions& o, bool live, StylizeTimings& tm) const;
    Result<std::vector<StylizedClip>> render(
        const StylizePlan& p, double strength, double towardsWeight, StylizeTimings& tm) const;

    int labelIndex(const std::string& name) const
    {
        for (std::size_t i = 0; i < nets->labels.size(); ++i)
            if (nets->labels[i] == name)
                return int(i);
        return -1;
    }

    std::string labelList() const
    {
        std::string s;
        for (std::size_t i = 0; i < nets->labels.size(); ++i)
            s += (i ? ", " : "") + nets->labels[i];
        return s;
    }
};

Stylizer::Stylizer(std::unique_ptr<Impl> impl)
    : m_impl(std::move(impl))
{ }
Stylizer::Stylizer(Stylizer&&) noexcept = default;
Stylizer& Stylizer::operator=(Stylizer&&) noexcept = default;
Stylizer::~Stylizer() = default;

Result<Stylizer> Stylizer::load(const std::filesystem::path& stylizerFile, const std::filesystem::path& aeFile,
    const std::filesystem::path& gmrFile, int threads)
{
    try {
        if (threads > 0)
            at::set_num_threads(threads);
        auto impl = std::make_unique<Impl>();
        auto read = [](const std::filesystem::path& path, const char* role, std::unique_ptr<Networks>& out) -> Status {
            Result<ModelFile> f = loadModelFile(path);
            if (!f)
                return f.error();
            Result<std::unique_ptr<Networks>> n = readNetworks(*f);
            if (!n) {
                Error e = n.error();
                e.file = path;
                return e;
            }
            const bool isGmr = (*n)->kind == NetKind::Gmr;
            if (isGmr != (std::string(role) == "regressor"))
                return makeError(Error::Kind::Model, std::string("this is not the ") + role + " model", path);
            out = std::move(*n);
            return Ok {};
        };
        if (Status st = read(aeFile, "autoencoder", impl->ae); !st)
            return st.error();
        if (Status st = read(gmrFile, "regressor", impl->gmr); !st)
            return st.error();
        Result<ModelFile> sf = loadModelFile(stylizerFile);
        if (!sf)
            return sf.error();
        Result<std::unique_ptr<StylizerNets>> nets = readStylizer(*sf);
        if (!nets) {
            Error e = nets.error();
            e.file = stylizerFile;
            return e;
        }
        const std::string want = sf->get("stylizer.ae_fingerprint");
        if (!want.empty() && want != weightsFingerprint(*impl->ae))
            return makeError(Error::Kind::Model,
                "this stylizer was trained on a different autoencoder than " + aeFile.string() + " (it names '"
                    + sf->get("stylizer.ae_file") + "')",
                stylizerFile);
        impl->nets = std::move(*nets);
        impl->file = std::move(*sf);
        impl->file.tensors.clear();
        impl->ae->train(false);
        impl->gmr->train(false);
        return Stylizer(std::move(impl));
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("cannot build the stylizer: ") + e.what(), stylizerFile);
    }
}

Result<Stylizer> Stylizer::loadShipped(bool supervised, int threads, const std::filesystem::path& folder)
{
    const std::filesystem::path dir = folder.empty() ? modelDirectory() : folder;
    return load(dir / (supervised ? kSupervisedStylizerFile : kUnsupervisedStylizerFile), dir / kAutoencoderFile,
        dir / kRegressorFile, threads);
}

bool Stylizer::supervised() const
{
    return m_impl->nets->supervised();
}
const std::vector<std::string>& Stylizer::labels() const
{
    return m_impl->nets->labels;
}
const ModelFile& Stylizer::file() const
{
    return m_impl->file;
}
void Stylizer::setBf16(bool on)
{
    m_impl->bf16 = on;
}

long long Stylizer::parameterCount() const
{
    return m_impl->nets->parameterCount() + m_impl->ae->parameterCount() + m_impl->gmr->parameterCount();
}

Result<std::vector<float>> Stylizer::styleCode(const io::Clip& clip, const std::string& label) const
{
    const Impl& im = *m_impl;
    int index = 0;
    if (im.nets->supervised()) {
        index = im.labelIndex(label);
        if (index < 0)
            return makeError(Error::Kind::Usage,
                "the supervised stylizer needs the clip's style label (one of: " + im.labelList() + "); "
                    + (label.empty() ? "it has none" : "'" + label + "' is not one")
                    + ". The unsupervised stylizer takes any clip");
    }
    try {
        c10::InferenceMode guard;
        Result<Impl::Prepared> p = im.prepare(clip, kMinReferenceFrames, "style reference");
        if (!p)
            return p.error();
        const torch::Tensor mu = im.styleOf(p->z, index).mu[0].to(torch::kFloat32).contiguous();
        return std::vector<float>(mu.data_ptr<float>(), mu.data_ptr<float>() + mu.numel());
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("style encoding failed: ") + e.what());
    }
}

// Everything of one stylize call that does not depend on the strength and the interpolation
// weight: the content's features, latents and content codes, and the style vectors of the source,
// of the second source and of the content's own style.
struct StylizePlan {
    Stylizer::Impl::Prepared content;
    Stylizer::Impl::ContentCodes codes;
    io::Skeleton contentSkeleton; // for the end sites of the results
    torch::Tensor first, second, own; // (S, W), (S, W) or undefined, (1, W) or undefined
    std::string firstName, secondName;
    int samples = 1;
    unsigned long long seed = 1;
    bool cleanup = true, keepRaw = false;
};

Result<std::unique_ptr<StylizePlan>> Stylizer::Impl::plan(
    const io::Clip& content, const StyleSource& style, const StylizeOptions& o, bool live, StylizeTimings& tm) const
{
    if (o.samples < 1 || o.samples > 64)
        return makeError(Error::Kind::Usage, "samples must be 1 to 64");
    auto t = std::chrono::steady_clock::now();
    auto plan = std::make_unique<StylizePlan>();
    Result<Prepared> prepared = prepare(content, kMinContentFrames, "content clip");
    if (!prepared)
        return prepared.error();
    plan->content = std::move(*prepared);
    const Prepared& c = plan->content;
    tm.encodeMs = msSince(t);
    t = std::chrono::steady_clock::now();
    plan->codes = contentCodes(c.z);
    tm.generateMs = msSince(t); // the content encoder's part of the generation
    t = std::chrono::steady_clock::now();
    plan->contentSkeleton = content.skeleton;
    plan->samples = o.samples;
    plan->seed = o.seed;
    plan->cleanup = o.cleanup;
    plan->keepRaw = o.keepRaw;

    const int S = o.samples;
    const int styleSize = nets->sizes.style;
    const bool supervised = nets->supervised();
    const int labelCount = int(nets->labels.size());

    // Style vectors [code ; one-hot] of one source, one row per sample.
    auto vectorsOf = [&](const StyleSource& src, unsigned long long seed, std::string* name) -> Result<torch::Tensor> {
        torch::Tensor codes = torch::empty({ S, styleSize });
        int label = -1;
        switch (src.kind) {
        case StyleSource::Kind::Label: {
            if (!supervised)
                return makeError(Error::Kind::Usage,
                    "this stylizer has no labels (it is unsupervised); use a "
                    "reference clip or the prior, or the supervised model");
            label = labelIndex(src.label);
            if (label < 0)
                return makeError(
                    Error::Kind::Usage, "unknown style label '" + src.label + "'; the labels are: " + labelList());
            for (int i = 0; i < S; ++i)
                codes[i] = normalVector(styleSize, seed + std::uint64_t(i));
            *name = "label " + src.label;
            break;
        }
        case StyleSource::Kind::Prior: {
            if (supervised)
                return makeError(Error::Kind::Usage,
                    "prior sampling needs the unsupervised stylizer (the "
                    "supervised one draws styles per label: use a label)");
            for (int i = 0; i < S; ++i)
                codes[i] = normalVector(styleSize, seed + std::uint64_t(i));
            *name = "prior";
            break;
        }
        case StyleSource::Kind::Reference: {
            if (src.references.empty())
                return makeError(Error::Kind::Usage, "no reference clip");
            std::vector<torch::Tensor> mus, vars;
            std::vector<int> votes(std::size_t(std::max(1, labelCount)), 0);
            for (std::size_t r = 0; r < src.references.size(); ++r) {
                int refLabel = 0;
                if (supervised) {
                    const std::string l = r < src.referenceLabels.size() ? src.referenceLabels[r] : std::string();
                    refLabel = labelIndex(l);
                    if (refLabel < 0)
                        return makeError(Error::Kind::Usage,
                            "the supervised stylizer needs each reference's style label (one of: " + labelList() + "); "
                                + (l.empty() ? "reference " + std::to_string(r + 1) + " has none"
                                             : "'" + l + "' is not one")
                                + ". The unsupervised stylizer takes any clip");
                    ++votes[std::size_t(refLabel)];
                }
                Result<Impl::Prepared> p = prepare(src.references[r], kMinReferenceFrames, "style reference");
                if (!p)
                    return p.error();
                const StyleCode sc = styleOf(p->z, refLabel);
                mus.push_back(sc.mu[0]);
                vars.push_back(sc.logvar[0].exp());
            }
            const torch::Tensor mu = torch::stack(mus).mean(0);
            torch::Tensor var = torch::stack(vars).mean(0);
            if (mus.size() > 1)
                var = var + torch::stack(mus).var(0, /*unbiased=*/false);
            const torch::Tensor sd = var.sqrt();
            for (int i = 0; i < S; ++i)
                codes[i] = (i == 0 && !o.sampleAll) ? mu : mu + sd * normalVector(styleSize, seed + std::uint64_t(i));
            label = supervised ? int(std::max_element(votes.begin(), votes.end()) - votes.begin()) : -1;
            *name = src.references.size() == 1 ? "reference" : "references x" + std::to_string(src.references.size());
            break;
        }
        }
        torch::Tensor oneHot;
        if (supervised) {
            oneHot = torch::zeros({ S, labelCount });
            oneHot.select(1, label).fill_(1.0f);
        }
        return nets->styleVector(codes, oneHot);
    };

    Result<torch::Tensor> w = vectorsOf(style, o.seed, &plan->firstName);
    if (!w)
        return w.error();
    plan->first = *w;
    if (o.towards && (live || o.towardsWeight > 0)) {
        Result<torch::Tensor> other = vectorsOf(*o.towards, o.towardsSeed.value_or(o.seed), &plan->secondName);
        if (!other)
            return other.error();
        plan->second = *other;
    }
    if (live || o.strength < 1) {
        int own = 0;
        if (supervised) {
            const std::string name = !o.contentLabel.empty() ? o.contentLabel
                : labelIndex("normal") >= 0                  ? "normal"
                                                             : nets->labels.front();
            own = labelIndex(name);
            if (own < 0)
                return makeError(
                    Error::Kind::Usage, "unknown content style label '" + name + "'; the labels are: " + labelList());
        }
        const StyleCode sc = styleOf(c.z, own);
        torch::Tensor oneHot;
        if (supervised) {
            oneHot = torch::zeros({ 1, labelCount });
            oneHot.select(1, own).fill_(1.0f);
        }
        plan->own = nets->styleVector(sc.mu, oneHot);
    }
    tm.styleMs = msSince(t);
    return plan;
}

Result<std::vector<StylizedClip>> Stylizer::Impl::render(
    const StylizePlan& p, double strength, double towardsWeight, StylizeTimings& tm) const
{
    if (!(strength >= 0 && strength <= 1))
        return makeError(Error::Kind::Usage, "strength must be between 0 and 1");
    if (!(towardsWeight >= 0 && towardsWeight <= 1))
        return makeError(Error::Kind::Usage, "the interpolation weight must be between 0 and 1");
    auto t = std::chrono::steady_clock::now();
    const Prepared& c = p.content;
    const int S = p.samples;
    torch::Tensor target = p.first;
    std::string styleName = p.firstName;
    if (p.second.defined() && towardsWeight > 0) {
        target = (1 - towardsWeight) * target + towardsWeight * p.second;
        styleName += " to " + p.secondName + " " + std::to_string(int(std::lround(100 * towardsWeight))) + "%";
    }
    if (strength < 1) {
        target = strength * target + (1 - strength) * p.own;
        styleName += " at " + std::to_string(int(std::lround(100 * strength))) + "%";
    }
    tm.styleMs += msSince(t);
    t = std::chrono::steady_clock::now();

    const torch::Tensor zhat = generate(p.codes, target);
    tm.generateMs += msSince(t);
    t = std::chrono::steady_clock::now();

    torch::Tensor decoded = decode(zhat);
    const int rows = c.rows;
    // (S, 260, T) raw features of the generated motion.
    decoded = decoded.slice(2, 0, rows) * ae->std.view({ 1, -1, 1 }) + ae->mean.view({ 1, -1, 1 });
    tm.decodeMs = msSince(t);
    t = std::chrono::steady_clock::now();

    // Global motion: heading from the content, pace from the regressor on the generated pose.
    torch::Tensor contentRows
        = torch::from_blob(const_cast<float*>(c.features.rows.data()), { rows, kFeatureDim }, torch::kFloat32)
              .transpose(0, 1)
              .unsqueeze(0);
    decoded.slice(1, FeatureLayout::omega, FeatureLayout::omega + 1)
        .copy_(contentRows.slice(1, FeatureLayout::omega, FeatureLayout::omega + 1).expand({ S, -1, -1 }));
    {
        torch::Tensor x = (decoded - gmr->mean.view({ 1, -1, 1 })) / gmr->std.view({ 1, -1, 1 });
        x = padTime(x);
        const AutocastScope autocast(bf16);
        torch::Tensor v = gmr->regressor->forward(gmrInput(x)).to(torch::kFloat32).slice(2, 0, rows);
        v = v * gmr->std.slice(0, 1, 3).view({ 1, 2, 1 }) + gmr->mean.slice(0, 1, 3).view({ 1, 2, 1 });
        decoded.slice(1, FeatureLayout::vel2, FeatureLayout::vel2 + 2)
            .copy_(keepContentPath(contentRows.slice(1, FeatureLayout::vel2, FeatureLayout::vel2 + 2), v));
    }
    const torch::Tensor out = decoded.transpose(1, 2).contiguous(); // (S, T, 260)
    tm.globalMs = msSince(t);
    t = std::chrono::steady_clock::now();

    // The content's horizontal root step into each frame (cm): the clean-up keeps a result's pace
    // within kPaceRange of it.
    std::vector<double> contentSteps(std::size_t(rows + 1), 0.0);
    for (int f = 1; f <= rows; ++f)
        contentSteps[std::size_t(f)]
            = std::hypot(c.features.rows(f - 1, FeatureLayout::vel2), c.features.rows(f - 1, FeatureLayout::vel2 + 1));

    // Each sample's clip and clean-up on its own, two at a time (the networks' threads idle here).
    std::vector<StylizedClip> results(static_cast<std::size_t>(S));
    const float* generated = out.data_ptr<float>();
    forEachSample(S, [&](int i) {
        PoseFeatures pf;
        pf.frames = rows + 1;
        pf.placement = c.features.placement;
        pf.skeleton = c.features.skeleton;
        pf.rows.resize(rows, kFeatureDim);
        std::memcpy(pf.rows.data(), generated + std::size_t(i) * std::size_t(rows) * kFeatureDim,
            std::size_t(rows) * kFeatureDim * sizeof(float));
        StylizedClip& r = results[std::size_t(i)];
        r.clip = featuresToClip(pf);
        r.clip.sourceFormat = "stylized";
        if (p.keepRaw) {
            r.features.assign(pf.rows.data(), pf.rows.data() + pf.rows.size());
            r.featureRows = rows;
            r.raw = r.clip;
            addEndSites(r.raw, p.contentSkeleton);
        }
        if (p.cleanup) {
            std::vector<std::array<float, 4>> predicted(std::size_t(rows + 1));
            for (int f = 0; f <= rows; ++f)
                for (int k = 0; k < 4; ++k)
                    predicted[std::size_t(f)][std::size_t(k)]
                        = pf.rows(std::min(f, rows - 1), FeatureLayout::contacts + k);
            cleanUpFeet(r.clip, plantedFeet(r.clip, predicted), kModelLegs, &contentSteps);
        }
        addEndSites(r.clip, p.contentSkeleton);
        // Back to the content's frame rate and frame count.
        if (std::abs(c.sourceFps - kModelFps) > 1e-6) {
            r.clip = io::resample(r.clip, c.sourceFps);
            if (r.clip.frameCount != c.sourceFrames) {
                io::Clip fixed = r.clip;
                fixed.resetTransforms(c.sourceFrames);
                for (int f = 0; f < c.sourceFrames; ++f)
                    for (int j = 0; j < fixed.skeleton.size(); ++j) {
                        const int src = std::min(f, r.clip.frameCount - 1);
                        fixed.translation(f, j) = r.clip.translation(src, j);
                        fixed.rotation(f, j) = r.clip.rotation(src, j);
                    }
                r.clip = std::move(fixed);
            }
        }
        r.seed = p.seed + std::uint64_t(i);
        r.style = styleName;
    });
    tm.cleanupMs = msSince(t);
    return results;
}

Result<std::vector<StylizedClip>> Stylizer::stylize(
    const io::Clip& content, const StyleSource& style, const StylizeOptions& o, StylizeTimings* timings) const
{
    const Impl& im = *m_impl;
    if (!(o.strength >= 0 && o.strength <= 1))
        return makeError(Error::Kind::Usage, "strength must be between 0 and 1");
    if (!(o.towardsWeight >= 0 && o.towardsWeight <= 1))
        return makeError(Error::Kind::Usage, "the interpolation weight must be between 0 and 1");
    try {
        c10::InferenceMode guard;
        StylizeTimings tm;
        const auto t0 = std::chrono::steady_clock::now();
        Result<std::unique_ptr<StylizePlan>> plan = im.plan(content, style, o, false, tm);
        if (!plan)
            return plan.error();
        Result<std::vector<StylizedClip>> results = im.render(**plan, o.strength, o.towardsWeight, tm);
        tm.totalMs = msSince(t0);
        if (timings && results)
            *timings = tm;
        return results;
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("stylization failed: ") + e.what());
    }
}

// --- Live -----------------------------------------------------------------------------------------

LiveStylizer::LiveStylizer(const Stylizer* stylizer, std::unique_ptr<StylizePlan> plan)
    : m_stylizer(stylizer)
    , m_plan(std::move(plan))
{ }
LiveStylizer::LiveStylizer(LiveStylizer&&) noexcept = default;
LiveStylizer& LiveStylizer::operator=(LiveStylizer&&) noexcept = default;
LiveStylizer::~LiveStylizer() = default;

Result<LiveStylizer> LiveStylizer::prepare(
    const Stylizer& stylizer, const io::Clip& content, const StyleSource& style, const StylizeOptions& options)
{
    try {
        c10::InferenceMode guard;
        StylizeTimings tm;
        Result<std::unique_ptr<StylizePlan>> plan = stylizer.m_impl->plan(content, style, options, true, tm);
        if (!plan)
            return plan.error();
        return LiveStylizer(&stylizer, std::move(*plan));
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("stylization failed: ") + e.what());
    }
}

bool LiveStylizer::interpolates() const
{
    return m_plan->second.defined();
}

int LiveStylizer::samples() const
{
    return m_plan->samples;
}

Result<std::vector<StylizedClip>> LiveStylizer::update(
    double strength, double towardsWeight, StylizeTimings* timings) const
{
    try {
        c10::InferenceMode guard;
        StylizeTimings tm;
        const auto t0 = std::chrono::steady_clock::now();
        Result<std::vector<StylizedClip>> results = m_stylizer->m_impl->render(*m_plan, strength, towardsWeight, tm);
        tm.totalMs = msSince(t0);
        if (timings && results)
            *timings = tm;
        return results;
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("stylization failed: ") + e.what());
    }
}

} // namespace ms::model
