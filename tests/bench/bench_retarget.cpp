// bench_retarget: how well and how fast retargeting works on real clips.
//
//   bench_retarget [--cmu FILE] [--limit K] [--data DIR] [CMU_CLIP ...]
//
// 1. Every BVH of DIR (default MS_BENCH_DEFAULT_DATA, the Bandai-Namco dataset-2; --limit K takes the
//    first K by name) goes Bandai-Namco -> the CMU skeleton of --cmu (default 01_01.bvh of
//    assimp-testmodels) -> back onto its own skeleton, two ways: (a) backward through the same
//    retargeter; (b) written to a BVH file, read again and retargeted by a fresh retargeter, as a user
//    who retargets a file and later brings it back would. Reported: the joint position error of the
//    21 body joints (mm; the clips are in cm) as the mean over clips of each clip's mean and the
//    largest single error, and the largest error over the standing height; the mean angle between each
//    body bone on the Bandai clip and on its CMU version (degrees).
// 2. Each CMU_CLIP (default: 01_01 and 01_03) goes onto the model skeleton and back, as stylize does
//    without stylizing: joint position error of all joints (mm), foot skating (io::footSkating,
//    cm/s) and foot-contact agreement of the original, of its model-skeleton version and of the
//    round trip; and the time per frame of each direction (median of 5 runs).
// Exit status 0, 2 when a clip could not be read or mapped.

#include "model/model_rig.h"

#include "io/bvh.h"
#include "io/clip_file.h"
#include "io/file_io.h"
#include "io/foot_contact.h"
#include "io/kinematics.h"
#include "io/retarget.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#ifndef MS_BENCH_DEFAULT_DATA
#define MS_BENCH_DEFAULT_DATA "../shared/data/bandai-namco/dataset-2"
#endif

namespace fs = std::filesystem;
using namespace ms;

namespace {

struct PositionError {
    double mean = 0, max = 0;
};

// World position error of the given joints (all when empty), file units.
PositionError positionError(const io::Clip& a, const io::Clip& b, const std::vector<int>& joints)
{
    PositionError e;
    long long n = 0;
    io::GlobalPose pa, pb;
    const int frames = std::min(a.frameCount, b.frameCount);
    for (int f = 0; f < frames; ++f) {
        io::forwardKinematics(a, f, pa);
        io::forwardKinematics(b, f, pb);
        for (int j = 0; j < a.skeleton.size(); ++j) {
            if (!joints.empty() && std::find(joints.begin(), joints.end(), j) == joints.end())
                continue;
            const double d = (pa.positions[std::size_t(j)] - pb.positions[std::size_t(j)]).norm();
            e.mean += d;
            e.max = std::max(e.max, d);
            ++n;
        }
    }
    e.mean = n ? e.mean / double(n) : 0;
    return e;
}

std::vector<int> bodyJoints(const io::JointMap& map)
{
    std::vector<int> out;
    for (int j : map.joints)
        if (j >= 0)
            out.push_back(j);
    return out;
}

// Mean angle (degrees) between the bone slot -> next slot on two clips of the same motion.
double boneAngle(const io::Clip& a, const io::JointMap& ma, const io::Clip& b, const io::JointMap& mb)
{
    double sum = 0;
    long long n = 0;
    io::GlobalPose pa, pb;
    for (int f = 0; f < std::min(a.frameCount, b.frameCount); ++f) {
        io::forwardKinematics(a, f, pa);
        io::forwardKinematics(b, f, pb);
        for (int s = 0; s < io::kBodySlotCount; ++s) {
            const std::optional<io::BodySlot> next = io::nextSlot(io::BodySlot(s));
            if (!next || ma.joints[std::size_t(s)] < 0 || ma[*next] < 0 || mb.joints[std::size_t(s)] < 0
                || mb[*next] < 0)
                continue;
            const Eigen::Vector3d da
                = pa.positions[std::size_t(ma[*next])] - pa.positions[std::size_t(ma.joints[std::size_t(s)])];
            const Eigen::Vector3d db
                = pb.positions[std::size_t(mb[*next])] - pb.positions[std::size_t(mb.joints[std::size_t(s)])];
            if (da.norm() < 1e-9 || db.norm() < 1e-9)
                continue;
            sum += std::acos(std::clamp(da.normalized().dot(db.normalized()), -1.0, 1.0)) * 180.0 / 3.14159265358979;
            ++n;
        }
    }
    return n ? sum / double(n) : 0;
}

// Share of frames where both clips agree on "this foot touches the floor" (left and right).
double contactAgreement(const io::FootContacts& a, const io::FootContacts& b)
{
    const std::size_t n = std::min(a.left.size(), b.left.size());
    if (n == 0)
        return 1.0;
    std::size_t same = 0;
    for (std::size_t f = 0; f < n; ++f)
        same += (a.left[f] == b.left[f]) + (a.right[f] == b.right[f]);
    return double(same) / double(2 * n);
}

double cmPerUnit(const io::Clip& clip)
{
    const double h = io::skeletonHeight(clip.skeleton);
    return 100.0 * io::clipUnit(clip, h > 0 ? h : io::standingHeight(clip)).metresPerUnit;
}

template <class F> double medianMs(F&& run, int repeats = 5)
{
    std::vector<double> ms;
    for (int i = 0; i < repeats; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        run();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

} // namespace

int main(int argc, char** argv)
{
    fs::path cmuFile = "/usr/share/assimp/models/BVH/01_01.bvh";
    fs::path data = MS_BENCH_DEFAULT_DATA;
    int limit = 0;
    std::vector<fs::path> cmuClips;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--cmu" && i + 1 < argc)
            cmuFile = argv[++i];
        else if (a == "--data" && i + 1 < argc)
            data = argv[++i];
        else if (a == "--limit" && i + 1 < argc)
            limit = std::atoi(argv[++i]);
        else
            cmuClips.emplace_back(a);
    }
    if (cmuClips.empty())
        cmuClips = { "/usr/share/assimp/models/BVH/01_01.bvh", "/usr/share/assimp/models/BVH/01_03.bvh" };

    Result<io::Clip> cmu = io::readClip(cmuFile);
    if (!cmu) {
        std::fprintf(stderr, "%s\n", toDisplayString(cmu.error()).c_str());
        return 2;
    }
    Result<io::RetargetRig> cmuRig = io::makeRig(*cmu);
    if (!cmuRig) {
        std::fprintf(stderr, "%s: %s\n", cmuFile.c_str(), cmuRig.error().message.c_str());
        return 2;
    }

    // 1. Bandai-Namco -> CMU -> Bandai-Namco.
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(data, ec))
        if (e.is_regular_file() && e.path().extension() == ".bvh")
            files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (limit > 0 && int(files.size()) > limit)
        files.resize(std::size_t(limit));
    double sameMean = 0, sameMax = 0, fileMean = 0, fileMax = 0, relMax = 0, angle = 0;
    const fs::path temp = fs::temp_directory_path() / ("bench_retarget_" + std::to_string(::getpid()) + ".bvh");
    int done = 0;
    for (const fs::path& file : files) {
        Result<io::Clip> clip = io::readBvh(file);
        if (!clip)
            return std::fprintf(stderr, "%s\n", toDisplayString(clip.error()).c_str()), 2;
        Result<io::RetargetRig> rig = io::makeRig(*clip);
        if (!rig)
            return std::fprintf(stderr, "%s: %s\n", file.c_str(), rig.error().message.c_str()), 2;
        const io::Retargeter there(*rig, *cmuRig);
        const io::Clip onCmu = there.forward(*clip, nullptr);
        const std::vector<int> body = bodyJoints(rig->map);
        const PositionError same = positionError(*clip, there.backward(onCmu, &*clip), body);
        // Through a file and a fresh retargeter, as two separate runs would do it.
        if (Status w = io::writeClip(onCmu, temp); !w)
            return std::fprintf(stderr, "%s\n", toDisplayString(w.error()).c_str()), 2;
        Result<io::Clip> reread = io::readBvh(temp);
        Result<io::RetargetRig> rereadRig = reread ? io::makeRig(*reread) : Result<io::RetargetRig>(reread.error());
        if (!rereadRig)
            return std::fprintf(stderr, "%s\n", toDisplayString(rereadRig.error()).c_str()), 2;
        const io::Retargeter back(*rereadRig, *rig);
        const PositionError viaFile = positionError(*clip, back.forward(*reread, &*clip), body);
        sameMean += same.mean;
        sameMax = std::max(sameMax, same.max);
        fileMean += viaFile.mean;
        fileMax = std::max(fileMax, viaFile.max);
        relMax = std::max(relMax, viaFile.max / io::skeletonHeight(clip->skeleton));
        angle += boneAngle(*clip, rig->map, onCmu, cmuRig->map);
        ++done;
    }
    fs::remove(temp, ec);
    if (done > 0) {
        std::printf("Bandai-Namco -> CMU (%s) -> Bandai-Namco, %d clips of %s:\n", cmuFile.filename().c_str(), done,
            data.c_str());
        std::printf("  same retargeter back:   mean %.3g mm, max %.3g mm\n", 10 * sameMean / done, 10 * sameMax);
        std::printf("  via a BVH file, fresh:  mean %.3g mm, max %.3g mm (%.3g%% of the height)\n",
            10 * fileMean / done, 10 * fileMax, 100 * relMax);
        std::printf("  bone directions Bandai vs CMU version: mean %.3g deg\n", angle / done);
    }

    // 2. CMU clips onto the model skeleton and back.
    for (const fs::path& file : cmuClips) {
        Result<io::Clip> clip = io::readClip(file);
        if (!clip)
            return std::fprintf(stderr, "%s\n", toDisplayString(clip.error()).c_str()), 2;
        Result<model::ModelInput> in = model::toModelSkeleton(*clip);
        if (!in)
            return std::fprintf(stderr, "%s: %s\n", file.c_str(), in.error().message.c_str()), 2;
        const io::Clip back = model::toInputSkeleton(*in, in->clip);
        const double unit = cmPerUnit(*clip);
        const PositionError e = positionError(*clip, back, {});
        const double skateIn = io::footSkating(*clip, unit), skateModel = io::footSkating(in->clip, 1.0),
                     skateBack = io::footSkating(back, unit);
        const double agreeModel = contactAgreement(io::footContacts(*clip, unit), io::footContacts(in->clip, 1.0));
        const double agreeBack = contactAgreement(io::footContacts(*clip, unit), io::footContacts(back, unit));
        const double forwardMs = medianMs([&] { (void)in->retargeter.forward(*clip); });
        const double backwardMs = medianMs([&] { (void)model::toInputSkeleton(*in, in->clip); });
        std::printf("%s (%d frames, %.0f fps, %s) -> model skeleton -> back:\n", file.filename().c_str(),
            clip->frameCount, clip->fps(), in->mapping.c_str());
        std::printf("  joint position error: mean %.3g mm, max %.3g mm\n", 10 * unit * e.mean, 10 * unit * e.max);
        std::printf("  foot skating: original %.2f cm/s, on the model skeleton %.2f cm/s, round trip %.2f cm/s\n",
            skateIn, skateModel, skateBack);
        std::printf("  foot contacts agreeing with the original: model skeleton %.1f%%, round trip %.1f%%\n",
            100 * agreeModel, 100 * agreeBack);
        std::printf("  time: onto the model %.2f us/frame, back %.2f us/frame\n", 1000 * forwardMs / clip->frameCount,
            1000 * backwardMs / clip->frameCount);
    }
    return 0;
}
