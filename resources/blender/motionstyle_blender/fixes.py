# The two repairs Debian 12's Blender 3.4 needs to import motion files, each applied only when the
# running Blender is broken that way, and the imports that use them (the add-on and the plain
# `blender --python import_motionstyle.py` script share them).
#
# - BVH: Blender 3.4's importer opens files with mode 'rU', which Python 3.11 refuses
#   ("ValueError: invalid mode: 'rU'"). Its module gets an open() that drops the U.
# - glTF: Blender 3.4's importer uses numpy.bool, which NumPy 1.24 removed ("module 'numpy' has no
#   attribute 'bool'"); it meant the builtin bool.

import builtins
import os

import bpy


def _python_refuses_mode_ru():
    try:
        with builtins.open(os.devnull, "rU"):
            return False
    except ValueError:
        return True


def _open_without_u(file, mode="r", *args, **kwargs):
    return builtins.open(file, mode.replace("U", ""), *args, **kwargs)


def fix_bvh_import():
    """Makes bpy.ops.import_anim.bvh work where its 'rU' mode fails; True when a repair was applied."""
    import io_anim_bvh.import_bvh as importer

    if getattr(importer, "open", None) is _open_without_u:
        return True
    if not _python_refuses_mode_ru():
        return False
    importer.open = _open_without_u
    return True


def undo_bvh_import_fix():
    try:
        import io_anim_bvh.import_bvh as importer
    except ImportError:
        return
    if getattr(importer, "open", None) is _open_without_u:
        del importer.open


def fix_gltf_import():
    """Gives NumPy back its bool alias where the glTF importer needs it; True when it was missing."""
    import numpy

    if "bool" in numpy.__dict__:
        return False
    numpy.bool = bool
    return True


class ImportFailed(Exception):
    pass


def _run(importer, path, **options):
    if not os.path.isfile(path):
        raise ImportFailed("%s: no such file" % path)
    try:
        result = importer(filepath=path, **options)
    except RuntimeError as e:  # what bpy.ops raises for an importer's error or exception
        raise ImportFailed("%s: %s" % (path, str(e).strip()))
    if "FINISHED" not in result:
        raise ImportFailed("%s: Blender's importer returned %s" % (path, ", ".join(sorted(result))))


def import_bvh(path, frame_start=1, identity_axes=False, quaternions=False):
    """Imports a BVH file as an armature (the new active object) at the file's frame rate.

    Blender's own axis conversion (BVH Y up -> Blender Z up) unless identity_axes, which keeps the
    file's coordinates as the armature's (what the add-on needs when it converts axes itself).
    """
    fix_bvh_import()
    axes = dict(axis_forward="Y", axis_up="Z") if identity_axes else {}
    _run(bpy.ops.import_anim.bvh, path, global_scale=1.0, frame_start=frame_start, use_fps_scale=False,
         update_scene_fps=True, update_scene_duration=True, rotate_mode="QUATERNION" if quaternions else "NATIVE",
         **axes)
    return bpy.context.view_layer.objects.active


def import_gltf(path):
    fix_gltf_import()
    _run(bpy.ops.import_scene.gltf, path)


def import_fbx(path):
    _run(bpy.ops.import_scene.fbx, path)


def import_motion_file(path):
    """Imports a BVH, glTF, GLB or FBX file with Blender's importer and the repairs it needs."""
    extension = os.path.splitext(path)[1].lower()
    if extension == ".bvh":
        import_bvh(path)
    elif extension in (".gltf", ".glb"):
        import_gltf(path)
    elif extension == ".fbx":
        import_fbx(path)
    else:
        raise ImportFailed("%s: not a BVH, glTF, GLB or FBX file" % path)
