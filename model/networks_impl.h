#pragma once
// Internal: the LibTorch modules. Included only by model/*.cpp (never by a public header).

#include "model/motion_model.h"

#include <torch/torch.h>

namespace ms::model::detail {

struct EncoderOut {
    torch::Tensor z, mu, logvar; // mu/logvar undefined for the AE
};

class MotionEncoderImpl : public torch::nn::Module
{
public:
    MotionEncoderImpl(const NetSizes& s, bool vae);
    // x: (B, 256, T) with T a multiple of 4 -> z (B, dz, T / 4). `sample`: VAE draws z, else z = mu.
    EncoderOut forward(const torch::Tensor& x, bool sample);

private:
    bool m_vae;
    int m_latent;
    torch::nn::Conv1d e1 { nullptr }, e2 { nullptr }, e3 { nullptr };
};
TORCH_MODULE(MotionEncoder);

class MotionDecoderImpl : public torch::nn::Module
{
public:
    explicit MotionDecoderImpl(const NetSizes& s);
    torch::Tensor forward(const torch::Tensor& z); // (B, dz, Tz) -> (B, 260, 4 Tz)

private:
    torch::nn::Conv1d d1 { nullptr }, d2 { nullptr }, d3 { nullptr }, d4 { nullptr };
};
TORCH_MODULE(MotionDecoder);

class GlobalRegressorImpl : public torch::nn::Module
{
public:
    explicit GlobalRegressorImpl(const NetSizes& s);
    torch::Tensor forward(const torch::Tensor& x); // (B, 254, T) -> (B, 2, T)

private:
    torch::nn::Conv1d r1 { nullptr }, r2 { nullptr }, r3 { nullptr }, r4 { nullptr };
};
TORCH_MODULE(GlobalRegressor);

// All networks of one model kind, with the normalisation as buffers.
struct Networks {
    NetKind kind = NetKind::Ae;
    NetSizes sizes;
    MotionEncoder encoder { nullptr };
    MotionDecoder decoder { nullptr };
    GlobalRegressor regressor { nullptr };
    torch::Tensor mean, std; // (260)

    Networks(NetKind k, const NetSizes& s);
    std::vector<torch::Tensor> parameters() const;
    std::vector<std::pair<std::string, torch::Tensor>> namedParameters() const;
    void train(bool on);
    long long parameterCount() const;
};

void xavierInit(torch::nn::Module& m);

// Random draws of data-parallel training (model/distributed.h): while a BatchShardScope is alive, this
// thread's batches are the items [rank b, (rank + 1) b) of a global batch of world b items, and the
// noise of a batch is drawn for the whole global batch and sliced, so that every rank's generator
// advances alike and W ranks draw exactly what one process with the global batch draws. Without a
// scope (inference, one process) these are torch::randn_like and torch::dropout.
struct BatchShard {
    std::int64_t rank = 0, world = 1;
};
class BatchShardScope
{
public:
    explicit BatchShardScope(BatchShard shard);
    ~BatchShardScope();
    BatchShardScope(const BatchShardScope&) = delete;
    BatchShardScope& operator=(const BatchShardScope&) = delete;

private:
    BatchShard m_previous;
};
torch::Tensor shardedRandnLike(const torch::Tensor& x);
torch::Tensor shardedDropout(const torch::Tensor& x, double p, bool training);
// Layer pieces shared by every network of the project: LeakyReLU(0.2), reflection padding of one
// frame on each side, nearest-neighbour upsampling x2 in time, a Conv1d.
torch::Tensor lrelu(const torch::Tensor& x);
torch::Tensor reflect1(const torch::Tensor& x);
torch::Tensor up2(const torch::Tensor& x);
torch::nn::Conv1d conv(int in, int out, int k, int stride = 1, int pad = 0, bool bias = true);
// (B, C, T) -> replicate-padded to paddedLength(T).
torch::Tensor padTime(const torch::Tensor& x);
// (B, 260, T) normalised features -> network inputs.
torch::Tensor aeInput(const torch::Tensor& x); // channels [0, 256)
torch::Tensor gmrInput(const torch::Tensor& x); // channels {0} + [3, 256)

// A tensor as a model-file entry (float32 in memory; float16 on disk when storeHalf), and back into
// a tensor of the same shape (an error names a missing or mis-shaped tensor).
NamedTensor toNamedTensor(const std::string& name, const torch::Tensor& t, bool storeHalf);
Status copyTensor(const ModelFile& file, const std::string& name, torch::Tensor& dst);

// Weights and sizes to/from a ModelFile (the header keys net.*).
void writeNetworks(const Networks& n, ModelFile& file, bool storeHalf);
Result<std::unique_ptr<Networks>> readNetworks(const ModelFile& file);

NetKind kindFromString(const std::string& s, bool* ok);

// bfloat16 autocast on the CPU for the scope's lifetime (a no-op when `on` is false).
class AutocastScope
{
public:
    explicit AutocastScope(bool on);
    ~AutocastScope();
    AutocastScope(const AutocastScope&) = delete;
    AutocastScope& operator=(const AutocastScope&) = delete;

private:
    bool m_on;
};

} // namespace ms::model::detail
