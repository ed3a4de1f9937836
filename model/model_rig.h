#pragma once
// The model skeleton as a retargeting rig, and the way of any humanoid clip onto it and back: the
// stylizer reads and writes the 21-joint Bandai-Namco body, users bring CMU, Mixamo or their own rigs.

#include "io/clip.h"
#include "io/error.h"
#include "io/joint_map.h"
#include "io/retarget.h"

#include <optional>

namespace ms::model {

// The model skeleton (bandaiSkeleton(), slot order) with a standing frame of the training data as its
// reference pose: its zero pose is a straight line, and the standing frame gives each bone the roll
// the model was trained with.
io::RetargetRig modelRig();

// The retargeting rig of a clip (io::makeRig), except that a skeleton with the model's joint names
// (a Bandai-Namco file, a clip written on the model skeleton) takes the model's standing pose as its
// reference instead of its first frame: every such file then shares one reference, so a clip
// retargeted onto the model skeleton and back comes back to where it was.
Result<io::RetargetRig> clipRig(const io::Clip& clip, const io::JointMap& map, int referenceFrame = -1);

// A user's clip brought onto the model skeleton, with what it takes to bring results back.
struct ModelInput {
    io::Clip clip; // on the model skeleton's joint names, the input's frame rate and frame count
    io::Clip original; // the input as read
    io::Retargeter retargeter; // input rig -> model rig
    bool retargeted = false; // false when the input already used the model's joint names
    std::string mapping; // "Bandai-Namco (the model's skeleton)", "CMU, 21 of 21 slots", ...
};

// Detects the input's joint map unless `map` is given; the error of an unmappable skeleton names
// the missing body slots.
Result<ModelInput> toModelSkeleton(const io::Clip& clip, const io::JointMap* map = nullptr);

// A clip on the model skeleton (a stylized result of `input`) on the input's own skeleton: its joint
// names, hierarchy, offsets, channel orders and frame rate. Joints the model does not have (fingers,
// extra spine joints, props) keep the input's animation; the result has the input's frame count
// when it has the input's rate. With `lockFeet`, the feet planted in `onModel` are locked on the
// input's skeleton too (its legs have other proportions, so the same rotations would slide them).
io::Clip toInputSkeleton(const ModelInput& input, const io::Clip& onModel, bool lockFeet = false);

} // namespace ms::model
