#pragma once
// The generative latent stylizer: training and inference. No torch here (the modules live in
// model/stylizer_*.cpp).
//
// The stylizer works on the latent codes of a frozen motion autoencoder (model/motion_model.h): a
// content encoder keeps the timing of the motion and drops its style (instance normalisation), a
// probabilistic style encoder summarises a clip's style as a Gaussian (mean, log variance), and a
// generator rebuilds latent codes from a content code and a style code, every layer modulated by
// AdaIN. The supervised variant also feeds the one-hot style label to the style encoder and the
// generator; the unsupervised one has no labels and samples styles from the prior N(0, I).
// Decoded latents give pose features; the root's heading comes from the content and its pace from the
// global motion regressor.

#include "model/distributed.h"
#include "model/motion_model.h"

#include "io/clip.h"

#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ms::model {

struct StylizerSizes {
    int latent = 512; // the autoencoder's dz
    int mid1 = 768, mid2 = 512; // content encoder widths
    int style1 = 768, style2 = 768, style = 512; // style encoder widths and the style code size
    int gen1 = 768, gen2 = 1024, gen3 = 768; // generator widths
};

// The network design (model/stylizer_impl.h). Paper: instance normalisation in the content encoder
// and AdaIN in the generator, as published; a pose held for a whole window then cannot pass through
// the content code (its time mean is removed) and travels in the style code, which a new style
// replaces: a raised arm drops. PoseKeeping: no instance normalisation; the content code keeps held
// poses, the style modulates the generator's activations without replacing their means.
enum class StylizerDesign { Paper, PoseKeeping };
const char* toString(StylizerDesign d);

// Loss weights. Defaults: the paper's supervised setting; unsupervisedWeights() gives the other.
struct StylizerLossWeights {
    double reconstruction = 1.0; // latent and motion space, both inputs
    double homoStyle = 1.0; // KL(N1 || N2) between two clips of one style (of one take when unlabelled)
    double cycle = 0.1; // swap and cycle reconstruction
    double prior = 0.1; // KL of each style posterior to N(0, I)
    // The swap's style target (labelled clips): the restyled window's per-channel time mean and
    // spread must move as far as the same action's real clips move between the two styles.
    double styleTarget = 1.0;
    // The swap and prior outputs must keep the content's content code (the action stays the action).
    double contentKeep = 1.0;
};
StylizerLossWeights supervisedWeights();
StylizerLossWeights unsupervisedWeights();

struct StylizerTrainOptions {
    bool supervised = true;
    // The "without latent" ablation: train the same networks on the normalised pose features
    // directly (the autoencoder then only supplies the normalisation).
    bool featureSpace = false;
    StylizerDesign design = StylizerDesign::PoseKeeping;
    StylizerSizes sizes;
    std::optional<StylizerLossWeights> weights; // default: by `supervised`
    std::filesystem::path autoencoder; // the frozen AE (ae or vae model file)
    int steps = 6000;
    int batch = 16; // even: the swap pairs items 2k and 2k+1
    double learningRate = 1e-4;
    int window = 64; // frames, a multiple of 8
    int validateEvery = 250;
    int logEvery = 25;
    unsigned long long seed = 1;
    int threads = 2;
    bool bf16 = false;
    bool resume = false;
    double maxMinutes = 0;
    double gradClip = 0.5;
    bool storeHalf = false;
    std::filesystem::path out;
    const std::atomic<bool>* stop = nullptr;
    // Data-parallel training (model/distributed.h): `batch` is the global batch, each rank trains on
    // batch / world items of it (an even number); only rank 0 writes files. Null: one process.
    std::shared_ptr<ProcessGroup> group;
};

// The loss terms of one step (or the validation mean), each before its weight.
struct StylizerLosses {
    double total = 0;
    double recLatent = 0, recMotion = 0, cycLatent = 0, cycMotion = 0, klPrior = 0, homoStyle = 0;
    double styleTarget = 0, contentKeep = 0;
};

struct StylizerTrainReport {
    int steps = 0;
    int bestStep = 0;
    double bestValLoss = 0;
    StylizerLosses first, last; // mean of the first and the last logging interval
    double seconds = 0, totalSeconds = 0;
    long long parameters = 0;
    StepProfile profile; // this run's
};

// Trains on `data` (feature clips with style labels when supervised). Normalisation comes from the
// autoencoder; data.norm is ignored.
Result<StylizerTrainReport> trainStylizer(
    const TrainingSet& data, const StylizerTrainOptions& options, const LogFn& log);

// A stylizer with random weights for `autoencoder` (tests, benchmarks): labels empty = unsupervised.
// The header's stylizer.parameters lists the content encoder's, style encoder's and generator's counts.
Result<ModelFile> createStylizerFile(const StylizerSizes& sizes, const std::vector<std::string>& labels,
    const std::filesystem::path& autoencoder, unsigned long long seed, bool storeHalf = false,
    bool featureSpace = false, StylizerDesign design = StylizerDesign::PoseKeeping);

// --- Inference ------------------------------------------------------------------------------------

// The folder of the shipped models: $MOTIONSTYLE_MODELS when set, else share/motionstyle/models
// found from the running program's folder: bin/ (installed, or the build tree, where it links to the
// sources') or libexec/motionstyle (the installed motionstyle-model).
std::filesystem::path modelDirectory();

// The shipped files in that folder.
inline constexpr const char* kAutoencoderFile = "ae.msm";
inline constexpr const char* kRegressorFile = "gmr.msm";
inline constexpr const char* kSupervisedStylizerFile = "stylizer-supervised.msm";
inline constexpr const char* kUnsupervisedStylizerFile = "stylizer-unsupervised.msm";
// The "without latent" ablation (StylizerTrainOptions::featureSpace), for the evaluation only.
inline constexpr const char* kWithoutLatentStylizerFile = "stylizer-without-latent.msm";

// Where the style comes from.
struct StyleSource {
    enum class Kind { Reference, Label, Prior };
    Kind kind = Kind::Prior;
    // Reference: one clip, or several whose mean style code is used (samples then spread as the
    // clips' codes spread). The supervised model also needs each reference's style label.
    std::vector<io::Clip> references;
    std::vector<std::string> referenceLabels;
    std::string label; // Label: one of Stylizer::labels()

    static StyleSource fromReferences(std::vector<io::Clip> clips, std::vector<std::string> labels = {});
    static StyleSource fromLabel(std::string name);
    static StyleSource prior();
};

struct StylizeOptions {
    int samples = 1; // 1 to 64
    unsigned long long seed = 1; // sample i draws with seed + i
    double strength = 1.0; // 0: the content's own style, 1: the target's, between: a mix
    bool cleanup = true; // contact-locked feet with two-bone IK
    // Reference styles: sample 0 is the mean code (deterministic); other samples draw from the
    // spread. With sampleAll, sample 0 draws too.
    bool sampleAll = false;
    // Interpolation: mix the target style code with a second source's (0 = only the first).
    std::optional<StyleSource> towards;
    double towardsWeight = 0.0;
    // The second source's seed (default: seed): two draws of the prior, or of one label, need two.
    std::optional<unsigned long long> towardsSeed;
    // Supervised model: the content's own style label (for strength < 1). Default: "normal" when
    // the model knows it, else its first label.
    std::string contentLabel;
    // Also return the generated features and the clip before the clean-up (StylizedClip::features,
    // ::raw): the evaluation scores both; stylizing for a user does not need the copies.
    bool keepRaw = false;
};

struct StylizedClip {
    io::Clip clip; // the content's frame count and frame rate, on the model skeleton
    unsigned long long seed = 0;
    std::string style; // "label elderly", "prior", "reference walk_happy_01", ...
    // With StylizeOptions::keepRaw: the generated pose features (rows x kFeatureDim, 30 fps, the
    // regressor's root velocity) and the clip they make before the foot clean-up (at 30 fps).
    std::vector<float> features;
    int featureRows = 0;
    io::Clip raw;
};

// Measured on one stylized sample, for reports and tests.
struct StylizeTimings {
    double encodeMs = 0, styleMs = 0, generateMs = 0, decodeMs = 0, globalMs = 0, cleanupMs = 0, totalMs = 0;
};

class Stylizer
{
public:
    // The stylizer model and the autoencoder and regressor it works with (the stylizer checks that
    // the autoencoder is the one it was trained on). threads: LibTorch's intra-op threads.
    static Result<Stylizer> load(const std::filesystem::path& stylizerFile, const std::filesystem::path& aeFile,
        const std::filesystem::path& gmrFile, int threads = 2);
    // The shipped supervised or unsupervised stylizer from modelDirectory() (or `folder`).
    static Result<Stylizer> loadShipped(bool supervised, int threads = 2, const std::filesystem::path& folder = {});

    Stylizer(Stylizer&&) noexcept;
    Stylizer& operator=(Stylizer&&) noexcept;
    ~Stylizer();

    bool supervised() const;
    const std::vector<std::string>& labels() const; // empty when unsupervised
    const ModelFile& file() const; // the stylizer's header (no weights)
    long long parameterCount() const; // stylizer, autoencoder and regressor

    // Restyles `content` (the model skeleton: Bandai-Namco joint names; at least 16 frames, any
    // length). Returns `samples` clips with the content's frame count.
    Result<std::vector<StylizedClip>> stylize(const io::Clip& content, const StyleSource& style,
        const StylizeOptions& options, StylizeTimings* timings = nullptr) const;

    // The style code of `clip` as a style reference is encoded (the style encoder's mean over the
    // whole clip, StylizerSizes::style values): the clip on the model skeleton, at least
    // kMinReferenceFrames frames. The supervised model also needs the clip's style label.
    Result<std::vector<float>> styleCode(const io::Clip& clip, const std::string& label = {}) const;

    // Runs everything in bfloat16 where the CPU supports it (faster; outputs differ from fp32 by
    // well under a millimetre on the shipped models: measured by `motionstyle bench`).
    void setBf16(bool on);

private:
    friend class LiveStylizer;
    friend struct StylizePlan;
    struct Impl;
    explicit Stylizer(std::unique_ptr<Impl>);
    std::unique_ptr<Impl> m_impl;
};

// Minimum frames of a content clip and of a style reference.
inline constexpr int kMinContentFrames = 16;
inline constexpr int kMinReferenceFrames = 32;

} // namespace ms::model
