# BVH files between an armature's own axes and the Y-up axes motionstyle reads.
#
# Blender's BVH exporter writes the armature's own space as it is: an armature imported from BVH has
# Blender's Z-up there (the importer bakes its axis conversion into the bones), a native Blender rig
# too. motionstyle takes a BVH as Y up. When the armature's up axis (the scene's Z seen from the
# armature) is one of its own axes, a signed axis permutation P (a rotation) maps it onto Y, and the
# file can be rewritten exactly: offsets and positions become P v, and a rotation channel about axis
# A becomes one about P A (an axis, maybe negated: the angle's sign follows) in the same place of
# the channel list, since R_{PA}(t) = P R_A(t) P^-1.

from mathutils import Matrix, Vector

AXES = "XYZ"


class AxesError(Exception):
    pass


def up_permutation(armature_object):
    """P (3x3, a signed permutation) taking the armature's space to one whose Y is the scene's up."""
    up = armature_object.matrix_world.to_3x3().inverted_safe() @ Vector((0.0, 0.0, 1.0))
    if up.length == 0.0:
        raise AxesError("the armature '%s' has a zero scale" % armature_object.name)
    up.normalize()
    axis = max(range(3), key=lambda i: abs(up[i]))
    if abs(up[axis]) < 0.999:
        raise AxesError(
            "the armature '%s' is tilted: the scene's up is none of its own axes (apply its rotation, "
            "Ctrl+A, or turn it upright)" % armature_object.name)
    sign = 1.0 if up[axis] > 0 else -1.0
    rows = {  # the rotation taking (sign * axis) to +Y
        (0, 1.0): ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
        (0, -1.0): ((0, 1, 0), (-1, 0, 0), (0, 0, 1)),
        (1, 1.0): ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
        (1, -1.0): ((1, 0, 0), (0, -1, 0), (0, 0, -1)),
        (2, 1.0): ((1, 0, 0), (0, 0, 1), (0, -1, 0)),
        (2, -1.0): ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
    }[(axis, sign)]
    return Matrix(rows)


def _format(value):
    text = "%.6f" % value
    return "0.000000" if text == "-0.000000" else text


def rewrite(source_path, target_path, permutation):
    """Writes the BVH file at source_path with its space mapped through the permutation."""
    p = [[int(round(permutation[r][c])) for c in range(3)] for r in range(3)]
    # axis index a -> (the axis index P takes it to, the sign)
    image = {}
    for a in range(3):
        column = [p[r][a] for r in range(3)]
        b = next(r for r in range(3) if column[r] != 0)
        image[a] = (b, column[b])

    def mapped(v):
        return [sum(p[r][c] * v[c] for c in range(3)) for r in range(3)]

    # Per channel of a motion line: ("rot", sign), or ("pos", component, the line indices of the
    # joint's X, Y and Z positions).
    plan = []
    out = []
    with open(source_path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines) and lines[i].split()[:1] != ["MOTION"]:
        line = lines[i]
        words = line.split()
        indent = line[: len(line) - len(line.lstrip())]
        if words[:1] == ["OFFSET"]:
            v = mapped([float(w) for w in words[1:4]])
            out.append(indent + "OFFSET " + " ".join(_format(x) for x in v))
        elif words[:1] == ["CHANNELS"]:
            names = words[2:]
            first = len(plan)
            positions = [n for n in names if n.endswith("position")]
            if positions and sorted(positions) != ["Xposition", "Yposition", "Zposition"]:
                raise AxesError("%s: a joint with only some position channels (%s)" % (source_path, " ".join(names)))
            xyz = tuple(first + names.index(a + "position") for a in AXES) if positions else None
            new_names = []
            for n in names:
                if n.endswith("position"):
                    new_names.append(n)
                    plan.append(("pos", AXES.index(n[0]), xyz))
                else:
                    b, sign = image[AXES.index(n[0])]
                    new_names.append(AXES[b] + "rotation")
                    plan.append(("rot", sign))
            out.append(indent + "CHANNELS %d %s" % (len(new_names), " ".join(new_names)))
        else:
            out.append(line)
        i += 1
    out.extend(lines[i : i + 3])  # MOTION, Frames:, Frame Time:
    for line in lines[i + 3 :]:
        words = line.split()
        if not words:
            continue
        if len(words) != len(plan):
            raise AxesError("%s: a frame of %d values for %d channels" % (source_path, len(words), len(plan)))
        values = [float(w) for w in words]
        row = []
        for step in plan:
            if step[0] == "rot":
                row.append(step[1] * values[len(row)])
            else:
                row.append(mapped([values[j] for j in step[2]])[step[1]])
        out.append(" ".join(_format(x) for x in row))
    with open(target_path, "w", encoding="utf-8", newline="\n") as f:
        f.write("\n".join(out) + "\n")
