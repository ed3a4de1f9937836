// motionstyle map DIR... -o map.csv [--png map.png]: the t-SNE style map of a library of clips.

#include "cli.h"
#include "json_writer.h"
#include "png_canvas.h"

#include "model/style_map.h"
#include "model/stylizer.h"
#include "model/tsne.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>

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
      "  --supervised-codes  also encode every clip with the shipped supervised stylizer (with its style\n"
      "                      label) and report that stylizer's entanglement figure (its own t-SNE map)\n"
      "  --json              print a JSON summary (counts, timings, KL divergence, entanglement) on stdout\n"
      "\n"
      "Timings (style codes, neighbours, optimisation) and the skipped clips are reported on stderr, and so\n"
      "is the style-code/action entanglement where the clips have Bandai-Namco style and action labels:\n"
      "among a clip's 10 nearest neighbours of the same style (on the map, and in the code space), the\n"
      "share that also have its action, against the share of its action among all clips of its style\n"
      "(chance). Style codes that carry no action come down to chance.\n";

double secondsSince(std::chrono::steady_clock::time_point t)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Tableau 10 without its grey, which marks clips without a label.
constexpr Rgb kPalette[] = { { 31, 119, 180 }, { 255, 127, 14 }, { 44, 160, 44 }, { 214, 39, 40 }, { 148, 103, 189 },
    { 140, 86, 75 }, { 227, 119, 194 }, { 188, 189, 34 }, { 23, 190, 207 } };
constexpr Rgb kNoLabel = { 150, 150, 150 };

Status writePlot(const std::filesystem::path& file, const std::vector<model::StyleMapClip>& clips,
    const Eigen::MatrixX2d& y, bool names, const std::string& title)
{
    constexpr int kPlot = 760, kMargin = 20, kTop = 44, kLegend = 300;
    Canvas c(kMargin + kPlot + kMargin + kLegend, kTop + kPlot + kMargin, { 255, 255, 255 });
    c.text(kMargin, 14, title, { 40, 40, 40 }, 2);
    c.fillRect(kMargin - 1, kTop - 1, kPlot + 2, kPlot + 2, { 200, 200, 200 });
    c.fillRect(kMargin, kTop, kPlot, kPlot, { 250, 250, 250 });

    // Labels in name order, then the unlabelled; a colour each (cycling past nine labels).
    std::map<std::string, int> counts;
    for (const model::StyleMapClip& m : clips)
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

// The entanglement figure of one stylizer's codes, on its map and in its code space.
struct EntanglementFigure {
    std::string stylizer; // "unsupervised", "supervised"
    std::optional<model::ActionEntanglement> map, codes;
};

EntanglementFigure entanglementOf(
    const std::string& stylizer, const std::vector<model::StyleMapClip>& clips, const Eigen::MatrixX2d& points)
{
    EntanglementFigure f;
    f.stylizer = stylizer;
    f.map = model::actionEntanglement(clips, points);
    f.codes = model::actionEntanglement(clips, model::codeMatrix(clips).cast<double>());
    return f;
}

void printEntanglement(const EntanglementFigure& f)
{
    if (!f.map || !f.codes) {
        std::fprintf(stderr, "map: no entanglement figure for the %s codes (no clips with style and action labels)\n",
            f.stylizer.c_str());
        return;
    }
    std::fprintf(stderr,
        "map: entanglement, %s codes: of a clip's %d nearest same-style neighbours, %.3f share its action on the "
        "map, %.3f in the code space; chance %.3f (%d clips)\n",
        f.stylizer.c_str(), f.map->k, f.map->share, f.codes->share, f.map->chance, f.map->clips);
}

void writeEntanglement(JsonWriter& j, const EntanglementFigure& f)
{
    j.key(f.stylizer);
    if (!f.map || !f.codes) {
        j.null();
        return;
    }
    j.beginObject();
    j.key("map").value(f.map->share);
    j.key("codes").value(f.codes->share);
    j.key("chance").value(f.map->chance);
    j.key("clips").value(f.map->clips);
    j.key("k").value(f.map->k);
    j.endObject();
}

} // namespace

int runMap(const std::vector<std::string>& rawArgs)
{
    std::vector<std::string> argv = rawArgs;
    for (std::string& a : argv)
        if (a == "-o")
            a = "--out";
    const Arguments args(argv,
        { "--help", "--labels", "--exact", "--barnes-hut", "--force", "--json", "--supervised-codes" },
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
    std::vector<model::StyleMapClip> clips;
    std::vector<std::string> skipped; // "file: reason"
    std::size_t total = 0;
    const auto t0 = std::chrono::steady_clock::now(); // the style codes' time includes the model's loading
    if (!codesIn.empty()) {
        Result<std::vector<model::StyleMapClip>> read = model::readStyleCodes(codesIn);
        if (!read)
            return fail(toDisplayString(read.error()));
        clips = std::move(*read);
        total = clips.size();
    } else {
        std::vector<std::filesystem::path> inputs(args.positionals().begin(), args.positionals().end());
        Result<std::vector<std::filesystem::path>> files = model::styleMapFiles(inputs);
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
        const auto report = [](model::StyleMapStage, int done, int all) {
            if (done % 500 == 0 && done < all)
                std::fprintf(stderr, "map: style codes of %d of %d clips\n", done, all);
            return true;
        };
        Result<model::StyleCodes> codes = model::styleCodes(*stylizer, *files, report);
        if (!codes)
            return fail(toDisplayString(codes.error()));
        clips = std::move(codes->clips);
        skipped = std::move(codes->skipped);
    }
    const double codeSeconds = secondsSince(t0);
    for (const std::string& why : skipped)
        std::fprintf(stderr, "map: skipped %s\n", why.c_str());
    if (const std::string unlabelled = model::unlabelledSummary(clips, 10); !unlabelled.empty())
        std::fprintf(stderr, "map: %s\n", unlabelled.c_str());
    if (clips.size() < 2)
        return fail("the map needs at least 2 clips with a style code; " + std::to_string(clips.size()) + " of "
            + std::to_string(total) + " had one");

    const int n = int(clips.size()), d = int(clips.front().code.size());
    if (!perplexityGiven)
        o.perplexity = model::fittedPerplexity(n, o.perplexity);
    if (o.perplexity >= n)
        return fail("--perplexity must be below the number of clips (" + std::to_string(n) + ")", kUsage);

    if (!args.value("--codes-out").empty())
        if (Status st = model::writeTextFile(args.value("--codes-out"), model::styleCodesCsv(clips)); !st)
            return fail(toDisplayString(st.error()));

    const std::clock_t cpu0 = std::clock(); // process CPU time, all threads
    Result<model::TsneResult> map = model::embedStyleCodes(clips, o);
    const double tsneCpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    if (!map)
        return fail(toDisplayString(map.error()));

    if (Status st = model::writeTextFile(out, model::styleMapCsv(clips, map->points)); !st)
        return fail(toDisplayString(st.error()));
    if (!args.value("--png").empty()) {
        const std::string title = "style map: " + std::to_string(n) + " clips, t-SNE perplexity "
            + std::to_string(int(std::lround(o.perplexity)));
        if (Status st = writePlot(args.value("--png"), clips, map->points, args.has("--labels"), title); !st)
            return fail(toDisplayString(st.error()));
    }

    model::readActionLabels(clips);
    std::vector<EntanglementFigure> figures { entanglementOf("unsupervised", clips, map->points) };
    if (args.has("--supervised-codes")) {
        if (!codesIn.empty())
            return fail("--supervised-codes encodes clips: give folders, not --codes", kUsage);
        std::vector<std::filesystem::path> files;
        for (const model::StyleMapClip& c : clips)
            files.push_back(c.file);
        const std::filesystem::path modelsDir = args.value("--models", model::modelDirectory().string());
        Result<model::Stylizer> supervised = model::Stylizer::loadShipped(true, 1, modelsDir);
        if (!supervised)
            return fail(toDisplayString(supervised.error()));
        Result<model::StyleCodes> codes = model::styleCodes(*supervised, files);
        if (!codes)
            return fail(toDisplayString(codes.error()));
        std::fprintf(stderr, "map: supervised codes of %zu clips (%zu without a label it knows)\n", codes->clips.size(),
            codes->skipped.size());
        EntanglementFigure f;
        f.stylizer = "supervised";
        if (codes->clips.size() >= 2) {
            model::TsneOptions so = o;
            if (!perplexityGiven)
                so.perplexity = model::fittedPerplexity(int(codes->clips.size()), 30);
            Result<model::TsneResult> smap = model::embedStyleCodes(codes->clips, so);
            if (!smap)
                return fail(toDisplayString(smap.error()));
            f = entanglementOf("supervised", codes->clips, smap->points);
        }
        figures.push_back(f);
    }
    for (const EntanglementFigure& f : figures)
        printEntanglement(f);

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
        j.key("unlabelled").value(int(std::count_if(clips.begin(), clips.end(), [](const auto& c) {
            return c.label.empty();
        })));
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
        j.key("entanglement").beginObject();
        for (const EntanglementFigure& f : figures)
            writeEntanglement(j, f);
        j.endObject();
        j.endObject();
        std::printf("%s\n", j.str().c_str());
    }
    return kOk;
}

} // namespace ms::cli
