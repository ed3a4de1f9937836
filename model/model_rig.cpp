#include "model/model_rig.h"

#include "model/features.h"
#include "model/foot_cleanup.h"

#include "io/kinematics.h"

#include <cmath>

namespace ms::model {

namespace {

// Local rotations (w, x, y, z) of frame 0 of dataset-2's walk_normal_001, a person standing with the
// arms down, in slot order (the model's parents).
const std::array<Eigen::Quaterniond, kJoints> kReferencePose {
    Eigen::Quaterniond(0.704439, -0.043707, -0.036280, 0.707488), // Hips
    Eigen::Quaterniond(0.003195, 0.096216, -0.039758, 0.994561), // UpperLeg_L
    Eigen::Quaterniond(0.991065, 0.000650, 0.133376, -0.000087), // LowerLeg_L
    Eigen::Quaterniond(0.885523, -0.002993, -0.464358, 0.014541), // Foot_L
    Eigen::Quaterniond(0.987855, -0.000279, -0.155381, 0.000024), // Toes_L
    Eigen::Quaterniond(0.115659, 0.993266, -0.006151, -0.002888), // UpperLeg_R
    Eigen::Quaterniond(0.992308, 0.000204, 0.123797, 0.000003), // LowerLeg_R
    Eigen::Quaterniond(0.850854, -0.007212, -0.523717, 0.041431), // Foot_R
    Eigen::Quaterniond(0.983458, -0.000922, -0.181132, 0.000079), // Toes_R
    Eigen::Quaterniond(0.698859, 0.714183, -0.029658, 0.025675), // Spine
    Eigen::Quaterniond(0.999694, 0.021667, -0.005625, 0.010507), // Chest
    Eigen::Quaterniond(0.999605, -0.004132, 0.019700, 0.019606), // Neck
    Eigen::Quaterniond(0.998088, 0.000404, -0.033325, 0.052047), // Head
    Eigen::Quaterniond(0.589418, -0.405552, -0.396023, -0.575569), // Shoulder_L
    Eigen::Quaterniond(0.767341, 0.190799, -0.213534, -0.573747), // UpperArm_L
    Eigen::Quaterniond(0.968687, 0.069735, -0.237676, 0.017110), // LowerArm_L
    Eigen::Quaterniond(0.995007, 0.051742, -0.074448, 0.041734), // Hand_L
    Eigen::Quaterniond(0.605378, 0.448775, -0.391472, 0.528079), // Shoulder_R
    Eigen::Quaterniond(0.785926, 0.244142, -0.267795, -0.501000), // UpperArm_R
    Eigen::Quaterniond(0.969467, 0.048252, -0.240132, 0.011943), // LowerArm_R
    Eigen::Quaterniond(0.995786, 0.050958, -0.051153, 0.056533), // Hand_R
};

// The model's joints in slot order are the body slots in order.
io::JointMap slotOrderMap()
{
    io::JointMap map;
    for (int s = 0; s < io::kBodySlotCount; ++s)
        map.joints[std::size_t(s)] = s;
    map.scheme = "Bandai-Namco";
    return map;
}

} // namespace

io::RetargetRig modelRig()
{
    static_assert(io::kBodySlotCount == kJoints, "the model's joints are the body slots");
    io::RetargetRig rig;
    rig.skeleton = toIoSkeleton(bandaiSkeleton());
    rig.map = slotOrderMap();
    rig.reference = "the model's standing pose";
    for (int j = 0; j < kJoints; ++j) {
        rig.referenceRotations.push_back(kReferencePose[std::size_t(j)].normalized());
        rig.referenceTranslations.push_back(rig.skeleton.joints[std::size_t(j)].offset);
    }
    return rig;
}

Result<io::RetargetRig> clipRig(const io::Clip& clip, const io::JointMap& map, int referenceFrame)
{
    Result<io::RetargetRig> rig = io::makeRig(clip, map, referenceFrame);
    if (!rig || referenceFrame >= 0 || !matchSkeleton(clip.skeleton))
        return rig;
    // The model's reference, joint by joint through this skeleton's own hierarchy (extra joints such
    // as joint_Root keep their zero rotation).
    const io::RetargetRig model = modelRig();
    std::vector<Eigen::Quaterniond> modelWorld(static_cast<std::size_t>(kJoints));
    for (int j = 0; j < kJoints; ++j) {
        const int p = model.skeleton.joints[std::size_t(j)].parent;
        modelWorld[std::size_t(j)] = (p >= 0 ? modelWorld[std::size_t(p)] : Eigen::Quaterniond::Identity())
            * model.referenceRotations[std::size_t(j)];
    }
    const io::Skeleton& sk = clip.skeleton;
    std::vector<Eigen::Quaterniond> world(std::size_t(sk.size()), Eigen::Quaterniond::Identity());
    rig->referenceRotations.assign(std::size_t(sk.size()), Eigen::Quaterniond::Identity());
    rig->referenceTranslations.clear();
    for (int j = 0; j < sk.size(); ++j) {
        const int p = sk.joints[std::size_t(j)].parent;
        const Eigen::Quaterniond parentWorld = p >= 0 ? world[std::size_t(p)] : Eigen::Quaterniond::Identity();
        const int slot = model.skeleton.find(sk.joints[std::size_t(j)].name);
        world[std::size_t(j)] = slot >= 0 ? modelWorld[std::size_t(slot)] : parentWorld;
        rig->referenceRotations[std::size_t(j)] = (parentWorld.conjugate() * world[std::size_t(j)]).normalized();
        rig->referenceTranslations.push_back(sk.joints[std::size_t(j)].offset);
    }
    rig->reference = model.reference;
    return rig;
}

Result<ModelInput> toModelSkeleton(const io::Clip& clip, const io::JointMap* map)
{
    Result<io::JointMap> detected = map ? Result<io::JointMap>(*map) : io::detectJointMap(clip.skeleton);
    if (!detected)
        return detected.error();
    ModelInput in;
    in.original = clip;
    if (Result<ModelSkeleton> own = matchSkeleton(clip.skeleton); own) {
        // Already the model's rig: the stylizer reads it as it is, and results go back through the
        // joint names alone (its joint_Root and end sites come back from the input).
        Result<io::RetargetRig> rig = io::makeRig(clip, *detected);
        if (!rig)
            return rig.error();
        io::RetargetRig onModel = modelRig();
        onModel.skeleton = toIoSkeleton(*own);
        in.retargeter = io::Retargeter::sameAxes(*rig, onModel);
        in.clip = clip;
        in.mapping = "Bandai-Namco (the model's skeleton)";
        return in;
    }
    Result<io::RetargetRig> rig = io::makeRig(clip, *detected);
    if (!rig)
        return rig.error();
    in.retargeter = io::Retargeter(*rig, modelRig());
    in.clip = in.retargeter.forward(clip);
    in.clip.sourcePath = clip.sourcePath;
    in.clip.sourceFormat = clip.sourceFormat;
    in.retargeted = true;
    in.mapping = detected->scheme + ", " + std::to_string(detected->mappedCount()) + " of "
        + std::to_string(io::kBodySlotCount) + " slots, reference " + rig->reference;
    return in;
}

io::Clip toInputSkeleton(const ModelInput& input, const io::Clip& onModel, bool lockFeet)
{
    const io::Clip& original = input.original;
    // Back at the input's rate, frame for frame with the original, so that its own animation of the
    // joints the model lacks is taken unchanged.
    io::Clip resampled;
    if (std::abs(onModel.frameTime - original.frameTime) > 1e-9)
        resampled = io::resampleToFrames(
            onModel, original.fps(), int(std::lround(onModel.duration() / original.frameTime)) + 1);
    const io::Clip& sameRate = resampled.frameCount > 0 ? resampled : onModel;
    // The original itself, unless the result is longer: then held at its last pose (no copy otherwise).
    io::Clip longer;
    if (sameRate.frameCount > original.frameCount)
        longer = io::resampleToFrames(original, original.fps(), sameRate.frameCount);
    io::Clip out = input.retargeter.backward(sameRate, longer.frameCount > 0 ? &longer : &original);
    if (lockFeet && input.retargeted) {
        const io::JointMap& map = input.retargeter.from().map;
        const LegChains legs {
            { { map[io::BodySlot::LeftUpperLeg], map[io::BodySlot::LeftLowerLeg], map[io::BodySlot::LeftFoot] },
                { map[io::BodySlot::RightUpperLeg], map[io::BodySlot::RightLowerLeg], map[io::BodySlot::RightFoot] } }
        };
        // The root was already carried by the feet on the model skeleton (cleanUpFeet there); here the
        // legs only re-lock what the retargeting moved. The model skeleton is in cm.
        lockPlantedAnkles(out, plantedByRule(sameRate, 1.0), legs);
    }
    out.sourceFormat = original.sourceFormat;
    out.declaredMetresPerUnit = original.declaredMetresPerUnit;
    return out;
}

} // namespace ms::model
