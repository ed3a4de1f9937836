// motionstyle evaluate [ae] [--model MODEL] --data DIR... [--gmr GMR] [--clips LIST] [--split S] [--json]

#include "cli.h"
#include "json_writer.h"

#include "model/dataset.h"
#include "model/motion_model.h"
#include "model/stylizer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace ms::cli {

namespace {

constexpr const char* kHelp
    = "usage: motionstyle evaluate [ae] [--model MODEL] --data DIR... [--gmr GMR] [--clips LIST] [--split S]\n"
      "                            [--window N] [--json]\n"
      "       motionstyle evaluate stylizer --help\n"
      "\n"
      "Measures a trained autoencoder (AE or VAE model file; default: the shipped ae.msm) and the global\n"
      "motion regressor on clips.\n"
      "\n"
      "  MPJPE (mm): every clip is encoded and decoded whole (any length; padded inside, trimmed back).\n"
      "    Joint positions are the decoded root-relative positions (ric): each joint relative to the\n"
      "    root's ground projection, in that frame's heading frame, so the root's x/z and heading are\n"
      "    aligned per frame and the root height error counts. Mean over all frames and 21 joints.\n"
      "  Root error (mm): the regressor predicts the root velocity from the true features; the root is\n"
      "    integrated with the true heading over non-overlapping windows of N frames (default 64) that\n"
      "    start at the true root position; mean XZ distance over the window's frames and all windows.\n"
      "\n"
      "  --model MODEL  an ae/vae model file (.msm; default: the shipped autoencoder)\n"
      "  --gmr GMR      the regressor (default: gmr.msm next to MODEL, when present)\n"
      "  --data DIR     folders or manifests; repeat it or list several after it\n"
      "  --clips LIST   only the clips a split file (name,split,... as train writes it) lists, each in\n"
      "                 the split the file gives it: results that more data in the folders never change\n"
      "  --split S      test, val, train or all; default: test for the model's training sources\n"
      "                 (its split rule), all clips for other sources (unseen data)\n"
      "  --window N     root-error window in frames (default 64)\n"
      "  --cache DIR    feature cache (default $MS_CACHE_DIR or ~/.cache/motionstyle/features)\n"
      "  --threads N    torch threads (default 2)\n"
      "  --per-content  one result per content label\n"
      "  --json         print one JSON object\n";

struct SetResult {
    std::string source, split;
    int clips = 0;
    long long frames = 0;
    double jointErrorSum = 0; // cm, over frames x joints
    long long jointCount = 0;
    double rootErrorSum = 0; // cm, over window frames
    long long rootCount = 0;
    int windows = 0;
    double mpjpeMm() const { return jointCount ? 10.0 * jointErrorSum / double(jointCount) : -1; }
    double rootMm() const { return rootCount ? 10.0 * rootErrorSum / double(rootCount) : -1; }
};

} // namespace

int runEvaluate(const std::vector<std::string>& argv)
{
    if (!argv.empty() && argv[0] == "stylizer")
        return runEvaluateStylizer(argv);
    const Arguments args(argv, { "--help", "--json", "--per-content" },
        { "--model", "--gmr", "--data", "--split", "--window", "--cache", "--threads", "--clips" });
    if (args.has("--help")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle evaluate --help')", kUsage);
    // "ae" is optional (the model file says what it is); the other positionals follow --data.
    std::vector<std::string> positionals = args.positionals();
    if (!positionals.empty() && (positionals[0] == "ae" || positionals[0] == "vae"))
        positionals.erase(positionals.begin());
    else if (!positionals.empty() && !args.has("--data"))
        return fail("evaluate knows 'ae', not '" + positionals[0] + "' (see 'motionstyle evaluate --help')", kUsage);
    std::vector<std::filesystem::path> inputs;
    for (const std::string& dir : args.values("--data"))
        inputs.emplace_back(dir);
    for (const std::string& dir : positionals)
        inputs.emplace_back(dir);
    if (inputs.empty())
        return fail("evaluate needs --data DIR", kUsage);
    const std::string split = args.value("--split", "auto");
    if (split != "auto" && split != "test" && split != "val" && split != "train" && split != "all")
        return fail("--split takes test, val, train or all", kUsage);
    int window = 64, threads = 2;
    if (args.has("--window") && (!parseCount(args.value("--window"), window) || window < 2))
        return fail("--window needs an integer of at least 2", kUsage);
    if (args.has("--threads") && !parseCount(args.value("--threads"), threads))
        return fail("--threads needs a positive integer", kUsage);
    const bool json = args.has("--json");

    const std::filesystem::path modelPath = args.has("--model") ? std::filesystem::path(args.value("--model"))
                                                                : model::modelDirectory() / model::kAutoencoderFile;
    Result<model::MotionModel> ae = model::MotionModel::load(modelPath, threads);
    if (!ae)
        return fail(toDisplayString(ae.error()));
    if (ae->kind() == model::NetKind::Gmr)
        return fail(modelPath.string() + ": this is a regressor; pass it with --gmr and an ae/vae model with --model");
    std::filesystem::path gmrPath = args.value("--gmr");
    if (gmrPath.empty() && std::filesystem::exists(modelPath.parent_path() / "gmr.msm"))
        gmrPath = modelPath.parent_path() / "gmr.msm";
    std::optional<model::MotionModel> gmr;
    if (!gmrPath.empty()) {
        Result<model::MotionModel> g = model::MotionModel::load(gmrPath, threads);
        if (!g)
            return fail(toDisplayString(g.error()));
        if (g->kind() != model::NetKind::Gmr)
            return fail(gmrPath.string() + ": not a regressor model");
        gmr = std::move(*g);
    }

    const std::filesystem::path cache
        = args.has("--cache") ? std::filesystem::path(args.value("--cache")) : model::defaultCacheDir();
    Result<model::LoadedDataset> loaded = model::loadDataset(inputs, cache);
    if (!loaded)
        return fail(toDisplayString(loaded.error()));
    std::map<std::string, std::string> listed; // --clips: name -> split from the list file
    if (args.has("--clips")) {
        Result<std::map<std::string, std::string>> l = model::readSplitFile(args.value("--clips"));
        if (!l)
            return fail(toDisplayString(l.error()));
        listed = std::move(*l);
    }
    std::set<std::string> trainedOn;
    {
        std::stringstream ss(ae->file().get("train.sources"));
        std::string s;
        while (std::getline(ss, s, '|'))
            trainedOn.insert(s);
    }

    const auto t0 = std::chrono::steady_clock::now();
    std::map<std::string, SetResult> results;
    using L = model::FeatureLayout;
    for (const model::FeatureClip& f : loaded->features) {
        const model::ClipEntry& e = *f.entry;
        std::string entrySplit = model::toString(e.split);
        if (!listed.empty()) {
            const auto it = listed.find(e.name);
            if (it == listed.end())
                continue;
            entrySplit = it->second;
        }
        std::string want = split;
        if (want == "auto")
            want = trainedOn.count(e.source) ? "test" : "all";
        if (want != "all" && want != entrySplit)
            continue;
        const bool perContent = args.has("--per-content");
        SetResult& r = results[e.source + "/" + want + (perContent ? "/" + e.content : std::string())];
        r.source = perContent ? e.source + ":" + e.content : e.source;
        r.split = want;
        ++r.clips;
        r.frames += f.rows + 1;

        Result<std::vector<float>> rec = ae->reconstruct(f.data.data(), f.rows);
        if (!rec)
            return fail(e.name + ": " + rec.error().message);
        for (int t = 0; t < f.rows; ++t) {
            const float* a = f.data.data() + std::size_t(t) * model::kFeatureDim + L::ric;
            const float* b = rec->data() + std::size_t(t) * model::kFeatureDim + L::ric;
            for (int j = 0; j < model::kJoints; ++j) {
                const double dx = a[3 * j] - b[3 * j], dy = a[3 * j + 1] - b[3 * j + 1],
                             dz = a[3 * j + 2] - b[3 * j + 2];
                r.jointErrorSum += std::sqrt(dx * dx + dy * dy + dz * dz);
                ++r.jointCount;
            }
        }

        if (gmr && f.rows >= window) {
            Result<std::vector<float>> v = gmr->predictRootVelocity(f.data.data(), f.rows);
            if (!v)
                return fail(e.name + ": " + v.error().message);
            std::vector<Eigen::Vector3d> root;
            std::vector<double> theta;
            model::recoverRoot(f.data.data(), f.rows, root, theta);
            for (int s = 0; s + window <= f.rows; s += window) {
                Eigen::Vector3d p = root[std::size_t(s)];
                for (int t = s; t < s + window; ++t) {
                    const double c = std::cos(-theta[std::size_t(t)]), sn = std::sin(-theta[std::size_t(t)]);
                    const double vx = (*v)[std::size_t(t) * 2], vz = (*v)[std::size_t(t) * 2 + 1];
                    // rotY(-theta) applied to (vx, 0, vz)
                    p.x() += c * vx + sn * vz;
                    p.z() += -sn * vx + c * vz;
                    const Eigen::Vector3d& q = root[std::size_t(t + 1)];
                    r.rootErrorSum += std::hypot(p.x() - q.x(), p.z() - q.z());
                    ++r.rootCount;
                }
                ++r.windows;
            }
        }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (results.empty())
        return fail("no clips matched the split");

    if (json) {
        JsonWriter w;
        w.beginObject();
        // Paths relative to the model's folder, so that the output can be kept beside the models.
        const std::filesystem::path base = std::filesystem::absolute(modelPath).parent_path();
        auto relative = [&](const std::filesystem::path& p) {
            return p.empty() ? std::string() : std::filesystem::absolute(p).lexically_relative(base).string();
        };
        w.key("model").value(relative(modelPath));
        w.key("kind").value(model::toString(ae->kind()));
        w.key("modelSteps").value(ae->file().getInt("train.steps"));
        w.key("gmr").value(relative(gmrPath));
        if (args.has("--clips"))
            w.key("clips").value(relative(args.value("--clips")));
        w.key("gmrSteps").value(gmr ? gmr->file().getInt("train.steps") : 0);
        w.key("rootWindow").value(window);
        w.key("mpjpeAlignment").value("root-relative heading-frame positions (ric), per frame");
        w.key("sets").beginArray();
        for (const auto& [key, r] : results) {
            w.beginObject();
            w.key("source").value(r.source);
            w.key("split").value(r.split);
            w.key("clips").value(r.clips);
            w.key("frames").value(int(r.frames));
            w.key("mpjpeMm").value(r.mpjpeMm());
            if (gmr) {
                w.key("rootErrorMm").value(r.rootMm());
                w.key("rootWindows").value(r.windows);
            }
            w.endObject();
        }
        w.endArray();
        w.key("targets").beginObject();
        w.key("mpjpeMm").value(40.0);
        w.key("rootErrorMm").value(46.0);
        w.endObject();
        w.key("seconds").value(seconds);
        w.endObject();
        std::printf("%s\n", w.str().c_str());
        return kOk;
    }
    std::printf("model:  %s (%s, %d steps)\n", modelPath.c_str(), model::toString(ae->kind()),
        ae->file().getInt("train.steps"));
    if (gmr)
        std::printf("gmr:    %s (%d steps), root error over %d-frame windows\n", gmrPath.c_str(),
            gmr->file().getInt("train.steps"), window);
    for (const auto& [key, r] : results) {
        std::printf("%-12s %-5s %4d clips %7lld frames  MPJPE %7.2f mm (target <= 40)", r.source.c_str(),
            r.split.c_str(), r.clips, r.frames, r.mpjpeMm());
        if (gmr)
            std::printf("  root error %7.2f mm over %d windows (target <= 46)", r.rootMm(), r.windows);
        std::printf("\n");
    }
    return kOk;
}

} // namespace ms::cli
