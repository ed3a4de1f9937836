#include "model/dataset.h"

#include "model/model_file.h"
#include "model/stylizer.h"

#include "io/bvh.h"
#include "io/clip_file.h"
#include "io/file_io.h"
#include "io/json.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace ms::model {

namespace fs = std::filesystem;

namespace {

std::uint64_t fnv1a(std::string_view s, std::uint64_t h = 1469598103934665603ull)
{
    for (unsigned char c : s) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

std::string trim(std::string s)
{
    const auto b = s.find_first_not_of(" \t\r\n");
    const auto e = s.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// Label names of a Bandai-Namco cfg file, "dataset-2_" style prefixes removed.
std::vector<std::string> readLabelNames(const fs::path& file)
{
    std::vector<std::string> names;
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
        line = trim(line);
        if (line.empty())
            continue;
        if (line.rfind("dataset-", 0) == 0 && line.find('_') != std::string::npos)
            line = line.substr(line.find('_') + 1);
        names.push_back(line);
    }
    return names;
}

// The cfg folder of a Bandai-Namco folder: dir/cfg or a parent's cfg.
fs::path findCfg(fs::path dir)
{
    for (int up = 0; up < 3 && !dir.empty(); ++up) {
        if (fs::exists(dir / "cfg" / "content_label.txt"))
            return dir / "cfg";
        if (dir == dir.parent_path())
            break;
        dir = dir.parent_path();
    }
    return {};
}

std::string sourceNameOf(const fs::path& input)
{
    fs::path p = fs::absolute(input).lexically_normal();
    if (p.filename().empty())
        p = p.parent_path();
    if (p.filename() == "data" && !findCfg(p).empty())
        p = p.parent_path();
    return p.filename().string();
}

// The lists a clip's JSON indices point into: its folder's cfg, when there is one.
struct CfgLabels {
    std::vector<std::string> contents, styles;
};

CfgLabels readCfgLabels(const fs::path& cfg)
{
    return { readLabelNames(cfg / "content_label.txt"), readLabelNames(cfg / "style_label.txt") };
}

// Part `field` of a Bandai-Namco file stem "<data set>_<action>_<style>_<take>" (0 the data set,
// 1 the action, 2 the style); empty when the stem has no such part.
std::string stemField(const std::string& stem, int field)
{
    std::size_t from = 0;
    for (int k = 0; k < field; ++k) {
        from = stem.find('_', from);
        if (from == std::string::npos)
            return {};
        ++from;
    }
    return stem.substr(from, stem.find('_', from) - from);
}

// A model's lists for a clip whose folder has no cfg: those of the data set its name starts with.
const DatasetLabels* modelLabelsFor(const std::string& stem)
{
    const std::string source = stemField(stem, 0);
    for (const DatasetLabels& d : datasetLabels())
        if (d.source == source)
            return &d;
    return nullptr;
}

// The labels of e.file from the JSON file beside it ({"content": i, "style": j}: indices into the
// cfg's names, or names), when there is one; without a cfg (null), indices into a model's lists of
// the clip's data set where the file name agrees. Why the style stays unnamed goes to e.noStyleLabel.
Status readLabels(const CfgLabels* cfg, ClipEntry& e)
{
    fs::path label = e.file;
    label.replace_extension(".json");
    if (!fs::exists(label)) {
        e.noStyleLabel = "no label file " + label.filename().string();
        return Ok {};
    }
    Result<std::string> text = io::readFileBytes(label);
    if (!text)
        return text.error();
    Result<io::JsonValue> parsed = io::parseJson(*text, label);
    if (!parsed)
        return parsed.error();
    const io::JsonValue& v = *parsed;
    if (v.type != io::JsonValue::Type::Object)
        return makeError(Error::Kind::Parse, "the label file is not a JSON object", label, v.line);
    const DatasetLabels* model = cfg ? nullptr : modelLabelsFor(e.name);
    // `key`'s label; `field` its part of the file name; `what` the labels' plural ("styles").
    auto name = [&](const char* key, int field, const char* what, const std::vector<std::string>* cfgNames,
                    const std::vector<std::string>* modelNames, std::string& why) -> std::string {
        const io::JsonValue* x = v.find(key);
        if (!x) {
            why = label.filename().string() + " has no \"" + key + "\"";
            return {};
        }
        if (x->type == io::JsonValue::Type::String)
            return x->text;
        if (x->type != io::JsonValue::Type::Number || x->number != std::floor(x->number) || std::abs(x->number) > 1e9) {
            why = std::string("\"") + key + "\" in " + label.filename().string() + " is not a label index or name";
            return {};
        }
        const double i = x->number;
        const std::string index = std::string(key) + " " + std::to_string((long long)i);
        if (cfgNames) {
            if (i >= 0 && i < double(cfgNames->size()))
                return (*cfgNames)[std::size_t(i)];
            why = index + " is not one of the " + std::to_string(cfgNames->size()) + " in cfg/" + key + "_label.txt";
            return {};
        }
        if (!modelNames) {
            why = index + " cannot be named: no cfg folder beside the clip, and no label list of its data set";
            return {};
        }
        if (i < 0 || i >= double(modelNames->size())) {
            why = index + " is not one of " + model->source + "'s " + std::to_string(modelNames->size()) + " " + what;
            return {};
        }
        const std::string& named = (*modelNames)[std::size_t(i)];
        const std::string said = stemField(e.name, field);
        if (said != named) {
            why = index + " is " + named + " in " + model->source + "'s list, but the file name says "
                + (said.empty() ? std::string("none") : said);
            return {};
        }
        return named;
    };
    std::string unused;
    e.content
        = name("content", 1, "actions", cfg ? &cfg->contents : nullptr, model ? &model->contents : nullptr, unused);
    e.style
        = name("style", 2, "styles", cfg ? &cfg->styles : nullptr, model ? &model->styles : nullptr, e.noStyleLabel);
    if (model && e.source.empty())
        e.source = model->source;
    return Ok {};
}

Status scanFolder(const fs::path& dir, std::vector<ClipEntry>& out)
{
    const fs::path cfgDir = findCfg(dir);
    std::optional<CfgLabels> cfg;
    if (!cfgDir.empty())
        cfg = readCfgLabels(cfgDir);
    const std::string source = sourceNameOf(dir);
    std::error_code ec;
    for (fs::recursive_directory_iterator it(dir, ec), end; it != end; it.increment(ec)) {
        if (ec)
            return makeError(Error::Kind::Io, "cannot list the folder: " + ec.message(), dir);
        if (!it->is_regular_file())
            continue;
        std::string ext = it->path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (ext != ".bvh")
            continue;
        ClipEntry e;
        e.file = it->path();
        e.name = it->path().stem().string();
        e.source = source;
        if (Status st = readLabels(cfg ? &*cfg : nullptr, e); !st)
            return st;
        out.push_back(std::move(e));
    }
    return Ok {};
}

Status scanManifest(const fs::path& file, std::vector<ClipEntry>& out)
{
    Result<std::string> text = io::readFileBytes(file);
    if (!text)
        return text.error();
    const fs::path base = file.parent_path();
    const std::string source = file.stem().string();
    auto add = [&](const std::string& rel, const std::string& content, const std::string& style) {
        ClipEntry e;
        e.file = fs::path(rel).is_absolute() ? fs::path(rel) : base / rel;
        e.name = e.file.stem().string();
        e.source = source;
        e.content = content;
        e.style = style;
        out.push_back(std::move(e));
    };
    if (file.extension() == ".json") {
        Result<io::JsonValue> parsed = io::parseJson(*text, file);
        if (!parsed)
            return parsed.error();
        if (parsed->type != io::JsonValue::Type::Array)
            return makeError(Error::Kind::Parse,
                "a JSON manifest must be an array of {\"file\", \"content\", \"style\"}", file, parsed->line);
        for (const io::JsonValue& item : parsed->items) {
            const io::JsonValue* f = item.find("file");
            if (!f || f->type != io::JsonValue::Type::String)
                return makeError(Error::Kind::Parse, "a manifest entry has no \"file\" string", file, item.line);
            const io::JsonValue* c = item.find("content");
            const io::JsonValue* s = item.find("style");
            add(f->text, c ? c->text : std::string(), s ? s->text : std::string());
        }
        return Ok {};
    }
    std::istringstream in(*text);
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        line = trim(line);
        if (line.empty() || line[0] == '#' || (lineNo == 1 && line.rfind("file", 0) == 0))
            continue;
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ','))
            cells.push_back(trim(cell));
        if (cells.empty() || cells[0].empty())
            return makeError(Error::Kind::Parse, "expected 'file,content,style'", file, lineNo);
        add(cells[0], cells.size() > 1 ? cells[1] : "", cells.size() > 2 ? cells[2] : "");
    }
    return Ok {};
}

template <class T> void put(std::string& s, const T& v)
{
    s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T> bool get(const std::string& s, std::size_t& i, T& v)
{
    if (i + sizeof(T) > s.size())
        return false;
    std::memcpy(&v, s.data() + i, sizeof(T));
    i += sizeof(T);
    return true;
}

} // namespace

const std::vector<DatasetLabels>& datasetLabels()
{
    static const std::vector<DatasetLabels> lists = [] {
        std::vector<DatasetLabels> out;
        Result<ModelFile> header = loadModelHeader(modelDirectory() / kSupervisedStylizerFile);
        const std::string sources = header ? header->get("train.sources") : std::string();
        if (!sources.empty() && sources.find('|') == std::string::npos)
            out.push_back({ sources, header->contentLabels, header->styleLabels });
        return out;
    }();
    return lists;
}

const char* toString(Split split)
{
    switch (split) {
    case Split::Train: return "train";
    case Split::Val: return "val";
    case Split::Test: return "test";
    }
    return "train";
}

Split splitOfName(const std::string& stem)
{
    const std::uint64_t bucket = fnv1a(stem) % 100;
    return bucket < 80 ? Split::Train : bucket < 90 ? Split::Val : Split::Test;
}

Result<std::map<std::string, std::string>> readSplitFile(const fs::path& file)
{
    Result<std::string> text = io::readFileBytes(file);
    if (!text)
        return text.error();
    std::map<std::string, std::string> listed;
    std::istringstream in(*text);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (line.empty() || line[0] == '#' || line.rfind("name,", 0) == 0)
            continue;
        const auto a = line.find(','), b = line.find(',', a + 1);
        if (a == std::string::npos || b == std::string::npos)
            return makeError(Error::Kind::Parse,
                "line " + std::to_string(number) + ": expected 'name,split,source,content,style', not '" + line + "'",
                file);
        listed[line.substr(0, a)] = line.substr(a + 1, b - a - 1);
    }
    return listed;
}

Result<ClipEntry> describeClip(const fs::path& file)
{
    ClipEntry e;
    e.file = file;
    e.name = file.stem().string();
    e.split = splitOfName(e.name);
    const fs::path cfgDir = findCfg(fs::absolute(file).parent_path());
    e.source = cfgDir.empty() ? std::string() : sourceNameOf(cfgDir.parent_path());
    std::optional<CfgLabels> cfg;
    if (!cfgDir.empty())
        cfg = readCfgLabels(cfgDir);
    if (Status st = readLabels(cfg ? &*cfg : nullptr, e); !st)
        return st.error();
    return e;
}

Result<std::vector<ClipEntry>> scanInputs(const std::vector<fs::path>& inputs)
{
    std::vector<ClipEntry> out;
    for (const fs::path& input : inputs) {
        std::error_code ec;
        Status st = Ok {};
        if (fs::is_directory(input, ec))
            st = scanFolder(input, out);
        else if (fs::is_regular_file(input, ec))
            st = scanManifest(input, out);
        else
            return makeError(Error::Kind::Io, "no such folder or manifest", input);
        if (!st)
            return st.error();
    }
    std::sort(out.begin(), out.end(),
        [](const ClipEntry& a, const ClipEntry& b) { return a.name != b.name ? a.name < b.name : a.file < b.file; });
    for (ClipEntry& e : out)
        e.split = splitOfName(e.name);
    return out;
}

Status writeSplitFile(const std::vector<ClipEntry>& clips, const fs::path& file)
{
    std::string text = "# split by FNV-1a(file stem) % 100: 0-79 train, 80-89 val, 90-99 test\n"
                       "name,split,source,content,style,file\n";
    for (const ClipEntry& e : clips)
        text += e.name + "," + toString(e.split) + "," + e.source + "," + e.content + "," + e.style + ","
            + e.file.string() + "\n";
    return io::writeFileAtomically(file, text);
}

Result<FeatureClip> loadFeatures(const ClipEntry& entry, const fs::path& cacheDir)
{
    std::error_code ec;
    const fs::path abs = fs::absolute(entry.file, ec).lexically_normal();
    const auto size = fs::file_size(abs, ec);
    if (ec)
        return makeError(Error::Kind::Io, "cannot read the clip: " + ec.message(), entry.file);
    const auto mtime = fs::last_write_time(abs, ec).time_since_epoch().count();
    const std::string key = abs.string() + "|" + std::to_string(size) + "|" + std::to_string(mtime) + "|"
        + std::to_string(kFeatureVersion);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(key)));
    const fs::path cacheFile = cacheDir.empty() ? fs::path() : cacheDir / (entry.name + "-" + hex + ".feat");
    constexpr std::uint32_t kMagic = 0x4641534d; // "MSAF"

    FeatureClip out;
    out.entry = &entry;
    if (!cacheFile.empty() && fs::exists(cacheFile, ec)) {
        Result<std::string> bytes = io::readFileBytes(cacheFile);
        std::size_t i = 0;
        std::uint32_t magic = 0, version = 0, dim = 0;
        std::int32_t rows = 0;
        if (bytes && get(*bytes, i, magic) && magic == kMagic && get(*bytes, i, version) && version == kFeatureVersion
            && get(*bytes, i, dim) && dim == kFeatureDim && get(*bytes, i, rows) && get(*bytes, i, out.placement.floorY)
            && get(*bytes, i, out.placement.startXZ.x()) && get(*bytes, i, out.placement.startXZ.y())
            && get(*bytes, i, out.placement.startYaw)
            && bytes->size() - i == std::size_t(rows) * kFeatureDim * sizeof(float)) {
            out.rows = rows;
            out.data.resize(std::size_t(rows) * kFeatureDim);
            std::memcpy(out.data.data(), bytes->data() + i, out.data.size() * sizeof(float));
            return out;
        }
        // A stale or damaged cache file: recompute below and overwrite it.
    }
    Result<io::Clip> clip = io::readClip(entry.file);
    if (!clip)
        return clip.error();
    Result<PoseFeatures> f = computeFeatures(*clip);
    if (!f) {
        Error e = f.error();
        e.file = entry.file;
        return e;
    }
    out.rows = int(f->rows.rows());
    out.placement = f->placement;
    out.data.assign(f->rows.data(), f->rows.data() + f->rows.size());
    if (!cacheFile.empty()) {
        fs::create_directories(cacheDir, ec);
        std::string bytes;
        put(bytes, kMagic);
        put(bytes, std::uint32_t(kFeatureVersion));
        put(bytes, std::uint32_t(kFeatureDim));
        put(bytes, std::int32_t(out.rows));
        put(bytes, out.placement.floorY);
        put(bytes, out.placement.startXZ.x());
        put(bytes, out.placement.startXZ.y());
        put(bytes, out.placement.startYaw);
        bytes.append(reinterpret_cast<const char*>(out.data.data()), out.data.size() * sizeof(float));
        (void)io::writeFileAtomically(cacheFile, bytes); // a failed cache write only costs time later
    }
    return out;
}

Normalisation computeNormalisation(const std::vector<const FeatureClip*>& clips)
{
    std::vector<double> sum(kFeatureDim, 0.0), sq(kFeatureDim, 0.0);
    double n = 0;
    for (const FeatureClip* c : clips)
        for (int t = 0; t < c->rows; ++t) {
            const float* row = c->data.data() + std::size_t(t) * kFeatureDim;
            for (int d = 0; d < kFeatureDim; ++d) {
                sum[std::size_t(d)] += row[d];
                sq[std::size_t(d)] += double(row[d]) * row[d];
            }
            n += 1;
        }
    Normalisation norm;
    norm.mean.assign(kFeatureDim, 0.f);
    norm.std.assign(kFeatureDim, 1.f);
    if (n == 0)
        return norm;
    std::vector<double> sd(kFeatureDim);
    for (int d = 0; d < kFeatureDim; ++d) {
        const double m = sum[std::size_t(d)] / n;
        norm.mean[std::size_t(d)] = float(m);
        sd[std::size_t(d)] = std::sqrt(std::max(0.0, sq[std::size_t(d)] / n - m * m));
    }
    for (const auto& g : featureGroups()) {
        double avg = 0;
        for (int d = g[0]; d < g[1]; ++d)
            avg += sd[std::size_t(d)];
        avg /= (g[1] - g[0]);
        if (!(avg > 1e-8))
            avg = 1.0;
        for (int d = g[0]; d < g[1]; ++d)
            norm.std[std::size_t(d)] = float(avg);
    }
    return norm;
}

LengthStats lengthStats(std::vector<int> frames)
{
    LengthStats s;
    s.clips = int(frames.size());
    if (frames.empty())
        return s;
    std::sort(frames.begin(), frames.end());
    auto pct = [&](double p) {
        const double pos = p * (frames.size() - 1);
        const std::size_t lo = std::size_t(std::floor(pos));
        const std::size_t hi = std::min(lo + 1, frames.size() - 1);
        return frames[lo] + (pos - double(lo)) * (frames[hi] - frames[lo]);
    };
    s.min = frames.front();
    s.max = frames.back();
    s.p10 = pct(0.1);
    s.median = pct(0.5);
    s.p90 = pct(0.9);
    for (int f : frames)
        s.totalFrames += f;
    return s;
}

Result<LoadedDataset> loadDataset(const std::vector<fs::path>& inputs, const fs::path& cacheDir)
{
    Result<std::vector<ClipEntry>> entries = scanInputs(inputs);
    if (!entries)
        return entries.error();
    LoadedDataset d;
    d.entries = std::move(*entries);
    d.features.reserve(d.entries.size());
    for (const ClipEntry& e : d.entries) {
        Result<FeatureClip> f = loadFeatures(e, cacheDir);
        if (!f) {
            d.skipped.push_back(toDisplayString(f.error()));
            continue;
        }
        d.features.push_back(std::move(*f));
    }
    return d;
}

fs::path defaultCacheDir()
{
    if (const char* c = std::getenv("MS_CACHE_DIR"); c && *c)
        return c;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
        return fs::path(x) / "motionstyle" / "features";
    if (const char* h = std::getenv("HOME"); h && *h)
        return fs::path(h) / ".cache" / "motionstyle" / "features";
    return fs::temp_directory_path() / "motionstyle-features";
}

} // namespace ms::model
