#pragma once
// The motion autoencoder (AE / VAE) and the global motion regressor (GMR): training and inference.
// No torch here: the LibTorch modules live in model/*.cpp, behind this torch-free header.
//
// Networks follow the official GenMoStyle implementation:
//   encoder  normalised features [0, 256) -> Conv(k3, s2) 256->h1 -> Conv(k3, s2) h1->h2 -> 1x1 -> z
//            (Dropout 0.2 before LReLU 0.2, reflection padding; the VAE's 1x1 gives mu and log var)
//   decoder  z -> Conv(k3) dz->h2 -> up x2, Conv(k3) h2->h2 -> up x2, Conv(k3) h2->h1 -> 1x1 -> 260
//   GMR      omega + [3, 256) (254 ch) -> Conv k3 -> 512 -> 256 -> 128 -> 1x1 (no bias) -> v_x, v_z
// Paper sizes: h1 = 384, h2 = 512, dz = 512.

#include "model/dataset.h"
#include "model/distributed.h"
#include "model/features.h"
#include "model/model_file.h"

#include "io/error.h"

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ms::model {

enum class NetKind { Ae, Vae, Gmr };
const char* toString(NetKind kind);

struct NetSizes {
    int hidden1 = 384; // encoder E1 output, decoder D3 output
    int hidden2 = 512; // encoder E2 output, decoder D1/D2 width
    int latent = 512; // dz
    int gmr1 = 512, gmr2 = 256, gmr3 = 128;
};

// Everything a training run reads: raw (unnormalised) features, mirrored copies included in train.
struct TrainingSet {
    std::vector<FeatureClip> train;
    std::vector<FeatureClip> val;
    Normalisation norm;
    ModelSkeleton skeleton = bandaiSkeleton();
    std::vector<std::string> contentLabels, styleLabels, sources;
    std::string splitFile; // where the split was written, recorded in the model
};

struct TrainOptions {
    NetKind kind = NetKind::Ae;
    NetSizes sizes;
    int steps = 20000;
    int batch = 16;
    double learningRate = 0; // 0: 1e-4 for AE/VAE, 2e-4 for the GMR (section 2, 3)
    std::vector<int> windows { 64, 32 }; // training window lengths (frames of features)
    std::vector<double> windowWeights { 0.75, 0.25 };
    int validateEvery = 500;
    int logEvery = 50;
    unsigned long long seed = 1;
    int threads = 2;
    bool bf16 = false; // CPU autocast to bfloat16
    bool resume = false;
    double maxMinutes = 0; // stop (with a checkpoint) after this wall time; 0 = no limit
    std::filesystem::path out; // best model; OUT.last.msm and OUT.opt.pt hold the resume state
    double lambdaSparsity = 1e-3, lambdaSmooth = 1e-3, lambdaKld = 1e-3;
    double noiseProb = 0.5, noiseScale = 0.1; // GMR input noise
    double gradClip = 0.5;
    bool storeHalf = false; // write weights as float16
    const std::atomic<bool>* stop = nullptr; // polled every step (e.g. set by SIGINT)
    // Data-parallel training (model/distributed.h): `batch` is the global batch, each rank trains on
    // batch / world items of it; only rank 0 writes files. Null: one process.
    std::shared_ptr<ProcessGroup> group;
};

// Where a training run's time went: seconds summed over this run's steps, phase by phase, and
// over its validation passes and file writes. The run's last log line shows it per step.
struct StepProfile {
    int steps = 0;
    double batch = 0; // drawing the batch and gathering its windows into tensors
    double forward = 0; // the loss
    double backward = 0; // the gradients
    double allreduce = 0; // averaging the gradients over the ranks (0 in one process)
    double optimizer = 0; // gradient clipping and the optimiser's step
    int validations = 0;
    double validation = 0; // all validation passes
    int writes = 0;
    double files = 0; // writing the best model and the checkpoints
    double wall = 0, cpu = 0; // the whole run: wall time and this process's CPU time (its share on a busy machine)
};

struct TrainReport {
    int steps = 0; // total steps done (including earlier runs when resumed)
    int bestStep = 0;
    double bestValLoss = 0;
    double lastTrainLoss = 0;
    double seconds = 0; // this run's wall time
    double totalSeconds = 0; // all runs
    long long parameters = 0;
    StepProfile profile; // this run's
};

using LogFn = std::function<void(const std::string&)>;
// "1h05m" / "3m07s" for progress lines; "?" when unknown.
std::string formatDuration(double seconds);
Result<TrainReport> train(const TrainingSet& data, const TrainOptions& options, const LogFn& log);

// Inference with a trained model file. All inputs and outputs are raw feature rows (x 260), the
// normalisation is applied inside. Any row count >= 1 works: the networks pad to a multiple of 4
// (at least 8) by repeating the last row and trim the output back.
class MotionModel
{
public:
    static Result<MotionModel> load(const std::filesystem::path& file, int threads = 2);
    // Builds a model with random weights (tests).
    static MotionModel create(NetKind kind, const NetSizes& sizes, unsigned long long seed);

    MotionModel(MotionModel&&) noexcept;
    MotionModel& operator=(MotionModel&&) noexcept;
    ~MotionModel();

    NetKind kind() const;
    const ModelFile& file() const; // header, skeleton, labels, normalisation (weights not kept here)
    long long parameterCount() const;

    // AE / VAE (the VAE decodes its mean): rows x 260 -> rows x 260.
    Result<std::vector<float>> reconstruct(const float* rows, int count) const;
    // AE / VAE: latent codes, latent x ceil(padded / 4), row-major.
    Result<std::vector<float>> encode(const float* rows, int count, int* latentFrames = nullptr) const;
    // GMR: rows x 260 (uses omega and [3, 256)) -> rows x 2 raw (v_x, v_z).
    Result<std::vector<float>> predictRootVelocity(const float* rows, int count) const;

    // The model as a file (weights included), e.g. to save a freshly created model.
    ModelFile toFile() const;

private:
    struct Impl;
    explicit MotionModel(std::unique_ptr<Impl>);
    std::unique_ptr<Impl> m_impl;
};

// Frames after padding for the networks: a multiple of 4, at least 8.
int paddedLength(int frames);

} // namespace ms::model
