// motionstyle train ae|gmr|stylizer|classifier --data DIR... --out MODEL [--steps N] [--resume] [--vae] ...

#include "cli.h"

#include "model/classifier.h"
#include "model/dataset.h"
#include "model/distributed.h"
#include "model/motion_model.h"
#include "model/stylizer.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace ms::cli {

namespace {

constexpr const char* kHelp
    = "usage: motionstyle train ae|gmr --data DIR... --out MODEL [--steps N] [--resume] [--vae] [options]\n"
      "       motionstyle train stylizer --ae MODEL --data DIR... [--unsupervised] --out MODEL [--steps N]\n"
      "                                  [--resume] [--bf16] [options]\n"
      "       motionstyle train classifier --target style|content --data DIR... --out MODEL [--steps N]\n"
      "                                    [--resume] [--bf16] [options]\n"
      "\n"
      "Trains the motion autoencoder (ae; --vae for the VAE variant), the global motion regressor (gmr),\n"
      "the latent stylizer (stylizer: on the codes of the frozen autoencoder given by --ae; supervised\n"
      "by the clips' style labels unless --unsupervised) or a classifier of the evaluation (classifier:\n"
      "the clips' style or content labels by --target, every clip needs one; its own normalisation;\n"
      "float16 weights; the test split's accuracy is printed at the end) on folders of BVH clips\n"
      "(Bandai-Namco layout with JSON labels, a CSV/JSON manifest, or plain folders). Features are\n"
      "cached on disk; the split (by file name) is written to MODEL.split.csv.\n"
      "Mirrored copies of the training clips are added in feature space. The best model by validation\n"
      "loss is written to MODEL; MODEL.last.msm and MODEL.opt.pt hold the state for --resume.\n"
      "\n"
      "With --distributed every kind trains data-parallel over the processes of a launcher, one per rank:\n"
      "srun (SLURM_PROCID, SLURM_NTASKS; rank 0's address is the first node of the step, or 127.0.0.1 on\n"
      "one node; the port comes from the job id) or torchrun-style RANK, WORLD_SIZE, MASTER_ADDR and\n"
      "MASTER_PORT (MASTER_ADDR and MASTER_PORT also override srun's). --batch is the global batch: each\n"
      "rank trains on batch / ranks items of it, the gradients are averaged over the ranks every step, so\n"
      "that the run follows one process with the whole batch. Rank 0 writes MODEL, the checkpoints and\n"
      "the log; every rank reads the data (and MODEL.last.msm with --resume) from shared storage.\n"
      "GLOO_SOCKET_IFNAME picks the network interface between nodes.\n"
      "\n"
      "  --data DIR          a folder or manifest; repeat it or list several after it\n"
      "  --out MODEL         the model file to write (.msm)\n"
      "  --steps N           total optimisation steps (default 20000; stylizer 6000; classifier 4000)\n"
      "  --resume            continue from MODEL.last.msm / MODEL.opt.pt\n"
      "  --vae               train the VAE variant (with ae)\n"
      "  --ae MODEL          the frozen autoencoder the stylizer works on (with stylizer)\n"
      "  --unsupervised      a stylizer without labels (style from clips or the prior only)\n"
      "  --without-latent    the ablation: the same stylizer on pose features, not on the autoencoder's\n"
      "                      codes (the autoencoder then only gives the normalisation)\n"
      "  --design D          the stylizer's networks: pose-keeping (default; no instance normalisation,\n"
      "                      held poses stay in the content code) or paper (as published)\n"
      "  --weights R,H,C,K,T,P   the stylizer's loss weights: reconstruction, homo-style, cycle, prior KL,\n"
      "                      style target, content keeping (default 1,1,0.1,0.1,1,1 supervised;\n"
      "                      1,0.1,1,0.1,1,1 unsupervised)\n"
      "  --target T          what the classifier tells apart: style or content (with classifier)\n"
      "  --min-window N, --max-window N   the classifier's random crop lengths in rows, multiples of 8\n"
      "                      (default 32 and 160)\n"
      "  --widths A,B,C,D    the classifier's convolution widths (default 256,256,256,256)\n"
      "  --window N          the stylizer's training window in frames, a multiple of 8 (default 64)\n"
      "  --batch N           batch size (default 16; classifier 32)\n"
      "  --lr X              learning rate (default 1e-4 ae/vae, 2e-4 gmr and classifier)\n"
      "  --windows A,B       training window lengths in frames, multiples of 4 (default 64,32)\n"
      "  --validate-every N  validation interval in steps (default 500; stylizer and classifier 250)\n"
      "  --log-every N       progress line interval in steps (default 50; stylizer 25)\n"
      "  --seed N            random seed (default 1)\n"
      "  --threads N         torch threads (default 2)\n"
      "  --latent N, --hidden1 N, --hidden2 N   network sizes (default 512, 384, 512: the paper's)\n"
      "  --bf16              bfloat16 autocast on the CPU\n"
      "  --no-mirror         no mirror augmentation\n"
      "  --max-minutes X     stop with a checkpoint after X minutes of wall time\n"
      "  --cache DIR         feature cache (default $MS_CACHE_DIR or ~/.cache/motionstyle/features)\n"
      "  --half              store the weights as float16\n"
      "  --distributed       data-parallel training over the launcher's ranks (see above)\n"
      "  --dist-timeout S    seconds to wait for the other ranks, at the start and in every step\n"
      "                      (default 300): a missing or stalled rank gives an error, not a hang\n";

std::atomic<bool> g_stop { false };
extern "C" void onSignal(int)
{
    g_stop = true;
}

bool parseInt(const std::string& s, int& out)
{
    double d = 0;
    if (!parsePositive(s, d) || d != double(int(d)))
        return false;
    out = int(d);
    return true;
}

std::string timestamp()
{
    std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%H:%M:%S", std::gmtime(&t));
    return buf;
}

} // namespace

int runTrain(const std::vector<std::string>& argv)
{
    const Arguments args(argv,
        { "--help", "--resume", "--vae", "--bf16", "--no-mirror", "--half", "--unsupervised", "--without-latent",
            "--distributed" },
        { "--data", "--out", "--steps", "--batch", "--lr", "--windows", "--validate-every", "--log-every", "--seed",
            "--threads", "--latent", "--hidden1", "--hidden2", "--max-minutes", "--cache", "--ae", "--window",
            "--target", "--min-window", "--max-window", "--widths", "--dist-timeout", "--design", "--weights" });
    if (args.has("--help")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle train --help')", kUsage);
    if (args.positionals().empty())
        return fail("train needs 'ae', 'gmr', 'stylizer' or 'classifier' (see 'motionstyle train --help')", kUsage);
    const std::string what = args.positionals()[0];
    if (what != "ae" && what != "gmr" && what != "stylizer" && what != "classifier")
        return fail("train knows 'ae', 'gmr', 'stylizer' and 'classifier', not '" + what + "'", kUsage);
    if (what != "ae" && args.has("--vae"))
        return fail("--vae applies to 'train ae' only", kUsage);
    const bool stylizer = what == "stylizer";
    if (stylizer && !args.has("--ae"))
        return fail("train stylizer needs --ae MODEL (the autoencoder it works on)", kUsage);
    if (!stylizer
        && (args.has("--ae") || args.has("--unsupervised") || args.has("--window") || args.has("--without-latent")
            || args.has("--design") || args.has("--weights")))
        return fail(
            "--ae, --unsupervised, --without-latent, --design and --window apply to 'train stylizer' only", kUsage);
    const bool classifier = what == "classifier";
    if (classifier && !args.has("--target"))
        return fail("train classifier needs --target style or --target content", kUsage);
    if (classifier && args.value("--target") != "style" && args.value("--target") != "content")
        return fail("--target is 'style' or 'content', not '" + args.value("--target") + "'", kUsage);
    if (!classifier
        && (args.has("--target") || args.has("--min-window") || args.has("--max-window") || args.has("--widths")))
        return fail("--target, --min-window, --max-window and --widths apply to 'train classifier' only", kUsage);

    // --data may be repeated and may be followed by more folders (the extra positionals).
    std::vector<std::filesystem::path> inputs;
    for (const std::string& dir : dataFolders(args))
        inputs.emplace_back(dir);
    if (inputs.empty())
        return fail("train needs --data DIR", kUsage);
    if (!args.has("--out"))
        return fail("train needs --out MODEL", kUsage);

    model::TrainOptions o;
    o.kind = what == "gmr" ? model::NetKind::Gmr : args.has("--vae") ? model::NetKind::Vae : model::NetKind::Ae;
    o.out = args.value("--out");
    o.resume = args.has("--resume");
    o.bf16 = args.has("--bf16");
    o.storeHalf = args.has("--half");
    struct IntFlag {
        const char* name;
        int* target;
    };
    int seed = 1;
    const IntFlag ints[] = { { "--steps", &o.steps }, { "--batch", &o.batch }, { "--validate-every", &o.validateEvery },
        { "--log-every", &o.logEvery }, { "--seed", &seed }, { "--threads", &o.threads },
        { "--latent", &o.sizes.latent }, { "--hidden1", &o.sizes.hidden1 }, { "--hidden2", &o.sizes.hidden2 } };
    for (const IntFlag& f : ints)
        if (args.has(f.name) && !parseInt(args.value(f.name), *f.target))
            return fail(std::string(f.name) + " needs a positive integer, not '" + args.value(f.name) + "'", kUsage);
    o.seed = static_cast<unsigned long long>(seed);
    model::StylizerTrainOptions so;
    so.supervised = !args.has("--unsupervised");
    so.featureSpace = args.has("--without-latent");
    if (args.has("--design")) {
        const std::string d = args.value("--design");
        if (d != "pose-keeping" && d != "paper")
            return fail("--design expects pose-keeping or paper, not '" + d + "'", kUsage);
        so.design = d == "paper" ? model::StylizerDesign::Paper : model::StylizerDesign::PoseKeeping;
    }
    so.autoencoder = args.value("--ae");
    so.out = o.out;
    so.resume = o.resume;
    so.bf16 = o.bf16;
    so.storeHalf = o.storeHalf;
    so.seed = o.seed;
    so.threads = o.threads;
    if (args.has("--steps"))
        so.steps = o.steps;
    if (args.has("--batch"))
        so.batch = o.batch;
    if (args.has("--validate-every"))
        so.validateEvery = o.validateEvery;
    if (args.has("--log-every"))
        so.logEvery = o.logEvery;
    if (args.has("--latent") || args.has("--hidden1") || args.has("--hidden2")) {
        // Small stylizers for tests: every width scales with --hidden1 (the latent comes from the AE).
        const int h = o.sizes.hidden1;
        so.sizes = { 0, h, h, h, h, h, h, h, h };
    }
    if (args.has("--window") && (!parseInt(args.value("--window"), so.window) || so.window % 8 != 0 || so.window < 16))
        return fail("--window needs a multiple of 8, at least 16", kUsage);
    if (stylizer && (so.batch % 2 != 0))
        return fail("--batch must be even for the stylizer (items are swapped in pairs)", kUsage);
    if (args.has("--lr") && !parsePositive(args.value("--lr"), o.learningRate))
        return fail("--lr needs a positive number", kUsage);
    if (args.has("--max-minutes") && !parsePositive(args.value("--max-minutes"), o.maxMinutes))
        return fail("--max-minutes needs a positive number", kUsage);
    if (o.learningRate > 0)
        so.learningRate = o.learningRate;
    if (args.has("--weights")) {
        std::vector<double> v;
        std::stringstream in(args.value("--weights"));
        for (std::string item; std::getline(in, item, ',');) {
            double d = 0;
            if (!parsePositive(item, d) && item != "0")
                return fail("--weights expects six numbers of 0 or more, comma-separated", kUsage);
            v.push_back(d);
        }
        if (v.size() != 6)
            return fail("--weights expects six numbers (reconstruction, homo-style, cycle, prior KL, style target, "
                        "content keeping), got "
                    + std::to_string(v.size()),
                kUsage);
        so.weights = model::StylizerLossWeights { v[0], v[1], v[2], v[3], v[4], v[5] };
    }
    so.maxMinutes = o.maxMinutes;
    if (args.has("--windows")) {
        o.windows.clear();
        std::string s = args.value("--windows");
        std::size_t pos = 0;
        while (pos <= s.size()) {
            const std::size_t comma = std::min(s.find(',', pos), s.size());
            int w = 0;
            if (!parseInt(s.substr(pos, comma - pos), w) || w % 4 != 0 || w < 8)
                return fail("--windows needs multiples of 4, at least 8, separated by commas", kUsage);
            o.windows.push_back(w);
            pos = comma + 1;
        }
        // The longest window gets 3/4 of the batches, the others share the rest.
        o.windowWeights.assign(o.windows.size(), o.windows.size() > 1 ? 0.25 / double(o.windows.size() - 1) : 1.0);
        if (o.windows.size() > 1)
            o.windowWeights[std::size_t(std::max_element(o.windows.begin(), o.windows.end()) - o.windows.begin())]
                = 0.75;
    }
    model::ClassifierTrainOptions co;
    if (classifier) {
        co.target
            = args.value("--target") == "style" ? model::ClassifierTarget::Style : model::ClassifierTarget::Content;
        co.out = o.out;
        co.resume = o.resume;
        co.bf16 = o.bf16;
        co.seed = o.seed;
        co.threads = o.threads;
        co.maxMinutes = o.maxMinutes;
        if (args.has("--steps"))
            co.steps = o.steps;
        if (args.has("--batch"))
            co.batch = o.batch;
        if (args.has("--validate-every"))
            co.validateEvery = o.validateEvery;
        if (args.has("--log-every"))
            co.logEvery = o.logEvery;
        if (o.learningRate > 0)
            co.learningRate = o.learningRate;
        if (args.has("--min-window") && !parseInt(args.value("--min-window"), co.minWindow))
            return fail("--min-window needs a positive integer", kUsage);
        if (args.has("--max-window") && !parseInt(args.value("--max-window"), co.maxWindow))
            return fail("--max-window needs a positive integer", kUsage);
        if (co.minWindow < 16 || co.minWindow % 8 != 0 || co.maxWindow % 8 != 0 || co.maxWindow < co.minWindow)
            return fail("--min-window and --max-window need multiples of 8, at least 16, the shortest first", kUsage);
        if (args.has("--widths")) {
            co.sizes.widths.clear();
            const std::string s = args.value("--widths");
            std::size_t pos = 0;
            while (pos <= s.size()) {
                const std::size_t comma = std::min(s.find(',', pos), s.size());
                int w = 0;
                if (!parseInt(s.substr(pos, comma - pos), w))
                    return fail("--widths needs positive integers separated by commas", kUsage);
                co.sizes.widths.push_back(w);
                pos = comma + 1;
            }
        }
    }
    // Where this process stands; the group itself is joined once the data is read (ranks read at
    // different speeds, and a rendezvous is bounded by the timeout).
    const bool distributed = args.has("--distributed");
    double distTimeout = 300;
    if (args.has("--dist-timeout") && !parsePositive(args.value("--dist-timeout"), distTimeout))
        return fail("--dist-timeout needs a positive number of seconds", kUsage);
    if (args.has("--dist-timeout") && !distributed)
        return fail("--dist-timeout applies with --distributed only", kUsage);
    model::DistributedEnv env;
    if (distributed) {
        Result<model::DistributedEnv> e = model::distributedEnvFromEnvironment();
        if (!e)
            return fail(toDisplayString(e.error()), kUsage);
        env = *e;
    }
    const bool leader = env.rank == 0;
    const std::string who
        = distributed ? "rank " + std::to_string(env.rank) + " of " + std::to_string(env.worldSize) + ": " : "";
    auto failRank = [&](const std::string& message, int code = kFailed) { return fail(who + message, code); };

    const std::filesystem::path cache
        = args.has("--cache") ? std::filesystem::path(args.value("--cache")) : model::defaultCacheDir();

    auto log = [leader](const std::string& line) {
        if (!leader) // one log for the run: rank 0's
            return;
        std::printf("[%s] %s\n", timestamp().c_str(), line.c_str());
        std::fflush(stdout);
    };
    if (distributed)
        log("distributed: rank 0 of " + std::to_string(env.worldSize) + " (" + env.launcher
            + " environment), rendezvous at " + env.masterAddr + ":" + std::to_string(env.masterPort) + ", timeout "
            + std::to_string(int(distTimeout + 0.5)) + " s");
    log("reading clips (feature cache " + cache.string() + ")");
    Result<model::LoadedDataset> loaded = model::loadDataset(inputs, cache);
    if (!loaded)
        return fail(toDisplayString(loaded.error()));
    model::LoadedDataset& ds = *loaded;
    for (const std::string& s : ds.skipped)
        log("skipped " + s);
    if (ds.features.empty())
        return fail("no usable clips in the data folders");

    const int minWindow = stylizer ? so.window
        : classifier               ? co.minWindow
                                   : *std::min_element(o.windows.begin(), o.windows.end());
    model::TrainingSet set;
    std::map<std::string, int> perSplit;
    std::set<std::string> sources, contents, styles;
    std::vector<int> lengths;
    int tooShort = 0;
    for (const model::FeatureClip& f : ds.features) {
        sources.insert(f.entry->source);
        if (!f.entry->content.empty())
            contents.insert(f.entry->content);
        if (!f.entry->style.empty())
            styles.insert(f.entry->style);
        lengths.push_back(f.rows + 1);
        ++perSplit[model::toString(f.entry->split)];
        if (f.rows < minWindow) {
            ++tooShort;
            continue;
        }
        if (f.entry->split == model::Split::Train) {
            set.train.push_back(f);
            if (!args.has("--no-mirror")) {
                model::FeatureClip m = f;
                m.mirrored = true;
                model::mirrorFeatures(m.data.data(), m.rows);
                set.train.push_back(std::move(m));
            }
        } else if (f.entry->split == model::Split::Val) {
            set.val.push_back(f);
        }
    }
    const model::LengthStats ls = model::lengthStats(lengths);
    char buf[320];
    std::snprintf(buf, sizeof buf,
        "%d clips (train %d, val %d, test %d); frames min %.0f p10 %.1f median %.1f p90 %.1f max %.0f, "
        "%lld in all; %d clips shorter than %d+1 frames are not used",
        ls.clips, perSplit["train"], perSplit["val"], perSplit["test"], ls.min, ls.p10, ls.median, ls.p90, ls.max,
        ls.totalFrames, tooShort, minWindow);
    log(buf);
    set.sources.assign(sources.begin(), sources.end());
    set.contentLabels.assign(contents.begin(), contents.end());
    set.styleLabels.assign(styles.begin(), styles.end());
    set.splitFile = o.out.string() + ".split.csv";
    if (leader) {
        if (Status st = model::writeSplitFile(ds.entries, set.splitFile); !st)
            return fail(toDisplayString(st.error()));
        log("split written to " + set.splitFile);
    }
    if (distributed) {
        const auto t0 = std::chrono::steady_clock::now();
        Result<std::shared_ptr<model::ProcessGroup>> g = model::ProcessGroup::join(env, distTimeout);
        if (!g)
            return fail(toDisplayString(g.error()));
        std::snprintf(buf, sizeof buf, "joined the process group of %d ranks in %.2f s", env.worldSize,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        log(buf);
        o.group = so.group = co.group = *g;
    }

    if (stylizer) {
        so.stop = &g_stop;
        std::signal(SIGINT, onSignal);
        std::signal(SIGTERM, onSignal);
        Result<model::StylizerTrainReport> r = model::trainStylizer(set, so, log);
        if (!r)
            return failRank(toDisplayString(r.error()));
        std::snprintf(buf, sizeof buf,
            "done: %d steps, best validation loss %.5f at step %d, %.1f min this run (%.1f in all) -> %s", r->steps,
            r->bestValLoss, r->bestStep, r->seconds / 60.0, r->totalSeconds / 60.0, so.out.c_str());
        log(buf);
        return kOk;
    }

    std::vector<const model::FeatureClip*> statClips;
    for (const model::FeatureClip& f : set.train)
        statClips.push_back(&f);
    set.norm = model::computeNormalisation(statClips); // training split only, mirrors included

    if (classifier) {
        co.stop = &g_stop;
        std::signal(SIGINT, onSignal);
        std::signal(SIGTERM, onSignal);
        Result<model::ClassifierTrainReport> r = model::trainClassifier(set, co, log);
        if (!r)
            return failRank(toDisplayString(r.error()));
        std::snprintf(buf, sizeof buf,
            "done: %d steps, best validation loss %.5f (accuracy %.4f) at step %d, %.1f min this run (%.1f in all) "
            "-> %s",
            r->steps, r->bestValLoss, r->bestValAccuracy, r->bestStep, r->seconds / 60.0, r->totalSeconds / 60.0,
            co.out.c_str());
        log(buf);
        if (!leader)
            return kOk;
        // The ceiling of the evaluation: the best model on the test split, whole clips and 160-row crops.
        Result<model::MotionClassifier> best = model::MotionClassifier::load(co.out, co.threads);
        if (!best)
            return fail(toDisplayString(best.error()));
        std::vector<const model::FeatureClip*> test;
        for (const model::FeatureClip& f : ds.features)
            if (f.entry->split == model::Split::Test)
                test.push_back(&f);
        for (int crop : { 0, 160 }) {
            Result<model::ClassifierAccuracy> a = model::measureAccuracy(*best, test, crop, co.seed);
            if (!a) {
                log("no test-split accuracy: " + toDisplayString(a.error()));
                break;
            }
            std::snprintf(buf, sizeof buf, "test split (%s): accuracy %.4f (%d of %d clips%s)",
                crop ? "one random 160-row crop per clip" : "whole clips", a->accuracy, a->correct, a->clips,
                crop ? (", " + std::to_string(a->cropped) + " of them longer and cropped").c_str() : "");
            log(buf);
        }
        return kOk;
    }

    o.stop = &g_stop;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    Result<model::TrainReport> r = model::train(set, o, log);
    if (!r)
        return failRank(toDisplayString(r.error()));
    std::snprintf(buf, sizeof buf,
        "done: %d steps, best validation loss %.5f at step %d, %.1f min this run (%.1f in all) -> %s", r->steps,
        r->bestValLoss, r->bestStep, r->seconds / 60.0, r->totalSeconds / 60.0, o.out.c_str());
    log(buf);
    return kOk;
}

} // namespace ms::cli
