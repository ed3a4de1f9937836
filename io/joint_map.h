#pragma once
// Which joint of a skeleton plays which part of a human body: the body slots every humanoid rig has,
// found by name for the usual naming schemes (CMU, Mixamo, Bandai-Namco, 100STYLE, Rokoko, LAFAN1,
// Unreal, Rigify, 3ds Max Biped, SMPL and plain Left/Right, L/R, _l/_r, .L/.R variants) and by the
// rest-pose geometry when names do not help; saved and loaded as JSON so that a user can fix one.

#include "io/clip.h"
#include "io/error.h"

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ms::io {

// The 21 slots, in the model's order: hips, the left leg, the right leg, the spine chain to the head,
// the left arm from the clavicle, the right arm.
enum class BodySlot : std::uint8_t {
    Hips,
    LeftUpperLeg,
    LeftLowerLeg,
    LeftFoot,
    LeftToes,
    RightUpperLeg,
    RightLowerLeg,
    RightFoot,
    RightToes,
    Spine,
    Chest,
    Neck,
    Head,
    LeftShoulder, // the clavicle
    LeftUpperArm,
    LeftLowerArm,
    LeftHand,
    RightShoulder,
    RightUpperArm,
    RightLowerArm,
    RightHand,
};
inline constexpr int kBodySlotCount = 21;

std::string_view toString(BodySlot slot); // "LeftUpperArm"
std::optional<BodySlot> bodySlotFromName(std::string_view name);
// A rig without these cannot be retargeted; the others (chest, neck, clavicles, toes) then follow
// their parent slot.
bool isRequired(BodySlot slot);
// The slot that the next joint towards the body's end plays (LeftUpperLeg -> LeftLowerLeg ...), the
// one whose position gives a slot's bone direction; nullopt for hands, head and toes.
std::optional<BodySlot> nextSlot(BodySlot slot);
// The partner slot on the other side (itself for the spine chain and the hips).
BodySlot mirrorSlot(BodySlot slot);

struct JointMap {
    std::array<int, kBodySlotCount> joints; // joint index per slot, -1 when the rig has none
    std::string scheme; // how it was found: "CMU", "Mixamo", ..., "names", "geometry" or "file"

    JointMap() { joints.fill(-1); }
    int operator[](BodySlot slot) const { return joints[std::size_t(slot)]; }
    int& operator[](BodySlot slot) { return joints[std::size_t(slot)]; }
    // The slot a joint plays, or nullopt.
    std::optional<BodySlot> slotOf(int joint) const;
    std::vector<BodySlot> missingRequired() const;
    int mappedCount() const;
};

// The mapping of a skeleton, by names first and by rest-pose geometry where names leave required
// slots open (only when the geometry agrees with every slot the names found). An Unsupported error
// names the slots it could not find.
Result<JointMap> detectJointMap(const Skeleton& skeleton);

// Empty when `map` is usable for `skeleton` (all required slots, each joint a real joint below the
// hips, limbs in parent-to-child order); otherwise the sentence saying what is wrong.
std::string checkJointMap(const JointMap& map, const Skeleton& skeleton);

// {"format": "motionstyle-joint-map", "version": 1, "scheme": ..., "slots": {"Hips": "Hips", ...}}
// with null for a slot the rig does not have.
std::string jointMapToJson(const JointMap& map, const Skeleton& skeleton);
// The inverse; errors give the file and line of the bad entry (an unknown slot, a joint the skeleton
// lacks) and checkJointMap's verdict.
Result<JointMap> jointMapFromJson(std::string_view text, const Skeleton& skeleton, const std::filesystem::path& file);
Result<JointMap> loadJointMap(const std::filesystem::path& file, const Skeleton& skeleton);
Status saveJointMap(const JointMap& map, const Skeleton& skeleton, const std::filesystem::path& file);

} // namespace ms::io
