# A result, imported as its own armature, moved onto a copy of the content's armature.
#
# The result's armature (Blender's BVH importer, identity axes, quaternions) has the content's joints
# at the same places, in the content's space mapped through P (bvh_axes), but bones of its own rest
# orientation. Per joint the motion relative to rest is the same in both, so a bone's basis
# (location and rotation relative to its rest) carries over by one constant rotation
# C = Qr^-1 P Qc (Qr, Qc: the two bones' rest orientations in their armature's space):
# basis_copy = C^-1 basis_result C. No frame needs evaluating.

import re

import bpy
from mathutils import Quaternion, Vector

_PATH = re.compile(r'^pose\.bones\["((?:[^"\\]|\\.)*)"\]\.(location|rotation_quaternion)$')
_LINEAR = 1  # Keyframe.interpolation 'LINEAR' as foreach_set takes it


def _curves_by_bone(action):
    bones = {}
    for curve in action.fcurves:
        match = _PATH.match(curve.data_path)
        if not match:
            continue
        name = match.group(1).replace('\\"', '"').replace("\\\\", "\\")
        count = len(curve.keyframe_points)
        co = [0.0] * (2 * count)
        curve.keyframe_points.foreach_get("co", co)
        bones.setdefault(name, {}).setdefault(match.group(2), {})[curve.array_index] = (co[0::2], co[1::2])
    return bones


def _new_curve(action, data_path, index, group, times, values):
    curve = action.fcurves.new(data_path=data_path, index=index, action_group=group)
    curve.keyframe_points.add(len(times))
    co = [0.0] * (2 * len(times))
    co[0::2] = times
    co[1::2] = values
    curve.keyframe_points.foreach_set("co", co)
    curve.keyframe_points.foreach_set("interpolation", [_LINEAR] * len(times))
    curve.update()


def copy_armature(original, name, offset):
    """A copy of the armature object (its own armature data, no animation) and of the meshes it deforms."""
    copy = original.copy()
    copy.data = original.data.copy()
    copy.name = name
    copy.data.name = name
    copy.animation_data_clear()
    copy.matrix_world = original.matrix_world.copy()
    copy.matrix_world.translation = original.matrix_world.translation + offset
    collections = original.users_collection or [bpy.context.scene.collection]
    for collection in collections:
        collection.objects.link(copy)
    for child in original.children:
        if child.type != "MESH":
            continue
        mesh = child.copy()
        mesh.parent = copy
        mesh.matrix_parent_inverse = child.matrix_parent_inverse.copy()
        for modifier in mesh.modifiers:
            if modifier.type == "ARMATURE" and modifier.object == original:
                modifier.object = copy
        for collection in child.users_collection or collections:
            collection.objects.link(mesh)
    return copy


def move_action(result, copy, permutation, action_name):
    """A new action on the copy holding the result armature's motion; returns it."""
    source = _curves_by_bone(result.animation_data.action)
    action = bpy.data.actions.new(action_name)
    p = permutation.to_3x3()
    for bone in copy.pose.bones:
        curves = source.get(bone.name)
        result_bone = result.data.bones.get(bone.name)
        if curves is None or result_bone is None:
            continue
        c = result_bone.matrix_local.to_3x3().inverted() @ p @ copy.data.bones[bone.name].matrix_local.to_3x3()
        c_inv = c.inverted()
        path = 'pose.bones["%s"].' % bpy.utils.escape_identifier(bone.name)
        locations = curves.get("location")
        if locations and len(locations) == 3:
            times = locations[0][0]
            vectors = [c_inv @ Vector(v) for v in zip(*(locations[k][1] for k in range(3)))]
            for k in range(3):
                _new_curve(action, path + "location", k, bone.name, times, [v[k] for v in vectors])
        rotations = curves.get("rotation_quaternion")
        if not rotations or len(rotations) != 4:
            continue
        times = rotations[0][0]
        quaternions = [(c_inv @ Quaternion(q).to_matrix() @ c).to_quaternion()
                       for q in zip(*(rotations[k][1] for k in range(4)))]
        if bone.rotation_mode == "AXIS_ANGLE":
            bone.rotation_mode = "QUATERNION"
        if bone.rotation_mode == "QUATERNION":
            previous = Quaternion()
            for q in quaternions:  # one hemisphere, so that keys interpolate the short way
                if q.dot(previous) < 0:
                    q.negate()
                previous = q
            for k in range(4):
                _new_curve(action, path + "rotation_quaternion", k, bone.name, times, [q[k] for q in quaternions])
        else:
            eulers, previous = [], None
            for q in quaternions:
                e = q.to_euler(bone.rotation_mode, previous) if previous else q.to_euler(bone.rotation_mode)
                eulers.append(e)
                previous = e
            for k in range(3):
                _new_curve(action, path + "rotation_euler", k, bone.name, times, [e[k] for e in eulers])
    copy.animation_data_create()
    copy.animation_data.action = action
    return action


def remove_armature(obj):
    """Removes an imported armature with its data and actions."""
    data = obj.data
    action = obj.animation_data.action if obj.animation_data else None
    bpy.data.objects.remove(obj)
    if data is not None and data.users == 0:
        bpy.data.armatures.remove(data)
    if action is not None and action.users == 0:
        bpy.data.actions.remove(action)
