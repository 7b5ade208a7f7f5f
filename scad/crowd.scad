// Armature: a crowd doing a stadium wave: the lecture's array of one symbol,
// the humanoid, each instance in its own pose.
//
//   M_figure<i>  = T(-row(i) * spacing, column(i) * spacing, 0)   (the instance transform)
//   column(i)    = i % COLUMNS, row(i) = floor(i / COLUMNS)        (row by row)
//   arms(i)      = WAVE_SWING * sin(clamp(phase - column(i) * WAVE_STEP, 0, 180))
//   figure i     = humanoid(left_shoulder = -arms(i), right_shoulder = -arms(i))
//
// count figures on a grid, COLUMNS to a row: row 0 stands along +Y, the rows
// behind it along -X; every figure faces +X, the field. The wave runs along
// the rows: a figure swings both arms forward and up (to WAVE_SWING, nearly
// overhead) and down again as the wave (phase, degrees) passes its column,
// WAVE_STEP degrees after the column before it; animating phase from 0 to
// 180 + (COLUMNS - 1) * WAVE_STEP sends it through the whole crowd. The
// humanoid is scad/humanoid.scad, included after the Scene parameters (its
// view lines read them); `scene = true` keeps it from drawing a figure of
// its own. Node names are prefixed per
// figure: figure0_torso, figure0_left_upper_arm, ... The Python twin is
// py/armature/models/crowd.py, the poses poses/crowd.json (scad/crowd.json
// links to it). Z up, millimetres, degrees.
/* [Scene] */
// Number of figures, COLUMNS to a row
count = 10; // [1:1:1000]
// Distance between neighbouring figures, in a row and from row to row, mm
spacing = 100; // [100:5:300]

// The Scene's parameters come before the include: the view below needs them
// where the included file assigns $vpt and $vpd.
include <humanoid.scad>

/* [Joints] */
// How far the wave has run, degrees: column c swings its arms as phase passes c * WAVE_STEP
phase = 90; // [0:5:960]

/* [Hidden] */
part = "all";
show_frames = false;
scene = true;                  // humanoid.scad: draw nothing of your own

include <lib/armature.scad>

COLUMNS = 40;                  // figures to a row
WAVE_STEP = 20;                // phase (degrees) from one column to the next
WAVE_SWING = 170;              // the arms' forward swing at the crest, degrees (180: straight up)

// Function: wave_swing()
// Usage:
//   swing = wave_swing(phase, column);
// Description:
//   The forward swing of a figure's arms, degrees, when the wave has run
//   `phase` degrees: a bump of WAVE_SWING * sin(), 0 until the wave reaches
//   the column, back to 0 once it has passed (180 degrees later).
// Arguments:
//   phase = how far the wave has run, degrees.
//   column = the figure's column, 0 first.
function wave_swing(phase, column) =
    WAVE_SWING * sin(min(max(phase - column * WAVE_STEP, 0), 180));

// Module: crowd()
// Usage:
//   crowd(count, spacing, phase);
// Description:
//   Node "crowd", the scene's frame (no geometry of its own), and count
//   figures on a grid: node "figure<i>" (symbol "figure", no geometry of
//   its own) is the i-th instance transform, row by row, and the humanoid
//   hangs from it with its node names prefixed "figure<i>_", both arms
//   swung forward by wave_swing(phase, column).
// Arguments:
//   count = number of figures (at least 1).
//   spacing = distance between neighbouring figures, mm.
//   phase = how far the wave has run, degrees.
// Example:
//   crowd(10, 100, phase = 90);
module crowd(count, spacing, phase) {
    node("crowd");
    for (i = [0 : count - 1]) {
        column = i % COLUMNS;
        row = floor(i / COLUMNS);
        swing = -wave_swing(phase, column);
        translate([-row * spacing, column * spacing, 0]) {
            node(str("figure", i), "figure");
            humanoid(left_shoulder = swing, right_shoulder = swing, prefix = str("figure", i, "_"));
        }
    }
}

crowd(count, spacing, phase);

// Function: view_box()
// Usage:
//   [low, high] = view_box();
// Description:
//   A box that holds the whole grid, count figures spacing apart, which
//   the GUI frames (humanoid.scad's view lines call it: a function defined
//   again replaces the included one).
//   tests/test_view.py holds every part in the view it frames, every shipped pose.
//   40 is COLUMNS, written out: humanoid.scad's view lines call this where
//   humanoid.scad stands, before this file's COLUMNS is assigned.
function view_box() = [[-(ceil(count / 40) - 1) * spacing - 60, -90, 0],
                        [65, (min(count, 40) - 1) * spacing + 90, 215]];
