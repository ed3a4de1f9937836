// stylize's options, its shared setup and the work on one clip (see stylize_clip.h).

#include "stylize_clip.h"

#include "model/model_rig.h"

#include "io/clip_file.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ms::cli {

namespace {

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

Error clipError(const std::filesystem::path& content, const std::string& message)
{
    return makeError(Error::Kind::Io, content.string() + ": " + message);
}

} // namespace

int parseStylizeRequest(const Arguments& args, std::vector<std::string> refs, StylizeRequest& r)
{
    const int sources = int(!refs.empty()) + int(args.has("--label")) + int(args.has("--prior"));
    if (sources != 1)
        return fail("stylize needs exactly one style source: --reference REF, --label NAME or --prior", kUsage);
    model::StylizeOptions& o = r.options;
    o.cleanup = !args.has("--no-cleanup");
    if (args.has("--samples") && (!parseCount(args.value("--samples"), o.samples) || o.samples > 64))
        return fail("--samples needs an integer from 1 to 64", kUsage);
    o.seed = 1;
    if (args.has("--seed") && !parseSeed(args.value("--seed"), o.samples, o.seed))
        return fail(seedRule("--seed", o.samples), kUsage);
    if (args.has("--strength") && !parseUnit(args.value("--strength"), o.strength))
        return fail("--strength needs a number from 0 to 1", kUsage);
    if (args.has("--threads") && !parseCount(args.value("--threads"), r.threads))
        return fail("--threads needs a positive integer", kUsage);
    if (args.has("--mix") && !args.has("--towards"))
        return fail("--mix needs --towards", kUsage);
    if (args.has("--towards-seed") && !args.has("--towards"))
        return fail("--towards-seed needs --towards", kUsage);
    if (args.has("--towards-seed")) {
        unsigned long long towardsSeed = 0;
        if (!parseSeed(args.value("--towards-seed"), o.samples, towardsSeed))
            return fail(seedRule("--towards-seed", o.samples), kUsage);
        o.towardsSeed = towardsSeed;
    }
    o.towardsWeight = 0.5;
    if (args.has("--mix") && !parseUnit(args.value("--mix"), o.towardsWeight))
        return fail("--mix needs a number from 0 to 1", kUsage);

    r.kind = !refs.empty() ? "reference" : args.has("--label") ? "label" : "prior";
    r.refs = std::move(refs);
    r.label = args.value("--label");
    r.towards = args.value("--towards");
    r.modelChoice = args.value("--model", r.kind == "label" ? "supervised" : "unsupervised");
    r.modelsDir = args.has("--models") ? std::filesystem::path(args.value("--models")) : model::modelDirectory();
    r.modelSkeleton = args.has("--model-skeleton");
    r.mapFile = args.value("--map");
    if (args.has("--format")) {
        r.format = "." + args.value("--format");
        const std::vector<std::string> writable = io::writableExtensions();
        if (std::find(writable.begin(), writable.end(), r.format) == writable.end())
            return fail("--format takes bvh, gltf, glb or fbx", kUsage);
    }
    return kOk;
}

int loadStylizeSetup(const StylizeRequest& r, StylizeSetup& out)
{
    out.request = r;
    Result<model::Stylizer> stylizer = r.modelChoice == "supervised" || r.modelChoice == "unsupervised"
        ? model::Stylizer::loadShipped(r.modelChoice == "supervised", r.threads, r.modelsDir)
        : model::Stylizer::load(
            r.modelChoice, r.modelsDir / model::kAutoencoderFile, r.modelsDir / model::kRegressorFile, r.threads);
    if (!stylizer)
        return fail(toDisplayString(stylizer.error()));
    out.stylizer.emplace(std::move(*stylizer));

    Result<model::NamedStyleSource> style = loadSource(r.kind, r.refs, r.label);
    if (!style)
        return fail(toDisplayString(style.error()));
    // A reference too short for the style encoder is named here, before any content is read (the
    // stylizer's own message would come with the content's name).
    if (r.kind == "reference") {
        std::vector<std::filesystem::path> files;
        for (const std::string& ref : r.refs)
            for (const std::filesystem::path& f : model::clipFilesOf(ref))
                files.push_back(f);
        const std::vector<io::Clip>& clips = style->source.references;
        for (std::size_t i = 0; i < files.size() && i < clips.size(); ++i)
            if (clips[i].frameCount < model::kMinReferenceFrames)
                return fail(files[i].string() + ": a style reference needs at least "
                    + std::to_string(model::kMinReferenceFrames) + " frames; this one has "
                    + std::to_string(clips[i].frameCount));
    }
    out.style = std::move(*style);
    out.name = out.style.name;
    if (!r.towards.empty()) {
        const std::string& t = r.towards;
        Result<model::NamedStyleSource> towards = t == "prior" ? loadSource("prior", {}, {})
            : t.rfind("label:", 0) == 0                        ? loadSource("label", {}, t.substr(6))
                                                               : loadSource("reference", { t }, {});
        if (!towards)
            return fail(toDisplayString(towards.error()));
        out.request.options.towards = std::move(towards->source);
        out.name += "-to-" + towards->name + "-" + std::to_string(int(std::lround(100 * r.options.towardsWeight)));
    }
    if (r.options.strength < 1)
        out.name += "-w" + std::to_string(int(std::lround(100 * r.options.strength)));
    return kOk;
}

std::string resultExtensionFor(const StylizeRequest& r, const std::filesystem::path& content)
{
    return !r.format.empty() ? r.format : r.modelSkeleton ? std::string(".bvh") : model::resultExtension(content);
}

std::vector<std::filesystem::path> stylizeOutputs(
    const StylizeSetup& setup, const std::filesystem::path& content, const std::filesystem::path& outDir)
{
    const StylizeRequest& r = setup.request;
    const std::string extension = resultExtensionFor(r, content);
    std::vector<std::filesystem::path> outputs;
    for (int i = 0; i < r.options.samples; ++i)
        outputs.push_back(
            outDir / (model::resultStem(content, setup.name, r.options.seed + std::uint64_t(i)) + extension));
    return outputs;
}

Result<StylizedFiles> stylizeClip(const StylizeSetup& setup, const std::filesystem::path& contentPath,
    const std::vector<std::filesystem::path>& outputs, io::WriteMode mode)
{
    const StylizeRequest& r = setup.request;
    Result<io::Clip> content = io::readClip(contentPath);
    if (!content)
        return makeError(content.error().kind, toDisplayString(content.error()));
    Result<io::JointMap> contentMap
        = !r.mapFile.empty() ? io::loadJointMap(r.mapFile, content->skeleton) : io::detectJointMap(content->skeleton);
    if (!contentMap)
        return clipError(contentPath, toDisplayString(contentMap.error()));
    Result<model::ModelInput> input = model::toModelSkeleton(*content, &*contentMap);
    if (!input)
        return clipError(contentPath, input.error().message);

    model::StylizeOptions o = r.options;
    o.contentLabel = model::contentLabelFor(contentPath, *setup.stylizer);
    Result<std::vector<model::StylizedClip>> results = setup.stylizer->stylize(input->clip, setup.style.source, o);
    if (!results) // a reference's own fault is the reference's (its length is checked per clip)
        return clipError(results.error().message.find("style reference") != std::string::npos && !r.refs.empty()
                ? std::filesystem::path(r.refs.front())
                : contentPath,
            results.error().message);
    StylizedFiles out;
    for (std::size_t i = 0; i < results->size() && i < outputs.size(); ++i) {
        io::Clip& result = (*results)[i].clip;
        if (!r.modelSkeleton)
            result = model::toInputSkeleton(*input, result, o.cleanup);
        // io's writers go through a temporary sibling that is synced before it is renamed into place.
        if (Status st = io::writeClip(result, outputs[i], mode); !st) {
            std::error_code ec;
            for (std::size_t k = 0; k < i; ++k) // no part of a set stays behind (a full disk, a name taken)
                std::filesystem::remove(outputs[k], ec);
            return makeError(st.error().kind, toDisplayString(st.error()));
        }
    }
    out.results = std::move(*results);
    out.contentFrames = content->frameCount;
    out.contentFps = content->fps();
    out.skeleton = r.modelSkeleton ? std::string("model") : input->mapping;
    return out;
}

} // namespace ms::cli
