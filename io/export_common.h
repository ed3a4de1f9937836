#pragma once
// What every exporter of node hierarchies (Assimp's glTF/FBX, our binary FBX) decides the same way.

#include "io/clip.h"
#include "io/kinematics.h"

#include <string>
#include <vector>

namespace ms::io::detail {

// One unique, non-empty node name per joint (animation channels find their node by name), at most
// 1000 bytes (aiString holds 1023). Unnamed BVH end sites get Assimp's own BVH name for them,
// "EndSite_<parent>", so that an import shows the same tree. `rootName` gets a further unique name
// ("RootNode") for a scene root above the joints.
std::vector<std::string> exportNodeNames(const Skeleton& skeleton, std::string& rootName);

// The unit an exported file declares: the clip's declared unit, else the one guessed from the
// skeleton's height (the motion's when the rig has no pair of legs).
ClipUnit exportUnit(const Clip& clip);

// A joint's channel list as BVH writes it ("Zrotation Xrotation Yrotation"), empty for an end site;
// recorded in exported files under kChannelOrderKey (io/assimp_scene.h).
std::string channelList(const Joint& joint);

// Why a clip cannot be exported (no joints, no frames, transforms that do not match, values that are
// not finite or beyond limits::kMaxClipValue); empty when it can.
std::string exportProblem(const Clip& clip);

} // namespace ms::io::detail
