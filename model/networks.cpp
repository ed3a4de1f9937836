// The LibTorch modules of the autoencoder and the regressor, and MotionModel inference.

#include "model/networks_impl.h"

#include <cstring>

namespace ms::model {

namespace F = torch::nn::functional;
using namespace detail;

const char* toString(NetKind kind)
{
    switch (kind) {
    case NetKind::Ae: return "ae";
    case NetKind::Vae: return "vae";
    case NetKind::Gmr: return "gmr";
    }
    return "ae";
}

int paddedLength(int frames)
{
    return std::max(8, (frames + 3) / 4 * 4);
}

namespace detail {

torch::Tensor lrelu(const torch::Tensor& x)
{
    return F::leaky_relu(x, F::LeakyReLUFuncOptions().negative_slope(0.2));
}
torch::Tensor reflect1(const torch::Tensor& x)
{
    return F::pad(x, F::PadFuncOptions({ 1, 1 }).mode(torch::kReflect));
}
torch::Tensor up2(const torch::Tensor& x)
{
    return x.repeat_interleave(2, /*dim=*/2);
} // nearest x2
torch::nn::Conv1d conv(int in, int out, int k, int stride, int pad, bool bias)
{
    return torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, k).stride(stride).padding(pad).bias(bias));
}

NetKind kindFromString(const std::string& s, bool* ok)
{
    *ok = true;
    if (s == "ae")
        return NetKind::Ae;
    if (s == "vae")
        return NetKind::Vae;
    if (s == "gmr")
        return NetKind::Gmr;
    *ok = false;
    return NetKind::Ae;
}

void xavierInit(torch::nn::Module& m)
{
    torch::NoGradGuard guard;
    for (auto& p : m.named_parameters()) {
        if (p.key().find("weight") != std::string::npos)
            torch::nn::init::xavier_normal_(p.value());
        else
            torch::nn::init::zeros_(p.value());
    }
}

namespace {
thread_local BatchShard t_shard;
} // namespace

BatchShardScope::BatchShardScope(BatchShard shard)
    : m_previous(t_shard)
{
    t_shard = shard;
}

BatchShardScope::~BatchShardScope()
{
    t_shard = m_previous;
}

torch::Tensor shardedRandnLike(const torch::Tensor& x)
{
    if (t_shard.world <= 1)
        return torch::randn_like(x);
    std::vector<std::int64_t> sizes = x.sizes().vec();
    const std::int64_t b = sizes[0];
    sizes[0] = b * t_shard.world;
    return torch::randn(sizes, x.options()).slice(0, t_shard.rank * b, (t_shard.rank + 1) * b);
}

torch::Tensor shardedDropout(const torch::Tensor& x, double p, bool training)
{
    if (t_shard.world <= 1 || !training || p <= 0)
        return torch::dropout(x, p, training);
    // What torch::dropout does on the CPU (a Bernoulli mask scaled by 1 / (1 - p)), for the global batch.
    std::vector<std::int64_t> sizes = x.sizes().vec();
    const std::int64_t b = sizes[0];
    sizes[0] = b * t_shard.world;
    torch::Tensor noise = torch::empty(sizes, x.options()).bernoulli_(1 - p);
    noise = noise.slice(0, t_shard.rank * b, (t_shard.rank + 1) * b).div_(1 - p);
    return x * noise;
}

MotionEncoderImpl::MotionEncoderImpl(const NetSizes& s, bool vae)
    : m_vae(vae)
    , m_latent(s.latent)
{
    e1 = register_module("e1", conv(kAeChannels, s.hidden1, 3, 2));
    e2 = register_module("e2", conv(s.hidden1, s.hidden2, 3, 2));
    e3 = register_module("e3", conv(s.hidden2, vae ? 2 * s.latent : s.latent, 1));
}

EncoderOut MotionEncoderImpl::forward(const torch::Tensor& x, bool sample)
{
    constexpr double kDropout = 0.2;
    torch::Tensor h = lrelu(shardedDropout(e1(reflect1(x)), kDropout, is_training()));
    h = lrelu(shardedDropout(e2(reflect1(h)), kDropout, is_training()));
    h = e3(h);
    EncoderOut out;
    if (!m_vae) {
        out.z = h;
        return out;
    }
    out.mu = h.slice(1, 0, m_latent);
    out.logvar = h.slice(1, m_latent, 2 * m_latent);
    out.z = sample ? out.mu + shardedRandnLike(out.mu) * torch::exp(0.5 * out.logvar) : out.mu;
    return out;
}

MotionDecoderImpl::MotionDecoderImpl(const NetSizes& s)
{
    d1 = register_module("d1", conv(s.latent, s.hidden2, 3));
    d2 = register_module("d2", conv(s.hidden2, s.hidden2, 3, 1, 1));
    d3 = register_module("d3", conv(s.hidden2, s.hidden1, 3, 1, 1));
    d4 = register_module("d4", conv(s.hidden1, kFeatureDim, 1));
}

torch::Tensor MotionDecoderImpl::forward(const torch::Tensor& z)
{
    torch::Tensor h = lrelu(d1(reflect1(z)));
    h = lrelu(d2(up2(h)));
    h = lrelu(d3(up2(h)));
    return d4(h);
}

GlobalRegressorImpl::GlobalRegressorImpl(const NetSizes& s)
{
    r1 = register_module("r1", conv(kGmrInChannels, s.gmr1, 3));
    r2 = register_module("r2", conv(s.gmr1, s.gmr2, 3));
    r3 = register_module("r3", conv(s.gmr2, s.gmr3, 3));
    r4 = register_module("r4", conv(s.gmr3, 2, 1, 1, 0, /*bias=*/false));
}

torch::Tensor GlobalRegressorImpl::forward(const torch::Tensor& x)
{
    torch::Tensor h = lrelu(r1(reflect1(x)));
    h = lrelu(r2(reflect1(h)));
    h = lrelu(r3(reflect1(h)));
    return r4(h);
}

Networks::Networks(NetKind k, const NetSizes& s)
    : kind(k)
    , sizes(s)
{
    if (k == NetKind::Gmr) {
        regressor = GlobalRegressor(s);
        xavierInit(*regressor);
    } else {
        encoder = MotionEncoder(s, k == NetKind::Vae);
        decoder = MotionDecoder(s);
        xavierInit(*encoder);
        xavierInit(*decoder);
    }
    mean = torch::zeros({ kFeatureDim });
    std = torch::ones({ kFeatureDim });
}

std::vector<std::pair<std::string, torch::Tensor>> Networks::namedParameters() const
{
    std::vector<std::pair<std::string, torch::Tensor>> out;
    auto add = [&](const char* prefix, const torch::nn::Module& m) {
        for (const auto& p : m.named_parameters())
            out.emplace_back(std::string(prefix) + p.key(), p.value());
    };
    if (kind == NetKind::Gmr) {
        add("gmr.", *regressor);
    } else {
        add("enc.", *encoder);
        add("dec.", *decoder);
    }
    return out;
}

std::vector<torch::Tensor> Networks::parameters() const
{
    std::vector<torch::Tensor> out;
    for (auto& p : namedParameters())
        out.push_back(p.second);
    return out;
}

void Networks::train(bool on)
{
    if (kind == NetKind::Gmr) {
        regressor->train(on);
    } else {
        encoder->train(on);
        decoder->train(on);
    }
}

long long Networks::parameterCount() const
{
    long long n = 0;
    for (auto& p : namedParameters())
        n += p.second.numel();
    return n;
}

torch::Tensor padTime(const torch::Tensor& x)
{
    const int T = int(x.size(2));
    const int Tp = paddedLength(T);
    if (Tp == T)
        return x;
    return F::pad(x, F::PadFuncOptions({ 0, Tp - T }).mode(torch::kReplicate));
}

torch::Tensor aeInput(const torch::Tensor& x)
{
    return x.slice(1, 0, kAeChannels);
}

torch::Tensor gmrInput(const torch::Tensor& x)
{
    return torch::cat({ x.slice(1, 0, 1), x.slice(1, 3, kAeChannels) }, 1);
}

NamedTensor toNamedTensor(const std::string& name, const torch::Tensor& t, bool storeHalf)
{
    const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous().cpu();
    NamedTensor nt;
    nt.name = name;
    for (auto d : c.sizes())
        nt.shape.push_back(d);
    nt.values.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    nt.storeHalf = storeHalf;
    return nt;
}

Status copyTensor(const ModelFile& file, const std::string& name, torch::Tensor& dst)
{
    const NamedTensor* t = file.find(name);
    if (!t)
        return makeError(Error::Kind::Model, "the model file has no tensor '" + name + "'");
    if (std::int64_t(t->values.size()) != dst.numel() || std::int64_t(t->shape.size()) != dst.dim())
        return makeError(Error::Kind::Model, "tensor '" + name + "' has the wrong shape for the stated sizes");
    std::memcpy(dst.data_ptr<float>(), t->values.data(), t->values.size() * sizeof(float));
    return Ok {};
}

void writeNetworks(const Networks& n, ModelFile& file, bool storeHalf)
{
    file.header["net.kind"] = toString(n.kind);
    file.header["net.hidden1"] = std::to_string(n.sizes.hidden1);
    file.header["net.hidden2"] = std::to_string(n.sizes.hidden2);
    file.header["net.latent"] = std::to_string(n.sizes.latent);
    file.header["net.gmr"]
        = std::to_string(n.sizes.gmr1) + " " + std::to_string(n.sizes.gmr2) + " " + std::to_string(n.sizes.gmr3);
    file.header["net.parameters"] = std::to_string(n.parameterCount());
    file.tensors.clear();
    auto add = [&](const std::string& name, const torch::Tensor& t, bool half) {
        file.tensors.push_back(toNamedTensor(name, t, half));
    };
    add("norm.mean", n.mean, false);
    add("norm.std", n.std, false);
    for (const auto& [name, t] : n.namedParameters())
        add(name, t, storeHalf);
}

Result<std::unique_ptr<Networks>> readNetworks(const ModelFile& file)
{
    bool ok = false;
    const NetKind kind = kindFromString(file.get("net.kind"), &ok);
    if (!ok)
        return makeError(
            Error::Kind::Model, "the model file names no known network kind ('" + file.get("net.kind") + "')");
    NetSizes s;
    s.hidden1 = file.getInt("net.hidden1", s.hidden1);
    s.hidden2 = file.getInt("net.hidden2", s.hidden2);
    s.latent = file.getInt("net.latent", s.latent);
    {
        std::istringstream in(file.get("net.gmr", "512 256 128"));
        in >> s.gmr1 >> s.gmr2 >> s.gmr3;
    }
    auto n = std::make_unique<Networks>(kind, s);
    torch::NoGradGuard guard;
    auto copyInto = [&](const std::string& name, torch::Tensor& dst) { return copyTensor(file, name, dst); };
    Status st = copyInto("norm.mean", n->mean);
    if (!st)
        return st.error();
    st = copyInto("norm.std", n->std);
    if (!st)
        return st.error();
    for (auto& [name, p] : n->namedParameters()) {
        torch::Tensor dst = p;
        st = copyInto(name, dst);
        if (!st)
            return st.error();
    }
    n->train(false);
    return n;
}

} // namespace detail

// --- MotionModel ----------------------------------------------------------------------------------

struct MotionModel::Impl {
    std::unique_ptr<Networks> nets;
    ModelFile file; // without weights
    // (1, 260, T) normalised, padded input from raw rows.
    torch::Tensor input(const float* rows, int count) const
    {
        torch::Tensor x = torch::from_blob(const_cast<float*>(rows), { count, kFeatureDim }, torch::kFloat32);
        x = ((x - nets->mean) / nets->std).transpose(0, 1).unsqueeze(0).contiguous();
        return padTime(x);
    }
};

MotionModel::MotionModel(std::unique_ptr<Impl> impl)
    : m_impl(std::move(impl))
{ }
MotionModel::MotionModel(MotionModel&&) noexcept = default;
MotionModel& MotionModel::operator=(MotionModel&&) noexcept = default;
MotionModel::~MotionModel() = default;

Result<MotionModel> MotionModel::load(const std::filesystem::path& path, int threads)
{
    Result<ModelFile> file = loadModelFile(path);
    if (!file)
        return file.error();
    try {
        if (threads > 0)
            at::set_num_threads(threads);
        Result<std::unique_ptr<Networks>> nets = readNetworks(*file);
        if (!nets) {
            Error e = nets.error();
            e.file = path;
            return e;
        }
        auto impl = std::make_unique<Impl>();
        impl->nets = std::move(*nets);
        impl->file = std::move(*file);
        impl->file.tensors.clear();
        return MotionModel(std::move(impl));
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("cannot build the networks: ") + e.what(), path);
    }
}

MotionModel MotionModel::create(NetKind kind, const NetSizes& sizes, unsigned long long seed)
{
    torch::manual_seed(seed);
    auto impl = std::make_unique<Impl>();
    impl->nets = std::make_unique<Networks>(kind, sizes);
    impl->nets->train(false);
    impl->file.header["net.kind"] = toString(kind);
    return MotionModel(std::move(impl));
}

NetKind MotionModel::kind() const
{
    return m_impl->nets->kind;
}
const ModelFile& MotionModel::file() const
{
    return m_impl->file;
}
long long MotionModel::parameterCount() const
{
    return m_impl->nets->parameterCount();
}

ModelFile MotionModel::toFile() const
{
    ModelFile f = m_impl->file;
    writeNetworks(*m_impl->nets, f, false);
    return f;
}

Result<std::vector<float>> MotionModel::reconstruct(const float* rows, int count) const
{
    if (kind() == NetKind::Gmr)
        return makeError(Error::Kind::Model, "reconstruct needs an autoencoder model, this is a regressor");
    if (count < 1)
        return makeError(Error::Kind::Model, "reconstruct needs at least one feature row");
    try {
        c10::InferenceMode guard;
        Networks& n = *m_impl->nets;
        torch::Tensor x = m_impl->input(rows, count);
        torch::Tensor y = n.decoder->forward(n.encoder->forward(aeInput(x), false).z);
        y = y.slice(2, 0, count).squeeze(0).transpose(0, 1) * n.std + n.mean;
        y = y.contiguous();
        return std::vector<float>(y.data_ptr<float>(), y.data_ptr<float>() + y.numel());
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("the autoencoder failed: ") + e.what());
    }
}

Result<std::vector<float>> MotionModel::encode(const float* rows, int count, int* latentFrames) const
{
    if (kind() == NetKind::Gmr)
        return makeError(Error::Kind::Model, "encode needs an autoencoder model, this is a regressor");
    if (count < 1)
        return makeError(Error::Kind::Model, "encode needs at least one feature row");
    try {
        c10::InferenceMode guard;
        Networks& n = *m_impl->nets;
        torch::Tensor z = n.encoder->forward(aeInput(m_impl->input(rows, count)), false).z.squeeze(0).contiguous();
        if (latentFrames)
            *latentFrames = int(z.size(1));
        return std::vector<float>(z.data_ptr<float>(), z.data_ptr<float>() + z.numel());
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("the encoder failed: ") + e.what());
    }
}

Result<std::vector<float>> MotionModel::predictRootVelocity(const float* rows, int count) const
{
    if (kind() != NetKind::Gmr)
        return makeError(Error::Kind::Model, "predictRootVelocity needs a regressor model");
    if (count < 1)
        return makeError(Error::Kind::Model, "the regressor needs at least one feature row");
    try {
        c10::InferenceMode guard;
        Networks& n = *m_impl->nets;
        torch::Tensor v = n.regressor->forward(gmrInput(m_impl->input(rows, count)));
        v = v.slice(2, 0, count).squeeze(0).transpose(0, 1) * n.std.slice(0, 1, 3) + n.mean.slice(0, 1, 3);
        v = v.contiguous();
        return std::vector<float>(v.data_ptr<float>(), v.data_ptr<float>() + v.numel());
    } catch (const std::exception& e) {
        return makeError(Error::Kind::Model, std::string("the regressor failed: ") + e.what());
    }
}

} // namespace ms::model
