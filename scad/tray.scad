// Armature: a figure carrying a tray (the lecture's "several objects sitting on
// a tray that is being carried around").
//
//   M_tray   = M_right_lower_arm * T(0, 0, -(LOWER_ARM_LENGTH + HAND_CENTER)) * R_y(wrist)
//              * T(TRAY_REACH, 0, HAND_RADIUS - TRAY_SINK)
//   M_object = M_tray * T(x, y, TRAY_TOP - SINK)          (teapot, cup0, cup1, plate)
//
// The figure is scad/humanoid.scad's (included first, `scene = true`, so it
// draws nothing of its own), its nodes composed here with the tray hanging from
// the right forearm: with the upper arm swung about Y by right_shoulder and the
// forearm by -right_elbow, the tray is level when wrist = right_elbow -
// right_shoulder (and right_shoulder_raise = 0), which every shipped pose keeps.
// The objects are children of the tray, placed on its top: they go wherever
// it goes. The same tree is py/armature/models/tray.py; the poses are
// poses/tray.json (scad/tray.json links to it). Z up, millimetres, degrees.

include <humanoid.scad>

/* [Joints] */
// Torso: the whole figure about the vertical axis, degrees (+ turns left)
torso_turn = 0; // [-180:1:180]
// Head nod about the neck's Y axis, degrees (+ chin down, - look up)
head_nod = 0; // [-45:1:60]
// Head turn about the neck's vertical axis, degrees (+ looks left)
head_turn = 0; // [-80:1:80]
// Left shoulder swing about Y, degrees (- forward/up, + back)
left_shoulder = 0; // [-180:1:60]
// Left shoulder raise about X, degrees (+ sideways, away from the body)
left_shoulder_raise = 0; // [-20:1:170]
// Left elbow, degrees (+ bends the forearm forward)
left_elbow = 0; // [0:1:150]
// Right shoulder swing about Y, degrees (- forward/up, + back)
right_shoulder = 0; // [-180:1:60]
// Right shoulder raise about X, degrees (+ sideways, away from the body)
right_shoulder_raise = 0; // [-20:1:170]
// Right elbow, degrees (+ bends the forearm forward)
right_elbow = 90; // [0:1:150]
// Left hip swing about Y, degrees (- leg forward, + back)
left_hip = 0; // [-120:1:40]
// Left hip raise about X, degrees (+ spreads the leg sideways)
left_hip_raise = 0; // [-15:1:45]
// Left knee, degrees (+ bends the lower leg backwards)
left_knee = 0; // [0:1:150]
// Right hip swing about Y, degrees (- leg forward, + back)
right_hip = 0; // [-120:1:40]
// Right hip raise about X, degrees (+ spreads the leg sideways)
right_hip_raise = 0; // [-15:1:45]
// Right knee, degrees (+ bends the lower leg backwards)
right_knee = 0; // [0:1:150]
// Wrist: the tray about the forearm's Y axis, degrees (level at right_elbow - right_shoulder)
wrist = 90; // [-180:1:180]

/* [Hidden] */
part = "all";
show_frames = false;
scene = true;                  // humanoid.scad: draw nothing of your own

include <lib/armature.scad>

// Material: the density of every part, kg/m^3 (PLA), the figure's and the tray's
// (the URDF's and the MJCF's masses; the Python twin's DENSITY must equal it).
DENSITY = 1240;

// Dimensions (mm).
TRAY_RADIUS = 24;
TRAY_THICKNESS = 1.5;          // the tray's floor
TRAY_RIM = [3, 1.5];           // the rim's height and width
TRAY_REACH = 14;               // the tray's centre in front of the hand
TRAY_SINK = 0.5;               // the tray sits 0.5 mm into the hand ball: parts overlap, never just touch
SINK = 0.5;                    // each object sits 0.5 mm into the tray's floor
TEAPOT_SIZE = 6;
TEAPOT_AT = [7, -7];
CUP_RADIUS = 3.2;
CUP_WALL = 0.6;
CUP_HEIGHT = 5;
CUP_BOTTOM = 0.8;
CUPS_AT = [[-6, 11], [6, 12]];
PLATE_RADIUS = 6;
PLATE_HEIGHT = 0.8;
PLATE_AT = [-10, -7];

// Colours: the tray's own symbols' (the figure's are humanoid_colours()), a
// CSS colour name each, one ["symbol", "colour"] pair a line; node() tints the
// part with it and the Python twin reads it (armature.hierarchy.colors).
function tray_colours() = [
    ["tray", "slategray"],
    ["teapot", "gold"],
    ["cup", "royalblue"],
    ["plate", "bisque"],
];

// Module: tray_scene()
// Usage:
//   tray_scene();
// Description:
//   The figure (the humanoid's nodes, with the Customizer's joints) with the
//   tray in its right hand and the teapot, two cups and a plate on the tray.
module tray_scene() {
    $colours = concat(humanoid_colours(), tray_colours());
    torso(torso_turn) {
        head(head_nod, head_turn);
        left_upper_arm(left_shoulder, left_shoulder_raise) left_lower_arm(left_elbow);
        right_upper_arm(right_shoulder, right_shoulder_raise) right_lower_arm(right_elbow) tray(wrist) {
            on_tray(TEAPOT_AT) node("teapot") _teapot_shape();
            for (i = [0 : len(CUPS_AT) - 1]) on_tray(CUPS_AT[i]) node(str("cup", i), "cup") _cup_shape();
            on_tray(PLATE_AT) node("plate") _plate_shape();
        }
        left_upper_leg(left_hip, left_hip_raise) left_lower_leg(left_knee);
        right_upper_leg(right_hip, right_hip_raise) right_lower_leg(right_knee);
    }
}

// Module: tray()
// Usage:
//   tray(wrist) { objects }
// Description:
//   Node "tray": hangs from the right forearm at the hand, turned by wrist
//   about Y, its floor on top of the hand ball and its centre TRAY_REACH in
//   front of it. children() hang from the tray's frame (z = 0: the floor's underside).
// Arguments:
//   wrist = the tray's turn about the forearm's Y axis, degrees.
module tray(wrist) {
    translate([0, 0, -(LOWER_ARM_LENGTH + HAND_CENTER)]) rotate([0, wrist, 0])
        translate([TRAY_REACH, 0, HAND_RADIUS - TRAY_SINK]) {
            node("tray") _tray_shape();
            children();
        }
}

// Module: on_tray()
// Usage:
//   on_tray([x, y]) node(...) shape();
// Description:
//   Places its children on the tray's floor at (x, y), sunk SINK into it.
module on_tray(at) {
    translate([at[0], at[1], TRAY_THICKNESS - SINK]) children();
}

module _tray_shape() {
    cylinder(h = TRAY_THICKNESS, r = TRAY_RADIUS);
    tube(h = TRAY_RIM[0], r = TRAY_RADIUS, ir = TRAY_RADIUS - TRAY_RIM[1]);
}

module _teapot_shape() {
    teapot(size = TEAPOT_SIZE);
}

module _cup_shape() {
    tube(h = CUP_HEIGHT, r = CUP_RADIUS, ir = CUP_RADIUS - CUP_WALL);
    cylinder(h = CUP_BOTTOM, r = CUP_RADIUS - CUP_WALL + 0.5);
}

module _plate_shape() {
    cylinder(h = PLATE_HEIGHT, r = PLATE_RADIUS);
}

tray_scene();
