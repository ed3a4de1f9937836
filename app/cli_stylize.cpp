// motionstyle stylize CONTENT (--reference REF... | --label NAME | --prior) -o OUTDIR, and `styles`.

#include "cli.h"
#include "json_writer.h"
#include "stylize_clip.h"

#include "model/dataset.h"
#include "model/model_rig.h"
#include "model/style_sources.h"
#include "model/stylizer.h"

#include "io/clip_file.h"
#include "io/file_io.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace ms::cli {

namespace {

constexpr const char* kHelp
    = "usage: motionstyle stylize CONTENT (--reference REF... | --label NAME | --prior) -o OUTDIR [options]\n"
      "       motionstyle stylize --batch LIST_OR_DIR (--reference REF... | --label NAME | --prior)\n"
      "                           -o OUTDIR [--jobs N] [--shard K/M] [options]\n"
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
      "  --seed S          random seed (default 1): sample i uses S + i, so results are reproducible;\n"
      "                    every seed is from 0 to 2147483647, so S is at most 2147483647 - (N - 1)\n"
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
      "  --force           overwrite existing output files (without it, a run never replaces a file,\n"
      "                    also one that another run creates while this one works)\n"
      "  --threads N       LibTorch threads (default 2)\n"
      "  --json            print one JSON object listing the files (one clip only)\n"
      "\n"
      "Batches:\n"
      "  --batch LIST_OR_DIR  every BVH, FBX, glTF and GLB clip of a folder (recursive), or the clips of a\n"
      "                    list file (one path a line, relative to the list's folder; lines starting\n"
      "                    with '#' are comments), sorted by path. Each clip gets the files a single\n"
      "                    'stylize CLIP' would write, with the same seeds, in OUTDIR under the clip's\n"
      "                    folder relative to the batch's (for a list: the deepest folder holding all\n"
      "                    its clips). A clip whose files all exist is skipped, so a stopped batch\n"
      "                    resumes where it was (--force redoes every clip); results appear only\n"
      "                    complete (written under a temporary name, synced, renamed). Clips that\n"
      "                    cannot be stylized are listed in OUTDIR/failed.csv (path,reason) and the\n"
      "                    others go on. Progress goes to stderr about once a second. Exit status 3\n"
      "                    when some clips failed.\n"
      "  --jobs N          N worker processes (default 1), each with --threads LibTorch threads\n"
      "                    (default 1 with --jobs)\n"
      "  --shard K/M       only the clips whose 0-based index i in the sorted list has i % M == K, for\n"
      "                    the tasks of an array job (K from 0 to M-1); failures go to failed-K.csv.\n"
      "                    Shards and workers change no result: their files equal a one-process run's.\n"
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

} // namespace

int runStylize(const std::vector<std::string>& rawArgs)
{
    std::vector<std::string> argv = rawArgs; // "-o DIR" is "--out DIR"
    for (std::string& a : argv)
        if (a == "-o")
            a = "--out";
    const Arguments args(argv,
        { "--help", "--prior", "--no-cleanup", "--force", "--json", "--model-skeleton", "--batch-worker" },
        { "--reference", "--label", "--samples", "--seed", "--strength", "--model", "--models", "--out", "--threads",
            "--towards", "--mix", "--towards-seed", "--map", "--format", "--batch", "--jobs", "--shard" });
    if (args.has("--help")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle stylize --help')", kUsage);
    const bool batch = args.has("--batch");
    if (!batch && args.positionals().empty())
        return fail("stylize needs a CONTENT clip (see 'motionstyle stylize --help')", kUsage);
    // Extra positionals after --reference are more references ("--reference a.bvh b.bvh").
    std::vector<std::string> refs = args.values("--reference");
    const std::size_t firstRef = batch ? 0 : 1; // a batch has no CONTENT positional
    if (!refs.empty())
        refs.insert(refs.end(), args.positionals().begin() + std::ptrdiff_t(firstRef), args.positionals().end());
    else if (args.positionals().size() > firstRef)
        return fail(
            std::string(batch ? "stylize --batch takes its clips from LIST_OR_DIR" : "stylize takes one CONTENT clip")
                + "; unexpected '" + args.positionals()[firstRef] + "'",
            kUsage);
    if (!batch && (args.has("--jobs") || args.has("--shard")))
        return fail(std::string(args.has("--jobs") ? "--jobs" : "--shard") + " needs --batch", kUsage);
    StylizeRequest request;
    if (const int code = parseStylizeRequest(args, std::move(refs), request); code != kOk)
        return code;
    const std::string outDir = args.value("--out");
    if (outDir.empty())
        return fail("stylize needs -o OUTDIR", kUsage);
    if (batch)
        return runStylizeBatch(args, argv, request);

    const std::string contentPath = args.positionals()[0];
    // The output folder first: a folder that cannot be written is found before the models load.
    if (const Status writable = io::checkWritableFolder(outDir); !writable)
        return fail(toDisplayString(writable.error()));
    StylizeSetup setup;
    if (const int code = loadStylizeSetup(request, setup); code != kOk)
        return code;
    // Names next, so that nothing is computed when a file would be overwritten. Without --force the
    // files are also created exclusively, so that a run started meanwhile into the same folder cannot
    // have its results replaced by this one's (it fails instead).
    const bool force = args.has("--force");
    const std::vector<std::filesystem::path> outputs = stylizeOutputs(setup, contentPath, outDir);
    for (const std::filesystem::path& p : outputs)
        if (!force && io::nameExists(p))
            return fail(p.string() + " exists; pass --force to overwrite it");
    for (const std::filesystem::path& p : outputs)
        io::removeLeftoverTemporaries(p); // what a killed run left, as the batch does
    Result<StylizedFiles> done
        = stylizeClip(setup, contentPath, outputs, force ? io::WriteMode::Replace : io::WriteMode::CreateNew);
    if (!done)
        return fail(done.error().message);
    const std::vector<model::StylizedClip>& results = done->results;

    if (args.has("--json")) {
        JsonWriter w;
        w.beginObject();
        w.key("content").value(contentPath);
        w.key("style").value(results[0].style);
        w.key("model").value(setup.stylizer->supervised() ? "supervised" : "unsupervised");
        w.key("frames").value(done->contentFrames);
        w.key("fps").value(done->contentFps);
        w.key("skeleton").value(done->skeleton);
        w.key("files").beginArray();
        for (const auto& p : outputs)
            w.value(p.string());
        w.endArray();
        w.endObject();
        std::printf("%s\n", w.str().c_str());
        return kOk;
    }
    for (std::size_t i = 0; i < outputs.size(); ++i)
        std::printf("%s  (%s, seed %llu, %d frames)\n", outputs[i].c_str(), results[i].style.c_str(), results[i].seed,
            results[i].clip.frameCount);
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
