// LibFile: animation.scad
//   Keyframed animation driven by OpenSCAD's $t: the interpolation of the
//   kit's py/armature/hierarchy/animation.py, written out in OpenSCAD (the same
//   formulas, in the same order, so both give the same numbers). The files in
//   scad/animations/ (written by `make animations`) `use` it: each sets a
//   model's joints from $t, and View > Animate in the GUI plays them.
// Usage:
//   use <../lib/animation.scad>
//   theta = armature_animate([[0, 0, "smooth"], [1, 55, "smooth"], [1.6, 0, "linear"]], $t * 1.6);

// Function: armature_ease()
// Usage:
//   e = armature_ease(easing, u);
// Description:
//   The eased fraction of a segment: `u` for "linear", smoothstep
//   `u * u * (3 - 2 * u)` for "smooth" (starts and stops at rest).
// Arguments:
//   easing = "linear" or "smooth".
//   u = the fraction of the segment's time gone, 0 to 1.
function armature_ease(easing, u) = easing == "smooth" ? u * u * (3 - 2 * u) : u;

// Function: armature_blend()
// Usage:
//   v = armature_blend(a, b, e);
// Description:
//   `a + (b - a) * e`, exactly `a` at e <= 0 and `b` at e >= 1, and held
//   between a and b, so a joint between two in-range values stays in range.
// Arguments:
//   a = the value at the segment's start.
//   b = the value at its end.
//   e = the eased fraction (armature_ease()).
function armature_blend(a, b, e) =
    e <= 0 ? a : e >= 1 ? b : min(max(a + (b - a) * e, min(a, b)), max(a, b));

// Function: armature_animate()
// Usage:
//   v = armature_animate(keys, time);
// Description:
//   The value at `time` of one parameter keyframed by `keys`: before the
//   first keyframe its value, after the last the last's; in between, eased
//   from the keyframe at or before `time` to the next one by the easing of
//   the earlier keyframe.
// Arguments:
//   keys = [[time, value, easing], ...], times increasing (seconds).
//   time = seconds from the start ($t * duration).
function armature_animate(keys, time) =
    let(n = len(keys))
    time <= keys[0][0] ? keys[0][1]
    : time >= keys[n - 1][0] ? keys[n - 1][1]
    : let(i = _armature_segment(keys, time, 0),
          u = (time - keys[i][0]) / (keys[i + 1][0] - keys[i][0]))
      armature_blend(keys[i][1], keys[i + 1][1], armature_ease(keys[i][2], u));

// The last index i (at most len(keys) - 2) whose time is at or before `time`.
function _armature_segment(keys, time, i) =
    i + 2 < len(keys) && keys[i + 1][0] <= time ? _armature_segment(keys, time, i + 1) : i;
