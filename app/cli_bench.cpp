// motionstyle bench [--json]: the stylizer's speed and memory on this machine.

#include "cli.h"
#include "json_writer.h"

#include "model/features.h"
#include "model/stylizer.h"
#include "model/synthetic_clip.h"

#include "io/clip_file.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

namespace ms::cli {

namespace {

constexpr const char* kHelp
    = "usage: motionstyle bench [--json] [--runs N] [--threads N] [--content CLIP] [--reference CLIP]\n"
      "                         [--models DIR] [--bf16]\n"
      "\n"
      "Times the whole stylization pipeline with the shipped models: features, encoding of the content and\n"
      "the reference, content and style codes, generation, decoding, global motion, foot clean-up and the\n"
      "output clip. Reports medians over N runs (default 50) after 5 warm-up runs:\n"
      "  batch1_ms             one 160-frame clip, one sample, motion-based (clean-up on; also off)\n"
      "  samples8_ms_per_clip  eight samples of one 160-frame clip in one call, per sample\n"
      "  long_clip_s           one 10-minute clip (18,000 frames), one sample\n"
      "  peak_rss_mb           the process's peak resident memory\n"
      "  fp32_vs_bf16_mm       mean joint distance between the fp32 and the bf16 output of one clip\n"
      "Without --content the clips are generated on the model's skeleton (timing depends on length only).\n"
      "Targets: 8 ms at batch 1, 2.5 ms per clip for 8 samples, 2 s for the 10-minute clip.\n";

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double peakRssMb()
{
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmHWM:", 0) == 0)
            return std::stod(line.substr(6)) / 1024.0;
    return 0;
}

io::Clip firstFrames(const io::Clip& clip, int frames)
{
    io::Clip c = clip;
    frames = std::min(frames, clip.frameCount);
    c.resetTransforms(frames);
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < c.skeleton.size(); ++j) {
            c.translation(f, j) = clip.translation(f, j);
            c.rotation(f, j) = clip.rotation(f, j);
        }
    c.sourceChannels.resize(0, 0);
    return c;
}

} // namespace

int runBench(const std::vector<std::string>& argv)
{
    const Arguments args(
        argv, { "--help", "--json", "--bf16" }, { "--runs", "--threads", "--content", "--reference", "--models" });
    if (args.has("--help")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle bench --help')", kUsage);
    double runsD = 50, threadsD = 2;
    if (args.has("--runs") && !parsePositive(args.value("--runs"), runsD))
        return fail("--runs needs a positive integer", kUsage);
    if (args.has("--threads") && !parsePositive(args.value("--threads"), threadsD))
        return fail("--threads needs a positive integer", kUsage);
    const int runs = int(runsD), threads = int(threadsD);
    const std::filesystem::path dir
        = args.has("--models") ? std::filesystem::path(args.value("--models")) : model::modelDirectory();
    Result<model::Stylizer> stylizer = model::Stylizer::loadShipped(false, threads, dir);
    if (!stylizer)
        return fail(toDisplayString(stylizer.error()));
    stylizer->setBf16(args.has("--bf16"));

    auto load = [&](const char* flag, unsigned seed) -> Result<io::Clip> {
        if (!args.has(flag))
            return model::syntheticBandaiClip(18000, 0.004, false, seed);
        return io::readClip(args.value(flag));
    };
    Result<io::Clip> content = load("--content", 7);
    if (!content)
        return fail(toDisplayString(content.error()));
    Result<io::Clip> reference = load("--reference", 11);
    if (!reference)
        return fail(toDisplayString(reference.error()));
    const io::Clip content160 = firstFrames(*content, 160), reference160 = firstFrames(*reference, 160);
    const model::StyleSource style = model::StyleSource::fromReferences({ reference160 });

    using Clock = std::chrono::steady_clock;
    auto timeCalls = [&](const io::Clip& c, const model::StylizeOptions& o, int n, int warm) -> Result<double> {
        std::vector<double> ms;
        for (int i = 0; i < warm + n; ++i) {
            const auto t0 = Clock::now();
            Result<std::vector<model::StylizedClip>> r = stylizer->stylize(c, style, o);
            if (!r)
                return r.error();
            if (i >= warm)
                ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
        return median(ms);
    };
    model::StylizeOptions one;
    model::StylizeOptions raw = one;
    raw.cleanup = false;
    model::StylizeOptions eight = one;
    eight.samples = 8;
    eight.sampleAll = true;

    Result<double> batch1 = timeCalls(content160, one, runs, 5);
    if (!batch1)
        return fail(toDisplayString(batch1.error()));
    Result<double> batch1Raw = timeCalls(content160, raw, runs, 5);
    Result<double> samples8 = timeCalls(content160, eight, std::max(10, runs / 2), 2);
    Result<double> samples8Raw = timeCalls(
        content160,
        [&] {
            auto o = eight;
            o.cleanup = false;
            return o;
        }(),
        std::max(10, runs / 2), 2);
    const io::Clip longClip = firstFrames(*content, 18000);
    Result<double> longMs = timeCalls(longClip, one, 3, 1);
    if (!batch1Raw || !samples8 || !samples8Raw || !longMs)
        return fail("the benchmark failed");
    model::StylizeTimings parts;
    Result<std::vector<model::StylizedClip>> first = stylizer->stylize(content160, style, one, &parts);
    const double rss = peakRssMb();
    // How far the other precision's output is from this one's: mean joint distance in mm.
    stylizer->setBf16(!args.has("--bf16"));
    Result<std::vector<model::StylizedClip>> other = stylizer->stylize(content160, style, one);
    double precisionMm = -1;
    if (first && other) {
        Result<model::JointTrack> a = model::modelJointTrack((*first)[0].clip);
        Result<model::JointTrack> b = model::modelJointTrack((*other)[0].clip);
        if (a && b) {
            double sum = 0;
            for (std::size_t i = 0; i < a->positions.size(); ++i)
                sum += (a->positions[i] - b->positions[i]).norm();
            precisionMm = 10.0 * sum / double(a->positions.size());
        }
    }

    if (args.has("--json")) {
        JsonWriter w;
        w.beginObject();
        w.key("threads").value(threads);
        w.key("runs").value(runs);
        w.key("precision").value(args.has("--bf16") ? "bf16" : "fp32");
        w.key("content_frames").value(content160.frameCount);
        w.key("batch1_ms").value(*batch1);
        w.key("batch1_no_cleanup_ms").value(*batch1Raw);
        w.key("samples8_ms_per_clip").value(*samples8 / 8.0);
        w.key("samples8_no_cleanup_ms_per_clip").value(*samples8Raw / 8.0);
        w.key("long_clip_frames").value(longClip.frameCount);
        w.key("long_clip_s").value(*longMs / 1000.0);
        w.key("peak_rss_mb").value(rss);
        w.key("fp32_vs_bf16_mm").value(precisionMm);
        w.key("batch1_parts_ms").beginObject();
        w.key("features_and_encode").value(parts.encodeMs);
        w.key("style").value(parts.styleMs);
        w.key("generate").value(parts.generateMs);
        w.key("decode").value(parts.decodeMs);
        w.key("global_motion").value(parts.globalMs);
        w.key("clip_and_cleanup").value(parts.cleanupMs);
        w.endObject();
        w.key("targets").beginObject();
        w.key("batch1_ms").value(8.0);
        w.key("samples8_ms_per_clip").value(2.5);
        w.key("long_clip_s").value(2.0);
        w.endObject();
        w.endObject();
        std::printf("%s\n", w.str().c_str());
        return kOk;
    }
    std::printf(
        "stylizer pipeline, %d threads, %s, median of %d runs\n", threads, args.has("--bf16") ? "bf16" : "fp32", runs);
    std::printf(
        "  160 frames, batch 1:        %8.2f ms (clean-up off: %.2f ms)   target <= 8 ms\n", *batch1, *batch1Raw);
    std::printf("  160 frames, 8 samples:      %8.2f ms per clip (clean-up off: %.2f)   target <= 2.5 ms\n",
        *samples8 / 8.0, *samples8Raw / 8.0);
    std::printf("  10-minute clip (%d frames): %8.2f s   target <= 2 s\n", longClip.frameCount, *longMs / 1000.0);
    std::printf("  parts at batch 1: features+encode %.2f, style %.2f, generate %.2f, decode %.2f, global %.2f, "
                "clip+clean-up %.2f ms\n",
        parts.encodeMs, parts.styleMs, parts.generateMs, parts.decodeMs, parts.globalMs, parts.cleanupMs);
    std::printf("  peak memory (RSS): %.0f MB\n", rss);
    std::printf(
        "  fp32 and bf16 outputs differ by %.3f mm (mean joint distance; bf16 allowed where < 1 mm)\n", precisionMm);
    return kOk;
}

} // namespace ms::cli
