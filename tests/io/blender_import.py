# Imports files into Blender and reports what Blender made of them, for tst_blender_interop.
#
#   blender -b --factory-startup --python-exit-code 1 --python blender_import.py -- JOBS.json OUT.json
#
# JOBS.json: [{"file": "...", "frame": 12, "fps": 120}, ...]; each file is imported into an empty scene by
# its extension (.bvh, .fbx, .gltf/.glb) with the importer's defaults, except: BVH with
# axis_forward='Y', axis_up='Z' (no axis change) and the file's frame rate; glTF with the scene at the
# job's fps (the glTF importer turns seconds into frames at the scene's rate). OUT.json gets, per job:
# armatures, bones, the first armature's action frame range, the scene's fps, and the world position
# (Blender's, Z up) of every bone's head at Blender frame "frame". A job that fails records its error;
# the script then exits through an exception, so that --python-exit-code makes Blender exit 1.

import builtins
import json
import sys
import traceback

import bpy


def patch_bvh_open():
    # Blender 3.4's BVH importer opens files with mode 'rU', which Python 3.11 refuses
    # ("ValueError: invalid mode: 'rU'"): give its module an open() that drops the U.
    import io_anim_bvh.import_bvh as module

    def open_without_u(file, mode="r", *args, **kwargs):
        return builtins.open(file, mode.replace("U", ""), *args, **kwargs)

    module.open = open_without_u


def patch_numpy_bool():
    # Blender 3.4's glTF importer uses np.bool, which NumPy 1.24 (Debian 12) no longer has
    # ("AttributeError: module 'numpy' has no attribute 'bool'"): it meant the builtin.
    import numpy
    if "bool" not in numpy.__dict__:
        numpy.bool = bool


def empty_scene():
    for collection in (bpy.data.objects, bpy.data.armatures, bpy.data.meshes, bpy.data.actions,
                       bpy.data.materials, bpy.data.cameras, bpy.data.lights):
        for item in list(collection):
            collection.remove(item)


def import_file(path, fps):
    lower = path.lower()
    scene = bpy.context.scene
    if lower.endswith(".bvh"):
        patch_bvh_open()
        result = bpy.ops.import_anim.bvh(filepath=path, axis_forward="Y", axis_up="Z", global_scale=1.0,
                                         frame_start=1, use_fps_scale=False, update_scene_fps=True,
                                         update_scene_duration=True, rotate_mode="NATIVE")
    elif lower.endswith(".fbx"):
        result = bpy.ops.import_scene.fbx(filepath=path)
    elif lower.endswith(".gltf") or lower.endswith(".glb"):
        patch_numpy_bool()
        scene.render.fps = round(fps)
        scene.render.fps_base = round(fps) / fps
        result = bpy.ops.import_scene.gltf(filepath=path)
    else:
        raise RuntimeError("no importer for " + path)
    if "FINISHED" not in result:
        raise RuntimeError("the importer returned %s" % sorted(result))


def report(job):
    scene = bpy.context.scene
    armatures = [o for o in scene.objects if o.type == "ARMATURE"]
    out = {
        "file": job["file"],
        "armatures": len(armatures),
        "bones": sum(len(a.data.bones) for a in armatures),
        "fps": scene.render.fps / scene.render.fps_base,
        "positions": {},
    }
    if armatures:
        arma = armatures[0]
        action = arma.animation_data.action if arma.animation_data else None
        if action is None and arma.animation_data and arma.animation_data.nla_tracks:
            strips = [s for t in arma.animation_data.nla_tracks for s in t.strips]
            action = strips[0].action if strips else None
        if action is not None:
            arma.animation_data.action = action
            out["action"] = action.name
            out["frame_range"] = list(action.frame_range)
        scene.frame_set(int(job["frame"]))
        for a in armatures:
            for bone in a.pose.bones:
                out["positions"][bone.name] = list(a.matrix_world @ bone.head)
    return out


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    if len(argv) != 2:
        raise SystemExit("usage: blender ... --python blender_import.py -- JOBS.json OUT.json")
    with open(argv[0]) as f:
        jobs = json.load(f)
    results, failed = [], 0
    for job in jobs:
        empty_scene()
        try:
            import_file(job["file"], float(job.get("fps", 24)))
            results.append(report(job))
        except Exception as e:
            traceback.print_exc()
            results.append({"file": job["file"], "error": "%s: %s" % (type(e).__name__, e)})
            failed += 1
    with open(argv[1], "w") as f:
        json.dump(results, f, indent=1)
    if failed:
        raise RuntimeError("%d of %d imports failed" % (failed, len(jobs)))


main()
