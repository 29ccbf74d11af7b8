"""Blender's Graph Editor Decimate (error mode) on a BVH file, for keyfit's quality benchmark.

Run with Blender's own Python (tested with Debian 12's Blender 3.4.1):

    blender -b --factory-startup --python bench/blender_decimate.py -- IN.bvh ERROR OUT.json

ERROR is the tolerance in keyfit's units: degrees for rotation channels and the file's length
units for translation channels (design.md's 'Figures to beat' hold translations to the same
number). The script

 1. imports IN.bvh with the BVH importer's default settings (Euler rotations in the file's own
    order, rotate_mode='NATIVE'; scale 1, so locations stay in file units), except that the
    scene's frame rate is set from the file (update_scene_fps) and no frame-rate scaling is
    applied (use_fps_scale=False), so file frame f is Blender frame f + 1 and every sample
    stays a keyframe of its own;
 2. saves every F-curve's samples, then runs bpy.ops.graph.decimate(mode='ERROR') in a Graph
    Editor context: once on the rotation F-curves with remove_error_margin = radians(ERROR)
    (Blender stores Euler angles in radians) and once on the location F-curves with
    remove_error_margin = ERROR (file units, since the import scale is 1);
 3. writes OUT.json:
      "fcurves": per F-curve its data path, array index, bone, kind, number of keyframes after
        decimation, and the max and RMS of |decimated - original| over the original frames
        (fcurve.evaluate at each frame), in degrees for rotations and file units for
        locations. These are Blender's own channels: the importer expresses each joint's
        rotation and location in the bone's rest frame (R_bone = B^-1 R_file B with B the
        bone's rest orientation), so they are not the file's channels one to one;
      "channels": the decimated curves mapped back into the file's channels at every frame
        (R_file = B R_bone B^-1 as Euler angles in the file's order, in degrees, the Euler
        solution nearest the file's own; location_file = B location_bone + rest offset), so
        that keyfit_quality measures Blender's result with the same error code as every other
        method ("joint" and "channel" name the file's channel, e.g. Hips / Xrotation);
      "roundtrip": the same mapping applied to the undecimated curves, compared with the
        file's values: a check of the mapping, expected near float precision (F-curves store
        float32);
      timings, the Blender version and the margins used.

Debian's Blender 3.4 BVH importer opens files with mode 'rU', which Python 3.11 no longer
accepts; the script maps 'rU' to 'r' in builtins.open for its own run instead of changing any
system file.
"""

import builtins
import json
import math
import os
import sys
import time

import bpy
from bpy_extras.io_utils import axis_conversion
from mathutils import Euler, Matrix, Vector

_builtin_open = builtins.open


def _open_without_universal_newlines(file, mode="r", *args, **kwargs):
    # 'U' was removed in Python 3.11; text mode already reads every line-end form.
    if isinstance(mode, str) and "U" in mode:
        mode = mode.replace("U", "") or "r"
    return _builtin_open(file, mode, *args, **kwargs)


builtins.open = _open_without_universal_newlines

from io_anim_bvh import import_bvh  # noqa: E402  (after the patch, for read_bvh below)

AXES = "XYZ"


def parse_arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) != 3:
        sys.stderr.write("usage: blender -b --factory-startup --python blender_decimate.py -- "
                         "IN.bvh ERROR OUT.json\n")
        sys.exit(2)
    return argv[0], float(argv[1]), argv[2]


def graph_editor_override():
    """A context override with a Graph Editor area: the decimate operator polls for one."""
    window = bpy.context.window_manager.windows[0]
    screen = window.screen
    area = max(screen.areas, key=lambda a: a.width * a.height)
    area.type = "GRAPH_EDITOR"
    space = area.spaces.active
    # Show every animated channel, not only those of selected bones.
    space.dopesheet.show_only_selected = False
    space.dopesheet.show_hidden = True
    region = next(r for r in area.regions if r.type == "WINDOW")
    return {"window": window, "screen": screen, "area": area, "region": region}


def kind_of(fcurve):
    return "rotation" if fcurve.data_path.endswith("rotation_euler") else "translation"


def bone_of(fcurve):
    # 'pose.bones["Hips"].location' -> 'Hips'
    path = fcurve.data_path
    return path[path.index('["') + 2:path.index('"]')]


def decimate(override, fcurves, select, margin):
    for fcurve in fcurves:
        chosen = select(fcurve)
        fcurve.select = chosen
        fcurve.hide = not chosen
        for point in fcurve.keyframe_points:
            point.select_control_point = chosen
            point.select_left_handle = chosen
            point.select_right_handle = chosen
    with bpy.context.temp_override(**override):
        bpy.ops.graph.decimate(mode="ERROR", remove_error_margin=margin)
    for fcurve in fcurves:
        fcurve.hide = False


def main():
    in_path, error, out_path = parse_arguments()
    started = time.perf_counter()
    frame_start = 1
    result = bpy.ops.import_anim.bvh(
        filepath=in_path,
        rotate_mode="NATIVE",
        global_scale=1.0,
        frame_start=frame_start,
        use_fps_scale=False,
        update_scene_fps=True,
        update_scene_duration=True,
    )
    if result != {"FINISHED"}:
        raise RuntimeError("BVH import failed: %s" % result)
    armature = bpy.context.view_layer.objects.active
    action = armature.animation_data.action
    fcurves = list(action.fcurves)
    imported = time.perf_counter()

    # The file's own values and rest offsets, read by the importer's parser (radians, units).
    nodes, _, _ = import_bvh.read_bvh(bpy.context, in_path, rotate_mode="NATIVE",
                                      global_scale=1.0)
    frames = len(next(iter(nodes.values())).anim_data) - 1  # anim_data[0] is a rest pose

    original = {}
    for fcurve in fcurves:
        original[(fcurve.data_path, fcurve.array_index)] = [
            fcurve.evaluate(frame_start + f) for f in range(frames)]

    override = graph_editor_override()
    decimate(override, fcurves, lambda c: kind_of(c) == "rotation", math.radians(error))
    decimate(override, fcurves, lambda c: kind_of(c) == "translation", error)
    decimated_at = time.perf_counter()

    report = []
    decimated = {}
    for fcurve in fcurves:
        key = (fcurve.data_path, fcurve.array_index)
        values = [fcurve.evaluate(frame_start + f) for f in range(frames)]
        decimated[key] = values
        scale = math.degrees(1.0) if kind_of(fcurve) == "rotation" else 1.0
        differences = [scale * abs(a - b) for a, b in zip(values, original[key])]
        report.append({
            "data_path": fcurve.data_path,
            "index": fcurve.array_index,
            "bone": bone_of(fcurve),
            "kind": kind_of(fcurve),
            "keyframes": len(fcurve.keyframe_points),
            "max_error": max(differences) if differences else 0.0,
            "rms_error": math.sqrt(sum(d * d for d in differences) / len(differences))
            if differences else 0.0,
        })

    # Back into the file's channels. The importer computed, per frame,
    #   R_bone = B^-1 R_file B              (B: the bone's rest orientation, before the
    #   loc_bone = B^-1 (loc_file - rest)    axis conversion it applies to the object)
    # so R_file = B R_bone B^-1 and loc_file = B loc_bone + rest. matrix_local holds the rest
    # orientation after the axis conversion G, hence B = G^-1 matrix_local.
    conversion = axis_conversion(from_forward="-Z", from_up="Y").to_4x4()
    conversion_inverse = conversion.inverted()

    def to_file(curves, bone_name, node, frame):
        pose_bone = armature.pose.bones[bone_name]
        rest = (conversion_inverse @ armature.data.bones[bone_name].matrix_local).to_3x3()
        rest_inverse = rest.inverted()
        file_values = node.anim_data[frame + 1]
        out = {}
        location_path = 'pose.bones["%s"].location' % bone_name
        if (location_path, 0) in curves:
            local = Vector([curves[(location_path, i)][frame] for i in range(3)])
            location = rest @ local + node.rest_head_local
            for i in range(3):
                out[AXES[i] + "position"] = location[i]
        rotation_path = 'pose.bones["%s"].rotation_euler' % bone_name
        if (rotation_path, 0) in curves:
            local = Euler([curves[(rotation_path, i)][frame] for i in range(3)],
                          pose_bone.rotation_mode)
            matrix = rest @ local.to_matrix() @ rest_inverse
            order = node.rot_order_str[::-1]  # as the importer builds the file's rotation
            nearest = Euler(file_values[3:], order)
            angles = matrix.to_euler(order, nearest)
            for i in range(3):
                out[AXES[i] + "rotation"] = math.degrees(angles[i])
        return out

    bone_names = {pb.name for pb in armature.pose.bones}
    channels = []
    roundtrip = {"rotation": 0.0, "translation": 0.0}
    for name, node in nodes.items():
        if name not in bone_names:
            continue
        series = {}
        for frame in range(frames):
            fitted = to_file(decimated, name, node, frame)
            check = to_file(original, name, node, frame)
            for channel, value in fitted.items():
                series.setdefault(channel, []).append(value)
                axis = AXES.index(channel[0])
                if channel.endswith("rotation"):
                    truth = math.degrees(node.anim_data[frame + 1][3 + axis])
                    d = abs((check[channel] - truth + 180.0) % 360.0 - 180.0)
                    roundtrip["rotation"] = max(roundtrip["rotation"], d)
                else:
                    truth = node.anim_data[frame + 1][axis]
                    roundtrip["translation"] = max(roundtrip["translation"],
                                                   abs(check[channel] - truth))
        for channel, values in series.items():
            channels.append({"joint": name, "channel": channel, "values": values})

    finished = time.perf_counter()
    out = {
        "tool": "blender graph.decimate ERROR",
        "blender": bpy.app.version_string,
        "file": os.path.basename(in_path),
        "frames": frames,
        "error": error,
        "margins": {"rotation_radians": math.radians(error), "translation_units": error},
        "seconds": {"import": imported - started, "decimate": decimated_at - imported,
                    "total": finished - started},
        "roundtrip": roundtrip,
        "keyframes": sum(r["keyframes"] for r in report),
        "fcurves": report,
        "channels": channels,
    }
    with _builtin_open(out_path + ".part", "w") as stream:
        json.dump(out, stream)
    os.replace(out_path + ".part", out_path)
    print("blender_decimate: %s at %g: %d keyframes on %d F-curves of %d frames, decimate %.1f s,"
          " roundtrip %.2g deg / %.2g units" % (
              out["file"], error, out["keyframes"], len(report), frames,
              out["seconds"]["decimate"], roundtrip["rotation"], roundtrip["translation"]))


try:
    main()
except Exception:  # report and exit non-zero: Blender would otherwise exit 0
    import traceback
    traceback.print_exc()
    sys.exit(1)
