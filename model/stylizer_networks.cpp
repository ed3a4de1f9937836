// The stylizer's LibTorch modules and their model-file form.

#include "model/stylizer_impl.h"

#include <cstring>
#include <sstream>

namespace ms::model {

// The paper's final settings for the first four, but the unsupervised prior KL at 0.1 (the paper's
// 0.01 leaves prior draws far from every real style); the style target and content keeping at 1.
StylizerLossWeights supervisedWeights()
{
    return { 1.0, 1.0, 0.1, 0.1, 1.0, 1.0 };
}
StylizerLossWeights unsupervisedWeights()
{
    return { 1.0, 0.1, 1.0, 0.1, 1.0, 1.0 };
}

const char* toString(StylizerDesign d)
{
    return d == StylizerDesign::Paper ? "paper" : "pose-keeping";
}

namespace detail {

torch::Tensor instanceNorm(const torch::Tensor& x)
{
    const torch::Tensor f = x.to(torch::kFloat32);
    const torch::Tensor mean = f.mean(2, /*keepdim=*/true);
    const torch::Tensor var = (f - mean).pow(2).mean(2, /*keepdim=*/true);
    return (f - mean) * torch::rsqrt(var + 1e-5);
}

ContentEncoderImpl::ContentEncoderImpl(const StylizerSizes& s, StylizerDesign design)
    : m_normalise(design == StylizerDesign::Paper)
{
    c1 = register_module("c1", conv(s.latent, s.mid1, 3, 2));
    c2 = register_module("c2", conv(s.mid1, s.mid2, 1));
    c3 = register_module("c3", conv(s.mid2, s.mid2, 1));
}

torch::Tensor ContentEncoderImpl::forward(const torch::Tensor& z)
{
    auto norm = [this](const torch::Tensor& x) { return m_normalise ? instanceNorm(x) : x; };
    torch::Tensor h = lrelu(norm(c1(reflect1(z))));
    h = lrelu(norm(c2(h)));
    return c3(h);
}

StyleEncoderImpl::StyleEncoderImpl(const StylizerSizes& s, int labels)
    : m_labels(labels)
    , m_style(s.style)
{
    s1 = register_module("s1", conv(s.latent, s.style1, 3, 2));
    s2 = register_module("s2", conv(s.style1 + labels, s.style2, 3, 2));
    s3 = register_module("s3", conv(s.style2, s.style, 3, 2));
    s5 = register_module("s5", conv(s.style, 2 * s.style, 1));
}

StyleCode StyleEncoderImpl::forward(const torch::Tensor& z, const torch::Tensor& label)
{
    torch::Tensor h = lrelu(s1(reflect1(z)));
    if (m_labels > 0)
        h = torch::cat({ h, label.to(h.dtype()).unsqueeze(2).expand({ -1, -1, h.size(2) }) }, 1);
    h = lrelu(s2(reflect1(h)));
    h = lrelu(s3(reflect1(h)));
    h = s5(h.mean(2, /*keepdim=*/true)).squeeze(2).to(torch::kFloat32);
    return { h.slice(1, 0, m_style), h.slice(1, m_style, 2 * m_style) };
}

AdaInImpl::AdaInImpl(int styleWidth, int channels, bool normalise)
    : m_channels(channels)
    , m_normalise(normalise)
{
    affine = register_module("affine", torch::nn::Linear(styleWidth, 2 * channels));
}

torch::Tensor AdaInImpl::forward(const torch::Tensor& x, const torch::Tensor& w)
{
    return modulate(m_normalise ? instanceNorm(x) : x, w);
}

torch::Tensor AdaInImpl::modulate(const torch::Tensor& prepared, const torch::Tensor& w)
{
    const torch::Tensor gb = affine(w).to(torch::kFloat32).unsqueeze(2);
    return gb.slice(1, 0, m_channels) * prepared + gb.slice(1, m_channels, 2 * m_channels);
}

GeneratorImpl::GeneratorImpl(const StylizerSizes& s, int labels, StylizerDesign design)
    : m_normalise(design == StylizerDesign::Paper)
{
    const int w = s.style + labels;
    g1 = register_module("g1", conv(s.mid2, s.gen1, 3, 1, 1));
    g2 = register_module("g2", conv(s.gen1, s.gen2, 3, 1, 1));
    g3 = register_module("g3", conv(s.gen2, s.gen3, 3, 1, 1));
    g4 = register_module("g4", conv(s.gen3, s.latent, 1));
    a1 = register_module("a1", AdaIn(w, s.gen1, m_normalise));
    a2 = register_module("a2", AdaIn(w, s.gen2, m_normalise));
    a3 = register_module("a3", AdaIn(w, s.gen3, m_normalise));
}

torch::Tensor GeneratorImpl::forward(const torch::Tensor& c, const torch::Tensor& w)
{
    return forwardFrom(contentPart(c), w);
}

torch::Tensor GeneratorImpl::contentPart(const torch::Tensor& c)
{
    const torch::Tensor h = lrelu(g1(c));
    return m_normalise ? instanceNorm(h) : h.to(torch::kFloat32);
}

torch::Tensor GeneratorImpl::forwardFrom(const torch::Tensor& contentPart, const torch::Tensor& w)
{
    torch::Tensor h = a1->modulate(contentPart, w);
    h = a2(lrelu(g2(h)), w);
    h = a3(lrelu(g3(up2(h))), w);
    return g4(h);
}

namespace {
// AdaIN starts as the identity on normalised activations: gamma bias 1, beta bias 0.
void initAdaIn(torch::nn::Module& generator)
{
    torch::NoGradGuard guard;
    for (auto& p : generator.named_parameters())
        if (p.key().find("affine.bias") != std::string::npos) {
            const std::int64_t half = p.value().size(0) / 2;
            p.value().slice(0, 0, half).fill_(1.0);
        }
}
} // namespace

StylizerNets::StylizerNets(const StylizerSizes& s, std::vector<std::string> labelNames, StylizerDesign d)
    : sizes(s)
    , labels(std::move(labelNames))
    , design(d)
{
    const int S = int(labels.size());
    content = ContentEncoder(s, d);
    style = StyleEncoder(s, S);
    generator = Generator(s, S, d);
    xavierInit(*content);
    xavierInit(*style);
    xavierInit(*generator);
    initAdaIn(*generator);
}

torch::Tensor StylizerNets::styleVector(const torch::Tensor& code, const torch::Tensor& oneHot) const
{
    return supervised() ? torch::cat({ code, oneHot.to(code.dtype()) }, 1) : code;
}

std::vector<std::pair<std::string, torch::Tensor>> StylizerNets::namedParameters() const
{
    std::vector<std::pair<std::string, torch::Tensor>> out;
    auto add = [&](const char* prefix, const torch::nn::Module& m) {
        for (const auto& p : m.named_parameters())
            out.emplace_back(std::string(prefix) + p.key(), p.value());
    };
    add("content.", *content);
    add("style.", *style);
    add("gen.", *generator);
    return out;
}

void StylizerNets::train(bool on)
{
    content->train(on);
    style->train(on);
    generator->train(on);
}

long long StylizerNets::parameterCount() const
{
    long long n = 0;
    for (auto& p : namedParameters())
        n += p.second.numel();
    return n;
}

namespace {
std::string joinSizes(const StylizerSizes& s)
{
    std::ostringstream o;
    o << s.latent << ' ' << s.mid1 << ' ' << s.mid2 << ' ' << s.style1 << ' ' << s.style2 << ' ' << s.style << ' '
      << s.gen1 << ' ' << s.gen2 << ' ' << s.gen3;
    return o.str();
}
} // namespace

void writeStylizer(const StylizerNets& n, ModelFile& file, bool storeHalf)
{
    file.header["net.kind"] = "stylizer";
    file.header["stylizer.sizes"] = joinSizes(n.sizes);
    file.header["stylizer.supervised"] = n.supervised() ? "1" : "0";
    file.header["stylizer.space"] = n.featureSpace ? "features" : "latent";
    file.header["stylizer.design"] = toString(n.design);
    file.header["net.parameters"] = std::to_string(n.parameterCount());
    auto count = [](const torch::nn::Module& m) {
        long long c = 0;
        for (const auto& p : m.parameters())
            c += p.numel();
        return std::to_string(c);
    };
    file.header["stylizer.parameters"] = count(*n.content) + " " + count(*n.style) + " " + count(*n.generator);
    file.styleLabels = n.labels;
    file.tensors.clear();
    for (const auto& [name, t] : n.namedParameters())
        file.tensors.push_back(toNamedTensor(name, t, storeHalf));
}

Result<std::unique_ptr<StylizerNets>> readStylizer(const ModelFile& file)
{
    if (file.get("net.kind") != "stylizer")
        return makeError(Error::Kind::Model, "this is a '" + file.get("net.kind") + "' model, not a stylizer");
    StylizerSizes s;
    {
        std::istringstream in(file.get("stylizer.sizes"));
        in >> s.latent >> s.mid1 >> s.mid2 >> s.style1 >> s.style2 >> s.style >> s.gen1 >> s.gen2 >> s.gen3;
        if (!in)
            return makeError(Error::Kind::Model, "the stylizer's sizes are missing or damaged");
    }
    const bool supervised = file.get("stylizer.supervised") == "1";
    if (supervised && file.styleLabels.empty())
        return makeError(Error::Kind::Model, "a supervised stylizer without style labels");
    const std::string space = file.get("stylizer.space", "latent");
    if (space != "latent" && space != "features")
        return makeError(Error::Kind::Model, "unknown stylizer space '" + space + "' (expected latent or features)");
    if (space == "features" && s.latent != kFeatureDim)
        return makeError(Error::Kind::Model,
            "a feature-space stylizer must work on " + std::to_string(kFeatureDim) + " channels, this one has "
                + std::to_string(s.latent));
    const std::string designName = file.get("stylizer.design", "paper");
    if (designName != "paper" && designName != "pose-keeping")
        return makeError(Error::Kind::Model,
            "unknown stylizer design '" + designName + "' (expected paper or pose-keeping): a newer file?");
    const StylizerDesign design = designName == "paper" ? StylizerDesign::Paper : StylizerDesign::PoseKeeping;
    auto n = std::make_unique<StylizerNets>(s, supervised ? file.styleLabels : std::vector<std::string> {}, design);
    n->featureSpace = space == "features";
    torch::NoGradGuard guard;
    for (auto& [name, p] : n->namedParameters())
        if (Status st = copyTensor(file, name, p); !st)
            return st.error();
    n->train(false);
    return n;
}

std::string weightsFingerprint(const Networks& ae)
{
    std::uint32_t crc = 0;
    std::string all;
    for (const auto& [name, t] : ae.namedParameters()) {
        const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
        all.append(name);
        all.append(reinterpret_cast<const char*>(c.data_ptr<float>()), std::size_t(c.numel()) * sizeof(float));
    }
    crc = crc32(all.data(), all.size());
    char buf[16];
    std::snprintf(buf, sizeof buf, "%08x", crc);
    return buf;
}

} // namespace detail

Result<ModelFile> createStylizerFile(const StylizerSizes& sizes, const std::vector<std::string>& labels,
    const std::filesystem::path& autoencoder, unsigned long long seed, bool storeHalf, bool featureSpace,
    StylizerDesign design)
{
    using namespace detail;
    try {
        Result<ModelFile> aeFile = loadModelFile(autoencoder);
        if (!aeFile)
            return aeFile.error();
        Result<std::unique_ptr<Networks>> ae = readNetworks(*aeFile);
        if (!ae)
            return ae.error();
        torch::manual_seed(seed);
        StylizerSizes s = sizes;
        s.latent = featureSpace ? kFeatureDim : (*ae)->sizes.latent;
        StylizerNets n(s, labels, design);
        n.featureSpace = featureSpace;
        ModelFile f;
        f.skeleton = aeFile->skeleton;
        writeStylizer(n, f, storeHalf);
        f.header["stylizer.ae_fingerprint"] = weightsFingerprint(**ae);
        f.header["stylizer.ae_file"] = autoencoder.filename().string();
        return f;
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("cannot create the stylizer: ") + e.what());
    }
}

} // namespace ms::model
