# Imports motion files into Blender with the repairs Debian 12's Blender 3.4 needs (BVH's 'rU' open
# mode, glTF's numpy.bool), without installing the add-on:
#
#   blender --python import_motionstyle.py -- CLIP... [--save FILE.blend]
#   blender -b --python-exit-code 1 --python import_motionstyle.py -- walk_label-elderly_s1.bvh --save walk.blend
#
# CLIP: .bvh (one armature, the scene set to the file's frame rate and length; Blender's axes,
# Y up in the file -> Z up), .gltf, .glb, .fbx, each with Blender's own importer and its defaults.
# --save writes the scene to a .blend file afterwards. A file that cannot be imported is an error
# naming it; with --python-exit-code Blender then exits with that code.
#
# The repairs live in the add-on's module motionstyle_blender.fixes: this script loads it from
# motionstyle_blender.zip beside it (the installed layout) or from the motionstyle_blender folder
# beside it (the source tree).

import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
packed = os.path.join(here, "motionstyle_blender.zip")
sys.path.insert(0, packed if os.path.isfile(packed) else here)

import bpy  # noqa: E402

from motionstyle_blender import fixes  # noqa: E402


def main(argv):
    args = argv[argv.index("--") + 1:] if "--" in argv else []
    save = None
    if "--save" in args:
        at = args.index("--save")
        if at + 1 >= len(args):
            raise SystemExit("import_motionstyle.py: --save needs a .blend file")
        save = args[at + 1]
        del args[at:at + 2]
    if not args:
        raise SystemExit("usage: blender --python import_motionstyle.py -- CLIP... [--save FILE.blend]")
    for path in args:
        fixes.import_motion_file(os.path.abspath(path))
        print("import_motionstyle.py: imported %s" % path)
    if save:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(save))


try:
    main(sys.argv)
except fixes.ImportFailed as e:
    print("import_motionstyle.py: error: %s" % e, file=sys.stderr)
    raise SystemExit(1)
