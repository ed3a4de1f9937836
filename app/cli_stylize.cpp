// motionstyle stylize CONTENT (--reference REF... | --label NAME | --prior) -o OUTDIR, and `styles`.

#include "cli.h"
#include "json_writer.h"

#include "model/dataset.h"
#include "model/model_rig.h"
#include "model/style_sources.h"
#include "model/stylizer.h"

#include "io/clip_file.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace ms::cli {

namespace {

constexpr const char* kHelp
    = "usage: motionstyle stylize CONTENT (--reference REF... | --label NAME | --prior) -o OUTDIR [options]\n"
      "\n"
      "Restyles the CONTENT clip and writes one file per sample to OUTDIR, named CONTENT_STYLE_sSEED,\n"
      "on the content's own skeleton (joint names, hierarchy, offsets, channel orders, frame rate) and\n"
      "in its format (BVH, glTF, GLB, FBX; BVH for the others). The result keeps the content's length,\n"
      "timing, path and turns; its pose, pace and character come from the style source:\n"
      "\n"
      "  --reference REF   the style of a clip; repeat it or name a folder for the mean style of several\n"
      "                    clips (samples then spread as those clips differ). Sample 1 is the mean style\n"
      "                    (deterministic), the others draw around it.\n"
      "  --label NAME      a style label of the supervised model ('motionstyle styles' lists them); every\n"
      "                    sample draws a new variation of that style\n"
      "  --prior           a random style from the unsupervised model's prior\n"
      "\n"
      "  -o, --out DIR     output folder (created when missing)\n"
      "  --samples N       how many results (default 1, at most 64)\n"
      "  --seed S          random seed (default 1): sample i uses S + i, so results are reproducible\n"
      "  --strength W      0 keeps the content's own style, 1 (default) applies the target fully\n"
      "  --towards REF|label:NAME|prior   interpolate from the style source towards a second one ...\n"
      "  --mix W           ... by W (0 to 1, default 0.5)\n"
      "  --towards-seed S  the second source's seed (default: --seed): --prior --towards prior mixes two\n"
      "                    draws of the prior\n"
      "  --model M         supervised, unsupervised or a stylizer file (default: supervised for --label,\n"
      "                    unsupervised otherwise; with the supervised model a reference needs its\n"
      "                    Bandai-Namco style label beside it)\n"
      "  --models DIR      the folder of ae.msm, gmr.msm and the stylizers (default: the shipped models)\n"
      "  --no-cleanup      keep the raw output (no foot locking)\n"
      "  --map FILE        the content's joint map (JSON, see 'motionstyle retarget --save-map')\n"
      "  --model-skeleton  write the results on the model's 21-joint skeleton at the content's rate\n"
      "  --format F        bvh, gltf, glb or fbx instead of the content's format\n"
      "  --force           overwrite existing output files\n"
      "  --threads N       LibTorch threads (default 2)\n"
      "  --json            print one JSON object listing the files\n"
      "\n"
      "Content and references may use any humanoid skeleton that 'motionstyle info' can map onto the\n"
      "body slots: they are retargeted onto the model's Bandai-Namco skeleton, and the results back onto\n"
      "the content's. Joints the model does not have (fingers, extra spine joints, props) keep the\n"
      "content's own animation. The bundled weights are for non-commercial use only (CC BY-NC 4.0,\n"
      "from the Bandai-Namco Research Motion Datasets).\n";

constexpr const char* kStylesHelp
    = "usage: motionstyle styles [--models DIR] [--json]\n"
      "\n"
      "Lists the style labels of the shipped supervised stylizer (for 'stylize --label').\n";

bool parseUnit(const std::string& s, double& out)
{
    if (s == "0") {
        out = 0;
        return true;
    }
    return parsePositive(s, out) && out <= 1;
}

// "label:NAME", "prior", or clip files / folders.
Result<model::NamedStyleSource> loadSource(
    const std::string& kind, const std::vector<std::string>& refs, const std::string& label)
{
    if (kind == "label")
        return model::labelSource(label);
    if (kind == "prior")
        return model::priorSource();
    return model::referenceSource(std::vector<std::filesystem::path>(refs.begin(), refs.end()));
}

} // namespace

int runStylize(const std::vector<std::string>& rawArgs)
{
    std::vector<std::string> argv = rawArgs; // "-o DIR" is "--out DIR"
    for (std::string& a : argv)
        if (a == "-o")
            a = "--out";
    const Arguments args(argv, { "--help", "--prior", "--no-cleanup", "--force", "--json", "--model-skeleton" },
        { "--reference", "--label", "--samples", "--seed", "--strength", "--model", "--models", "--out", "--threads",
            "--towards", "--mix", "--towards-seed", "--map", "--format" });
    if (args.has("--help")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle stylize --help')", kUsage);
    if (args.positionals().empty())
        return fail("stylize needs a CONTENT clip (see 'motionstyle stylize --help')", kUsage);
    // Extra positionals after --reference are more references ("--reference a.bvh b.bvh").
    std::vector<std::string> refs = args.values("--reference");
    const std::string contentPath = args.positionals()[0];
    if (!refs.empty())
        refs.insert(refs.end(), args.positionals().begin() + 1, args.positionals().end());
    else if (args.positionals().size() > 1)
        return fail("stylize takes one CONTENT clip; unexpected '" + args.positionals()[1] + "'", kUsage);
    const int sources = int(!refs.empty()) + int(args.has("--label")) + int(args.has("--prior"));
    if (sources != 1)
        return fail("stylize needs exactly one style source: --reference REF, --label NAME or --prior", kUsage);
    const std::string outDir = args.value("--out");
    if (outDir.empty())
        return fail("stylize needs -o OUTDIR", kUsage);

    model::StylizeOptions o;
    o.cleanup = !args.has("--no-cleanup");
    int seed = 1, threads = 2;
    if (args.has("--samples") && (!parseCount(args.value("--samples"), o.samples) || o.samples > 64))
        return fail("--samples needs an integer from 1 to 64", kUsage);
    if (args.has("--seed")) {
        if (args.value("--seed") == "0")
            seed = 0;
        else if (!parseCount(args.value("--seed"), seed))
            return fail("--seed needs a non-negative integer", kUsage);
    }
    o.seed = static_cast<unsigned long long>(seed);
    if (args.has("--strength") && !parseUnit(args.value("--strength"), o.strength))
        return fail("--strength needs a number from 0 to 1", kUsage);
    if (args.has("--threads") && !parseCount(args.value("--threads"), threads))
        return fail("--threads needs a positive integer", kUsage);
    if (args.has("--mix") && !args.has("--towards"))
        return fail("--mix needs --towards", kUsage);
    if (args.has("--towards-seed") && !args.has("--towards"))
        return fail("--towards-seed needs --towards", kUsage);
    if (args.has("--towards-seed")) {
        int towardsSeed = 0;
        if (args.value("--towards-seed") != "0" && !parseCount(args.value("--towards-seed"), towardsSeed))
            return fail("--towards-seed needs a non-negative integer", kUsage);
        o.towardsSeed = static_cast<unsigned long long>(towardsSeed);
    }
    o.towardsWeight = 0.5;
    if (args.has("--mix") && !parseUnit(args.value("--mix"), o.towardsWeight))
        return fail("--mix needs a number from 0 to 1", kUsage);

    const std::string kind = !refs.empty() ? "reference" : args.has("--label") ? "label" : "prior";
    const std::string modelChoice = args.value("--model", kind == "label" ? "supervised" : "unsupervised");
    const std::filesystem::path modelsDir
        = args.has("--models") ? std::filesystem::path(args.value("--models")) : model::modelDirectory();
    Result<model::Stylizer> stylizer = modelChoice == "supervised" || modelChoice == "unsupervised"
        ? model::Stylizer::loadShipped(modelChoice == "supervised", threads, modelsDir)
        : model::Stylizer::load(
            modelChoice, modelsDir / model::kAutoencoderFile, modelsDir / model::kRegressorFile, threads);
    if (!stylizer)
        return fail(toDisplayString(stylizer.error()));

    Result<io::Clip> content = io::readClip(contentPath);
    if (!content)
        return fail(toDisplayString(content.error()));
    Result<io::JointMap> contentMap = args.has("--map") ? io::loadJointMap(args.value("--map"), content->skeleton)
                                                        : io::detectJointMap(content->skeleton);
    if (!contentMap)
        return fail(contentPath + ": " + toDisplayString(contentMap.error()));
    Result<model::ModelInput> input = model::toModelSkeleton(*content, &*contentMap);
    if (!input)
        return fail(contentPath + ": " + input.error().message);
    o.contentLabel = model::contentLabelFor(contentPath, *stylizer);

    Result<model::NamedStyleSource> style = loadSource(kind, refs, args.value("--label"));
    if (!style)
        return fail(toDisplayString(style.error()));
    std::string name = style->name;
    if (args.has("--towards")) {
        const std::string t = args.value("--towards");
        Result<model::NamedStyleSource> towards = t == "prior" ? loadSource("prior", {}, {})
            : t.rfind("label:", 0) == 0                        ? loadSource("label", {}, t.substr(6))
                                                               : loadSource("reference", { t }, {});
        if (!towards)
            return fail(toDisplayString(towards.error()));
        o.towards = std::move(towards->source);
        name += "-to-" + towards->name + "-" + std::to_string(int(std::lround(100 * o.towardsWeight)));
    }
    if (o.strength < 1)
        name += "-w" + std::to_string(int(std::lround(100 * o.strength)));

    // The content's format where we write it, else BVH; the model skeleton only in BVH.
    const bool modelSkeleton = args.has("--model-skeleton");
    std::string extension = modelSkeleton ? ".bvh" : model::resultExtension(contentPath);
    if (args.has("--format")) {
        extension = "." + args.value("--format");
        const std::vector<std::string> writable = io::writableExtensions();
        if (std::find(writable.begin(), writable.end(), extension) == writable.end())
            return fail("--format takes bvh, gltf, glb or fbx", kUsage);
    }

    // Names first, so that nothing is computed when a file would be overwritten.
    std::vector<std::filesystem::path> outputs;
    for (int i = 0; i < o.samples; ++i) {
        outputs.push_back(std::filesystem::path(outDir)
            / (model::resultStem(contentPath, name, o.seed + std::uint64_t(i)) + extension));
        if (!args.has("--force") && std::filesystem::exists(outputs.back()))
            return fail(outputs.back().string() + " exists; pass --force to overwrite it");
    }

    Result<std::vector<model::StylizedClip>> results = stylizer->stylize(input->clip, style->source, o);
    if (!results)
        return fail(contentPath + ": " + results.error().message);
    std::error_code ec;
    std::filesystem::create_directories(outDir, ec);
    if (ec)
        return fail(outDir + ": cannot create the folder: " + ec.message());
    for (std::size_t i = 0; i < results->size(); ++i) {
        io::Clip& result = (*results)[i].clip;
        if (!modelSkeleton)
            result = model::toInputSkeleton(*input, result, o.cleanup);
        if (Status st = io::writeClip(result, outputs[i]); !st)
            return fail(toDisplayString(st.error()));
    }

    if (args.has("--json")) {
        JsonWriter w;
        w.beginObject();
        w.key("content").value(contentPath);
        w.key("style").value((*results)[0].style);
        w.key("model").value(stylizer->supervised() ? "supervised" : "unsupervised");
        w.key("frames").value(content->frameCount);
        w.key("fps").value(content->fps());
        w.key("skeleton").value(modelSkeleton ? std::string("model") : input->mapping);
        w.key("files").beginArray();
        for (const auto& p : outputs)
            w.value(p.string());
        w.endArray();
        w.endObject();
        std::printf("%s\n", w.str().c_str());
        return kOk;
    }
    for (std::size_t i = 0; i < outputs.size(); ++i)
        std::printf("%s  (%s, seed %llu, %d frames)\n", outputs[i].c_str(), (*results)[i].style.c_str(),
            (*results)[i].seed, (*results)[i].clip.frameCount);
    return kOk;
}

int runStyles(const std::vector<std::string>& argv)
{
    const Arguments args(argv, { "--help", "--json" }, { "--models" });
    if (args.has("--help")) {
        std::fputs(kStylesHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle styles --help')", kUsage);
    const std::filesystem::path dir
        = args.has("--models") ? std::filesystem::path(args.value("--models")) : model::modelDirectory();
    Result<model::Stylizer> s = model::Stylizer::loadShipped(true, 1, dir);
    if (!s)
        return fail(toDisplayString(s.error()));
    if (args.has("--json")) {
        JsonWriter w;
        w.beginObject();
        w.key("labels").beginArray();
        for (const auto& l : s->labels())
            w.value(l);
        w.endArray();
        w.endObject();
        std::printf("%s\n", w.str().c_str());
        return kOk;
    }
    for (const auto& l : s->labels())
        std::printf("%s\n", l.c_str());
    return kOk;
}

} // namespace ms::cli
