# Blender with its window (under Xvfb) and the MotionStyle add-on, for tst_blender_addon_gui and for
# the README's screenshot.
#
#   blender --factory-startup --enable-event-simulate --python addon_gui_session.py -- \
#       ADDON.zip MOTIONSTYLE CONTENT.bvh OUT.json [SCREENSHOT.png]
#
# Installs the zip, imports CONTENT, then, from the window's event loop:
#   - starts the operator as the sidebar's Stylize button does (INVOKE_DEFAULT; label 'elderly', 16
#     samples, so that the command line runs long enough): it must return at once, with the command
#     line running and Blender's event loop going on (a timer ticks); a second later, a simulated Esc
#     key press over the 3D view: the child must be gone and the scene as it was. OUT.json gets
#     what was seen.
#   - with SCREENSHOT: runs the operator to its end instead, opens the sidebar on the MotionStyle
#     tab, frames the content and its two samples, and saves the window's picture.
# Blender quits by itself; a failure is written to OUT.json as "error".

import json
import os
import sys
import traceback

import addon_utils
import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
zip_path, program, content, out_path = argv[:4]
screenshot = argv[4] if len(argv) > 4 else None
out = {}


def scene_state():
    scene = bpy.context.scene
    return {"objects": sorted(o.name for o in bpy.data.objects), "actions": sorted(a.name for a in bpy.data.actions),
            "frame": scene.frame_current, "fps": scene.render.fps / scene.render.fps_base}


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return window, area, region


def finish():
    with open(out_path, "w") as f:
        json.dump(out, f)
    bpy.ops.wm.quit_blender()


def guarded(step):
    def run():
        try:
            return step()
        except Exception:
            out["error"] = traceback.format_exc()
            finish()
            return None
    return run


def setup():
    bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
    addon_utils.enable("motionstyle_blender", default_set=True, handle_error=None)
    bpy.context.preferences.addons["motionstyle_blender"].preferences.executable = program
    bpy.context.preferences.view.show_splash = False
    import motionstyle_blender
    motionstyle_blender.style_labels(bpy.context)  # starts asking for the labels
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    window, area, region = view3d()
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.import_anim.bvh(filepath=content, update_scene_fps=True, update_scene_duration=True)
    out["before"] = scene_state()


def start_and_escape():
    from motionstyle_blender import stylize
    window, area, region = view3d()
    with bpy.context.temp_override(window=window, area=area, region=region):
        # 16 samples, so that the command line still runs when the Esc key comes (seconds later on a
        # loaded machine).
        result = bpy.ops.motionstyle.stylize("INVOKE_DEFAULT", label="elderly", samples=16, seed=1)
    jobs = list(stylize.running_jobs)
    out["invoke"] = {"result": sorted(result), "jobs": len(jobs)}
    out["pid"] = jobs[0].process.pid if jobs else None
    out["ticks_at_invoke"] = out.get("ticks", 0)
    bpy.app.timers.register(guarded(press_escape), first_interval=1.0)
    return None


def press_escape():
    from motionstyle_blender import stylize
    # Esc once the event loop has gone round a few times with the operator waiting (on a loaded
    # machine the window's first redraws can take seconds), while the command line still runs.
    if out.get("ticks", 0) < 3 and any(j.running() for j in stylize.running_jobs):
        return 0.2
    out["running_before_escape"] = [j.running() for j in stylize.running_jobs]
    out["ticks_before_escape"] = out.get("ticks", 0)
    window, area, region = view3d()
    window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=region.x + region.width // 2,
                          y=region.y + region.height // 2)
    window.event_simulate(type="ESC", value="PRESS")
    window.event_simulate(type="ESC", value="RELEASE")
    bpy.app.timers.register(guarded(after_escape), first_interval=2.0)
    return None


def tick():
    out["ticks"] = out.get("ticks", 0) + 1  # the event loop runs while the operator waits
    return 0.1 if "after" not in out else None


def after_escape():
    from motionstyle_blender import stylize
    pid = out.get("pid")
    alive = False
    if pid:
        try:
            os.kill(pid, 0)
            alive = True
        except ProcessLookupError:
            pass
    out["after"] = scene_state()
    out["alive_after_escape"] = alive
    out["jobs_after_escape"] = len(stylize.running_jobs)
    finish()
    return None


def stylize_for_screenshot():
    window, area, region = view3d()
    window.event_simulate(type="ESC", value="PRESS")  # closes the splash screen
    window.event_simulate(type="ESC", value="RELEASE")
    with bpy.context.temp_override(window=window, area=area, region=region):
        result = bpy.ops.motionstyle.stylize("EXEC_DEFAULT", label="elderly", samples=2, seed=1)
    out["result"] = sorted(result)
    scene = bpy.context.scene
    # The label is a dynamic enum, which a timer cannot set by name: its stored index instead, once
    # the add-on's thread has the labels.
    import motionstyle_blender
    if motionstyle_blender._labels["thread"]:
        motionstyle_blender._labels["thread"].join()
    scene.motionstyle["label"] = motionstyle_blender.style_labels(bpy.context).index("elderly")
    scene.frame_set(1180)
    space = area.spaces.active
    space.show_region_ui = True
    space.shading.type = "SOLID"
    space.overlay.show_relationship_lines = False
    for obj in scene.objects:
        obj.select_set(obj.type == "ARMATURE")
        if obj.type == "ARMATURE":
            obj.data.display_type = "OCTAHEDRAL"
            obj.show_in_front = True
    # The content stays the active object, so that the sidebar shows its action.
    bpy.context.view_layer.objects.active = bpy.data.objects["01_01"]
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.view3d.view_axis(type="FRONT")
        bpy.ops.view3d.view_selected()
    bpy.app.timers.register(guarded(open_tab), first_interval=1.0)
    return None


def open_tab():
    # Ctrl+wheel over the sidebar steps through its tabs (Item, Tool, View, MotionStyle).
    window, area, region = view3d()
    sidebar = next(r for r in area.regions if r.type == "UI")
    window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=sidebar.x + sidebar.width // 2,
                          y=sidebar.y + sidebar.height // 2)
    for _ in range(3):
        window.event_simulate(type="WHEELDOWNMOUSE", value="PRESS", ctrl=True)
    # And a click on the tab itself, the fourth of the strip at the region's right edge (measured on
    # Blender 3.4's default theme at 1920x1080).
    x, y = sidebar.x + sidebar.width - 8, sidebar.y + sidebar.height - 178
    window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=x, y=y)
    window.event_simulate(type="LEFTMOUSE", value="PRESS", x=x, y=y)
    window.event_simulate(type="LEFTMOUSE", value="RELEASE", x=x, y=y)
    bpy.app.timers.register(guarded(take_screenshot), first_interval=2.0)
    return None


def take_screenshot():
    window, area, region = view3d()
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.screen.screenshot(filepath=screenshot)
    out["screenshot"] = screenshot
    finish()
    return None


def first():
    setup()
    if screenshot:
        stylize_for_screenshot()
    else:
        start_and_escape()
        bpy.app.timers.register(tick, first_interval=0.1)
    return None


bpy.app.timers.register(guarded(first), first_interval=1.0)
