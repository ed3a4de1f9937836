// motionstyle info CLIP [--json]

#include "cli.h"
#include "json_writer.h"

#include "io/clip_file.h"
#include "io/joint_map.h"
#include "io/kinematics.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

namespace ms::cli {

namespace {

constexpr const char* kHelp
    = "usage: motionstyle info CLIP [--json]\n"
      "\n"
      "Describes a motion clip (BVH, FBX, glTF, Collada): format, joints and their names, roots,\n"
      "channel orders, frame count, fps, duration, height and the guessed length unit. The height is\n"
      "the skeleton's (leg plus spine-to-head length), the same for every clip of one rig. The body map\n"
      "says which joints play the hips, legs, spine, head and arms (what retargeting and the stylizer\n"
      "use), or which body parts could not be found.\n"
      "\n"
      "  --json   print one JSON object instead of text\n";

// "ZXY" for a joint with three rotation channels, the raw channel letters otherwise ("Z", "XZX").
std::string rotationLabel(const io::Joint& joint)
{
    std::string label;
    for (io::Channel c : joint.channels)
        if (!io::isPosition(c))
            label += "XYZ"[int(io::axisOf(c))];
    return label.empty() ? "none" : label;
}

// At most this many names on a line of the text output (a skeleton may have 60,000 joints, one line
// 400 KB); --json lists them all.
constexpr std::size_t kMaxNamesShown = 40;

// " a b c", or the first kMaxNamesShown of the names and how many there are.
void printNames(const std::vector<std::string>& names)
{
    for (std::size_t i = 0; i < names.size() && i < kMaxNamesShown; ++i)
        std::printf(" %s", names[i].c_str());
    if (names.size() > kMaxNamesShown)
        std::printf(" ... %zu more (%zu in all)", names.size() - kMaxNamesShown, names.size());
}

// "by rest-pose geometry", "by joint names" or "CMU names": how the body map was found.
std::string schemeText(const std::string& scheme)
{
    if (scheme == "geometry")
        return "by rest-pose geometry";
    if (scheme == "names")
        return "by joint names";
    return scheme + " names";
}

// The output is the result: a pipeline must learn when it was not written (a full disk, a closed pipe).
int finishOutput()
{
    if (std::fflush(stdout) != 0 || std::ferror(stdout))
        return fail(std::string("cannot write the output: ") + std::strerror(errno));
    return kOk;
}

} // namespace

int runInfo(const std::vector<std::string>& argv)
{
    const Arguments args(argv, { "--json", "--help" }, {});
    if (args.has("--help")) {
        std::fputs(kHelp, stdout);
        return kOk;
    }
    if (!args.ok())
        return fail(args.error() + " (see 'motionstyle info --help')", kUsage);
    if (args.positionals().size() != 1)
        return fail("info takes one clip (see 'motionstyle info --help')", kUsage);

    const std::string path = args.positionals()[0];
    const Result<io::Clip> loaded = io::readClip(path);
    if (!loaded)
        return fail(toDisplayString(loaded.error()));
    const io::Clip& clip = *loaded;
    const io::Skeleton& sk = clip.skeleton;

    // Height from the skeleton (constant across its clips); from the motion only for a rig without a
    // recognisable pair of legs.
    const double skeletal = io::skeletonHeight(sk);
    const bool fromSkeleton = skeletal > 0;
    const double height = fromSkeleton ? skeletal : io::standingHeight(clip);
    const io::ClipUnit clipUnit = io::clipUnit(clip, height);
    const io::LengthUnit unit = clipUnit.unit;
    const bool unitKnown = clipUnit.declared || unit != io::LengthUnit::Unknown;
    std::vector<std::string> names, roots;
    std::map<std::string, int> orders, layouts; // rotation order / channel count -> joints
    int endSites = 0;
    for (const io::Joint& j : sk.joints) {
        if (j.isEndSite) {
            ++endSites;
            continue;
        }
        names.push_back(j.name);
        if (j.parent < 0)
            roots.push_back(j.name);
        ++orders[rotationLabel(j)];
        ++layouts[std::to_string(j.channels.size())];
    }

    const Result<io::JointMap> bodyMap = io::detectJointMap(sk);

    if (args.has("--json")) {
        JsonWriter w;
        w.beginObject();
        w.key("file").value(path);
        w.key("format").value(clip.sourceFormat);
        w.key("joints").value(int(names.size()));
        w.key("endSites").value(endSites);
        w.key("jointNames").beginArray();
        for (const std::string& n : names)
            w.value(n);
        w.endArray();
        w.key("roots").beginArray();
        for (const std::string& r : roots)
            w.value(r);
        w.endArray();
        w.key("rotationOrders").beginObject();
        for (const auto& [order, count] : orders)
            w.key(order).value(count);
        w.endObject();
        w.key("channelsPerJoint").beginObject();
        for (const auto& [n, count] : layouts)
            w.key(n).value(count);
        w.endObject();
        w.key("channels").value(sk.channelCount());
        w.key("frames").value(clip.frameCount);
        w.key("fps").value(clip.fps());
        w.key("frameTime").value(clip.frameTime);
        w.key("duration").value(clip.duration());
        w.key("standingHeight").value(height);
        w.key("heightFrom").value(fromSkeleton ? "skeleton" : "motion");
        w.key("unit").value(clipUnit.declared && unit == io::LengthUnit::Unknown ? "declared" : io::toString(unit));
        w.key("unitFrom").value(clipUnit.declared ? "file" : "height");
        w.key("metresPerUnit").value(unitKnown ? clipUnit.metresPerUnit : -1.0);
        w.key("standingHeightMetres").value(unitKnown ? height * clipUnit.metresPerUnit : -1.0);
        w.key("bodyMap");
        if (bodyMap) {
            w.beginObject();
            w.key("scheme").value(bodyMap->scheme);
            for (int s = 0; s < io::kBodySlotCount; ++s) {
                const int j = bodyMap->joints[std::size_t(s)];
                w.key(std::string(io::toString(io::BodySlot(s))));
                if (j >= 0)
                    w.value(sk.joints[std::size_t(j)].name);
                else
                    w.null();
            }
            w.endObject();
        } else {
            w.null();
            w.key("bodyMapError").value(bodyMap.error().message);
        }
        w.key("warnings").beginArray();
        for (const std::string& warning : clip.warnings)
            w.value(warning);
        w.endArray();
        w.endObject();
        std::printf("%s\n", w.str().c_str());
        return finishOutput();
    }

    std::printf("file:       %s\n", path.c_str());
    std::printf("format:     %s\n", clip.sourceFormat.c_str());
    std::printf("joints:     %zu (+%d end sites)\n", names.size(), endSites);
    std::printf("roots:     ");
    printNames(roots);
    std::printf("\nrotations: ");
    for (const auto& [order, count] : orders)
        std::printf(" %s on %d joint%s", order.c_str(), count, count == 1 ? "" : "s");
    std::printf("\nchannels:   %d (", sk.channelCount());
    bool first = true;
    for (const auto& [n, count] : layouts) {
        std::printf("%s%s on %d joint%s", first ? "" : ", ", n.c_str(), count, count == 1 ? "" : "s");
        first = false;
    }
    std::printf(")\nframes:     %d\n", clip.frameCount);
    std::printf("fps:        %.6g (frame time %.7g s)\n", clip.fps(), clip.frameTime);
    std::printf("duration:   %.3f s\n", clip.duration());
    if (!unitKnown)
        std::printf("height:     %.4g file units (unit unknown)\n", height);
    else if (unit == io::LengthUnit::Unknown)
        std::printf("height:     %.4g file units of %.6g m = %.2f m (unit declared by the file)\n", height,
            clipUnit.metresPerUnit, height * clipUnit.metresPerUnit);
    else
        std::printf("height:     %.4g %s = %.2f m%s\n", height, std::string(io::toString(unit)).c_str(),
            height * clipUnit.metresPerUnit, clipUnit.declared ? " (unit declared by the file)" : "");
    std::printf("joint names:");
    printNames(names);
    std::printf("\n");
    if (bodyMap)
        std::printf("body map:   %s, %d of %d body slots (hips %s, left hand %s)\n",
            schemeText(bodyMap->scheme).c_str(), bodyMap->mappedCount(), io::kBodySlotCount,
            sk.joints[std::size_t((*bodyMap)[io::BodySlot::Hips])].name.c_str(),
            sk.joints[std::size_t((*bodyMap)[io::BodySlot::LeftHand])].name.c_str());
    else
        std::printf("body map:   none: %s\n", bodyMap.error().message.c_str());
    for (const std::string& warning : clip.warnings)
        std::printf("warning:    %s\n", warning.c_str());
    return finishOutput();
}

} // namespace ms::cli
