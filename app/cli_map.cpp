// motionstyle map DIR... -o map.csv [--png map.png]: the t-SNE style map of a library of clips.

#include "cli.h"
#include "json_writer.h"
#include "png_canvas.h"

#include "model/dataset.h"
#include "model/model_rig.h"
#include "model/stylizer.h"
#include "model/tsne.h"

#include "io/clip_file.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace ms::cli {

namespace {

constexpr const char* kHelp
    = "usage: motionstyle map (DIR... | --codes CODES.csv) -o MAP.csv [--png MAP.png] [options]\n"
      "\n"
      "Places every clip (BVH, FBX, glTF, GLB) of the folders, searched recursively, on a 2D map of\n"
      "styles: each clip's style code (the style encoder's mean, as 'stylize --reference' encodes a\n"
      "reference) embedded with t-SNE, so that clips of similar style lie close together. The codes\n"
      "come from the shipped unsupervised stylizer, whose style space is the one meant for motion\n"
      "references: it encodes any clip without a label (the supervised one needs each clip's label).\n"
      "Clips on other skeletons are retargeted onto the model's first. A clip that cannot be read,\n"
      "mapped or encoded (fewer than 32 frames) is listed as skipped, with the reason.\n"
      "\n"
      "  -o, --out FILE      the map as CSV: file,name,label,x,y (label: the Bandai-Namco style label\n"
      "                      beside the clip, empty when there is none)\n"
      "  --png FILE          also a scatter plot, coloured by label, with a legend\n"
      "  --labels            write each clip's name beside its point in the PNG (small libraries)\n"
      "  --codes-out FILE    also the style codes as CSV: file,name,label,c0,c1,...\n"
      "  --codes FILE        map the codes of such a CSV instead of encoding clips (no DIR then)\n"
      "  --perplexity P      t-SNE perplexity (default 30; lowered to fit small libraries)\n"
      "  --exact             exact t-SNE gradients (default: exact up to 1000 clips, Barnes-Hut above)\n"
      "  --barnes-hut        Barnes-Hut whatever the size (theta 0.5, 3P nearest neighbours)\n"
      "  --iterations N      optimisation steps (default 1000, the first 250 exaggerated)\n"
      "  --init pca|random   starting layout (default pca: the first two principal components)\n"
      "  --seed S            the random starting layout's seed (default 0; with --init random)\n"
      "  --models DIR        the folder of ae.msm, gmr.msm and the stylizers (default: the shipped models)\n"
      "  --threads N         t-SNE threads (default 2; the style codes use one LibTorch thread)\n"
      "  --force             overwrite existing output files\n"
      "  --json              print a JSON summary (counts, timings, KL divergence) on stdout\n"
      "\n"
      "Timings (style codes, neighbours, optimisation) and the skipped clips are reported on stderr.\n";

bool parseCount(const std::string& s, int& out)
{
    double d = 0;
    if (!parsePositive(s, d) || d != double(int(d)))
        return false;
    out = int(d);
    return true;
}

double secondsSince(std::chrono::steady_clock::time_point t)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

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

// Every clip file under the inputs (files are taken as given), sorted, without duplicates.
Result<std::vector<std::filesystem::path>> clipFiles(const std::vector<std::string>& inputs)
{
    std::set<std::filesystem::path> out;
    for (const std::string& in : inputs) {
        std::error_code ec;
        if (std::filesystem::is_regular_file(in, ec)) {
            out.insert(std::filesystem::path(in).lexically_normal());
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

std::string csvField(const std::string& s)
{
    if (s.find_first_of(",\"\n\r") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

struct MapClip {
    std::filesystem::path file;
    std::string name, label;
    std::vector<float> code;
};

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

// A --codes-out file back: file,name,label,c0,...
Result<std::vector<MapClip>> readCodes(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in)
        return makeError(Error::Kind::Io, "cannot open the codes file", file);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = csvSplit(line);
    if (header.size() < 4 || header[0] != "file" || header[1] != "name" || header[2] != "label" || header[3] != "c0")
        return makeError(Error::Kind::Parse, "expected the header file,name,label,c0,... of --codes-out", file, 1);
    std::vector<MapClip> clips;
    for (int row = 2; std::getline(in, line); ++row) {
        if (line.empty() || line == "\r")
            continue;
        const std::vector<std::string> f = csvSplit(line);
        if (f.size() != header.size())
            return makeError(Error::Kind::Parse,
                "has " + std::to_string(f.size()) + " fields, expected " + std::to_string(header.size()), file, row);
        MapClip m;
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

// Writes `text` to a temporary file beside `file`, then renames it over `file`.
Status writeText(const std::filesystem::path& file, const std::string& text)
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

// Tableau 10 without its grey, which marks clips without a label.
constexpr Rgb kPalette[] = { { 31, 119, 180 }, { 255, 127, 14 }, { 44, 160, 44 }, { 214, 39, 40 }, { 148, 103, 189 },
    { 140, 86, 75 }, { 227, 119, 194 }, { 188, 189, 34 }, { 23, 190, 207 } };
constexpr Rgb kNoLabel = { 150, 150, 150 };

Status writePlot(const std::filesystem::path& file, const std::vector<MapClip>& clips, const Eigen::MatrixX2d& y,
    bool names, const std::string& title)
{
    constexpr int kPlot = 760, kMargin = 20, kTop = 44, kLegend = 300;
    Canvas c(kMargin + kPlot + kMargin + kLegend, kTop + kPlot + kMargin, { 255, 255, 255 });
    c.text(kMargin, 14, title, { 40, 40, 40 }, 2);
    c.fillRect(kMargin - 1, kTop - 1, kPlot + 2, kPlot + 2, { 200, 200, 200 });
    c.fillRect(kMargin, kTop, kPlot, kPlot, { 250, 250, 250 });

    // Labels in name order, then the unlabelled; a colour each (cycling past nine labels).
    std::map<std::string, int> counts;
    for (const MapClip& m : clips)
        ++counts[m.label];
    std::map<std::string, Rgb> colour;
    int next = 0;
    for (const auto& [label, n] : counts)
        colour[label] = label.empty() ? kNoLabel : kPalette[next++ % int(std::size(kPalette))];

    // One scale for both axes (t-SNE distances mean the same either way), 4% padding.
    const Eigen::Vector2d lo = y.colwise().minCoeff(), hi = y.colwise().maxCoeff();
    const double span = std::max((hi - lo).maxCoeff(), 1e-12);
    const double scale = kPlot * 0.92 / span;
    const Eigen::Vector2d mid = (lo + hi) / 2;
    auto px = [&](int i) { return kMargin + kPlot / 2.0 + (y(i, 0) - mid.x()) * scale; };
    auto py = [&](int i) { return kTop + kPlot / 2.0 - (y(i, 1) - mid.y()) * scale; }; // y up
    const double radius = clips.size() > 1500 ? 2.6 : clips.size() > 300 ? 3.5 : 5.0;
    for (const auto& [label, n] : counts) // unlabelled ("") first, underneath
        for (int i = 0; i < int(clips.size()); ++i)
            if (clips[std::size_t(i)].label == label)
                c.disc(px(i), py(i), radius, colour[label], 0.8);
    if (names)
        for (int i = 0; i < int(clips.size()); ++i)
            c.text(int(px(i) + radius + 2), int(py(i) - 3), clips[std::size_t(i)].name, { 60, 60, 60 }, 1);

    int ly = kTop + 8;
    const int lx = kMargin + kPlot + kMargin;
    for (const auto& [label, n] : counts) {
        c.disc(lx + 8, ly + 7, 6, colour[label]);
        c.text(lx + 22, ly, (label.empty() ? std::string("no label") : label) + " (" + std::to_string(n) + ")",
            { 40, 40, 40 }, 2);
        ly += 26;
        if (ly > kTop + kPlot - 20)
            break;
    }
    return c.writePng(file);
}

} // namespace

int runMap(const std::vector<std::string>& rawArgs)
{
    std::vector<std::string> argv = rawArgs;
    for (std::string& a : argv)
        if (a == "-o")
            a = "--out";
    const Arguments args(argv, { "--help", "--labels", "--exact", "--barnes-hut", "--force", "--json" },
        { "--out", "--png", "--codes-out", "--codes", "--perplexity", "--iterations", "--init", "--seed", "--models",
            "--threads" });
    if (args.has("--help")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle map --help')", kUsage);
    if (args.positionals().empty() == args.value("--codes").empty())
        return fail("map needs folders of clips or --codes FILE, not both (see 'motionstyle map --help')", kUsage);
    const std::string out = args.value("--out");
    if (out.empty())
        return fail("map needs -o MAP.csv", kUsage);
    if (args.has("--exact") && args.has("--barnes-hut"))
        return fail("--exact and --barnes-hut exclude each other", kUsage);

    model::TsneOptions o;
    int threads = 2, seed = 0;
    if (args.has("--perplexity") && (!parsePositive(args.value("--perplexity"), o.perplexity)))
        return fail("--perplexity needs a positive number", kUsage);
    if (args.has("--iterations") && !parseCount(args.value("--iterations"), o.iterations))
        return fail("--iterations needs a positive integer", kUsage);
    if (args.has("--seed") && args.value("--seed") != "0" && !parseCount(args.value("--seed"), seed))
        return fail("--seed needs a non-negative integer", kUsage);
    if (args.has("--threads") && !parseCount(args.value("--threads"), threads))
        return fail("--threads needs a positive integer", kUsage);
    const std::string init = args.value("--init", "pca");
    if (init != "pca" && init != "random")
        return fail("--init is pca or random, not '" + init + "'", kUsage);
    o.init = init == "pca" ? model::TsneOptions::Init::Pca : model::TsneOptions::Init::Random;
    o.seed = static_cast<unsigned long long>(seed);
    o.threads = threads;
    o.exaggerationIterations = std::min(o.exaggerationIterations, o.iterations);
    if (args.has("--exact"))
        o.method = model::TsneOptions::Method::Exact;
    if (args.has("--barnes-hut"))
        o.method = model::TsneOptions::Method::BarnesHut;
    const bool perplexityGiven = args.has("--perplexity");

    const std::vector<std::string> outputs = { out, args.value("--png"), args.value("--codes-out") };
    for (const std::string& f : outputs) {
        std::error_code ec;
        if (!f.empty() && !args.has("--force") && std::filesystem::exists(f, ec))
            return fail(f + ": exists (use --force to overwrite)");
    }

    const std::string codesIn = args.value("--codes");
    std::vector<MapClip> clips;
    std::vector<std::string> skipped; // "file: reason"
    std::size_t total = 0;
    const auto t0 = std::chrono::steady_clock::now();
    if (!codesIn.empty()) {
        Result<std::vector<MapClip>> read = readCodes(codesIn);
        if (!read)
            return fail(toDisplayString(read.error()));
        clips = std::move(*read);
        total = clips.size();
    } else {
        Result<std::vector<std::filesystem::path>> files = clipFiles(args.positionals());
        if (!files)
            return fail(toDisplayString(files.error()));
        if (files->empty())
            return fail("the folders hold no BVH, FBX or glTF clips");
        total = files->size();

        // One LibTorch thread: a clip's tensors are small, and two OpenMP threads made the codes of 200
        // clips 5x slower on the shared 2-core machine (14.6 s against 2.7 s).
        const std::filesystem::path modelsDir = args.value("--models", model::modelDirectory().string());
        Result<model::Stylizer> stylizer = model::Stylizer::loadShipped(false, 1, modelsDir);
        if (!stylizer)
            return fail(toDisplayString(stylizer.error()));

        // Style codes, one clip at a time; a bad clip is skipped, never the end of the run.
        auto skip = [&](Error e, const std::filesystem::path& f) {
            if (e.file.empty())
                e.file = f;
            skipped.push_back(toDisplayString(e));
        };
        for (std::size_t i = 0; i < files->size(); ++i) {
            const std::filesystem::path& f = (*files)[i];
            if (i > 0 && i % 500 == 0)
                std::fprintf(stderr, "map: style codes of %zu of %zu clips\n", i, files->size());
            Result<io::Clip> clip = io::readClip(f);
            if (!clip) {
                skip(clip.error(), f);
                continue;
            }
            Result<model::ModelInput> onModel = model::toModelSkeleton(*clip);
            if (!onModel) {
                skip(onModel.error(), f);
                continue;
            }
            Result<std::vector<float>> code = stylizer->styleCode(onModel->clip);
            if (!code) {
                skip(code.error(), f);
                continue;
            }
            MapClip m;
            m.file = f;
            m.name = f.stem().string();
            Result<model::ClipEntry> e = model::describeClip(f);
            m.label = e ? e->style : std::string();
            m.code = std::move(*code);
            clips.push_back(std::move(m));
        }
    }
    const double codeSeconds = secondsSince(t0);
    for (const std::string& why : skipped)
        std::fprintf(stderr, "map: skipped %s\n", why.c_str());
    if (clips.size() < 2)
        return fail("the map needs at least 2 clips with a style code; " + std::to_string(clips.size()) + " of "
            + std::to_string(total) + " had one");

    const int n = int(clips.size()), d = int(clips.front().code.size());
    Eigen::MatrixXf codes(n, d);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < d; ++j)
            codes(i, j) = clips[std::size_t(i)].code[std::size_t(j)];
    // A perplexity needs about 3P neighbours: small libraries get a smaller one unless one was given.
    if (!perplexityGiven)
        o.perplexity = std::min(o.perplexity, std::max(1.0, (n - 1) / 3.0));
    if (o.perplexity >= n)
        return fail("--perplexity must be below the number of clips (" + std::to_string(n) + ")", kUsage);

    if (!args.value("--codes-out").empty()) {
        std::string text = "file,name,label";
        for (int j = 0; j < d; ++j)
            text += ",c" + std::to_string(j);
        text += "\n";
        char buf[32];
        for (const MapClip& m : clips) {
            text += csvField(m.file.string()) + "," + csvField(m.name) + "," + csvField(m.label);
            for (float v : m.code) {
                std::snprintf(buf, sizeof buf, ",%.9g", double(v));
                text += buf;
            }
            text += "\n";
        }
        if (Status st = writeText(args.value("--codes-out"), text); !st)
            return fail(toDisplayString(st.error()));
    }

    const std::clock_t cpu0 = std::clock(); // process CPU time, all threads
    Result<model::TsneResult> map = model::tsne(codes, o);
    const double tsneCpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    if (!map)
        return fail(toDisplayString(map.error()));

    std::string text = "file,name,label,x,y\n";
    char buf[64];
    for (int i = 0; i < n; ++i) {
        const MapClip& m = clips[std::size_t(i)];
        std::snprintf(buf, sizeof buf, ",%.6f,%.6f\n", map->points(i, 0), map->points(i, 1));
        text += csvField(m.file.string()) + "," + csvField(m.name) + "," + csvField(m.label) + buf;
    }
    if (Status st = writeText(out, text); !st)
        return fail(toDisplayString(st.error()));
    if (!args.value("--png").empty()) {
        const std::string title = "style map: " + std::to_string(n) + " clips, t-SNE perplexity "
            + std::to_string(int(std::lround(o.perplexity)));
        if (Status st = writePlot(args.value("--png"), clips, map->points, args.has("--labels"), title); !st)
            return fail(toDisplayString(st.error()));
    }

    std::fprintf(stderr,
        "map: %d clips (%zu skipped), %d-D style codes; t-SNE %s, perplexity %.4g, %d iterations, KL %.4f\n"
        "map: time: style codes %.2f s, neighbours and affinities %.2f s, optimisation %.2f s (t-SNE %.2f s, CPU "
        "%.2f s)\n",
        n, skipped.size(), d, map->exact ? "exact" : "Barnes-Hut", o.perplexity, map->iterations, map->kl, codeSeconds,
        map->affinitySeconds, map->optimiseSeconds, map->affinitySeconds + map->optimiseSeconds, tsneCpu);
    if (args.has("--json")) {
        JsonWriter j;
        j.beginObject();
        j.key("clips").value(n);
        j.key("skipped").value(int(skipped.size()));
        j.key("dimensions").value(d);
        j.key("method").value(map->exact ? "exact" : "barnes-hut");
        j.key("perplexity").value(o.perplexity);
        j.key("iterations").value(map->iterations);
        j.key("kl").value(map->kl);
        j.key("code_seconds").value(codeSeconds);
        j.key("affinity_seconds").value(map->affinitySeconds);
        j.key("optimise_seconds").value(map->optimiseSeconds);
        j.key("tsne_seconds").value(map->affinitySeconds + map->optimiseSeconds);
        j.key("tsne_cpu_seconds").value(tsneCpu);
        j.endObject();
        std::printf("%s\n", j.str().c_str());
    }
    return kOk;
}

} // namespace ms::cli
