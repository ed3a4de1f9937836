#include "model/model_file.h"

#include "io/file_io.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace ms::model {

namespace {

constexpr char kMagic[8] = { 'M', 'S', 'M', 'O', 'D', 'E', 'L', '\0' };

template <class T> void put(std::string& s, const T& v)
{
    s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

// An int8 tensor has one scale per slice of its first dimension (one in all for a scalar).
std::size_t int8Slices(const std::vector<std::int64_t>& shape)
{
    return shape.empty() ? 1 : std::size_t(shape.front());
}

struct Reader {
    const std::string& s;
    std::size_t i = 0;
    template <class T> bool get(T& v)
    {
        if (i + sizeof(T) > s.size())
            return false;
        std::memcpy(&v, s.data() + i, sizeof(T));
        i += sizeof(T);
        return true;
    }
    bool bytes(std::size_t n, std::string& out)
    {
        if (n > s.size() - i)
            return false;
        out.assign(s.data() + i, n);
        i += n;
        return true;
    }
};

std::string joinLabels(const std::vector<std::string>& v)
{
    std::string out;
    for (std::size_t i = 0; i < v.size(); ++i)
        out += (i ? "|" : "") + v[i];
    return out;
}

std::vector<std::string> splitLabels(const std::string& s)
{
    std::vector<std::string> out;
    if (s.empty())
        return out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, '|'))
        out.push_back(item);
    return out;
}

std::string formatDouble(double v)
{
    std::ostringstream o;
    o.imbue(std::locale::classic());
    o.precision(17);
    o << v;
    return o.str();
}

Error damaged(const std::filesystem::path& name, const std::string& what)
{
    return makeError(Error::Kind::Model, "the model file is damaged: " + what, name);
}

// The header's "key value" lines into m: the feature layout checked, the skeleton and labels read.
Status readHeader(const std::string& text, const std::filesystem::path& name, ModelFile& m)
{
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
        const auto sp = line.find(' ');
        if (sp == std::string::npos)
            m.header[line] = "";
        else
            m.header[line.substr(0, sp)] = line.substr(sp + 1);
    }
    if (m.getInt("feature.dim") != kFeatureDim || m.getInt("feature.version") != kFeatureVersion)
        return makeError(Error::Kind::Model,
            "the model file uses feature layout " + m.get("feature.version", "?") + " with " + m.get("feature.dim", "?")
                + " channels; this build uses layout " + std::to_string(kFeatureVersion) + " with "
                + std::to_string(kFeatureDim),
            name);
    for (int j = 0; j < kJoints; ++j) {
        const std::string v = m.get("joint." + std::string(j < 10 ? "0" : "") + std::to_string(j));
        std::istringstream in(v);
        in.imbue(std::locale::classic());
        Eigen::Vector3d o;
        if (!(in >> m.skeleton.names[std::size_t(j)] >> m.skeleton.parents[std::size_t(j)] >> o.x() >> o.y() >> o.z()))
            return damaged(name, "joint " + std::to_string(j) + " of the skeleton is missing");
        m.skeleton.offsets[std::size_t(j)] = o;
    }
    m.contentLabels = splitLabels(m.get("labels.content"));
    m.styleLabels = splitLabels(m.get("labels.style"));
    return Ok {};
}

} // namespace

std::uint32_t crc32(const void* data, std::size_t size)
{
    static const std::array<std::uint32_t, 256> table = [] {
        std::array<std::uint32_t, 256> t {};
        for (std::uint32_t i = 0; i < 256; ++i) {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k)
                c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    std::uint32_t c = 0xFFFFFFFFu;
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i)
        c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

const NamedTensor* ModelFile::find(const std::string& name) const
{
    for (const NamedTensor& t : tensors)
        if (t.name == name)
            return &t;
    return nullptr;
}

std::string ModelFile::get(const std::string& key, const std::string& fallback) const
{
    const auto it = header.find(key);
    return it == header.end() ? fallback : it->second;
}

int ModelFile::getInt(const std::string& key, int fallback) const
{
    const std::string v = get(key);
    try {
        return v.empty() ? fallback : std::stoi(v);
    } catch (...) {
        return fallback;
    }
}

double ModelFile::getDouble(const std::string& key, double fallback) const
{
    const std::string v = get(key);
    if (v.empty())
        return fallback;
    std::istringstream in(v);
    in.imbue(std::locale::classic());
    double d = fallback;
    in >> d;
    return in.fail() ? fallback : d;
}

std::string encodeModelFile(const ModelFile& model)
{
    std::map<std::string, std::string> header = model.header;
    for (int j = 0; j < kJoints; ++j) {
        const Eigen::Vector3d& o = model.skeleton.offsets[std::size_t(j)];
        header["joint." + std::string(j < 10 ? "0" : "") + std::to_string(j)] = model.skeleton.names[std::size_t(j)]
            + " " + std::to_string(model.skeleton.parents[std::size_t(j)]) + " " + formatDouble(o.x()) + " "
            + formatDouble(o.y()) + " " + formatDouble(o.z());
    }
    header["labels.content"] = joinLabels(model.contentLabels);
    header["labels.style"] = joinLabels(model.styleLabels);
    header["feature.version"] = std::to_string(kFeatureVersion);
    header["feature.dim"] = std::to_string(kFeatureDim);
    std::string text;
    for (const auto& [k, v] : header)
        text += k + " " + v + "\n";

    std::string out(kMagic, sizeof kMagic);
    put(out, model.formatVersion);
    put(out, std::uint64_t(text.size()));
    out += text;
    put(out, std::uint32_t(model.tensors.size()));
    for (const NamedTensor& t : model.tensors) {
        put(out, std::uint32_t(t.name.size()));
        out += t.name;
        put(out, std::uint8_t(t.storeInt8 ? 2 : t.storeHalf ? 1 : 0));
        put(out, std::uint32_t(t.shape.size()));
        for (std::int64_t d : t.shape)
            put(out, d);
        if (t.storeInt8) {
            const std::size_t slices = int8Slices(t.shape), per = slices ? t.values.size() / slices : 0;
            std::vector<float> scales(slices, 0.0f);
            for (std::size_t s = 0; s < slices; ++s) {
                for (std::size_t i = 0; i < per; ++i)
                    scales[s] = std::max(scales[s], std::abs(t.values[s * per + i]));
                scales[s] /= 127.0f;
                put(out, scales[s]);
            }
            for (std::size_t s = 0; s < slices; ++s)
                for (std::size_t i = 0; i < per; ++i) {
                    const float q = scales[s] > 0 ? std::round(t.values[s * per + i] / scales[s]) : 0.0f;
                    put(out, std::int8_t(std::clamp(q, -127.0f, 127.0f)));
                }
        } else if (t.storeHalf) {
            for (float v : t.values)
                put(out, Eigen::half(v).x);
        } else {
            out.append(reinterpret_cast<const char*>(t.values.data()), t.values.size() * sizeof(float));
        }
    }
    put(out, crc32(out.data(), out.size()));
    return out;
}

Result<ModelFile> decodeModelFile(const std::string& bytes, const std::filesystem::path& name)
{
    if (bytes.size() < sizeof kMagic + 4 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        return makeError(Error::Kind::Model, "not a motionstyle model file (no MSMODEL signature)", name);
    Reader r { bytes, sizeof kMagic };
    ModelFile m;
    r.get(m.formatVersion);
    if (m.formatVersion != kModelFormatVersion)
        return makeError(Error::Kind::Model,
            "the model file has format version " + std::to_string(m.formatVersion) + "; this build reads version "
                + std::to_string(kModelFormatVersion),
            name);
    if (bytes.size() < sizeof kMagic + 4 + 8 + 4 + 4)
        return damaged(name, "it is truncated");
    std::uint32_t stored = 0;
    std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
    if (crc32(bytes.data(), bytes.size() - 4) != stored)
        return damaged(name, "checksum mismatch (truncated or modified)");
    std::uint64_t headerBytes = 0;
    std::string text;
    if (!r.get(headerBytes) || !r.bytes(std::size_t(headerBytes), text))
        return damaged(name, "the header is truncated");
    if (Status st = readHeader(text, name, m); !st)
        return st.error();
    std::uint32_t count = 0;
    if (!r.get(count))
        return damaged(name, "the tensor table is truncated");
    for (std::uint32_t k = 0; k < count; ++k) {
        NamedTensor t;
        std::uint32_t len = 0, rank = 0;
        std::uint8_t dtype = 0;
        if (!r.get(len) || !r.bytes(len, t.name) || !r.get(dtype) || !r.get(rank) || rank > 8 || dtype > 2)
            return damaged(name, "tensor " + std::to_string(k) + " has a bad description");
        std::int64_t n = 1;
        for (std::uint32_t d = 0; d < rank; ++d) {
            std::int64_t dim = 0;
            if (!r.get(dim) || dim < 0 || dim > (std::int64_t(1) << 32))
                return damaged(name, "tensor '" + t.name + "' has a bad shape");
            t.shape.push_back(dim);
            n *= dim;
        }
        const std::size_t elem = dtype == 2 ? 1 : dtype == 1 ? 2 : 4;
        const std::size_t slices = dtype == 2 ? int8Slices(t.shape) : 0;
        if (std::uint64_t(n) * elem + slices * 4 > bytes.size() - 4 - r.i)
            return damaged(name, "tensor '" + t.name + "' is truncated");
        t.values.resize(std::size_t(n));
        t.storeHalf = dtype == 1;
        t.storeInt8 = dtype == 2;
        if (t.storeInt8) {
            std::vector<float> scales(slices);
            for (float& sc : scales)
                r.get(sc);
            const std::size_t per = slices ? std::size_t(n) / slices : 0;
            for (std::size_t i = 0; i < std::size_t(n); ++i) {
                std::int8_t q = 0;
                r.get(q);
                t.values[i] = float(q) * scales[i / per];
            }
        } else if (t.storeHalf) {
            for (std::int64_t i = 0; i < n; ++i) {
                std::uint16_t h = 0;
                r.get(h);
                Eigen::half hv;
                hv.x = h;
                t.values[std::size_t(i)] = float(hv);
            }
        } else {
            std::memcpy(t.values.data(), bytes.data() + r.i, std::size_t(n) * 4);
            r.i += std::size_t(n) * 4;
        }
        m.tensors.push_back(std::move(t));
    }
    if (r.i != bytes.size() - 4)
        return damaged(name, "unexpected bytes after the tensors");
    return m;
}

Status saveModelFile(const ModelFile& model, const std::filesystem::path& file)
{
    return io::writeFileAtomically(file, encodeModelFile(model));
}

Result<ModelFile> loadModelFile(const std::filesystem::path& file)
{
    Result<std::string> bytes = io::readFileBytes(file);
    if (!bytes)
        return bytes.error();
    return decodeModelFile(*bytes, file);
}

Result<ModelFile> loadModelHeader(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in)
        return makeError(Error::Kind::Io, "cannot open the model file", file);
    std::string start(sizeof kMagic + 4 + 8, '\0');
    if (!in.read(start.data(), std::streamsize(start.size())) || std::memcmp(start.data(), kMagic, sizeof kMagic) != 0)
        return makeError(Error::Kind::Model, "not a motionstyle model file (no MSMODEL signature)", file);
    ModelFile m;
    std::uint64_t headerBytes = 0;
    std::memcpy(&m.formatVersion, start.data() + sizeof kMagic, 4);
    std::memcpy(&headerBytes, start.data() + sizeof kMagic + 4, 8);
    if (m.formatVersion != kModelFormatVersion)
        return makeError(Error::Kind::Model,
            "the model file has format version " + std::to_string(m.formatVersion) + "; this build reads version "
                + std::to_string(kModelFormatVersion),
            file);
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    if (ec || headerBytes > size - start.size())
        return damaged(file, "the header is truncated");
    std::string text(std::size_t(headerBytes), '\0');
    if (!in.read(text.data(), std::streamsize(text.size())))
        return damaged(file, "the header is truncated");
    if (Status st = readHeader(text, file, m); !st)
        return st.error();
    return m;
}

} // namespace ms::model
