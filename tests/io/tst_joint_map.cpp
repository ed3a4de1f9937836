// Body slots found on skeletons of every naming scheme built here (the joint each slot must get is
// written out by hand from the scheme's anatomy), by geometry on meaningless names, refusals that
// name the missing slots, and joint map files.

#include "io/clip_file.h"
#include "io/joint_map.h"
#include "io/skeleton_builder.h"
#include "test_utils.h"

#include <QTest>

#include <algorithm>
#include <cmath>
#include <fstream>

using namespace ms::io;
using ms::Result;
using ms::test::SkeletonBuilder;

namespace {

// The joint name each slot must get, in slot order:
// Hips, LeftUpperLeg, LeftLowerLeg, LeftFoot, LeftToes, RightUpperLeg, RightLowerLeg, RightFoot,
// RightToes, Spine, Chest, Neck, Head, LeftShoulder, LeftUpperArm, LeftLowerArm, LeftHand,
// RightShoulder, RightUpperArm, RightLowerArm, RightHand.
// "(none)" for a slot the rig does not have.
using Expected = std::array<std::string, kBodySlotCount>;

struct Case {
    Skeleton skeleton;
    Expected expected;
    std::string scheme; // JointMap::scheme
};

// T-pose arm offsets bent down by `degrees` (an A-pose), in the XY plane, on the left side.
Eigen::Vector3d armOffset(double length, double degrees)
{
    const double a = degrees * M_PI / 180.0;
    return { length * std::cos(a), -length * std::sin(a), 0 };
}

Case cmu()
{
    return { ms::test::cmuSkeleton(),
        { "Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RightUpLeg", "RightLeg", "RightFoot",
            "RightToeBase", "LowerBack", "Spine1", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
            "RightShoulder", "RightArm", "RightForeArm", "RightHand" },
        "CMU" };
}

// The 21-joint CMU subset of the style-transfer papers (Aberman's rest.bvh): the ten zero-length
// joints gone, so no clavicles; Neck1 is the neck and the arms hang off Spine1.
Case cmu21()
{
    SkeletonBuilder b;
    b.add("Hips", "", { 0, 17.0, 0 });
    b.pair("%UpLeg", "Hips", { 1.36, -1.79, 0.84 });
    b.pair("%Leg", "%UpLeg", { 2.45, -6.73, 0 });
    b.pair("%Foot", "%Leg", { 2.56, -7.04, 0 });
    b.pair("%ToeBase", "%Foot", { 0.16, -0.43, 2.32 });
    b.add("Spine", "Hips", { 0.03, 2.04, -0.19 });
    b.add("Spine1", "Spine", { 0.06, 2.05, -0.04 });
    b.add("Neck1", "Spine1", { -0.05, 1.75, 0.17 });
    b.add("Head", "Neck1", { 0.10, 1.76, -0.12 });
    b.pair("%Arm", "Spine1", { 3.36, 1.2, -0.31 });
    b.pair("%ForeArm", "%Arm", { 4.98, 0, 0 });
    b.pair("%Hand", "%ForeArm", { 3.48, 0, 0 });
    b.pair("^Fingers", "%Hand", { 0.72, 0, 0 });
    return { b.skeleton(),
        { "Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RightUpLeg", "RightLeg", "RightFoot",
            "RightToeBase", "Spine", "Spine1", "Neck1", "Head", "(none)", "LeftArm", "LeftForeArm", "LeftHand",
            "(none)", "RightArm", "RightForeArm", "RightHand" },
        "names" };
}

Case mixamo(const std::string& p)
{
    Expected e { "Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RightUpLeg", "RightLeg", "RightFoot",
        "RightToeBase", "Spine", "Spine2", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
        "RightShoulder", "RightArm", "RightForeArm", "RightHand" };
    for (std::string& name : e)
        name = p + name;
    // Without the namespace nothing names the family: the generic name rules still map it.
    return { ms::test::mixamoSkeleton(p), e, p.empty() ? "names" : "Mixamo" };
}

// Bandai-Namco: a static joint_Root above the hips, _L/_R suffixes, bones along +X in the zero pose
// (the offsets of the dataset's rig).
Case bandai()
{
    SkeletonBuilder b;
    b.add("joint_Root", "", { 0, 0, 0 });
    b.add("Hips", "joint_Root", { 0, 0, 0 });
    b.add("Spine", "Hips", { 15.74, 0, 0 });
    b.add("Chest", "Spine", { 8.98, -0.41, 0 });
    b.add("Neck", "Chest", { 16.38, 0, 0 });
    b.add("Head", "Neck", { 6.46, 0, 0 });
    b.end("Head", { 15, 0, 0 });
    b.add("Shoulder_L", "Chest", { 12.99, -0.24, 4.98 });
    b.add("UpperArm_L", "Shoulder_L", { 5.35, 0, 0 });
    b.add("LowerArm_L", "UpperArm_L", { 24.33, 0, 0 });
    b.add("Hand_L", "LowerArm_L", { 22.29, 0, 0 });
    b.end("Hand_L", { 8, 0, 0 });
    b.add("Shoulder_R", "Chest", { 12.99, -0.24, -4.98 });
    b.add("UpperArm_R", "Shoulder_R", { -5.35, 0, 0 });
    b.add("LowerArm_R", "UpperArm_R", { -24.33, 0, 0 });
    b.add("Hand_R", "LowerArm_R", { -22.29, 0, 0 });
    b.end("Hand_R", { -8, 0, 0 });
    b.add("UpperLeg_L", "Hips", { -2.19, -6.47, 0 });
    b.add("LowerLeg_L", "UpperLeg_L", { 39.08, 0, 0 });
    b.add("Foot_L", "LowerLeg_L", { 40.99, 0, 0 });
    b.add("Toes_L", "Foot_L", { 11.75, 0, 0 });
    b.end("Toes_L", { 6, 0, 0 });
    b.add("UpperLeg_R", "Hips", { -2.19, 6.47, 0 });
    b.add("LowerLeg_R", "UpperLeg_R", { -39.08, 0, 0 });
    b.add("Foot_R", "LowerLeg_R", { -40.99, 0, 0 });
    b.add("Toes_R", "Foot_R", { -11.75, 0, 0 });
    b.end("Toes_R", { -6, 0, 0 });
    return { b.skeleton(),
        { "Hips", "UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L", "UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R",
            "Spine", "Chest", "Neck", "Head", "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L", "Shoulder_R",
            "UpperArm_R", "LowerArm_R", "Hand_R" },
        "Bandai-Namco" };
}

// 100STYLE: four chest joints; Collar is the clavicle, Shoulder the upper arm, Hip the thigh, Ankle
// the foot and Toe the toes.
Case style100()
{
    SkeletonBuilder b;
    b.add("Hips", "", { 0, 90, 0 });
    b.add("Chest", "Hips", { 0, 8, 0 });
    b.add("Chest2", "Chest", { 0, 8, 0 });
    b.add("Chest3", "Chest2", { 0, 8, 0 });
    b.add("Chest4", "Chest3", { 0, 8, 0 });
    b.add("Neck", "Chest4", { 0, 12, 0 });
    b.add("Head", "Neck", { 0, 10, 0 });
    b.end("Head", { 0, 15, 0 });
    b.pair("%Collar", "Chest4", { 3, 10, 0 });
    b.pair("%Shoulder", "%Collar", { 14, 0, 0 });
    b.pair("%Elbow", "%Shoulder", { 27, 0, 0 });
    b.pair("%Wrist", "%Elbow", { 25, 0, 0 });
    b.pairEnd("%Wrist", { 8, 0, 0 });
    b.pair("%Hip", "Hips", { 9, -3, 0 });
    b.pair("%Knee", "%Hip", { 0, -42, 0 });
    b.pair("%Ankle", "%Knee", { 0, -40, 0 });
    b.pair("%Toe", "%Ankle", { 0, -5, 13 });
    b.pairEnd("%Toe", { 0, 0, 5 });
    return { b.skeleton(),
        { "Hips", "LeftHip", "LeftKnee", "LeftAnkle", "LeftToe", "RightHip", "RightKnee", "RightAnkle", "RightToe",
            "Chest", "Chest4", "Neck", "Head", "LeftCollar", "LeftShoulder", "LeftElbow", "LeftWrist", "RightCollar",
            "RightShoulder", "RightElbow", "RightWrist" },
        "100STYLE" };
}

// Rokoko (metres here): lower-case left/right prefixes, spine1-4, ToeTip leaves and finger joints.
Case rokoko()
{
    SkeletonBuilder b;
    b.add("hips", "", { 0, 0.95, 0 });
    b.pair("~Thigh", "hips", { 0.09, -0.04, 0 });
    b.pair("~Shin", "~Thigh", { 0, -0.43, 0 });
    b.pair("~Foot", "~Shin", { 0, -0.42, 0 });
    b.pair("~Toe", "~Foot", { 0, -0.06, 0.13 });
    b.pair("~ToeTip", "~Toe", { 0, 0, 0.05 });
    b.add("spine1", "hips", { 0, 0.08, 0 });
    b.add("spine2", "spine1", { 0, 0.09, 0 });
    b.add("spine3", "spine2", { 0, 0.09, 0 });
    b.add("spine4", "spine3", { 0, 0.09, 0 });
    b.add("neck", "spine4", { 0, 0.13, 0 });
    b.add("head", "neck", { 0, 0.1, 0 });
    b.end("head", { 0, 0.17, 0 });
    b.pair("~Shoulder", "spine4", { 0.03, 0.11, 0 });
    b.pair("~Arm", "~Shoulder", { 0.14, 0, 0 });
    b.pair("~ForeArm", "~Arm", { 0.27, 0, 0 });
    b.pair("~Hand", "~ForeArm", { 0.25, 0, 0 });
    for (const char* finger : { "Thumb", "Index" }) {
        const std::string f = std::string("~") + finger;
        b.pair(f + "Proximal", "~Hand", { 0.05, 0, 0.03 });
        b.pair(f + "Medial", f + "Proximal", { 0.03, 0, 0 });
        b.pair(f + "Distal", f + "Medial", { 0.02, 0, 0 });
        b.pair(f + "Tip", f + "Distal", { 0.02, 0, 0 });
    }
    return { b.skeleton(),
        { "hips", "leftThigh", "leftShin", "leftFoot", "leftToe", "rightThigh", "rightShin", "rightFoot", "rightToe",
            "spine1", "spine4", "neck", "head", "leftShoulder", "leftArm", "leftForeArm", "leftHand", "rightShoulder",
            "rightArm", "rightForeArm", "rightHand" },
        "Rokoko" };
}

// LAFAN1 (Ubisoft): bones along +X in the zero pose, sides apart along Z.
Case lafan1()
{
    SkeletonBuilder b(2);
    b.add("Hips", "", { 0, 90, 0 });
    b.pair("%UpLeg", "Hips", { 0.103, 1.858, 10.548 });
    b.pair("%Leg", "%UpLeg", { 43.5, 0, 0 });
    b.pair("%Foot", "%Leg", { 42.372, 0, 0 });
    b.pair("%Toe", "%Foot", { 17.3, 0, 0 });
    b.add("Spine", "Hips", { 6.901, -2.604, 0 });
    b.add("Spine1", "Spine", { 12.588, 0, 0 });
    b.add("Spine2", "Spine1", { 12.343, 0, 0 });
    b.add("Neck", "Spine2", { 25.833, 0, 0 });
    b.add("Head", "Neck", { 11.767, 0, 0 });
    b.pair("%Shoulder", "Spine2", { 19.746, -1.480, 6.0 });
    b.pair("%Arm", "%Shoulder", { 11.284, 0, 0 });
    b.pair("%ForeArm", "%Arm", { 33.0, 0, 0 });
    b.pair("%Hand", "%ForeArm", { 25.2, 0, 0 });
    return { b.skeleton(),
        { "Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToe", "RightUpLeg", "RightLeg", "RightFoot", "RightToe",
            "Spine", "Spine2", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "RightShoulder",
            "RightArm", "RightForeArm", "RightHand" },
        "names" };
}

// Unreal's mannequin (A-pose): root below pelvis, _l/_r suffixes, twist bones, and the ik_ bones that
// hang off the root.
Skeleton unrealSkeleton()
{
    SkeletonBuilder b;
    b.add("root", "", { 0, 0, 0 });
    b.add("pelvis", "root", { 0, 95, 0 });
    b.add("spine_01", "pelvis", { 0, 9, -1 });
    b.add("spine_02", "spine_01", { 0, 10, 0 });
    b.add("spine_03", "spine_02", { 0, 12, 0 });
    b.add("neck_01", "spine_03", { 0, 15, 0 });
    b.add("head", "neck_01", { 0, 9, 1 });
    b.pair("clavicle_?", "spine_03", { 3, 11, 1 });
    b.pair("upperarm_?", "clavicle_?", { 14, 0, -1 });
    b.pair("lowerarm_?", "upperarm_?", armOffset(28, 45));
    b.pair("hand_?", "lowerarm_?", armOffset(26, 45));
    b.pair("upperarm_twist_01_?", "upperarm_?", armOffset(6, 45));
    b.pair("lowerarm_twist_01_?", "lowerarm_?", armOffset(20, 45));
    b.pair("thumb_01_?", "hand_?", { 2, -2, 3 });
    b.pair("thumb_02_?", "thumb_01_?", { 2, -2, 0 });
    b.pair("index_01_?", "hand_?", armOffset(9, 45));
    b.pair("index_02_?", "index_01_?", armOffset(3, 45));
    b.pair("thigh_?", "pelvis", { 9, -3, 0 });
    b.pair("calf_?", "thigh_?", { 0, -43, 0 });
    b.pair("foot_?", "calf_?", { 0, -42, 0 });
    b.pair("ball_?", "foot_?", { 0, -6, 13 });
    b.pair("thigh_twist_01_?", "thigh_?", { 0, -20, 0 });
    b.pair("calf_twist_01_?", "calf_?", { 0, -20, 0 });
    b.add("ik_foot_root", "root", { 0, 0, 0 });
    b.pair("ik_foot_?", "ik_foot_root", { 9, 7, 0 });
    b.add("ik_hand_root", "root", { 0, 0, 0 });
    b.add("ik_hand_gun", "ik_hand_root", { -55, 95, 0 });
    b.pair("ik_hand_?", "ik_hand_gun", { 5, 0, 0 });
    return b.skeleton();
}

const Expected kUnreal { "pelvis", "thigh_l", "calf_l", "foot_l", "ball_l", "thigh_r", "calf_r", "foot_r", "ball_r",
    "spine_01", "spine_03", "neck_01", "head", "clavicle_l", "upperarm_l", "lowerarm_l", "hand_l", "clavicle_r",
    "upperarm_r", "lowerarm_r", "hand_r" };

Case unreal()
{
    return { unrealSkeleton(), kUnreal, "Unreal" };
}

// Blender's Rigify metarig (metres): the bone "spine" is the hips, spine.001-.003 the torso (the
// shoulders on spine.003), spine.004-.005 the neck and spine.006 the head; .L/.R suffixes.
Case rigify()
{
    SkeletonBuilder b;
    b.add("spine", "", { 0, 1.0, 0.03 });
    b.add("spine.001", "spine", { 0, 0.12, 0 });
    b.add("spine.002", "spine.001", { 0, 0.12, 0 });
    b.add("spine.003", "spine.002", { 0, 0.15, 0 });
    b.add("spine.004", "spine.003", { 0, 0.18, 0 });
    b.add("spine.005", "spine.004", { 0, 0.05, 0 });
    b.add("spine.006", "spine.005", { 0, 0.05, 0.01 });
    b.end("spine.006", { 0, 0.2, 0 });
    b.pair("pelvis.^", "spine", { 0, 0, 0 });
    b.pairEnd("pelvis.^", { 0.15, 0.1, 0.1 });
    b.pair("thigh.^", "spine", { 0.1, -0.05, 0 });
    b.pair("shin.^", "thigh.^", { 0, -0.45, 0.02 });
    b.pair("foot.^", "shin.^", { 0, -0.42, -0.03 });
    b.pair("toe.^", "foot.^", { 0, -0.07, 0.13 });
    b.pairEnd("toe.^", { 0, 0, 0.06 });
    b.pair("heel.02.^", "foot.^", { -0.03, -0.07, -0.05 });
    b.pair("breast.^", "spine.003", { 0.1, 0.0, 0.1 });
    b.pair("shoulder.^", "spine.003", { 0.02, 0.14, 0.05 });
    b.pair("upper_arm.^", "shoulder.^", { 0.17, 0, -0.04 });
    b.pair("forearm.^", "upper_arm.^", { 0.28, 0, 0 });
    b.pair("hand.^", "forearm.^", { 0.26, 0, 0 });
    b.pair("palm.01.^", "hand.^", { 0.02, 0, 0.02 });
    b.pair("f_index.01.^", "palm.01.^", { 0.08, 0, 0 });
    b.pair("thumb.01.^", "hand.^", { 0.02, -0.01, 0.03 });
    return { b.skeleton(),
        { "spine", "thigh.L", "shin.L", "foot.L", "toe.L", "thigh.R", "shin.R", "foot.R", "toe.R", "spine.001",
            "spine.003", "spine.004", "spine.006", "shoulder.L", "upper_arm.L", "forearm.L", "hand.L", "shoulder.R",
            "upper_arm.R", "forearm.R", "hand.R" },
        "Rigify" };
}

// 3ds Max Biped: names with spaces, the Bip01 node above Bip01 Pelvis, the clavicles on the neck,
// Nub joints at the ends.
Case biped()
{
    SkeletonBuilder b;
    b.add("Bip01", "", { 0, 95, 0 });
    b.add("Bip01 Pelvis", "Bip01", { 0, 0, 0 });
    b.add("Bip01 Spine", "Bip01 Pelvis", { 0, 8, 0 });
    b.add("Bip01 Spine1", "Bip01 Spine", { 0, 12, 0 });
    b.add("Bip01 Spine2", "Bip01 Spine1", { 0, 12, 0 });
    b.add("Bip01 Neck", "Bip01 Spine2", { 0, 14, 0 });
    b.add("Bip01 Head", "Bip01 Neck", { 0, 8, 0 });
    b.add("Bip01 HeadNub", "Bip01 Head", { 0, 18, 0 });
    b.pair("Bip01 ^ Clavicle", "Bip01 Neck", { 2, 0, 0 });
    b.pair("Bip01 ^ UpperArm", "Bip01 ^ Clavicle", { 15, 0, 0 });
    b.pair("Bip01 ^ Forearm", "Bip01 ^ UpperArm", { 27, 0, 0 });
    b.pair("Bip01 ^ Hand", "Bip01 ^ Forearm", { 25, 0, 0 });
    b.pair("Bip01 ^ Finger0", "Bip01 ^ Hand", { 2, 0, 3 });
    b.pair("Bip01 ^ Finger0Nub", "Bip01 ^ Finger0", { 3, 0, 0 });
    b.pair("Bip01 ^ Finger1", "Bip01 ^ Hand", { 8, 0, 1 });
    b.pair("Bip01 ^ Finger1Nub", "Bip01 ^ Finger1", { 4, 0, 0 });
    b.pair("Bip01 ^ Thigh", "Bip01 Pelvis", { 9, -3, 0 });
    b.pair("Bip01 ^ Calf", "Bip01 ^ Thigh", { 0, -43, 0 });
    b.pair("Bip01 ^ Foot", "Bip01 ^ Calf", { 0, -42, 0 });
    b.pair("Bip01 ^ Toe0", "Bip01 ^ Foot", { 0, -6, 13 });
    b.pair("Bip01 ^ Toe0Nub", "Bip01 ^ Toe0", { 0, 0, 5 });
    return { b.skeleton(),
        { "Bip01 Pelvis", "Bip01 L Thigh", "Bip01 L Calf", "Bip01 L Foot", "Bip01 L Toe0", "Bip01 R Thigh",
            "Bip01 R Calf", "Bip01 R Foot", "Bip01 R Toe0", "Bip01 Spine", "Bip01 Spine2", "Bip01 Neck", "Bip01 Head",
            "Bip01 L Clavicle", "Bip01 L UpperArm", "Bip01 L Forearm", "Bip01 L Hand", "Bip01 R Clavicle",
            "Bip01 R UpperArm", "Bip01 R Forearm", "Bip01 R Hand" },
        "3ds Max Biped" };
}

// SMPL's 24 joints in its own order (metres, T-pose): Hip is the thigh, Ankle the foot, Foot the toes,
// Collar the clavicle, Shoulder the upper arm, Wrist the hand (Hand is the knuckles beyond it).
// `lower`: SMPL-X's lower_snake spelling (pelvis, left_hip ...).
Case smpl(bool lower)
{
    auto n = [&](const std::string& upper, const std::string& snake) { return lower ? snake : upper; };
    SkeletonBuilder b;
    b.add(n("Pelvis", "pelvis"), "", { 0, 0.93, 0 });
    b.pair(n("^_Hip", "~_hip"), n("Pelvis", "pelvis"), { 0.07, -0.09, 0 });
    b.add(n("Spine1", "spine1"), n("Pelvis", "pelvis"), { 0, 0.11, -0.02 });
    b.pair(n("^_Knee", "~_knee"), n("^_Hip", "~_hip"), { 0.04, -0.38, 0 });
    b.add(n("Spine2", "spine2"), n("Spine1", "spine1"), { 0, 0.14, 0.03 });
    b.pair(n("^_Ankle", "~_ankle"), n("^_Knee", "~_knee"), { -0.01, -0.40, -0.04 });
    b.add(n("Spine3", "spine3"), n("Spine2", "spine2"), { 0, 0.06, 0 });
    b.pair(n("^_Foot", "~_foot"), n("^_Ankle", "~_ankle"), { 0.04, -0.06, 0.12 });
    b.add(n("Neck", "neck"), n("Spine3", "spine3"), { 0, 0.22, -0.03 });
    b.pair(n("^_Collar", "~_collar"), n("Spine3", "spine3"), { 0.08, 0.12, -0.02 });
    b.add(n("Head", "head"), n("Neck", "neck"), { 0, 0.09, 0.05 });
    b.pair(n("^_Shoulder", "~_shoulder"), n("^_Collar", "~_collar"), { 0.12, 0.05, -0.01 });
    b.pair(n("^_Elbow", "~_elbow"), n("^_Shoulder", "~_shoulder"), { 0.26, -0.01, -0.02 });
    b.pair(n("^_Wrist", "~_wrist"), n("^_Elbow", "~_elbow"), { 0.25, 0.01, 0 });
    b.pair(n("^_Hand", "~_hand"), n("^_Wrist", "~_wrist"), { 0.08, -0.01, -0.01 });
    const Expected upper { "Pelvis", "L_Hip", "L_Knee", "L_Ankle", "L_Foot", "R_Hip", "R_Knee", "R_Ankle", "R_Foot",
        "Spine1", "Spine3", "Neck", "Head", "L_Collar", "L_Shoulder", "L_Elbow", "L_Wrist", "R_Collar", "R_Shoulder",
        "R_Elbow", "R_Wrist" };
    const Expected snake { "pelvis", "left_hip", "left_knee", "left_ankle", "left_foot", "right_hip", "right_knee",
        "right_ankle", "right_foot", "spine1", "spine3", "neck", "head", "left_collar", "left_shoulder", "left_elbow",
        "left_wrist", "right_collar", "right_shoulder", "right_elbow", "right_wrist" };
    return { b.skeleton(), lower ? snake : upper, lower ? "names" : "SMPL" };
}

// A skeleton renamed joint0, joint1 ... (end sites stay unnamed): the expected names follow the
// renaming, so the slots are those of the named rig.
Case renamed(Case c)
{
    std::vector<std::string> newName(std::size_t(c.skeleton.size()));
    int k = 0;
    for (int j = 0; j < c.skeleton.size(); ++j) {
        Joint& joint = c.skeleton.joints[std::size_t(j)];
        if (joint.isEndSite)
            continue;
        const int index = k++;
        for (std::string& e : c.expected)
            if (e == joint.name)
                e = "joint" + std::to_string(index);
        joint.name = "joint" + std::to_string(index);
    }
    c.scheme = "geometry";
    return c;
}

// The same character mirrored (x -> -x): the joints built as the left side are now on the right.
Case mirrored(Case c)
{
    for (Joint& j : c.skeleton.joints)
        j.offset.x() = -j.offset.x();
    const Expected e = c.expected;
    for (int s = 0; s < kBodySlotCount; ++s)
        c.expected[std::size_t(s)] = e[std::size_t(mirrorSlot(BodySlot(s)))];
    return c;
}

// The same character turned to face +X instead of +Z: its sides stay its own.
Case turned(Case c)
{
    const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
    for (Joint& j : c.skeleton.joints)
        j.offset = q * j.offset;
    return c;
}

// DAZ Genesis 8 (cm, A-pose): a leading l/r before a capital, Bend/Twist halves of the long bones,
// Lower/Upper halves of the abdomen, chest and neck, metatarsals between the foot and the toes.
Case dazGenesis8()
{
    SkeletonBuilder b;
    b.add("hip", "", { 0, 105, 0 });
    b.add("pelvis", "hip", { 0, -2, 0 });
    b.pair("?ThighBend", "pelvis", { 8, -5, 0 });
    b.pair("?ThighTwist", "?ThighBend", { 0, -20, 0 });
    b.pair("?Shin", "?ThighTwist", { 0, -25, 0 });
    b.pair("?Foot", "?Shin", { 0, -42, 0 });
    b.pair("?Metatarsals", "?Foot", { 0, -5, 5 });
    b.pair("?Toe", "?Metatarsals", { 0, -2, 8 });
    b.add("abdomenLower", "hip", { 0, 5, 0 });
    b.add("abdomenUpper", "abdomenLower", { 0, 8, 0 });
    b.add("chestLower", "abdomenUpper", { 0, 10, 0 });
    b.add("chestUpper", "chestLower", { 0, 10, 0 });
    b.add("neckLower", "chestUpper", { 0, 12, 0 });
    b.add("neckUpper", "neckLower", { 0, 4, 0 });
    b.add("head", "neckUpper", { 0, 6, 0 });
    b.pair("?Collar", "chestUpper", { 3, 8, 0 });
    b.pair("?ShldrBend", "?Collar", armOffset(12, 40));
    b.pair("?ShldrTwist", "?ShldrBend", armOffset(12, 40));
    b.pair("?ForearmBend", "?ShldrTwist", armOffset(14, 40));
    b.pair("?ForearmTwist", "?ForearmBend", armOffset(12, 40));
    b.pair("?Hand", "?ForearmTwist", armOffset(12, 40));
    return { b.skeleton(),
        { "hip", "lThighBend", "lShin", "lFoot", "lToe", "rThighBend", "rShin", "rFoot", "rToe", "abdomenLower",
            "chestUpper", "neckLower", "head", "lCollar", "lShldrBend", "lForearmBend", "lHand", "rCollar",
            "rShldrBend", "rForearmBend", "rHand" },
        "DAZ Genesis" };
}

// MakeHuman's default skeleton (decimetres, T-pose): numbered spine05 (lowest) to spine01, neck01-03,
// .L/.R suffixes, a shoulder01 bone between the clavicle and the upper arm, wrist for the hand, and an
// unnamed root where the legs (below sided pelvis bones) meet.
Case makeHuman()
{
    SkeletonBuilder b;
    b.add("root", "", { 0, 10, 0 });
    b.add("spine05", "root", { 0, 0.5, 0 });
    b.add("spine04", "spine05", { 0, 0.8, 0 });
    b.add("spine03", "spine04", { 0, 0.8, 0 });
    b.add("spine02", "spine03", { 0, 0.9, 0 });
    b.add("spine01", "spine02", { 0, 0.9, 0 });
    b.add("neck01", "spine01", { 0, 1.2, 0 });
    b.add("neck02", "neck01", { 0, 0.3, 0 });
    b.add("neck03", "neck02", { 0, 0.3, 0 });
    b.add("head", "neck03", { 0, 0.4, 0 });
    b.pair("clavicle.^", "spine01", { 0.3, 0.8, 0 });
    b.pair("shoulder01.^", "clavicle.^", { 1.3, 0, 0 });
    b.pair("upperarm01.^", "shoulder01.^", { 0.4, 0, 0 });
    b.pair("upperarm02.^", "upperarm01.^", { 1.4, 0, 0 });
    b.pair("lowerarm01.^", "upperarm02.^", { 1.3, 0, 0 });
    b.pair("lowerarm02.^", "lowerarm01.^", { 1.3, 0, 0 });
    b.pair("wrist.^", "lowerarm02.^", { 0.1, 0, 0 });
    b.pair("pelvis.^", "root", { 0.9, -0.4, 0 });
    b.pair("upperleg01.^", "pelvis.^", { 0, -0.4, 0 });
    b.pair("upperleg02.^", "upperleg01.^", { 0, -2, 0 });
    b.pair("lowerleg01.^", "upperleg02.^", { 0, -2.2, 0 });
    b.pair("lowerleg02.^", "lowerleg01.^", { 0, -2, 0 });
    b.pair("foot.^", "lowerleg02.^", { 0, -0.3, 0 });
    b.pair("toe1-1.^", "foot.^", { 0, -0.5, 1 });
    return { b.skeleton(),
        { "root", "upperleg01.L", "lowerleg01.L", "foot.L", "toe1-1.L", "upperleg01.R", "lowerleg01.R", "foot.R",
            "toe1-1.R", "spine05", "spine01", "neck01", "head", "clavicle.L", "upperarm01.L", "lowerarm01.L", "wrist.L",
            "clavicle.R", "upperarm01.R", "lowerarm01.R", "wrist.R" },
        "MakeHuman" };
}

// A VRoid Studio VRM (metres): J_Bip_C_ for the centre, J_Bip_L_/J_Bip_R_ for the sides, Mecanim's
// bone names after them, and secondary (hair) bones.
Case vroid()
{
    SkeletonBuilder b;
    b.add("Root", "", { 0, 0, 0 });
    b.add("J_Bip_C_Hips", "Root", { 0, 0.95, 0 });
    b.add("J_Bip_C_Spine", "J_Bip_C_Hips", { 0, 0.06, 0 });
    b.add("J_Bip_C_Chest", "J_Bip_C_Spine", { 0, 0.1, 0 });
    b.add("J_Bip_C_UpperChest", "J_Bip_C_Chest", { 0, 0.1, 0 });
    b.add("J_Bip_C_Neck", "J_Bip_C_UpperChest", { 0, 0.12, 0 });
    b.add("J_Bip_C_Head", "J_Bip_C_Neck", { 0, 0.08, 0 });
    b.add("J_Sec_Hair1_01", "J_Bip_C_Head", { 0, 0.1, -0.05 });
    b.pair("J_Bip_^_Shoulder", "J_Bip_C_UpperChest", { 0.02, 0.08, 0 });
    b.pair("J_Bip_^_UpperArm", "J_Bip_^_Shoulder", { 0.08, 0, 0 });
    b.pair("J_Bip_^_LowerArm", "J_Bip_^_UpperArm", { 0.22, 0, 0 });
    b.pair("J_Bip_^_Hand", "J_Bip_^_LowerArm", { 0.22, 0, 0 });
    b.pair("J_Bip_^_UpperLeg", "J_Bip_C_Hips", { 0.08, -0.05, 0 });
    b.pair("J_Bip_^_LowerLeg", "J_Bip_^_UpperLeg", { 0, -0.4, 0 });
    b.pair("J_Bip_^_Foot", "J_Bip_^_LowerLeg", { 0, -0.4, 0 });
    b.pair("J_Bip_^_ToeBase", "J_Bip_^_Foot", { 0, -0.05, 0.1 });
    return { b.skeleton(),
        { "J_Bip_C_Hips", "J_Bip_L_UpperLeg", "J_Bip_L_LowerLeg", "J_Bip_L_Foot", "J_Bip_L_ToeBase", "J_Bip_R_UpperLeg",
            "J_Bip_R_LowerLeg", "J_Bip_R_Foot", "J_Bip_R_ToeBase", "J_Bip_C_Spine", "J_Bip_C_UpperChest",
            "J_Bip_C_Neck", "J_Bip_C_Head", "J_Bip_L_Shoulder", "J_Bip_L_UpperArm", "J_Bip_L_LowerArm", "J_Bip_L_Hand",
            "J_Bip_R_Shoulder", "J_Bip_R_UpperArm", "J_Bip_R_LowerArm", "J_Bip_R_Hand" },
        "VRoid" };
}

// Unity's Mecanim humanoid bone names, which VRM uses for its humanoid bones too (metres).
Case mecanim()
{
    SkeletonBuilder b;
    b.add("Hips", "", { 0, 0.95, 0 });
    b.add("Spine", "Hips", { 0, 0.06, 0 });
    b.add("Chest", "Spine", { 0, 0.1, 0 });
    b.add("UpperChest", "Chest", { 0, 0.1, 0 });
    b.add("Neck", "UpperChest", { 0, 0.12, 0 });
    b.add("Head", "Neck", { 0, 0.08, 0 });
    b.pair("%Shoulder", "UpperChest", { 0.02, 0.08, 0 });
    b.pair("%UpperArm", "%Shoulder", { 0.08, 0, 0 });
    b.pair("%LowerArm", "%UpperArm", { 0.22, 0, 0 });
    b.pair("%Hand", "%LowerArm", { 0.22, 0, 0 });
    b.pair("%UpperLeg", "Hips", { 0.08, -0.05, 0 });
    b.pair("%LowerLeg", "%UpperLeg", { 0, -0.4, 0 });
    b.pair("%Foot", "%LowerLeg", { 0, -0.4, 0 });
    b.pair("%Toes", "%Foot", { 0, -0.05, 0.1 });
    return { b.skeleton(),
        { "Hips", "LeftUpperLeg", "LeftLowerLeg", "LeftFoot", "LeftToes", "RightUpperLeg", "RightLowerLeg", "RightFoot",
            "RightToes", "Spine", "UpperChest", "Neck", "Head", "LeftShoulder", "LeftUpperArm", "LeftLowerArm",
            "LeftHand", "RightShoulder", "RightUpperArm", "RightLowerArm", "RightHand" },
        "Mecanim" };
}

// Reallusion iClone / Character Creator 3-4 (cm): CC_Base_ prefix, _L_/_R_ in the middle, Hip above
// Pelvis, Waist and Spine01-02, NeckTwist01-02 for the neck, twist bones beside the limbs.
Case iclone()
{
    SkeletonBuilder b;
    b.add("CC_Base_BoneRoot", "", { 0, 0, 0 });
    b.add("CC_Base_Hip", "CC_Base_BoneRoot", { 0, 100, 0 });
    b.add("CC_Base_Pelvis", "CC_Base_Hip", { 0, -2, 0 });
    b.pair("CC_Base_^_Thigh", "CC_Base_Pelvis", { 9, -5, 0 });
    b.pair("CC_Base_^_ThighTwist01", "CC_Base_^_Thigh", { 0, -20, 0 });
    b.pair("CC_Base_^_Calf", "CC_Base_^_Thigh", { 0, -42, 0 });
    b.pair("CC_Base_^_CalfTwist01", "CC_Base_^_Calf", { 0, -20, 0 });
    b.pair("CC_Base_^_Foot", "CC_Base_^_Calf", { 0, -40, 0 });
    b.pair("CC_Base_^_ToeBase", "CC_Base_^_Foot", { 0, -6, 12 });
    b.add("CC_Base_Waist", "CC_Base_Hip", { 0, 5, 0 });
    b.add("CC_Base_Spine01", "CC_Base_Waist", { 0, 10, 0 });
    b.add("CC_Base_Spine02", "CC_Base_Spine01", { 0, 12, 0 });
    b.add("CC_Base_NeckTwist01", "CC_Base_Spine02", { 0, 20, 0 });
    b.add("CC_Base_NeckTwist02", "CC_Base_NeckTwist01", { 0, 4, 0 });
    b.add("CC_Base_Head", "CC_Base_NeckTwist02", { 0, 6, 0 });
    b.pair("CC_Base_^_Clavicle", "CC_Base_Spine02", { 3, 16, 0 });
    b.pair("CC_Base_^_Upperarm", "CC_Base_^_Clavicle", armOffset(14, 30));
    b.pair("CC_Base_^_UpperarmTwist01", "CC_Base_^_Upperarm", armOffset(7, 30));
    b.pair("CC_Base_^_Forearm", "CC_Base_^_Upperarm", armOffset(28, 30));
    b.pair("CC_Base_^_Hand", "CC_Base_^_Forearm", armOffset(26, 30));
    return { b.skeleton(),
        { "CC_Base_Hip", "CC_Base_L_Thigh", "CC_Base_L_Calf", "CC_Base_L_Foot", "CC_Base_L_ToeBase", "CC_Base_R_Thigh",
            "CC_Base_R_Calf", "CC_Base_R_Foot", "CC_Base_R_ToeBase", "CC_Base_Waist", "CC_Base_Spine02",
            "CC_Base_NeckTwist01", "CC_Base_Head", "CC_Base_L_Clavicle", "CC_Base_L_Upperarm", "CC_Base_L_Forearm",
            "CC_Base_L_Hand", "CC_Base_R_Clavicle", "CC_Base_R_Upperarm", "CC_Base_R_Forearm", "CC_Base_R_Hand" },
        "iClone" };
}

Case makeCase(const QString& name)
{
    if (name == "CMU")
        return cmu();
    if (name == "Mixamo mixamorig:")
        return mixamo("mixamorig:");
    if (name == "Mixamo mixamorig1:")
        return mixamo("mixamorig1:");
    if (name == "Mixamo without prefix")
        return mixamo("");
    if (name == "Bandai-Namco")
        return bandai();
    if (name == "100STYLE")
        return style100();
    if (name == "Rokoko")
        return rokoko();
    if (name == "LAFAN1")
        return lafan1();
    if (name == "Unreal")
        return unreal();
    if (name == "Rigify")
        return rigify();
    if (name == "Rigify DEF- bones") {
        Case c = rigify();
        for (Joint& j : c.skeleton.joints)
            if (!j.isEndSite)
                j.name = "DEF-" + j.name;
        for (std::string& e : c.expected)
            e = "DEF-" + e;
        return c;
    }
    if (name == "3ds Max Biped")
        return biped();
    if (name == "SMPL")
        return smpl(false);
    if (name == "SMPL-X names")
        return smpl(true);
    if (name == "joint0..N, T-pose with fingers")
        return renamed(mixamo(""));
    if (name == "joint0..N, A-pose with twist and ik bones")
        return renamed(unreal());
    if (name == "joint0..N, SMPL proportions")
        return renamed(smpl(false));
    if (name == "joint0..N, mirrored")
        return mirrored(renamed(mixamo("")));
    if (name == "joint0..N, facing +X")
        return turned(renamed(mixamo("")));
    if (name == "joint0..N, A-pose mirrored and facing +X")
        return turned(mirrored(renamed(unreal())));
    if (name == "CMU-21")
        return cmu21();
    if (name == "DAZ Genesis 8")
        return dazGenesis8();
    if (name == "MakeHuman")
        return makeHuman();
    if (name == "VRoid")
        return vroid();
    if (name == "Mecanim")
        return mecanim();
    if (name == "iClone")
        return iclone();
    if (name == "Mixamo with unnamed hands") {
        // The names leave the hands open; the geometry agrees with every slot they found, so it is used.
        Case c = mixamo("");
        for (Joint& j : c.skeleton.joints)
            if (j.name == "LeftHand" || j.name == "RightHand")
                j.name = j.name == "LeftHand" ? "boneA" : "boneB";
        c.expected[std::size_t(BodySlot::LeftHand)] = "boneA";
        c.expected[std::size_t(BodySlot::RightHand)] = "boneB";
        c.scheme = "geometry";
        return c;
    }
    qFatal("no case %s", qPrintable(name));
}

// Every slot whose joint is not the expected one, "Slot: got 'a', expected 'b'".
QString mismatches(const JointMap& map, const Skeleton& sk, const Expected& expected)
{
    QString out;
    for (int s = 0; s < kBodySlotCount; ++s) {
        const int j = map.joints[std::size_t(s)];
        const std::string got = j >= 0 ? sk.joints[std::size_t(j)].name : std::string("(none)");
        if (got != expected[std::size_t(s)])
            out += QString("%1: got '%2', expected '%3'; ")
                       .arg(QString::fromStdString(std::string(toString(BodySlot(s)))), QString::fromStdString(got),
                           QString::fromStdString(expected[std::size_t(s)]));
    }
    return out;
}

QString text(const ms::Error& e)
{
    return QString::fromStdString(ms::toDisplayString(e));
}

// A map file for cmuSkeleton() with `slotsBody` as the "slots" members (one per line from line 6).
std::string mapFile(const std::string& slotsBody)
{
    return "{\n  \"format\": \"motionstyle-joint-map\",\n  \"version\": 1,\n  \"scheme\": \"file\",\n  \"slots\": {\n"
        + slotsBody + "  }\n}\n";
}

// The CMU map as "slots" lines, with `replace` swapping some slot values.
std::string cmuSlots(const std::vector<std::pair<std::string, std::string>>& replace = {})
{
    const Expected e = cmu().expected;
    std::string out;
    for (int s = 0; s < kBodySlotCount; ++s) {
        std::string slot(toString(BodySlot(s)));
        std::string value = "\"" + e[std::size_t(s)] + "\"";
        for (const auto& [k, v] : replace)
            if (k == slot)
                value = v;
        out += "    \"" + slot + "\": " + value + (s + 1 < kBodySlotCount ? ",\n" : "\n");
    }
    return out;
}

} // namespace

class TestJointMap : public QObject
{
    Q_OBJECT
private slots:
    void slotNames();
    void detectsEveryScheme_data();
    void detectsEveryScheme();
    void realCmuFileMapsEverySlot();
    void humanoidSampleFilesAreMapped_data();
    void humanoidSampleFilesAreMapped();
    void nonHumanFbxIsRefusedNamingTheSlots_data();
    void nonHumanFbxIsRefusedNamingTheSlots();
    void missingHandsAreNamed();
    void jsonRoundTrip();
    void jsonErrors_data();
    void jsonErrors();
    void checkCatchesAJointUsedTwice();
};

void TestJointMap::slotNames()
{
    QCOMPARE(QString::fromStdString(std::string(toString(BodySlot::LeftUpperArm))), QString("LeftUpperArm"));
    QVERIFY(bodySlotFromName("RightToes") == BodySlot::RightToes);
    QVERIFY(!bodySlotFromName("Pelvis"));
    QVERIFY(mirrorSlot(BodySlot::LeftHand) == BodySlot::RightHand);
    QVERIFY(mirrorSlot(BodySlot::RightUpperLeg) == BodySlot::LeftUpperLeg);
    QVERIFY(mirrorSlot(BodySlot::Neck) == BodySlot::Neck);
    QVERIFY(nextSlot(BodySlot::LeftUpperLeg) == BodySlot::LeftLowerLeg);
    QVERIFY(nextSlot(BodySlot::LeftShoulder) == BodySlot::LeftUpperArm);
    QVERIFY(!nextSlot(BodySlot::Head));
    QVERIFY(isRequired(BodySlot::Hips) && isRequired(BodySlot::LeftHand));
    QVERIFY(!isRequired(BodySlot::Chest) && !isRequired(BodySlot::LeftShoulder) && !isRequired(BodySlot::RightToes));
}

void TestJointMap::detectsEveryScheme_data()
{
    QTest::addColumn<QString>("name");
    for (const char* name : { "CMU", "Mixamo mixamorig:", "Mixamo mixamorig1:", "Mixamo without prefix", "Bandai-Namco",
             "100STYLE", "Rokoko", "LAFAN1", "Unreal", "Rigify", "Rigify DEF- bones", "3ds Max Biped", "SMPL",
             "SMPL-X names", "joint0..N, T-pose with fingers", "joint0..N, A-pose with twist and ik bones",
             "joint0..N, SMPL proportions", "joint0..N, mirrored", "joint0..N, facing +X",
             "joint0..N, A-pose mirrored and facing +X", "CMU-21", "Mixamo with unnamed hands", "DAZ Genesis 8",
             "MakeHuman", "VRoid", "Mecanim", "iClone" })
        QTest::newRow(name) << QString(name);
}

void TestJointMap::detectsEveryScheme()
{
    QFETCH(QString, name);
    const Case c = makeCase(name);
    QVERIFY2(c.skeleton.validate().empty(), c.skeleton.validate().c_str());
    Result<JointMap> map = detectJointMap(c.skeleton);
    QVERIFY2(map.ok(), map.ok() ? "" : qPrintable(text(map.error())));
    const QString wrong = mismatches(*map, c.skeleton, c.expected);
    QVERIFY2(wrong.isEmpty(), qPrintable(wrong));
    QCOMPARE(QString::fromStdString(map->scheme), QString::fromStdString(c.scheme));
    QCOMPARE(map->mappedCount(),
        int(std::count_if(c.expected.begin(), c.expected.end(), [](const std::string& e) { return e != "(none)"; })));
    QCOMPARE(QString::fromStdString(checkJointMap(*map, c.skeleton)), QString());
}

void TestJointMap::realCmuFileMapsEverySlot()
{
    const std::filesystem::path file = ms::test::assimpModels() / "BVH" / "01_01.bvh";
    if (!std::filesystem::exists(file))
        QSKIP("assimp-testmodels is not installed");
    Result<Clip> clip = readClip(file);
    QVERIFY2(clip.ok(), clip.ok() ? "" : qPrintable(text(clip.error())));
    Result<JointMap> map = detectJointMap(clip->skeleton);
    QVERIFY2(map.ok(), map.ok() ? "" : qPrintable(text(map.error())));
    QCOMPARE(map->mappedCount(), kBodySlotCount);
    QCOMPARE(QString::fromStdString(map->scheme), QString("CMU"));
    // The file is the cgspeed conversion: the same names as cmuSkeleton().
    const QString wrong = mismatches(*map, clip->skeleton, cmu().expected);
    QVERIFY2(wrong.isEmpty(), qPrintable(wrong));
}

void TestJointMap::humanoidSampleFilesAreMapped_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<QStringList>("expected"); // slot=joint pairs that must hold
    // BCN_Epileptic.X: B_ prefix, _Left/_Right suffixes, Hip for the thigh, Ankle for the foot, no head
    // joint (the face hangs off B_Neck), and a pelvis named with "_L" that is no side.
    QTest::newRow("BCN_Epileptic.X") << "X/BCN_Epileptic.X"
                                     << QStringList { "Hips=B_Root_Pelvis_L", "LeftUpperLeg=B_Hip_Left",
                                            "LeftLowerLeg=B_Knee_Left", "LeftFoot=B_Ankle_Left", "LeftToes=B_Toe_Left",
                                            "Spine=B_Spine1", "Chest=B_Spine4", "Head=B_Neck",
                                            "LeftShoulder=B_Clavicle_Left", "LeftUpperArm=B_UpperArm_Left",
                                            "RightLowerArm=B_ForeArm_Right", "RightHand=B_Hand_Right" };
    // MotionCaptureROM.ase: a 3ds Max Biped with German names (Becken, Wirbelsaeule, Hals, Kopf,
    // Schluesselbein, Oberarm, Unterarm, Oberschenkel, Unterschenkel, Fuss, Zeh), whose thighs hang off
    // the first spine bone (grep *NODE_PARENT): that bone is where legs and spine part, the hips.
    QTest::newRow("MotionCaptureROM.ase")
        << "ASE/MotionCaptureROM.ase"
        << QStringList { "Hips=Bip01 Wirbels_ule", "Spine=Bip01 Wirbels_ule1", "Neck=Bip01 Hals", "Head=Bip01 Kopf",
               "LeftUpperLeg=Bip01 L Oberschenkel", "LeftLowerLeg=Bip01 L Unterschenkel", "LeftFoot=Bip01 L Fu_",
               "LeftToes=Bip01 L Zeh0", "RightShoulder=Bip01 R Schl_sselbein", "RightUpperArm=Bip01 R Oberarm",
               "RightLowerArm=Bip01 R Unterarm", "RightHand=Bip01 R Hand" };
}

void TestJointMap::humanoidSampleFilesAreMapped()
{
    QFETCH(QString, file);
    QFETCH(QStringList, expected);
    const std::filesystem::path path = ms::test::assimpModels() / file.toStdString();
    if (!std::filesystem::exists(path))
        QSKIP("assimp-testmodels is not installed");
    Result<Clip> clip = readClip(path);
    QVERIFY2(clip.ok(), clip.ok() ? "" : qPrintable(text(clip.error())));
    Result<JointMap> map = detectJointMap(clip->skeleton);
    QVERIFY2(map.ok(), map.ok() ? "" : qPrintable(text(map.error())));
    for (const QString& pair : expected) {
        const QStringList parts = pair.split('=');
        const std::optional<BodySlot> slot = bodySlotFromName(parts[0].toStdString());
        QVERIFY(slot);
        const int j = (*map)[*slot];
        QVERIFY2(j >= 0, qPrintable(parts[0] + " is not mapped"));
        QCOMPARE(QString::fromStdString(clip->skeleton.joints[std::size_t(j)].name), parts[1]);
    }
    QCOMPARE(QString::fromStdString(checkJointMap(*map, clip->skeleton)), QString());
}

void TestJointMap::nonHumanFbxIsRefusedNamingTheSlots_data()
{
    QTest::addColumn<QString>("file");
    QTest::newRow("animation_with_skeleton") << "animation_with_skeleton.fbx";
    QTest::newRow("huesitos") << "huesitos.fbx";
}

void TestJointMap::nonHumanFbxIsRefusedNamingTheSlots()
{
    QFETCH(QString, file);
    const std::filesystem::path path = ms::test::assimpModels() / "FBX" / file.toStdString();
    if (!std::filesystem::exists(path))
        QSKIP("assimp-testmodels is not installed");
    Result<Clip> clip = readClip(path);
    QVERIFY2(clip.ok(), clip.ok() ? "" : qPrintable(text(clip.error())));
    Result<JointMap> map = detectJointMap(clip->skeleton);
    QVERIFY2(!map.ok(), "a chain of bones mapped onto a human body");
    QVERIFY(map.error().kind == ms::Error::Kind::Unsupported);
    const QString message = text(map.error());
    // Plain bone chains ("Bone", "Bone.001" ...): nothing says hips, legs or arms, so every required slot
    // is missing.
    QVERIFY2(message.contains("no joint for the body slots Hips, LeftUpperLeg, LeftLowerLeg, LeftFoot, "
                              "RightUpperLeg, RightLowerLeg, RightFoot, Spine, Head, LeftUpperArm, LeftLowerArm, "
                              "LeftHand, RightUpperArm, RightLowerArm, RightHand;"),
        qPrintable(message));
}

void TestJointMap::missingHandsAreNamed()
{
    const Skeleton sk = ms::test::cmuSkeleton(false);
    Result<JointMap> map = detectJointMap(sk);
    QVERIFY2(!map.ok(), "a skeleton without hands was mapped");
    const QString message = text(map.error());
    QVERIFY2(message.contains("no joint for the body slots LeftHand, RightHand;"), qPrintable(message));
    QVERIFY2(message.contains("joint map"), qPrintable(message)); // says how to fix it
}

void TestJointMap::jsonRoundTrip()
{
    for (const Case& c : { cmu(), biped(), rigify(), mixamo("mixamorig:") }) {
        Result<JointMap> map = detectJointMap(c.skeleton);
        QVERIFY(map.ok());
        const std::string json = jointMapToJson(*map, c.skeleton);
        Result<JointMap> back = jointMapFromJson(json, c.skeleton, "map.json");
        QVERIFY2(back.ok(), back.ok() ? "" : qPrintable(text(back.error())));
        QVERIFY(back->joints == map->joints);
        QCOMPARE(QString::fromStdString(back->scheme), QString("file"));
    }
    // A map with an absent optional slot writes null and reads it back as absent.
    const Case c = cmu();
    JointMap map = *detectJointMap(c.skeleton);
    map[BodySlot::LeftShoulder] = -1;
    map[BodySlot::Chest] = -1;
    const std::filesystem::path file = ms::test::outputDir("tst_joint_map") / "cmu.json";
    QVERIFY(saveJointMap(map, c.skeleton, file).ok());
    Result<JointMap> back = loadJointMap(file, c.skeleton);
    QVERIFY2(back.ok(), back.ok() ? "" : qPrintable(text(back.error())));
    QVERIFY(back->joints == map.joints);
    std::ifstream in(file);
    const std::string saved((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    QVERIFY(saved.find("\"LeftShoulder\": null") != std::string::npos);
    QVERIFY(saved.find("\"LeftHand\": \"LeftHand\"") != std::string::npos);
}

void TestJointMap::jsonErrors_data()
{
    QTest::addColumn<QString>("json");
    QTest::addColumn<int>("line"); // 0: the error names no line
    QTest::addColumn<QString>("message");

    // Slot lines start at line 6: Hips is on 6, LeftUpperLeg on 7 ... LeftHand (slot 16) on 22.
    std::string missingComma = mapFile(cmuSlots());
    missingComma.replace(missingComma.find("\"LeftToeBase\","), 14, "\"LeftToeBase\"");
    QTest::newRow("missing comma") << QString::fromStdString(missingComma) << 11
                                   << "map.json:11:5: expected ',' or '}'";
    std::string unclosed = mapFile(cmuSlots());
    unclosed.replace(unclosed.find("\"Head\",\n"), 8, "\"Head,\n");
    QTest::newRow("unclosed string") << QString::fromStdString(unclosed) << 18 << "a string is not closed on its line";
    std::string unknown = mapFile(cmuSlots());
    unknown.replace(unknown.find("\"LeftHand\":"), 11, "\"LeftHnd\":");
    QTest::newRow("unknown slot") << QString::fromStdString(unknown) << 22 << "unknown body slot 'LeftHnd'";
    QTest::newRow("joint the skeleton lacks")
        << QString::fromStdString(mapFile(cmuSlots({ { "RightFoot", "\"RightAnkle\"" } }))) << 13
        << "slot RightFoot: the skeleton has no joint 'RightAnkle'";
    QTest::newRow("not a name") << QString::fromStdString(mapFile(cmuSlots({ { "Neck", "3" } }))) << 17
                                << "slot Neck needs a joint name in quotes or null";
    QTest::newRow("hand above the forearm")
        << QString::fromStdString(
               mapFile(cmuSlots({ { "LeftLowerArm", "\"LeftHand\"" }, { "LeftHand", "\"LeftForeArm\"" } })))
        << 0
        << "the joint map does not fit the skeleton: slot LeftHand ('LeftForeArm') is not below LeftLowerArm "
           "('LeftHand')";
    QTest::newRow("required slot null") << QString::fromStdString(mapFile(cmuSlots({ { "RightHand", "null" } }))) << 0
                                        << "no joint for the body slots RightHand";
    QTest::newRow("leg on the spine") << QString::fromStdString(
        mapFile(cmuSlots({ { "Chest", "null" }, { "Neck", "null" }, { "LeftUpperLeg", "\"Spine\"" },
            { "LeftLowerLeg", "\"Spine1\"" }, { "LeftFoot", "\"Neck\"" }, { "LeftToes", "null" } })))
                                      << 0 << "slot LeftUpperLeg is below the spine";
    QTest::newRow("not a joint map") << "{\"slots\": {}}" << 1 << "expected a joint map";
}

void TestJointMap::jsonErrors()
{
    QFETCH(QString, json);
    QFETCH(int, line);
    QFETCH(QString, message);
    Result<JointMap> map = jointMapFromJson(json.toStdString(), ms::test::cmuSkeleton(), "map.json");
    QVERIFY2(!map.ok(), "a bad joint map was accepted");
    QCOMPARE(map.error().line, line);
    QCOMPARE(QString::fromStdString(map.error().file.string()), QString("map.json"));
    QVERIFY2(text(map.error()).contains(message), qPrintable(text(map.error())));
}

void TestJointMap::checkCatchesAJointUsedTwice()
{
    const Case c = cmu();
    JointMap map = *detectJointMap(c.skeleton);
    QCOMPARE(QString::fromStdString(checkJointMap(map, c.skeleton)), QString());
    map[BodySlot::LeftHand] = c.skeleton.find("RightHand");
    QCOMPARE(QString::fromStdString(checkJointMap(map, c.skeleton)),
        QString("joint 'RightHand' plays both LeftHand and RightHand"));
    // An end site cannot play a slot, nor a joint outside the skeleton.
    map = *detectJointMap(c.skeleton);
    for (int j = 0; j < c.skeleton.size(); ++j)
        if (c.skeleton.joints[std::size_t(j)].parent == c.skeleton.find("LeftToeBase"))
            map[BodySlot::LeftToes] = j; // its end site
    QVERIFY(c.skeleton.joints[std::size_t(map[BodySlot::LeftToes])].isEndSite);
    QCOMPARE(QString::fromStdString(checkJointMap(map, c.skeleton)),
        QString("slot LeftToes is an end site; it needs a joint"));
    map[BodySlot::LeftToes] = c.skeleton.size();
    QVERIFY(QString::fromStdString(checkJointMap(map, c.skeleton)).startsWith("slot LeftToes names joint"));
}

QTEST_APPLESS_MAIN(TestJointMap)
#include "tst_joint_map.moc"
