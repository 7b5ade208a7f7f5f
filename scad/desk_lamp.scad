// Armature: a desk lamp, the example of docs/new-model.md (three joints, no animation).
//
//   M_base      = R_z(swivel)
//   M_lower_arm = M_base      * T(0, 0, POST_HEIGHT) * R_y(shoulder)
//   M_upper_arm = M_lower_arm * T(0, 0, ARM_LENGTH)  * R_y(elbow)
//   M_shade     = M_upper_arm * T(0, 0, ARM_LENGTH)  * R_y(SHADE_TILT)
//
// Both arms draw one symbol, "arm": two instances of one shape. The twin is
// py/armature/models/desk_lamp.py; the poses are poses/desk_lamp.json.

/* [Joints] */
// Base turn about the vertical axis, degrees
swivel = 0; // [-180:1:180]
// Lower arm about its hinge on the post, degrees
shoulder = 20; // [-60:1:60]
// Upper arm about its hinge on the lower arm, degrees
elbow = 60; // [0:1:150]

/* [Hidden] */
part = "all";
show_frames = false;

include <lib/armature.scad>

// Dimensions (mm).
BASE_RADIUS = 40;
BASE_HEIGHT = 8;
POST_RADIUS = 6;
POST_HEIGHT = 30;              // the shoulder's axis above the table
HINGE = [7, 14];               // the post's and the shade's hinge: radius, width
ARM_HUB = [6, 18];             // an arm's hub: thinner and wider than a hinge, so no two surfaces meet
ARM_SECTION = 8;
ARM_LENGTH = 110;              // hinge to hinge
SHADE_TILT = 120;              // the shade, fixed on the upper arm, looks down
SHADE_NECK = [5, 14];          // radius, length
SHADE_CONE = [8, 30, 34];      // top radius, rim radius, height

// Material: kg/m^3 (PLA), for the URDF's and the MJCF's masses; the twin's density is the same.
DENSITY = 1240;

// Colours: one ["symbol", "colour"] pair a line, CSS colour names.
function desk_lamp_colours() = [
    ["base", "dimgray"],
    ["arm", "steelblue"],
    ["shade", "gold"],
];

// Module: desk_lamp()
// Usage:
//   desk_lamp(swivel = 0, shoulder = 20, elbow = 60);
// Description:
//   The lamp: base, lower arm, upper arm and shade, one inside the other.
// Arguments:
//   swivel = base turn, degrees. Default: 0
//   shoulder = lower arm's angle, degrees. Default: 20
//   elbow = upper arm's angle, degrees. Default: 60
// Example:
//   desk_lamp(30, 10, 90);
module desk_lamp(swivel = 0, shoulder = 20, elbow = 60) {
    $colours = desk_lamp_colours();
    base(swivel) lower_arm(shoulder) upper_arm(elbow) shade();
}

// Module: base()
// Usage:
//   base(swivel) lower_arm(...);
// Description:
//   Node "base": a disc and a post, turned by swivel about Z.
module base(swivel) {
    rotate([0, 0, swivel]) {
        node("base") _base_shape();
        children();
    }
}

// Module: lower_arm()
// Usage:
//   lower_arm(shoulder) upper_arm(...);
// Description:
//   Node "lower_arm", symbol "arm": on the post's hinge, turned by shoulder about Y.
module lower_arm(shoulder) {
    translate([0, 0, POST_HEIGHT]) rotate([0, shoulder, 0]) {
        node("lower_arm", "arm") _arm_shape();
        children();
    }
}

// Module: upper_arm()
// Usage:
//   upper_arm(elbow) shade();
// Description:
//   Node "upper_arm", symbol "arm": at the lower arm's end, turned by elbow about Y.
module upper_arm(elbow) {
    translate([0, 0, ARM_LENGTH]) rotate([0, elbow, 0]) {
        node("upper_arm", "arm") _arm_shape();
        children();
    }
}

// Module: shade()
// Usage:
//   shade();
// Description:
//   Node "shade": fixed at the upper arm's end, tilted to look down.
module shade() {
    translate([0, 0, ARM_LENGTH]) rotate([0, SHADE_TILT, 0]) {
        node("shade") _shade_shape();
        children();
    }
}

module _base_shape() {
    cylinder(h = BASE_HEIGHT, r = BASE_RADIUS);
    cylinder(h = POST_HEIGHT, r = POST_RADIUS);
    translate([0, 0, POST_HEIGHT]) hub(r = HINGE[0], w = HINGE[1]);
}

module _arm_shape() {
    hub(r = ARM_HUB[0], w = ARM_HUB[1]);
    slab([ARM_SECTION, ARM_SECTION, ARM_LENGTH]);
}

module _shade_shape() {
    hub(r = HINGE[0], w = HINGE[1]);
    cylinder(h = SHADE_NECK[1], r = SHADE_NECK[0]);
    translate([0, 0, SHADE_NECK[1] - 1]) cylinder(h = SHADE_CONE[2], r1 = SHADE_CONE[0], r2 = SHADE_CONE[1]);
}

desk_lamp(swivel, shoulder, elbow);

// Function: view_box()
// Usage:
//   [low, high] = view_box();
// Description:
//   A box that holds the lamp in every shipped pose, which the GUI frames.
function view_box() = [[-80, -50, 0], [200, 50, 260]];

// The GUI's view (lib: framing()): view_box(), from front right, above, while the view is the
// GUI's default or the kit's own; undef on the command line and once you turn the view.
_framing = framing();        // once, before $vpr changes what framing() sees
$vpr = _framing ? view_rotation() : undef;
$vpt = _framing ? (view_box()[0] + view_box()[1]) / 2 : undef;
$vpd = _framing ? view_distance(view_box()[0], view_box()[1]) : undef;
