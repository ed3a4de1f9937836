// motionstyle retarget IN --to SKELETON_FILE|model [--map MAP.json] -o OUT

#include "cli.h"

#include "model/model_rig.h"

#include "io/clip_file.h"
#include "io/joint_map.h"
#include "io/kinematics.h"
#include "io/retarget.h"

#include <cstdio>
#include <filesystem>

namespace ms::cli {

namespace {

constexpr const char* kHelp
    = "usage: motionstyle retarget IN --to SKELETON_FILE -o OUT [options]\n"
      "\n"
      "Moves the motion of IN onto another humanoid skeleton and writes OUT (.bvh, .gltf, .glb, .fbx).\n"
      "Both skeletons are mapped onto the body slots (hips, legs, spine, neck, head, clavicles, arms) by\n"
      "their joint names (CMU, Mixamo, Bandai-Namco, 100STYLE, Rokoko, Unreal, Rigify, Biped, SMPL and\n"
      "Left/Right, L/R, _l/_r, .L/.R variants), else by the rest pose's geometry. Each skeleton's rest\n"
      "pose is its reference (T-pose, A-pose ...) unless it is not a human pose: then its first frame,\n"
      "or for a skeleton with the model's joint names (Bandai-Namco) the model's standing pose;\n"
      "the two are aligned bone by bone, so bone directions and twists carry over, and the root moves\n"
      "by the ratio of leg lengths (which also converts units).\n"
      "\n"
      "  --to FILE|model   the skeleton to move onto: any clip file (its skeleton and, where needed, its\n"
      "                    first frame are used; joints without a body slot keep that file's pose), or\n"
      "                    'model' for the stylizer's 21-joint Bandai-Namco skeleton\n"
      "  -o, --out OUT     the file to write\n"
      "  --map FILE        IN's joint map (JSON) instead of the detected one\n"
      "  --to-map FILE     the target skeleton's joint map (JSON)\n"
      "  --save-map FILE   write IN's joint map (detected or given) as JSON, to edit and pass as --map;\n"
      "                    without -o nothing else is done\n"
      "  --reference-frame N   IN's frame N is its reference pose instead of the rest pose\n"
      "  --fps R           resample the result to R frames per second (default: IN's rate)\n"
      "  --force           overwrite OUT\n";

// A frame number: 0 or a count.
bool parseFrame(const std::string& s, int& out)
{
    if (s == "0") {
        out = 0;
        return true;
    }
    return parseCount(s, out);
}

Result<io::JointMap> mapOf(const io::Skeleton& skeleton, const std::string& file)
{
    return file.empty() ? io::detectJointMap(skeleton) : io::loadJointMap(file, skeleton);
}

} // namespace

int runRetarget(const std::vector<std::string>& rawArgs)
{
    std::vector<std::string> argv = rawArgs;
    for (std::string& a : argv)
        if (a == "-o")
            a = "--out";
    const Arguments args(argv, { "--help", "--force" },
        { "--to", "--out", "--map", "--to-map", "--save-map", "--reference-frame", "--fps" });
    if (args.has("--help")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle retarget --help')", kUsage);
    if (args.positionals().size() != 1)
        return fail("retarget takes one clip IN (see 'motionstyle retarget --help')", kUsage);
    const std::string out = args.value("--out");
    if (out.empty() && !args.has("--save-map"))
        return fail("retarget needs -o OUT (or --save-map FILE)", kUsage);
    if (!out.empty() && !args.has("--to"))
        return fail("retarget needs --to SKELETON_FILE (or --to model)", kUsage);
    int referenceFrame = -1;
    if (args.has("--reference-frame") && !parseFrame(args.value("--reference-frame"), referenceFrame))
        return fail("--reference-frame needs a frame number from 0", kUsage);
    double fps = 0;
    if (args.has("--fps") && !parsePositive(args.value("--fps"), fps))
        return fail("--fps needs a positive number", kUsage);
    if (!out.empty() && !args.has("--force") && io::nameExists(out))
        return fail(out + " exists; pass --force to overwrite it");

    const std::string inPath = args.positionals()[0];
    Result<io::Clip> in = io::readClip(inPath);
    if (!in)
        return fail(toDisplayString(in.error()));
    Result<io::JointMap> inMap = mapOf(in->skeleton, args.value("--map"));
    if (!inMap)
        return fail(inPath + ": " + toDisplayString(inMap.error()));
    if (args.has("--save-map")) {
        if (Status saved = io::saveJointMap(*inMap, in->skeleton, args.value("--save-map")); !saved)
            return fail(toDisplayString(saved.error()));
        if (out.empty())
            return kOk;
    }
    Result<io::RetargetRig> from = model::clipRig(*in, *inMap, referenceFrame);
    if (!from)
        return fail(inPath + ": " + from.error().message);

    const std::string toPath = args.value("--to");
    io::RetargetRig to;
    if (toPath == "model") {
        to = model::modelRig();
    } else {
        Result<io::Clip> t = io::readClip(toPath);
        if (!t)
            return fail(toDisplayString(t.error()));
        Result<io::JointMap> toMap = mapOf(t->skeleton, args.value("--to-map"));
        if (!toMap)
            return fail(toPath + ": " + toDisplayString(toMap.error()));
        Result<io::RetargetRig> rig = model::clipRig(*t, *toMap);
        if (!rig)
            return fail(toPath + ": " + rig.error().message);
        to = std::move(*rig);
    }
    const io::Retargeter retargeter(*from, to);
    io::Clip result = retargeter.forward(*in);
    result.sourcePath = in->sourcePath;
    result.sourceFormat = in->sourceFormat;
    if (fps > 0) {
        Result<io::Clip> resampled = io::resampleWithinLimits(result, fps);
        if (!resampled)
            return fail(toDisplayString(resampled.error()));
        result = std::move(*resampled);
    }
    // Created exclusively without --force: a file another program makes meanwhile is not replaced.
    if (Status written
        = io::writeClip(result, out, args.has("--force") ? io::WriteMode::Replace : io::WriteMode::CreateNew);
        !written)
        return fail(toDisplayString(written.error()));
    std::printf("%s  (%d frames at %.6g fps on %s's %d joints; %s mapped %d of %d body slots, %s; scale %.4g)\n",
        out.c_str(), result.frameCount, result.fps(), toPath == "model" ? "the model" : toPath.c_str(),
        result.skeleton.jointCountWithoutEndSites(), inMap->scheme.c_str(), inMap->mappedCount(), io::kBodySlotCount,
        from->reference.c_str(), retargeter.scale());
    return kOk;
}

} // namespace ms::cli
