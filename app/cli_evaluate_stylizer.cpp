// motionstyle evaluate stylizer: reconstruction, diversity and foot skating of the shipped stylizers.

#include "cli.h"
#include "json_writer.h"

#include "model/dataset.h"
#include "model/foot_cleanup.h"
#include "model/stylizer.h"

#include "io/bvh.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

namespace ms::cli {

namespace {

constexpr const char* kHelp
    = "usage: motionstyle evaluate stylizer [--models DIR] --data DIR... [--clips LIST] [--split S]\n"
      "                                     [--samples N] [--max-clips N] [--json]\n"
      "\n"
      "Measures the shipped stylizers on real clips (default: the test split):\n"
      "  reconstruction  each clip restyled with itself as the reference (mean style, no clean-up):\n"
      "                  MPJPE in mm of the hips-relative joint positions, supervised and unsupervised\n"
      "  diversity       N samples (default 3) per clip, label-based (supervised; the labels in turn) and\n"
      "                  prior-based (unsupervised): mean distance between samples, and from the content\n"
      "                  (hips-relative joint positions, mm)\n"
      "  foot skating    mean horizontal speed of a foot in contact (cm/s) of the content clips and of\n"
      "                  the label-based samples with and without the clean-up\n";

struct Mean {
    double sum = 0;
    long long n = 0;
    void add(double v, long long k = 1)
    {
        sum += v;
        n += k;
    }
    double value() const { return n ? sum / double(n) : 0; }
};

// Hips-relative joint positions per frame (cm), frames x 21.
Result<std::vector<Eigen::Vector3d>> relativePositions(const io::Clip& clip)
{
    Result<model::JointTrack> t = model::modelJointTrack(clip);
    if (!t)
        return t.error();
    std::vector<Eigen::Vector3d> out(t->positions.size());
    for (int f = 0; f < t->frames; ++f)
        for (int j = 0; j < model::kJoints; ++j)
            out[std::size_t(f) * model::kJoints + std::size_t(j)] = t->position(f, j) - t->position(f, 0);
    return out;
}

// Mean per-joint distance in mm between two position tracks (the shorter length).
double distanceMm(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b)
{
    const std::size_t n = std::min(a.size(), b.size());
    double s = 0;
    for (std::size_t i = 0; i < n; ++i)
        s += (a[i] - b[i]).norm();
    return n ? 10.0 * s / double(n) : 0;
}

} // namespace

int runEvaluateStylizer(const std::vector<std::string>& argv)
{
    const Arguments args(argv, { "--help", "--json" },
        { "--models", "--data", "--clips", "--split", "--samples", "--max-clips", "--cache", "--threads" });
    if (args.has("--help")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle evaluate stylizer --help')", kUsage);
    std::vector<std::filesystem::path> inputs;
    for (const std::string& d : dataFolders(args))
        inputs.emplace_back(d);
    if (inputs.empty())
        return fail("evaluate stylizer needs --data DIR", kUsage);
    double samplesD = 3, maxClipsD = 1e9, threadsD = 2;
    if (args.has("--samples") && (!parsePositive(args.value("--samples"), samplesD) || samplesD < 2 || samplesD > 64))
        return fail("--samples needs an integer from 2 to 64", kUsage);
    if (args.has("--max-clips") && !parsePositive(args.value("--max-clips"), maxClipsD))
        return fail("--max-clips needs a positive integer", kUsage);
    if (args.has("--threads") && !parsePositive(args.value("--threads"), threadsD))
        return fail("--threads needs a positive integer", kUsage);
    const std::string split = args.value("--split", "test");
    const std::filesystem::path dir
        = args.has("--models") ? std::filesystem::path(args.value("--models")) : model::modelDirectory();
    Result<model::Stylizer> sup = model::Stylizer::loadShipped(true, int(threadsD), dir);
    if (!sup)
        return fail(toDisplayString(sup.error()));
    Result<model::Stylizer> uns = model::Stylizer::loadShipped(false, int(threadsD), dir);
    if (!uns)
        return fail(toDisplayString(uns.error()));

    Result<std::vector<model::ClipEntry>> entries = model::scanInputs(inputs);
    if (!entries)
        return fail(toDisplayString(entries.error()));
    std::map<std::string, std::string> listed; // --clips: name -> split from the list file
    if (args.has("--clips")) {
        Result<std::map<std::string, std::string>> l = model::readSplitFile(args.value("--clips"));
        if (!l)
            return fail(toDisplayString(l.error()));
        listed = std::move(*l);
    }

    const int samples = int(samplesD);
    Mean recSup, recUns, divLabel, fromLabel, divPrior, fromPrior, skateContent, skateRaw, skateClean;
    std::map<std::string, int> perSource;
    int clips = 0, labelTurn = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const model::ClipEntry& e : *entries) {
        if (clips >= int(maxClipsD))
            break;
        std::string s = model::toString(e.split);
        if (!listed.empty()) {
            const auto it = listed.find(e.name);
            if (it == listed.end())
                continue;
            s = it->second;
        }
        if (split != "all" && s != split)
            continue;
        Result<io::Clip> clip = io::readBvh(e.file);
        if (!clip || clip->frameCount < model::kMinReferenceFrames)
            continue;
        Result<std::vector<Eigen::Vector3d>> content = relativePositions(*clip);
        if (!content)
            continue;
        ++clips;
        ++perSource[e.source];

        model::StylizeOptions raw;
        raw.cleanup = false;
        const bool knownLabel = std::find(sup->labels().begin(), sup->labels().end(), e.style) != sup->labels().end();
        if (knownLabel) {
            raw.contentLabel = e.style;
            auto r = sup->stylize(*clip, model::StyleSource::fromReferences({ *clip }, { e.style }), raw);
            if (!r)
                return fail(e.name + ": " + r.error().message);
            recSup.add(distanceMm(*content, *relativePositions((*r)[0].clip)));
        }
        auto u = uns->stylize(*clip, model::StyleSource::fromReferences({ *clip }), raw);
        if (!u)
            return fail(e.name + ": " + u.error().message);
        recUns.add(distanceMm(*content, *relativePositions((*u)[0].clip)));

        auto diversity = [&](const model::Stylizer& st, const model::StyleSource& src, bool cleanup, Mean& between,
                             Mean& from, Mean* skate) -> Status {
            model::StylizeOptions o;
            o.samples = samples;
            o.seed = 1000 + std::uint64_t(clips) * 100;
            o.cleanup = cleanup;
            auto r = st.stylize(*clip, src, o);
            if (!r)
                return r.error();
            std::vector<std::vector<Eigen::Vector3d>> pos;
            for (const auto& sc : *r) {
                pos.push_back(*relativePositions(sc.clip));
                from.add(distanceMm(*content, pos.back()));
                if (skate)
                    skate->add(*model::footSkating(sc.clip));
            }
            for (std::size_t i = 0; i < pos.size(); ++i)
                for (std::size_t k = i + 1; k < pos.size(); ++k)
                    between.add(distanceMm(pos[i], pos[k]));
            return Ok {};
        };
        const model::StyleSource label
            = model::StyleSource::fromLabel(sup->labels()[std::size_t(labelTurn++) % sup->labels().size()]);
        Mean unusedBetween, unusedFrom;
        if (Status st = diversity(*sup, label, false, divLabel, fromLabel, &skateRaw); !st)
            return fail(e.name + ": " + st.error().message);
        if (Status st = diversity(*sup, label, true, unusedBetween, unusedFrom, &skateClean); !st)
            return fail(e.name + ": " + st.error().message);
        if (Status st = diversity(*uns, model::StyleSource::prior(), false, divPrior, fromPrior, nullptr); !st)
            return fail(e.name + ": " + st.error().message);
        skateContent.add(*model::footSkating(*clip));
    }
    if (clips == 0)
        return fail("no clips of the " + split + " split in the data folders");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    if (args.has("--json")) {
        JsonWriter w;
        w.beginObject();
        w.key("split").value(split);
        w.key("clips").value(clips);
        w.key("sources").beginObject();
        for (const auto& [src, n] : perSource)
            w.key(src).value(n);
        w.endObject();
        w.key("samples").value(samples);
        w.key("reconstructionMpjpeMm").beginObject();
        w.key("supervised").value(recSup.value());
        w.key("unsupervised").value(recUns.value());
        w.endObject();
        w.key("diversityMm").beginObject();
        w.key("labelBetweenSamples").value(divLabel.value());
        w.key("labelFromContent").value(fromLabel.value());
        w.key("priorBetweenSamples").value(divPrior.value());
        w.key("priorFromContent").value(fromPrior.value());
        w.endObject();
        w.key("footSkatingCmPerS").beginObject();
        w.key("content").value(skateContent.value());
        w.key("labelRaw").value(skateRaw.value());
        w.key("labelCleanup").value(skateClean.value());
        w.endObject();
        w.key("seconds").value(seconds);
        w.endObject();
        std::printf("%s\n", w.str().c_str());
        return kOk;
    }
    std::printf("%d clips (%s split), %d samples each\n", clips, split.c_str(), samples);
    std::printf("reconstruction (clip as its own reference), MPJPE: supervised %.1f mm, unsupervised %.1f mm\n",
        recSup.value(), recUns.value());
    std::printf(
        "label-based: %.1f mm between samples, %.1f mm from the content\n", divLabel.value(), fromLabel.value());
    std::printf(
        "prior-based: %.1f mm between samples, %.1f mm from the content\n", divPrior.value(), fromPrior.value());
    std::printf("foot skating: content %.2f cm/s, stylized %.2f cm/s raw, %.2f cm/s with clean-up\n",
        skateContent.value(), skateRaw.value(), skateClean.value());
    return kOk;
}

} // namespace ms::cli
