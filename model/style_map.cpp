#include "model/style_map.h"

#include "model/dataset.h"
#include "model/model_rig.h"

#include "io/clip_file.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>

namespace ms::model {

namespace {

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

bool isClipFile(const std::filesystem::path& p)
{
    static const std::set<std::string> kExt = { ".bvh", ".fbx", ".gltf", ".glb" };
    return kExt.count(lower(p.extension().string())) > 0;
}

// Splits one CSV line (RFC 4180 quoting; no line breaks inside fields).
std::vector<std::string> csvSplit(const std::string& line)
{
    std::vector<std::string> out(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
            out.back() += line[++i];
        else if (c == '"')
            quoted = !quoted;
        else if (c == ',' && !quoted)
            out.emplace_back();
        else if (c != '\r')
            out.back() += c;
    }
    return out;
}

} // namespace

Result<std::vector<std::filesystem::path>> styleMapFiles(const std::vector<std::filesystem::path>& inputs)
{
    std::set<std::filesystem::path> out;
    for (const std::filesystem::path& in : inputs) {
        std::error_code ec;
        if (std::filesystem::is_regular_file(in, ec)) {
            out.insert(in.lexically_normal());
            continue;
        }
        if (!std::filesystem::is_directory(in, ec))
            return makeError(Error::Kind::Io, "no such file or folder", in);
        for (auto it = std::filesystem::recursive_directory_iterator(
                 in, std::filesystem::directory_options::skip_permission_denied, ec);
             !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
            if (it->is_regular_file(ec) && isClipFile(it->path()))
                out.insert(it->path().lexically_normal());
        if (ec)
            return makeError(Error::Kind::Io, "cannot list the folder: " + ec.message(), in);
    }
    return std::vector<std::filesystem::path>(out.begin(), out.end());
}

Result<std::vector<float>> styleCodeOf(const Stylizer& stylizer, const io::Clip& clip, const std::string& label)
{
    Result<ModelInput> onModel = toModelSkeleton(clip);
    if (!onModel)
        return onModel.error();
    return stylizer.styleCode(onModel->clip, label);
}

Result<StyleCodes> styleCodes(const Stylizer& stylizer, const std::vector<std::filesystem::path>& files,
    const StyleMapProgress& progress, int progressEvery)
{
    const auto t0 = std::chrono::steady_clock::now();
    StyleCodes out;
    auto skip = [&](Error e, const std::filesystem::path& f) {
        if (e.file.empty())
            e.file = f;
        out.skipped.push_back(toDisplayString(e));
    };
    const int total = int(files.size());
    progressEvery = std::max(1, progressEvery);
    for (int i = 0; i < total; ++i) {
        if (progress && i > 0 && i % progressEvery == 0 && !progress(StyleMapStage::Codes, i, total))
            return makeError(Error::Kind::Cancelled, "the style map was cancelled");
        const std::filesystem::path& f = files[std::size_t(i)];
        Result<ClipEntry> e = describeClip(f);
        StyleMapClip m;
        m.file = f;
        m.name = f.stem().string();
        m.label = e ? e->style : std::string();
        m.noLabel = e ? e->noStyleLabel : toDisplayString(e.error());
        m.action = e ? e->content : std::string();
        const auto& known = stylizer.labels();
        if (stylizer.supervised() && std::find(known.begin(), known.end(), m.label) == known.end()) {
            skip(makeError(Error::Kind::Usage,
                     m.label.empty() ? std::string("no style label for the supervised stylizer")
                                     : "style label '" + m.label + "' is not one of the supervised stylizer's"),
                f);
            continue;
        }
        Result<io::Clip> clip = io::readClip(f);
        if (!clip) {
            skip(clip.error(), f);
            continue;
        }
        Result<std::vector<float>> code = styleCodeOf(stylizer, *clip, stylizer.supervised() ? m.label : std::string());
        if (!code) {
            skip(code.error(), f);
            continue;
        }
        m.code = std::move(*code);
        out.clips.push_back(std::move(m));
    }
    if (progress && !progress(StyleMapStage::Codes, total, total))
        return makeError(Error::Kind::Cancelled, "the style map was cancelled");
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

double fittedPerplexity(int n, double perplexity)
{
    return std::min(perplexity, std::max(1.0, (n - 1) / 3.0));
}

Eigen::MatrixXf codeMatrix(const std::vector<StyleMapClip>& clips)
{
    const int n = int(clips.size()), d = clips.empty() ? 0 : int(clips.front().code.size());
    Eigen::MatrixXf codes(n, d);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < d; ++j)
            codes(i, j) = clips[std::size_t(i)].code[std::size_t(j)];
    return codes;
}

Result<TsneResult> embedStyleCodes(
    const std::vector<StyleMapClip>& clips, TsneOptions options, const StyleMapProgress& progress)
{
    for (const StyleMapClip& c : clips)
        if (c.code.size() != clips.front().code.size())
            return makeError(Error::Kind::Usage, "the style codes differ in size", c.file);
    options.progress = nullptr;
    if (progress)
        options.progress = [&progress](int iteration, int iterations, double) {
            return progress(StyleMapStage::Embedding, iteration, iterations);
        };
    Result<TsneResult> map = tsne(codeMatrix(clips), options);
    if (map && map->cancelled)
        return makeError(Error::Kind::Cancelled, "the style map was cancelled");
    return map;
}

std::optional<ActionEntanglement> actionEntanglement(
    const std::vector<StyleMapClip>& clips, const Eigen::MatrixXd& points, int k)
{
    ActionEntanglement out;
    out.k = k;
    const int n = std::min(int(clips.size()), int(points.rows()));
    double share = 0, chance = 0;
    std::vector<std::pair<double, int>> byDistance;
    for (int i = 0; i < n; ++i) {
        const StyleMapClip& c = clips[std::size_t(i)];
        if (c.label.empty() || c.action.empty())
            continue;
        byDistance.clear();
        int sameAction = 0;
        for (int j = 0; j < n; ++j) {
            const StyleMapClip& o = clips[std::size_t(j)];
            if (j == i || o.label != c.label || o.action.empty())
                continue;
            byDistance.emplace_back((points.row(i) - points.row(j)).squaredNorm(), j);
            sameAction += o.action == c.action;
        }
        if (byDistance.empty())
            continue;
        const std::size_t m = std::min(byDistance.size(), std::size_t(std::max(1, k)));
        std::partial_sort(byDistance.begin(), byDistance.begin() + std::ptrdiff_t(m), byDistance.end());
        int near = 0;
        for (std::size_t q = 0; q < m; ++q)
            near += clips[std::size_t(byDistance[q].second)].action == c.action;
        share += double(near) / double(m);
        chance += double(sameAction) / double(byDistance.size());
        ++out.clips;
    }
    if (!out.clips)
        return std::nullopt;
    out.share = share / out.clips;
    out.chance = chance / out.clips;
    return out;
}

void readActionLabels(std::vector<StyleMapClip>& clips)
{
    for (StyleMapClip& c : clips) {
        if (!c.action.empty())
            continue;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(c.file, ec))
            continue;
        if (Result<ClipEntry> e = describeClip(c.file))
            c.action = e->content;
    }
}

std::vector<std::string> unlabelledClips(const std::vector<StyleMapClip>& clips)
{
    std::vector<std::string> out;
    for (const StyleMapClip& c : clips)
        if (c.label.empty())
            out.push_back(c.name + (c.noLabel.empty() ? std::string() : " (" + c.noLabel + ")"));
    return out;
}

std::string unlabelledSummary(const std::vector<StyleMapClip>& clips, int listed)
{
    const std::vector<std::string> unlabelled = unlabelledClips(clips);
    const int count = int(unlabelled.size());
    if (count == 0)
        return {};
    std::string text = std::to_string(count) + (count == 1 ? " clip" : " clips") + " without a style label: ";
    for (int i = 0; i < std::min(count, listed); ++i)
        text += (i ? ", " : "") + unlabelled[std::size_t(i)];
    if (count > listed)
        text += " and " + std::to_string(count - listed) + " more";
    return text;
}

std::string csvField(const std::string& s)
{
    if (s.find_first_of(",\"\n\r") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string styleMapCsv(const std::vector<StyleMapClip>& clips, const Eigen::MatrixX2d& points)
{
    std::string text = "file,name,label,x,y\n";
    char buf[64];
    for (int i = 0; i < int(clips.size()) && i < int(points.rows()); ++i) {
        const StyleMapClip& m = clips[std::size_t(i)];
        std::snprintf(buf, sizeof buf, ",%.6f,%.6f\n", points(i, 0), points(i, 1));
        text += csvField(m.file.string()) + "," + csvField(m.name) + "," + csvField(m.label) + buf;
    }
    return text;
}

std::string styleCodesCsv(const std::vector<StyleMapClip>& clips)
{
    const int d = clips.empty() ? 0 : int(clips.front().code.size());
    std::string text = "file,name,label";
    for (int j = 0; j < d; ++j)
        text += ",c" + std::to_string(j);
    text += "\n";
    char buf[32];
    for (const StyleMapClip& m : clips) {
        text += csvField(m.file.string()) + "," + csvField(m.name) + "," + csvField(m.label);
        for (float v : m.code) {
            std::snprintf(buf, sizeof buf, ",%.9g", double(v));
            text += buf;
        }
        text += "\n";
    }
    return text;
}

Result<std::vector<StyleMapClip>> readStyleCodes(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in)
        return makeError(Error::Kind::Io, "cannot open the codes file", file);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = csvSplit(line);
    if (header.size() < 4 || header[0] != "file" || header[1] != "name" || header[2] != "label" || header[3] != "c0")
        return makeError(Error::Kind::Parse, "expected the header file,name,label,c0,... of --codes-out", file, 1);
    std::vector<StyleMapClip> clips;
    for (int row = 2; std::getline(in, line); ++row) {
        if (line.empty() || line == "\r")
            continue;
        const std::vector<std::string> f = csvSplit(line);
        if (f.size() != header.size())
            return makeError(Error::Kind::Parse,
                "has " + std::to_string(f.size()) + " fields, expected " + std::to_string(header.size()), file, row);
        StyleMapClip m;
        m.file = f[0];
        m.name = f[1];
        m.label = f[2];
        for (std::size_t j = 3; j < f.size(); ++j) {
            char* end = nullptr;
            const float v = std::strtof(f[j].c_str(), &end);
            if (end == f[j].c_str() || *end != '\0' || !std::isfinite(v))
                return makeError(Error::Kind::Parse, "'" + f[j] + "' is not a number", file, row);
            m.code.push_back(v);
        }
        clips.push_back(std::move(m));
    }
    return clips;
}

Status writeTextFile(const std::filesystem::path& file, const std::string& text)
{
    const std::filesystem::path tmp = file.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        if (!out.flush())
            return makeError(Error::Kind::Io, "cannot write the file", file);
    }
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        return makeError(Error::Kind::Io, "cannot write the file: " + ec.message(), file);
    }
    return Ok {};
}

} // namespace ms::model
