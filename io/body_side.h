#pragma once
// The one left/right naming rule: which side of the body a joint name marks, and the name of its
// mirror partner. Used by mirroring (io/kinematics) and by the studio's side tinting (render/).
//
// Markers, tried in this order:
//   - the words Left/Right, left/right or LEFT/RIGHT anywhere ("LeftUpLeg", "upperarm_left");
//   - a lone L/R/l/r between separators (_ . : space -) anywhere ("Bip01 L Thigh", "Shoulder_L",
//     "thigh.l"), or a leading L/R before a capital ("LHipJoint").

#include <cstddef>
#include <string>

namespace ms::io {

enum class NameSide { None, Left, Right };

// Where a name marks its side: the marker's position and length in the name, and the side.
struct SideMarker {
    NameSide side = NameSide::None;
    std::size_t pos = 0;
    std::size_t length = 0;
};

SideMarker findSideMarker(const std::string& name);

// The side a name marks (None without a marker).
inline NameSide sideOfName(const std::string& name)
{
    return findSideMarker(name).side;
}

// The name with its side marker swapped ("LeftArm" -> "RightArm"), or empty when it has none.
std::string swapSideName(const std::string& name);

} // namespace ms::io
