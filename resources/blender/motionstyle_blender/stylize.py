# bpy.ops.motionstyle.stylize: the active armature's action through `motionstyle stylize`, the
# samples back as actions on copies of the armature beside it.
#
# The work is a StylizeJob: export (Blender's BVH exporter, then the axes motionstyle reads), the
# command line as a child process, import. The scene changes only in the last step, so a job that
# fails or is cancelled before it leaves the scene as it was. In the interface the operator polls
# the child on a timer (Blender stays responsive, Esc kills the child); from a script or in
# background mode (blender -b) it waits for it.

import json
import os
import shutil
import subprocess
import tempfile
import time
import types

import bpy
from bpy.props import BoolProperty, FloatProperty, IntProperty, StringProperty
from mathutils import Vector

from . import bvh_axes, fixes, transfer

ADDON = __package__


class JobError(Exception):
    pass


def executable(context=None):
    """The motionstyle program: the add-on's preference, else the one on PATH."""
    context = context or bpy.context
    addon = context.preferences.addons.get(ADDON)
    configured = addon.preferences.executable if addon else ""
    if configured:
        path = bpy.path.abspath(configured)
        if not os.access(path, os.X_OK):
            raise JobError("motionstyle program '%s' (the add-on's preferences) cannot be run" % path)
        return path
    found = shutil.which("motionstyle")
    if not found:
        raise JobError("motionstyle is not on PATH: install it, or set its path in the add-on's preferences")
    return found


def last_error(text):
    """The command line's error message (its last 'motionstyle: error:' line), else its last line."""
    lines = [l.strip() for l in text.splitlines() if l.strip()]
    for line in reversed(lines):
        if line.startswith("motionstyle: error: "):
            return line[len("motionstyle: error: "):]
    return lines[-1] if lines else "no message"


def action_of(obj):
    return obj.animation_data.action if obj and obj.animation_data else None


def export_bvh(armature, action, path, permutation):
    """Blender's BVH exporter on the armature playing the action over the action's frame range, in
    the axes motionstyle reads; restores the armature's own action and the scene's frame."""
    from io_anim_bvh import export_bvh as exporter

    scene = bpy.context.scene
    first, last = (int(round(f)) for f in action.frame_range)
    if last - first + 1 < 2:
        raise JobError("the action '%s' has a single frame" % action.name)
    had = action_of(armature)
    if armature.animation_data is None:
        armature.animation_data_create()
    armature.animation_data.action = action
    raw = path + ".armature-axes.bvh"
    try:
        exporter.write_armature(types.SimpleNamespace(object=armature, scene=scene), raw, frame_start=first,
                                frame_end=last, global_scale=1.0, rotate_mode="NATIVE", root_transform_only=False)
    finally:
        armature.animation_data.action = had
    bvh_axes.rewrite(raw, path, permutation)
    os.remove(raw)
    return first, last


def style_name(label, reference, prior):
    if prior:
        return "prior"
    if label:
        return label
    if reference in bpy.data.actions:
        return reference
    return os.path.splitext(os.path.basename(reference))[0]


def armature_for(action, preferred):
    """An armature that can play the action: the preferred one when its bones cover the action's."""
    bones = {g.name for g in action.groups}
    candidates = [preferred] + [o for o in bpy.context.scene.objects if o.type == "ARMATURE" and o != preferred]
    for obj in candidates:
        if action_of(obj) == action:
            return obj
    for obj in candidates:
        if bones and bones <= set(obj.data.bones.keys()):
            return obj
    raise JobError("no armature in the scene has the bones of the action '%s'" % action.name)


def motion_extent(armature, first, last):
    """World box of the armature's bones over some frames of the range, and the rest height."""
    scene = bpy.context.scene
    current = scene.frame_current
    low, high = Vector((1e30,) * 3), Vector((-1e30,) * 3)
    step = max(1, (last - first) // 24)
    for frame in list(range(first, last + 1, step)) + [last]:
        scene.frame_set(frame)
        for bone in armature.pose.bones:
            for p in (armature.matrix_world @ bone.head, armature.matrix_world @ bone.tail):
                low = Vector(map(min, low, p))
                high = Vector(map(max, high, p))
    scene.frame_set(current)
    rest = [armature.matrix_world @ b.head_local for b in armature.data.bones]
    height = max(p.z for p in rest) - min(p.z for p in rest) if rest else 1.0
    return low, high, height


# The jobs whose command line runs, so that disabling the add-on (or a test) can reach them.
running_jobs = set()


class StylizeJob:
    """One stylization: start() exports and starts the command line, poll() says whether it still
    runs, finish() brings the samples in, cancel() stops it. Only finish() changes the scene."""

    def __init__(self, armature, label="", reference="", prior=False, samples=2, seed=1, strength=1.0,
                 cleanup=True, work_folder=""):
        self.armature = armature
        self.label, self.reference, self.prior = label, reference, prior
        self.samples, self.seed, self.strength, self.cleanup = samples, seed, strength, cleanup
        self.keep = bool(work_folder)
        self.folder = bpy.path.abspath(work_folder) if work_folder else tempfile.mkdtemp(prefix="motionstyle-")
        self.process = None
        self.started = 0.0
        self.new_objects = []

    def start(self):
        armature = self.armature
        if armature is None or armature.type != "ARMATURE":
            raise JobError("select an armature: the active object is not one")
        action = action_of(armature)
        if action is None:
            raise JobError("the armature '%s' has no action to stylize" % armature.name)
        sources = [bool(self.label), bool(self.reference), bool(self.prior)]
        if sum(sources) != 1:
            raise JobError("choose one style source: a label, a reference or the prior")
        try:
            self.permutation = bvh_axes.up_permutation(armature)
        except bvh_axes.AxesError as e:
            raise JobError(str(e))
        program = executable()
        reference_file = bpy.path.abspath(self.reference) if self.reference else ""
        reference_action = None
        if self.reference and not os.path.isfile(reference_file):
            if self.reference not in bpy.data.actions:
                raise JobError("the reference '%s' is neither a file nor an action of this file" % self.reference)
            reference_action = bpy.data.actions[self.reference]
            player = armature_for(reference_action, armature)
        os.makedirs(self.folder, exist_ok=True)
        self.action = action
        self.content = os.path.join(self.folder, "content.bvh")
        self.first, self.last = export_bvh(armature, action, self.content, self.permutation)
        command = [program, "stylize", self.content]
        if self.label:
            command += ["--label", self.label]
        elif self.prior:
            command += ["--prior"]
        elif reference_action is None:
            command += ["--reference", reference_file]
        else:
            reference_file = os.path.join(self.folder, "reference.bvh")
            export_bvh(player, reference_action, reference_file, bvh_axes.up_permutation(player))
            command += ["--reference", reference_file]
        command += ["--samples", str(self.samples), "--seed", str(self.seed), "--strength", repr(self.strength),
                    "--format", "bvh", "--force", "--json", "-o", os.path.join(self.folder, "results")]
        if not self.cleanup:
            command.append("--no-cleanup")
        self.command = command
        self.stdout = open(os.path.join(self.folder, "stdout.txt"), "w+")
        self.stderr = open(os.path.join(self.folder, "stderr.txt"), "w+")
        try:
            self.process = subprocess.Popen(command, stdout=self.stdout, stderr=self.stderr,
                                            stdin=subprocess.DEVNULL)
        except OSError as e:
            raise JobError("cannot run %s: %s" % (command[0], e.strerror or e))
        self.started = time.monotonic()
        running_jobs.add(self)

    def running(self):
        return self.process is not None and self.process.poll() is None

    def elapsed(self):
        return time.monotonic() - self.started

    def wait(self):
        self.process.wait()

    def cancel(self):
        if self.running():
            self.process.kill()
            self.process.wait()
        self.close()

    def close(self):
        running_jobs.discard(self)
        for f in (getattr(self, "stdout", None), getattr(self, "stderr", None)):
            if f:
                f.close()
        if not self.keep:
            shutil.rmtree(self.folder, ignore_errors=True)

    def finish(self):
        """After the child ended: the new actions' names, or JobError with its message."""
        try:
            if self.process.returncode != 0:
                self.stderr.seek(0)
                raise JobError(last_error(self.stderr.read()))
            self.stdout.seek(0)
            try:
                files = json.loads(self.stdout.read())["files"]
            except (ValueError, KeyError) as e:
                raise JobError("motionstyle printed no list of files (%s)" % e)
            return self._bring_in(files)
        finally:
            self.close()

    def _bring_in(self, files):
        scene = bpy.context.scene
        low, high, height = motion_extent(self.armature, self.first, self.last)
        spacing = (high.x - low.x) + 0.5 * max(height, 1e-6)
        style = style_name(self.label, self.reference, self.prior)
        view_layer = bpy.context.view_layer
        active, selected = view_layer.objects.active, [o for o in scene.objects if o.select_get()]
        frame, fps, fps_base = scene.frame_current, scene.render.fps, scene.render.fps_base
        frame_start, frame_end = scene.frame_start, scene.frame_end
        names = []
        try:
            for i, path in enumerate(files):
                seed = self.seed + i
                name = "%s · %s · seed %d" % (self.action.name, style, seed)
                result = fixes.import_bvh(path, frame_start=self.first, identity_axes=True, quaternions=True)
                self.new_objects.append(result)
                copy = transfer.copy_armature(self.armature, name, Vector((spacing * (i + 1), 0.0, 0.0)))
                self.new_objects.append(copy)
                action = transfer.move_action(result, copy, self.permutation, name)
                transfer.remove_armature(result)
                self.new_objects.remove(result)
                names.append(action.name)
        except Exception:
            for obj in self.new_objects:
                if obj.name in bpy.data.objects:
                    bpy.data.objects.remove(obj)
            raise
        finally:
            # The importer sets the scene's rate and range from each file and selects what it made.
            scene.render.fps, scene.render.fps_base = fps, fps_base
            scene.frame_start, scene.frame_end = frame_start, frame_end
            for o in scene.objects:
                o.select_set(o in selected)
            view_layer.objects.active = active
            scene.frame_set(frame)
        return names


class MOTIONSTYLE_OT_stylize(bpy.types.Operator):
    """Restyle the active armature's action with motionstyle; each sample comes back as an action on
    a copy of the armature beside it"""

    bl_idname = "motionstyle.stylize"
    bl_label = "Stylize"
    bl_options = {"REGISTER", "UNDO"}

    label: StringProperty(name="Label", description="A style label of 'motionstyle styles' (e.g. elderly)")
    reference: StringProperty(name="Reference", description="A reference clip file, or the name of an action")
    prior: BoolProperty(name="Prior", description="Random styles from the unsupervised model's prior")
    samples: IntProperty(name="Samples", default=2, min=1, max=64)
    seed: IntProperty(name="Seed", default=1, min=0)
    strength: FloatProperty(name="Strength", default=1.0, min=0.0, max=1.0)
    cleanup: BoolProperty(name="Foot Clean-up", default=True, description="Lock planted feet (two-bone IK)")
    work_folder: StringProperty(
        name="Work Folder", subtype="DIR_PATH",
        description="Keep the exported clip and the results here (empty: a temporary folder, removed after)")

    @classmethod
    def poll(cls, context):
        return context.object is not None and context.object.type == "ARMATURE"

    def _job(self, context):
        return StylizeJob(context.object, self.label, self.reference, self.prior, self.samples, self.seed,
                          self.strength, self.cleanup, self.work_folder)

    def _start(self, context):
        self.job = self._job(context)
        try:
            self.job.start()
        except (JobError, fixes.ImportFailed, bvh_axes.AxesError, OSError) as e:
            self.job.cancel()
            self.report({"ERROR"}, "MotionStyle: %s" % e)
            return False
        return True

    def _finish(self):
        try:
            names = self.job.finish()
        except (JobError, fixes.ImportFailed, bvh_axes.AxesError, OSError, RuntimeError, ReferenceError) as e:
            self.report({"ERROR"}, "MotionStyle: %s" % e)
            return {"CANCELLED"}
        self.report({"INFO"}, "MotionStyle: %s" % ", ".join(names))
        return {"FINISHED"}

    def execute(self, context):
        if not self._start(context):
            return {"CANCELLED"}
        self.job.wait()
        return self._finish()

    def invoke(self, context, event):
        if bpy.app.background:
            return self.execute(context)
        if not self._start(context):
            return {"CANCELLED"}
        wm = context.window_manager
        self.timer = wm.event_timer_add(0.25, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 100)
        self._status(context)
        return {"RUNNING_MODAL"}

    def _status(self, context):
        text = "MotionStyle: stylizing '%s' (%d samples), %.0f s. Esc cancels" % (
            self.job.action.name, self.samples, self.job.elapsed())
        context.workspace.status_text_set(text)
        # No progress figure comes from the command line: the bar fills towards a minute.
        context.window_manager.progress_update(min(99, int(100 * self.job.elapsed() / (self.job.elapsed() + 20))))

    def _end_modal(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self.timer)
        wm.progress_end()
        context.workspace.status_text_set(None)

    def modal(self, context, event):
        if event.type == "ESC":
            self.job.cancel()
            self._end_modal(context)
            self.report({"WARNING"}, "MotionStyle: cancelled")
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        if self.job.running():
            self._status(context)
            return {"PASS_THROUGH"}
        self._end_modal(context)
        return self._finish()
