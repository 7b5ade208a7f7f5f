// Armature: the robot arm of the lecture (CPT205, hierarchical modelling).
//
//   M_base    = R_z(theta)
//   M_lower   = M_base  * T(0, 0, SHOULDER_HEIGHT) * R_y(phi)
//   M_upper   = M_lower * T(0, ELBOW_OFFSET, LOWER_ARM_LENGTH) * R_y(psi)
//   M_gripper = M_upper * T(0, 0, UPPER_ARM_LENGTH + FLANGE_HEIGHT - GRIPPER_INSET) * rotate([90, -90, 0])
//
// Each node module turns and places its own frame, draws its part, and hands
// the frame on to children(): robot_arm() is base() { lower_arm() { ... } }.
// The same chain, with the same names, is py/armature/models/robot_arm.py;
// the poses are poses/robot_arm.json (scad/robot_arm.json links to it).
// Parts that meet overlap by 0.5 to 1 mm, never just touch, so that their
// union is one solid in every pose. Front is +X. Z up, millimetres, degrees.

/* [Joints] */
// Base turn about the vertical axis (theta), degrees
theta = 0; // [-180:1:180]
// Shoulder: lower arm about its horizontal joint axis (phi), degrees
phi = 0; // [-90:1:90]
// Elbow: upper arm about its joint on the lower arm (psi), degrees
psi = 0; // [-150:1:150]

/* [Hidden] */
part = "all";
show_frames = false;

include <lib/armature.scad>

// Dimensions (mm).
BASE_RADIUS = 45;
BASE_PLATE_HEIGHT = 12;
TURRET_SIZE = [50, 40, 16];
SHOULDER_HEIGHT = 56;          // shoulder axis above the table
SHOULDER_HUB_RADIUS = 12;
SHOULDER_HUB_WIDTH = 23;       // reaches 0.5 mm into each cheek: parts overlap, never just touch
CHEEK_SIZE = [26, 6, 44];      // the two yoke cheeks that hold the shoulder
CHEEK_Y = 14;                  // cheek centre, either side of the shoulder
LOWER_ARM_LENGTH = 100;        // shoulder axis to elbow axis
LOWER_ARM_SECTION = [16, 18];
ELBOW_HUB_RADIUS = 10;
ELBOW_HUB_WIDTH = 20;          // 0.5 mm into the upper arm's hub
ELBOW_OFFSET = 14.5;           // the upper arm runs beside the lower arm, 0.5 mm clear of it, in +Y
ELBOW_PIN_RADIUS = 4;
UPPER_ARM_LENGTH = 80;         // elbow axis to the tool flange
UPPER_ARM_SECTION = [12, 10];
UPPER_HUB_RADIUS = 9;
FLANGE_RADIUS = 8;
FLANGE_HEIGHT = 6;
PALM_SIZE = [10, 36, 14];      // gripper frame: X forward (approach), Y opening
FINGER_SIZE = [28, 5, 10];
GRIP_OPENING = 16;
GRIPPER_INSET = 1;             // the palm sits 1 mm into the flange

// Material: the density of every part, kg/m^3 (PLA). It draws nothing: the
// masses and inertias of the URDF and the MJCF (armature urdf, armature mjcf)
// are volume x DENSITY. The Python twin's DENSITY must equal it (tests/test_urdf.py).
DENSITY = 1240;

// Colours: each symbol's colour, a CSS colour name (OpenSCAD's color() and
// build123d's Color know the same 147 names: py/armature/hierarchy/colors.py). node()
// tints the part with it (lib: symbol_colour()); the Python twin reads this
// table (armature.hierarchy.colors.table), so the exports carry the same colours. One
// ["symbol", "colour"] pair a line. A function, not a variable: the
// Customizer, and a preset the GUI saves, never see it.
function robot_arm_colours() = [
    ["base", "slategray"],
    ["lower_arm", "orange"],
    ["upper_arm", "gold"],
    ["gripper", "dimgray"],
];

// Module: robot_arm()
// Usage:
//   robot_arm(theta = 0, phi = 0, psi = 0);
// Description:
//   The whole arm: base, lower arm, upper arm and gripper, one inside the other.
// Arguments:
//   theta = base turn, degrees. Default: 0
//   phi = shoulder angle, degrees. Default: 0
//   psi = elbow angle, degrees. Default: 0
// Example:
//   robot_arm(30, 45, -60);
module robot_arm(theta = 0, phi = 0, psi = 0) {
    $colours = robot_arm_colours();
    base(theta) lower_arm(phi) upper_arm(psi) gripper();
}

// Module: base()
// Usage:
//   base(theta) lower_arm(...);
// Description:
//   Node "base": a turntable plate, a turret and the shoulder yoke, turned by
//   theta about Z. children() hang from the base's frame.
// Arguments:
//   theta = turn about the vertical axis, degrees.
module base(theta) {
    rotate([0, 0, theta]) {
        node("base") _base_shape();
        children();
    }
}

// Module: lower_arm()
// Usage:
//   lower_arm(phi) upper_arm(...);
// Description:
//   Node "lower_arm": placed on the base at the shoulder axis and turned by
//   phi about Y. children() hang from its frame.
// Arguments:
//   phi = shoulder angle, degrees; positive leans the arm forward (+X).
module lower_arm(phi) {
    translate([0, 0, SHOULDER_HEIGHT]) rotate([0, phi, 0]) {
        node("lower_arm") _lower_arm_shape();
        children();
    }
}

// Module: upper_arm()
// Usage:
//   upper_arm(psi) gripper();
// Description:
//   Node "upper_arm": placed at the elbow, beside the lower arm, and turned by
//   psi about Y. children() hang from its frame.
// Arguments:
//   psi = elbow angle, degrees; positive bends forward (+X).
module upper_arm(psi) {
    translate([0, ELBOW_OFFSET, LOWER_ARM_LENGTH]) rotate([0, psi, 0]) {
        node("upper_arm") _upper_arm_shape();
        children();
    }
}

// Module: gripper()
// Usage:
//   gripper();
// Description:
//   Node "gripper": a fixed tool on the upper arm's flange. Its own frame has
//   X forward and Y across the jaws, so it is mounted with a two-axis
//   rotate([90, -90, 0]) (R_y(-90) * R_x(90), OpenSCAD's order).
module gripper() {
    translate([0, 0, UPPER_ARM_LENGTH + FLANGE_HEIGHT - GRIPPER_INSET]) rotate([90, -90, 0]) {
        node("gripper") _gripper_shape();
        children();
    }
}

module _base_shape() {
    cylinder(h = BASE_PLATE_HEIGHT, r = BASE_RADIUS);
    translate([0, 0, BASE_PLATE_HEIGHT + TURRET_SIZE[2] / 2]) cube(TURRET_SIZE, center = true);
    for (side = [-1, 1]) {
        y = side * CHEEK_Y;
        translate([0, y, BASE_PLATE_HEIGHT + TURRET_SIZE[2] - 1]) slab(CHEEK_SIZE);
        translate([0, y, SHOULDER_HEIGHT]) hub(r = CHEEK_SIZE[0] / 2, w = CHEEK_SIZE[1]);
    }
}

module _lower_arm_shape() {
    hub(r = SHOULDER_HUB_RADIUS, w = SHOULDER_HUB_WIDTH);
    slab([LOWER_ARM_SECTION[0], LOWER_ARM_SECTION[1], LOWER_ARM_LENGTH]);
    translate([0, 0, LOWER_ARM_LENGTH]) hub(r = ELBOW_HUB_RADIUS, w = ELBOW_HUB_WIDTH);
    // The elbow pin runs through the upper arm's hub and shows on its far side.
    pin_w = ELBOW_OFFSET + UPPER_ARM_SECTION[1];
    translate([0, pin_w / 2, LOWER_ARM_LENGTH]) hub(r = ELBOW_PIN_RADIUS, w = pin_w);
}

module _upper_arm_shape() {
    hub(r = UPPER_HUB_RADIUS, w = UPPER_ARM_SECTION[1]);
    slab([UPPER_ARM_SECTION[0], UPPER_ARM_SECTION[1], UPPER_ARM_LENGTH]);
    translate([0, 0, UPPER_ARM_LENGTH]) cylinder(h = FLANGE_HEIGHT, r = FLANGE_RADIUS);
}

module _gripper_shape() {
    translate([0, -PALM_SIZE[1] / 2, -PALM_SIZE[2] / 2]) cube(PALM_SIZE);
    for (side = [-1, 1])
        translate([PALM_SIZE[0], side * (GRIP_OPENING + FINGER_SIZE[1]) / 2 - FINGER_SIZE[1] / 2, -FINGER_SIZE[2] / 2])
            cube(FINGER_SIZE);
}

robot_arm(theta, phi, psi);

// Function: view_box()
// Usage:
//   [low, high] = view_box();
// Description:
//   A box that holds the whole arm in every shipped pose (its reach
//   towards +X and +Y, straight up), which the GUI frames.
//   tests/test_view.py holds every part in the view it frames, every shipped pose.
function view_box() = [[-120, -50, 0], [180, 160, 280]];

// The GUI's view (lib: framing()): view_box(), the whole arm in every shipped pose,
// from front right, above, while the view is the GUI's default or the kit's
// own; undef on the command line and once you turn the view. After the
// file's first `{`: never a Customizer parameter, never in a saved preset.
_framing = framing();        // once, before $vpr changes what framing() sees
$vpr = _framing ? view_rotation() : undef;
$vpt = _framing ? (view_box()[0] + view_box()[1]) / 2 : undef;
$vpd = _framing ? view_distance(view_box()[0], view_box()[1]) : undef;
