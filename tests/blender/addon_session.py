# One headless Blender session with the MotionStyle add-on, for tst_blender_addon.
#
#   blender -b --factory-startup --python-exit-code 1 --python addon_session.py -- \
#       ADDON.zip MOTIONSTYLE CONTENT.bvh BROKEN_REFERENCE.bvh WORK_FOLDER OUT.json
#
# Installs and enables the zip (Preferences > Add-ons > Install, into BLENDER_USER_SCRIPTS), points
# the add-on at the MOTIONSTYLE program, imports CONTENT with Blender's own BVH importer and its
# defaults (which needs the add-on's repair on Debian 12), then:
#   1. the operator with a broken reference file: what it raised, the scene after;
#   2. a job started and cancelled while the command line runs: the child's end, the scene after;
#   3. the operator as a button invokes it, label='elderly', samples=2, seed=1, keeping its files in
#      WORK_FOLDER (in background mode it runs to its end before it returns): the new
#      armatures and actions, and every bone's world head position, evaluated by Blender, at some
#      frames of the range, for the content and each new armature.
# OUT.json gets all of it. Any failure of the script itself ends in an exception, so that
# --python-exit-code makes Blender exit 1.

import json
import os
import sys
import time

import addon_utils
import bpy


def scene_state():
    scene = bpy.context.scene
    return {
        "objects": sorted(o.name for o in bpy.data.objects),
        "armatures": sorted(a.name for a in bpy.data.armatures),
        "actions": sorted(a.name for a in bpy.data.actions),
        "frame": scene.frame_current,
        "range": [scene.frame_start, scene.frame_end],
        "fps": scene.render.fps / scene.render.fps_base,
    }


def positions(obj, frames):
    scene = bpy.context.scene
    out = {}
    for frame in frames:
        scene.frame_set(frame)
        out[str(frame)] = {b.name: list(obj.matrix_world @ b.head) for b in obj.pose.bones}
    return out


def main():
    zip_path, program, content, broken, work, out_path = sys.argv[sys.argv.index("--") + 1:]
    out = {}

    bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
    addon_utils.enable("motionstyle_blender", default_set=True, handle_error=None)
    import motionstyle_blender
    from motionstyle_blender import stylize
    out["module"] = motionstyle_blender.__file__
    bpy.context.preferences.addons["motionstyle_blender"].preferences.executable = program

    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    result = bpy.ops.import_anim.bvh(filepath=content, update_scene_fps=True, update_scene_duration=True)
    assert "FINISHED" in result, result
    original = bpy.context.object
    action = original.animation_data.action
    out["content"] = {"object": original.name, "action": action.name, "bones": len(original.data.bones),
                      "frame_range": list(action.frame_range), "matrix_world": [list(r) for r in original.matrix_world]}
    before = scene_state()
    out["before"] = before

    # 1. A broken reference file.
    try:
        bpy.ops.motionstyle.stylize(reference=broken, samples=2)
        out["broken"] = {"raised": None}
    except RuntimeError as e:
        out["broken"] = {"raised": str(e)}
    out["broken"]["after"] = scene_state()

    # 2. Cancelled while the command line runs (what Esc does in the interface).
    job = stylize.StylizeJob(original, label="elderly", samples=2, seed=1)
    job.start()
    time.sleep(0.5)
    running = job.running()
    pid = job.process.pid
    job.cancel()
    try:
        os.kill(pid, 0)
        alive = True
    except ProcessLookupError:
        alive = False
    out["cancel"] = {"was_running": running, "returncode": job.process.returncode, "alive": alive,
                     "folder_left": os.path.exists(job.folder), "after": scene_state()}

    # 3. Two elderly samples, started as the sidebar's button starts the operator (INVOKE_DEFAULT):
    # under blender -b it must run to its end before it returns.
    started = time.monotonic()
    result = bpy.ops.motionstyle.stylize("INVOKE_DEFAULT", label="elderly", samples=2, seed=1, work_folder=work)
    out["run"] = {"result": sorted(result), "seconds": time.monotonic() - started, "after": scene_state()}
    first, last = (int(round(f)) for f in action.frame_range)
    frames = sorted(set(list(range(first, last + 1, 16)) + [last]))
    out["frames"] = frames
    out["positions"] = {original.name: positions(original, frames)}
    out["new"] = []
    for obj in bpy.data.objects:
        if obj.name in before["objects"]:
            continue
        new_action = obj.animation_data.action if obj.animation_data else None
        entry = {"object": obj.name, "type": obj.type, "matrix_world": [list(r) for r in obj.matrix_world]}
        if obj.type == "ARMATURE":
            entry["bones"] = len(obj.data.bones)
            entry["action"] = new_action.name if new_action else None
            entry["frame_range"] = list(new_action.frame_range) if new_action else None
            out["positions"][obj.name] = positions(obj, frames)
        out["new"].append(entry)

    with open(out_path, "w") as f:
        json.dump(out, f)


main()
