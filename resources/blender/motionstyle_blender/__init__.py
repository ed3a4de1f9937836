# MotionStyle for Blender: restyle the active armature's action with `motionstyle stylize` and get
# the samples back as actions on copies of the armature, from the 3D view's sidebar (N) > MotionStyle.

bl_info = {
    "name": "MotionStyle",
    "description": "Restyle the active action (label, reference or prior) with the motionstyle command line",
    "author": "The MotionStyle developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D View > Sidebar > MotionStyle",
    "category": "Animation",
}

import json
import subprocess
import threading

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty, StringProperty

from . import fixes, stylize

_labels = {"program": None, "items": [], "thread": None}


def _ask_labels(program):
    try:
        done = subprocess.run([program, "styles", "--json"], capture_output=True, text=True, timeout=600)
        items = json.loads(done.stdout)["labels"] if done.returncode == 0 else []
    except (OSError, ValueError, KeyError, subprocess.TimeoutExpired):
        items = []
    if _labels["program"] == program:
        _labels["items"] = items


def style_labels(context):
    """The labels of `motionstyle styles`, asked once per program path in a thread of their own (the
    program loads a model first), so that drawing the sidebar never waits: [] until they are known."""
    try:
        program = stylize.executable(context)
    except stylize.JobError:
        return []
    if _labels["program"] != program:
        _labels.update(program=program, items=[])
        _labels["thread"] = threading.Thread(target=_ask_labels, args=(program,), daemon=True)
        _labels["thread"].start()
    return _labels["items"]


# Blender keeps only pointers to the strings of dynamic enum items: the lists are kept here.
_enum_items = {}


def _label_items(self, context):
    items = [(l, l, "the supervised model's '%s' style" % l) for l in style_labels(context)]
    _enum_items["label"] = items or [("", "(asking motionstyle for its labels)", "")]
    return _enum_items["label"]


def _reference_actions(self, context):
    items = [(a.name, a.name, "") for a in bpy.data.actions]
    _enum_items["action"] = items or [("", "(no actions)", "")]
    return _enum_items["action"]


class MotionStylePreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    executable: StringProperty(
        name="motionstyle program", subtype="FILE_PATH",
        description="The motionstyle command line (empty: the one on PATH)")

    def draw(self, context):
        self.layout.prop(self, "executable")


class MotionStyleSettings(bpy.types.PropertyGroup):
    source: EnumProperty(name="Style", items=[
        ("LABEL", "Label", "A style label of the supervised model"),
        ("FILE", "File", "The style of a reference clip file"),
        ("ACTION", "Action", "The style of another action in this file"),
        ("PRIOR", "Prior", "Random styles from the unsupervised model's prior"),
    ])
    label: EnumProperty(name="Label", items=_label_items)
    reference_file: StringProperty(name="Reference", subtype="FILE_PATH")
    reference_action: EnumProperty(name="Reference", items=_reference_actions)
    samples: IntProperty(name="Samples", default=2, min=1, max=64)
    seed: IntProperty(name="Seed", default=1, min=0)
    strength: FloatProperty(name="Strength", default=1.0, min=0.0, max=1.0)
    cleanup: BoolProperty(name="Foot Clean-up", default=True)


class MOTIONSTYLE_PT_sidebar(bpy.types.Panel):
    bl_label = "MotionStyle"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "MotionStyle"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.motionstyle
        obj = context.object
        action = stylize.action_of(obj) if obj and obj.type == "ARMATURE" else None
        box = layout.box()
        if action:
            first, last = (int(round(f)) for f in action.frame_range)
            box.label(text=action.name, icon="ACTION")
            box.label(text="%s, frames %d-%d" % (obj.name, first, last))
        else:
            box.label(text="Select an armature with an action", icon="INFO")
        layout.prop(settings, "source", expand=True)
        if settings.source == "LABEL":
            layout.prop(settings, "label")
        elif settings.source == "FILE":
            layout.prop(settings, "reference_file")
        elif settings.source == "ACTION":
            layout.prop(settings, "reference_action")
        column = layout.column(align=True)
        column.prop(settings, "samples")
        column.prop(settings, "seed")
        column.prop(settings, "strength", slider=True)
        layout.prop(settings, "cleanup")
        row = layout.row()
        row.scale_y = 1.5
        row.enabled = action is not None
        op = row.operator(stylize.MOTIONSTYLE_OT_stylize.bl_idname, icon="PLAY")
        op.label = settings.label if settings.source == "LABEL" else ""
        op.reference = {"FILE": settings.reference_file, "ACTION": settings.reference_action}.get(settings.source, "")
        op.prior = settings.source == "PRIOR"
        op.samples, op.seed, op.strength, op.cleanup = settings.samples, settings.seed, settings.strength, settings.cleanup


_classes = (MotionStylePreferences, MotionStyleSettings, stylize.MOTIONSTYLE_OT_stylize, MOTIONSTYLE_PT_sidebar)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.motionstyle = PointerProperty(type=MotionStyleSettings)
    # Blender's own File > Import > BVH / glTF work too while the add-on is on.
    fixes.fix_bvh_import()
    fixes.fix_gltf_import()


def unregister():
    for job in list(stylize.running_jobs):
        job.cancel()
    fixes.undo_bvh_import_fix()
    del bpy.types.Scene.motionstyle
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
