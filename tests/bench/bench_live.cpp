// bench_live: how long one live update of the studio's strength and interpolation sliders takes.
//
//   bench_live [--threads N] [--runs N] [--cmu FILE] [--data DIR]
//
// Two 10-second clips: CMU 01_01 (120 fps, 31 joints; --cmu, default from assimp-testmodels) cut to
// 10 s, and the first dataset-2 walk of at least 10 s (--data, default MS_BENCH_DEFAULT_DATA) cut to
// 10 s. For each, 1 and 4 samples of the label "elderly" (the supervised model): the median and p90 of
// one live update (session::StylizeSession::runLive, what the studio's worker runs while a slider is
// dragged: the generator, decoder, regressor, clean-up, the results back on the content's skeleton
// with the feet locked, and the studio's per-clip analysis) when the strength changes, and when the
// interpolation weight towards "youthful" changes; and in the same run the full restyle of the same
// request (StylizeSession::run, what a release of the slider or any other change runs), with the
// ratio. Then where the time of one update goes (model::LiveStylizer's parts, the way back onto the
// content's skeleton, the analysis). LibTorch on --threads threads (default 2).
// Wall-clock median and p90, and the median CPU time of the process (all its threads) per update.
// Exit status 0, 2 when a clip or the models could not be read.

#include "model/live_stylizer.h"
#include "model/model_rig.h"
#include "model/stylizer.h"
#include "widgets/session/clip_loader.h"
#include "widgets/session/stylize_job.h"

#include "io/clip_file.h"

#include <QDir>
#include <QFile>
#include <QString>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#ifndef MS_BENCH_DEFAULT_DATA
#define MS_BENCH_DEFAULT_DATA "../shared/data/bandai-namco/dataset-2"
#endif
#ifndef MS_BENCH_CMU
#define MS_BENCH_CMU "01_01.bvh"
#endif

namespace fs = std::filesystem;
using namespace ms;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// CPU time of the whole process (all threads), ms: on a shared machine the wall clock also counts
// the time other processes had the cores.
double cpuMs()
{
    timespec ts {};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

double percentile(std::vector<double> v, double p)
{
    std::sort(v.begin(), v.end());
    const double at = p * double(v.size() - 1);
    const std::size_t lo = std::size_t(at);
    const std::size_t hi = std::min(v.size() - 1, lo + 1);
    return v[lo] + (v[hi] - v[lo]) * (at - double(lo));
}

// The first `seconds` of a clip (frame count from its own rate).
io::Clip firstSeconds(const io::Clip& clip, double seconds)
{
    const int frames = std::min(clip.frameCount, int(seconds / clip.frameTime + 0.5) + 1);
    io::Clip out = clip;
    out.resetTransforms(frames);
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < clip.skeleton.size(); ++j) {
            out.translation(f, j) = clip.translation(f, j);
            out.rotation(f, j) = clip.rotation(f, j);
        }
    return out;
}

struct Content {
    std::string name;
    fs::path path;
    std::shared_ptr<const io::Clip> clip;
};

fs::path firstLongWalk(const fs::path& data)
{
    std::vector<fs::path> files;
    std::error_code ec;
    for (const fs::path& dir : { data / "data", data })
        for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
            if (it->path().extension() == ".bvh" && it->path().filename().string().find("_walk_") != std::string::npos)
                files.push_back(it->path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
        Result<io::Clip> c = io::readClip(f);
        if (c && c->duration() >= 10.0)
            return f;
    }
    return {};
}

struct Figures {
    double median = 0, p90 = 0, cpu = 0; // wall ms, and the median CPU ms
};

struct Runs {
    std::vector<double> wall, cpu;
};

Figures figures(const Runs& r)
{
    return { percentile(r.wall, 0.5), percentile(r.wall, 0.9), percentile(r.cpu, 0.5) };
}

} // namespace

int main(int argc, char** argv)
{
    int threads = 2, runs = 20;
    fs::path cmu = MS_BENCH_CMU, data = MS_BENCH_DEFAULT_DATA;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
        if (a == "--threads")
            threads = std::max(1, std::atoi(next().c_str()));
        else if (a == "--runs")
            runs = std::max(3, std::atoi(next().c_str()));
        else if (a == "--cmu")
            cmu = next();
        else if (a == "--data")
            data = next();
        else {
            std::fprintf(stderr, "usage: bench_live [--threads N] [--runs N] [--cmu FILE] [--data DIR]\n");
            return 2;
        }
    }

    std::vector<Content> contents;
    {
        Result<io::Clip> c = io::readClip(cmu);
        if (!c) {
            std::fprintf(stderr, "%s\n", toDisplayString(c.error()).c_str());
            return 2;
        }
        contents.push_back({ "CMU 01_01, first 10 s (120 fps, 31 joints)", cmu,
            std::make_shared<const io::Clip>(firstSeconds(*c, 10.0)) });
        const fs::path walk = firstLongWalk(data);
        if (walk.empty()) {
            std::fprintf(stderr, "no dataset-2 walk of 10 s in %s\n", data.c_str());
            return 2;
        }
        Result<io::Clip> w = io::readClip(walk);
        contents.push_back({ walk.stem().string() + ", first 10 s (30 fps)", walk,
            std::make_shared<const io::Clip>(firstSeconds(*w, 10.0)) });
    }

    std::printf("live updates, LibTorch on %d threads, %d updates each (wall-clock median / p90 ms, median CPU ms "
                "of the process)\n",
        threads, runs);
    session::StylizeSession session(threads);
    for (const Content& content : contents) {
        std::printf(
            "\n%s: %d frames, %.2f s\n", content.name.c_str(), content.clip->frameCount, content.clip->duration());
        for (int samples : { 1, 4 }) {
            session::StylizeRequest r;
            r.contentPath = QString::fromStdString(content.path.string());
            r.content = content.clip;
            r.source = session::StylizeRequest::Source::Label;
            r.label = QStringLiteral("elderly");
            r.samples = samples;
            r.seed = 1;
            r.strength = 1.0;
            r.towardsLabel = QStringLiteral("youthful");

            auto timeRuns = [&](session::StylizeRequest req, bool live, bool weight, int n) -> Runs {
                Runs ms;
                for (int k = 0; k < n; ++k) {
                    // A different value each time, as a dragged slider gives.
                    const double v = 0.05 + 0.9 * double(k % 19) / 18.0;
                    (weight ? req.towardsWeight : req.strength) = v;
                    const auto t = Clock::now();
                    const double cpu0 = cpuMs();
                    Result<std::vector<session::StylizeResult>> out = live ? session.runLive(req) : session.run(req);
                    const double took = msSince(t);
                    ms.cpu.push_back(cpuMs() - cpu0);
                    if (!out || int(out->size()) != samples) {
                        std::fprintf(
                            stderr, "failed: %s\n", out ? "wrong count" : toDisplayString(out.error()).c_str());
                        std::exit(2);
                    }
                    ms.wall.push_back(took);
                }
                return ms;
            };
            // Warm up: the models load, the content and styles are read and prepared.
            timeRuns(r, false, false, 1);
            timeRuns(r, true, false, 2);
            const Figures strength = figures(timeRuns(r, true, false, runs));
            const Figures full = figures(timeRuns(r, false, false, std::max(3, runs / 4)));
            session::StylizeRequest ri = r;
            ri.interpolate = true;
            timeRuns(ri, true, true, 2);
            const Figures mix = figures(timeRuns(ri, true, true, runs));
            const Figures fullMix = figures(timeRuns(ri, false, true, std::max(3, runs / 4)));
            std::printf("  %d sample%s  strength: live %6.1f / %6.1f (cpu %6.1f)   full %6.1f / %6.1f (cpu %6.1f)   "
                        "ratio %.2f\n",
                samples, samples == 1 ? " " : "s", strength.median, strength.p90, strength.cpu, full.median, full.p90,
                full.cpu, strength.median / full.median);
            std::printf("             towards:  live %6.1f / %6.1f (cpu %6.1f)   full %6.1f / %6.1f (cpu %6.1f)   "
                        "ratio %.2f\n",
                mix.median, mix.p90, mix.cpu, fullMix.median, fullMix.p90, fullMix.cpu, mix.median / fullMix.median);
        }

        // Where one update's time goes (1 and 4 samples, strength changes): the model's parts,
        // the way back onto the content's skeleton, the studio's per-clip analysis.
        Result<model::Stylizer> stylizer = model::Stylizer::loadShipped(true, threads);
        Result<model::ModelInput> input = model::toModelSkeleton(*content.clip);
        if (!stylizer || !input) {
            std::fprintf(stderr, "cannot load the models or map the clip\n");
            return 2;
        }
        for (int samples : { 1, 4 }) {
            model::StylizeOptions o;
            o.samples = samples;
            o.contentLabel = "normal";
            Result<model::LiveStylizer> live
                = model::LiveStylizer::prepare(*stylizer, input->clip, model::StyleSource::fromLabel("elderly"), o);
            if (!live)
                return 2;
            std::vector<double> style, gen, dec, glob, clean, back, analysis;
            for (int k = 0; k < runs; ++k) {
                model::StylizeTimings tm;
                Result<std::vector<model::StylizedClip>> out = live->update(0.05 + 0.9 * double(k % 19) / 18.0, 0, &tm);
                if (!out)
                    return 2;
                auto t = Clock::now();
                std::vector<io::Clip> onContent;
                for (const model::StylizedClip& s : *out)
                    onContent.push_back(model::toInputSkeleton(*input, s.clip, true));
                back.push_back(msSince(t));
                t = Clock::now();
                for (io::Clip& c : onContent)
                    session::libraryClip(std::move(c), QStringLiteral("result"));
                analysis.push_back(msSince(t));
                style.push_back(tm.styleMs);
                gen.push_back(tm.generateMs);
                dec.push_back(tm.decodeMs);
                glob.push_back(tm.globalMs);
                clean.push_back(tm.cleanupMs);
            }
            std::printf("  parts, %d sample%s (medians, ms): style mix %.2f, generator %.1f, decoder %.1f, regressor "
                        "%.1f, clip + foot clean-up %.1f, back onto the content's skeleton %.1f, analysis %.1f\n",
                samples, samples == 1 ? "" : "s", percentile(style, 0.5), percentile(gen, 0.5), percentile(dec, 0.5),
                percentile(glob, 0.5), percentile(clean, 0.5), percentile(back, 0.5), percentile(analysis, 0.5));
        }
    }
    return 0;
}
