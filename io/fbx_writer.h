#pragma once
// Binary FBX (7.4) written by us: Assimp 5.2's binary FBX does not read back in Assimp itself, its
// ASCII FBX is refused by Blender ("ASCII FBX files are not supported"), and both write Null nodes
// that Blender shows as empties rather than bones.
//
// What the file holds: every joint, end sites included, as a Model of type LimbNode with a LimbNode
// NodeAttribute (an armature with bones in Blender, a skeleton in other tools), its offset as Lcl
// Translation and no rest rotation (the rest pose is the offsets, as in BVH); one AnimationStack with
// one AnimationLayer; per joint with channels a Lcl Rotation curve node (degrees, in the joint's own
// Euler order as the Model's RotationOrder; XYZ for a joint without three rotation channels) and, when
// it has position channels, a Lcl Translation one, each with one AnimationCurve per axis keyed at
// every frame (KeyTime in FBX ticks, 46,186,158,000 per second). GlobalSettings says Y up, the clip's
// unit (UnitScaleFactor, centimetres per unit: declared by its source or guessed from its height; 1
// when unknown), its frame rate (TimeMode, CustomFrameRate; a rate within 1e-5 of a standard one, such
// as BVH's six-digit 0.0083333 s, is written as that one, 120) and time span. Each Model also records
// its joint's BVH channel list (a KString property, kChannelOrderKey in io/assimp_scene.h), which our
// importer reads back.
//
// Arrays are stored uncompressed (no zlib here; both Blender's and Assimp's readers take either).

#include "io/clip.h"
#include "io/error.h"
#include "io/file_io.h"

#include <filesystem>
#include <string>

namespace ms::io {

// The file's bytes. The clip must pass exportProblem() (io/export_common.h); writeFbx checks it.
std::string formatFbx(const Clip& clip);

// Writes formatFbx() through a temporary file renamed into place. Refuses an empty or invalid clip,
// and one whose file would pass the 4 GiB that FBX 7.4's 32-bit offsets reach.
Status writeFbx(const Clip& clip, const std::filesystem::path& file, WriteMode mode = WriteMode::Replace);

} // namespace ms::io
