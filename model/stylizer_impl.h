#pragma once
// Internal: the stylizer's LibTorch modules (content encoder, style encoder, AdaIN generator).
// Included only by model/*.cpp.
//
// Shapes for a T-frame window (z: latent x T/4, T a multiple of 8), S style labels (0 unsupervised):
//   content encoder  z -> Conv k3 s2 (reflect) -> IN -> LReLU -> 1x1 -> IN -> LReLU -> 1x1   c: 512 x T/8
//   style encoder    z -> Conv k3 s2 -> LReLU -> [+ one-hot label over time] -> Conv k3 s2 -> LReLU
//                      -> Conv k3 s2 -> LReLU -> mean over time -> dense -> (mu, logvar)      512 each
//   generator        c -> [Conv k3 -> LReLU -> AdaIN(w)] x2 -> up x2 -> Conv k3 -> LReLU -> AdaIN(w)
//                      -> 1x1                                                                 512 x T/4
// with w = [style code ; one-hot label] and AdaIN(x) = gamma(w) * IN(x) + beta(w).
//
// Two designs share these shapes (StylizerDesign): the paper's, above, and the pose-keeping one,
// which drops every instance normalisation (content encoder and generator) so that what a window
// holds for its whole length (an arm kept up, the lean of a walk) stays in the content code; the
// style then modulates the generator's activations, h' = gamma(w) * h + beta(w), instead of
// replacing their time means.

#include "model/networks_impl.h"
#include "model/stylizer.h"

namespace ms::model::detail {

// Instance normalisation over time, per item and channel, in float32 whatever the input precision.
torch::Tensor instanceNorm(const torch::Tensor& x);

class ContentEncoderImpl : public torch::nn::Module
{
public:
    ContentEncoderImpl(const StylizerSizes& s, StylizerDesign design);
    torch::Tensor forward(const torch::Tensor& z); // (B, dz, Tz) -> (B, content, Tz / 2)

private:
    bool m_normalise;
    torch::nn::Conv1d c1 { nullptr }, c2 { nullptr }, c3 { nullptr };
};
TORCH_MODULE(ContentEncoder);

struct StyleCode {
    torch::Tensor mu, logvar; // (B, style)
};

class StyleEncoderImpl : public torch::nn::Module
{
public:
    StyleEncoderImpl(const StylizerSizes& s, int labels);
    // z (B, dz, Tz); label one-hot (B, S) or undefined when unsupervised.
    StyleCode forward(const torch::Tensor& z, const torch::Tensor& label);

private:
    int m_labels, m_style;
    torch::nn::Conv1d s1 { nullptr }, s2 { nullptr }, s3 { nullptr }, s5 { nullptr };
};
TORCH_MODULE(StyleEncoder);

class AdaInImpl : public torch::nn::Module
{
public:
    // normalise: AdaIN (the paper's); otherwise the modulation keeps the activations' time means.
    AdaInImpl(int styleWidth, int channels, bool normalise);
    torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& w); // x (B, C, T), w (B, W)
    // gamma(w) * x + beta(w) on x as forward() normalised it (or not), computed before.
    torch::Tensor modulate(const torch::Tensor& prepared, const torch::Tensor& w);

private:
    int m_channels;
    bool m_normalise;
    torch::nn::Linear affine { nullptr };
};
TORCH_MODULE(AdaIn);

class GeneratorImpl : public torch::nn::Module
{
public:
    GeneratorImpl(const StylizerSizes& s, int labels, StylizerDesign design);
    torch::Tensor forward(const torch::Tensor& c, const torch::Tensor& w); // (B, content, Tc) -> (B, dz, 2 Tc)
    // forward() in two parts: the first block's normalised activations depend on the content codes
    // only (the style enters at its AdaIN), so samples and live updates share them.
    torch::Tensor contentPart(const torch::Tensor& c); // (B, gen1, Tc)
    torch::Tensor forwardFrom(const torch::Tensor& contentPart, const torch::Tensor& w);

private:
    bool m_normalise;
    torch::nn::Conv1d g1 { nullptr }, g2 { nullptr }, g3 { nullptr }, g4 { nullptr };
    AdaIn a1 { nullptr }, a2 { nullptr }, a3 { nullptr };
};
TORCH_MODULE(Generator);

struct StylizerNets {
    StylizerSizes sizes;
    std::vector<std::string> labels; // empty: unsupervised
    // The "without latent" ablation: the same networks on normalised pose features (260 x T) instead
    // of autoencoder codes (dz x T/4); the autoencoder then only supplies the normalisation.
    bool featureSpace = false;
    StylizerDesign design = StylizerDesign::Paper;
    ContentEncoder content { nullptr };
    StyleEncoder style { nullptr };
    Generator generator { nullptr };

    StylizerNets(const StylizerSizes& s, std::vector<std::string> labelNames, StylizerDesign d);
    bool supervised() const { return !labels.empty(); }
    // w = [code ; one-hot] (supervised) or the code alone.
    torch::Tensor styleVector(const torch::Tensor& code, const torch::Tensor& oneHot) const;
    std::vector<std::pair<std::string, torch::Tensor>> namedParameters() const;
    void train(bool on);
    long long parameterCount() const;
};

// Weights and sizes to/from a ModelFile (net.kind "stylizer", keys stylizer.*; labels in styleLabels;
// stylizer.space "latent" or "features"; stylizer.design "paper" or "pose-keeping", "paper" when
// absent: files written before the second design).
void writeStylizer(const StylizerNets& n, ModelFile& file, bool storeHalf);
Result<std::unique_ptr<StylizerNets>> readStylizer(const ModelFile& file);

// A fingerprint of an autoencoder's weights, so that a stylizer refuses a different autoencoder.
std::string weightsFingerprint(const Networks& ae);

} // namespace ms::model::detail
