// Armature: the car of the lecture (CPT205, hierarchical modelling).
//
// A chassis and ONE wheel symbol placed four times: a DAG of four instance
// transforms over one geometry, as in the lecture's car.
//
//   M_chassis     = R_z(heading) * T(distance, 0, 0)
//   M_front_wheel = M_chassis * T(pos) * R_z(steer) * R_y(spin)
//   M_rear_wheel  = M_chassis * T(pos) * R_y(spin)
//   spin          = distance / WHEEL_RADIUS radians (rolls without slipping)
//
// Each node module places its own frame, draws its part, and hands the frame
// on to children(): car() is chassis() { front_left_wheel(); ... }. The same
// chain, with the same names, is py/armature/models/car.py; the poses are
// poses/car.json (scad/car.json links to it).
//
// A scene file may `include <car.scad>` after its own Scene parameters (the
// ones view_box() reads), then assign its joints (which override these,
// silently, as a main file may override an included one) and `scene = true;`:
// car.scad then draws nothing of its own, the scene places cars with
// car(..., prefix = "car0_") and defines its own view_box().
// scad/traffic.scad does so.
// Front is +X, left is +Y. Z up, millimetres, degrees.

/* [Joints] */
// Distance driven along the car's heading (+X forward), mm; spins every wheel
distance = 0; // [-1000:1:1000]
// Steering of the front wheels about their vertical axes, degrees; positive turns left (+Y)
steer = 0; // [-35:1:35]
// Heading: the whole car turned about Z at the world origin, degrees
heading = 0; // [-180:1:180]

/* [Hidden] */
part = "all";
show_frames = false;

include <lib/armature.scad>

// Dimensions (mm).
WHEEL_RADIUS = 20;             // tyre's outer radius: the rolling radius
TYRE_WIDTH = 14;
TYRE_INNER_RADIUS = 14;
RIM_RADIUS = 15;               // the rim overlaps the tyre's bead by 1 mm
RIM_INNER_RADIUS = 12;
RIM_WIDTH = 6;
HUB_RADIUS = 5;
HUB_WIDTH = 10;
SPOKE_COUNT = 5;
SPOKE_SIZE = [10, 4, 8];       // radial length, tangential width, thickness along the axle:
                               // thicker than the rim, so their outer corners stand free and
                               // show (to the vertex comparison too) how far the wheel turned
SPOKE_CENTRE = 8;              // spokes run from r = 3 (in the hub) to r = 13 (in the rim)
WHEELBASE = 130;               // front axle to rear axle
TRACK = 106;                   // wheel centre to wheel centre, across
BODY_SIZE = [200, 70, 26];
BODY_BOTTOM = 12;              // ground clearance of the body
CABIN_SIZE = [96, 62, 25];     // sits 1 mm into the body
CABIN_X = -12;                 // the cabin sits towards the back
BUMPER_SIZE = [6, 74, 10];     // 1 mm into the body at each end
BUMPER_BOTTOM = 14;
HEADLIGHT_RADIUS = 6;
HEADLIGHT_DEPTH = 3;           // 1 mm into the body front
HEADLIGHT_Y = 22;
HEADLIGHT_Z = 31;
TAIL_LIGHT_SIZE = [3, 14, 7];  // 1 mm into the body back
TAIL_LIGHT_Y = 24;
TAIL_LIGHT_Z = 27;

// Material: the density of every part, kg/m^3 (PLA). It draws nothing: the
// masses and inertias of the URDF and the MJCF (armature urdf, armature mjcf)
// are volume x DENSITY. The Python twin's DENSITY must equal it (tests/test_urdf.py).
DENSITY = 1240;

FRONT_AXLE_X = WHEELBASE / 2;
REAR_AXLE_X = -WHEELBASE / 2;

// Colours: each symbol's colour, a CSS colour name (OpenSCAD's color() and
// build123d's Color know the same 147 names: py/armature/hierarchy/colors.py). node()
// tints the part with it (lib: symbol_colour()); the Python twin reads this
// table (armature.hierarchy.colors.table), so the exports carry the same colours. One
// ["symbol", "colour"] pair a line. A function, not a variable: the
// Customizer, and a preset the GUI saves, never see it.
function car_colours() = [
    ["chassis", "royalblue"],
    ["wheel", "dimgray"],
];

// Function: wheel_spin()
// Usage:
//   spin = wheel_spin(distance);
// Description:
//   The turn of a wheel that has rolled `distance` without slipping:
//   distance / WHEEL_RADIUS radians, in degrees. Positive about +Y, so
//   driving forward (+X) moves the top of the wheel forward.
// Arguments:
//   distance = distance driven, mm.
function wheel_spin(distance) = distance / WHEEL_RADIUS * 180 / PI;

// Module: car()
// Usage:
//   car(distance = 0, steer = 0, heading = 0, prefix = "");
// Description:
//   The whole car: the chassis and its four wheels, one inside the other.
// Arguments:
//   distance = distance driven along the heading, mm. Default: 0
//   steer = front wheel steering, degrees; positive turns left. Default: 0
//   heading = turn of the whole car about Z at the origin, degrees. Default: 0
//   prefix = put before every node name (`"car0_"`), so that a scene of
//     several cars has unique node names. Default: ""
// Example:
//   car(distance = 150, steer = 20, heading = 15);
module car(distance = 0, steer = 0, heading = 0, prefix = "") {
    $colours = car_colours();
    spin = wheel_spin(distance);
    chassis(distance, heading, prefix) {
        front_left_wheel(steer, spin, prefix);
        front_right_wheel(steer, spin, prefix);
        rear_left_wheel(spin, prefix);
        rear_right_wheel(spin, prefix);
    }
}

// Module: chassis()
// Usage:
//   chassis(distance, heading, [prefix]) wheels();
// Description:
//   Node "chassis" (symbol "chassis"): body, cabin, bumpers, headlights at
//   the front (+X) and tail lights at the back, its frame on the ground
//   midway between the axles. Turned by heading about Z, then moved
//   distance along its own +X. children() hang from the chassis' frame.
// Arguments:
//   distance = distance driven along the heading, mm.
//   heading = turn about Z at the origin, degrees.
//   prefix = node name prefix. Default: ""
module chassis(distance, heading, prefix = "") {
    rotate([0, 0, heading]) translate([distance, 0, 0]) {
        node(str(prefix, "chassis"), "chassis") _chassis_shape();
        children();
    }
}

// Module: front_left_wheel()
// Usage:
//   front_left_wheel(steer, spin, [prefix]);
// Description:
//   Node "front_left_wheel" (symbol "wheel"): on the front axle, on the left
//   (+Y), steered by steer about its vertical axis, then spun about its axle.
// Arguments:
//   steer = steering angle, degrees; positive turns left.
//   spin = wheel turn about its axle, degrees (wheel_spin(distance)).
//   prefix = node name prefix. Default: ""
module front_left_wheel(steer, spin, prefix = "") {
    translate([FRONT_AXLE_X, TRACK / 2, WHEEL_RADIUS]) rotate([0, 0, steer]) rotate([0, spin, 0]) {
        node(str(prefix, "front_left_wheel"), "wheel") wheel_shape();
        children();
    }
}

// Module: front_right_wheel()
// Usage:
//   front_right_wheel(steer, spin, [prefix]);
// Description:
//   Node "front_right_wheel" (symbol "wheel"): on the front axle, on the
//   right (-Y), steered by steer about its vertical axis, then spun about its
//   axle. Same orientation convention as the left wheel (no mirroring).
// Arguments:
//   steer = steering angle, degrees; positive turns left.
//   spin = wheel turn about its axle, degrees (wheel_spin(distance)).
//   prefix = node name prefix. Default: ""
module front_right_wheel(steer, spin, prefix = "") {
    translate([FRONT_AXLE_X, -TRACK / 2, WHEEL_RADIUS]) rotate([0, 0, steer]) rotate([0, spin, 0]) {
        node(str(prefix, "front_right_wheel"), "wheel") wheel_shape();
        children();
    }
}

// Module: rear_left_wheel()
// Usage:
//   rear_left_wheel(spin, [prefix]);
// Description:
//   Node "rear_left_wheel" (symbol "wheel"): on the rear axle, on the left
//   (+Y), spun about its axle.
// Arguments:
//   spin = wheel turn about its axle, degrees (wheel_spin(distance)).
//   prefix = node name prefix. Default: ""
module rear_left_wheel(spin, prefix = "") {
    translate([REAR_AXLE_X, TRACK / 2, WHEEL_RADIUS]) rotate([0, spin, 0]) {
        node(str(prefix, "rear_left_wheel"), "wheel") wheel_shape();
        children();
    }
}

// Module: rear_right_wheel()
// Usage:
//   rear_right_wheel(spin, [prefix]);
// Description:
//   Node "rear_right_wheel" (symbol "wheel"): on the rear axle, on the right
//   (-Y), spun about its axle.
// Arguments:
//   spin = wheel turn about its axle, degrees (wheel_spin(distance)).
//   prefix = node name prefix. Default: ""
module rear_right_wheel(spin, prefix = "") {
    translate([REAR_AXLE_X, -TRACK / 2, WHEEL_RADIUS]) rotate([0, spin, 0]) {
        node(str(prefix, "rear_right_wheel"), "wheel") wheel_shape();
        children();
    }
}

// Module: wheel_shape()
// Usage:
//   wheel_shape();
// Description:
//   The wheel symbol, centred on its frame's origin, its axle along Y:
//   a tyre, a rim, a hub and SPOKE_COUNT spokes (a radial array). Symmetric
//   about its mid-plane y = 0, so it looks the same from either side; the
//   spokes show how far it has turned.
// Example:
//   wheel_shape();
module wheel_shape() {
    difference() {
        hub(r = WHEEL_RADIUS, w = TYRE_WIDTH);
        hub(r = TYRE_INNER_RADIUS, w = TYRE_WIDTH + 2);
    }
    difference() {
        hub(r = RIM_RADIUS, w = RIM_WIDTH);
        hub(r = RIM_INNER_RADIUS, w = RIM_WIDTH + 2);
    }
    hub(r = HUB_RADIUS, w = HUB_WIDTH);
    // The spokes are laid out about Z, then turned onto the axle (Y).
    rotate([90, 0, 0]) radial_array(SPOKE_COUNT, SPOKE_CENTRE) cube(SPOKE_SIZE, center = true);
}

module _chassis_shape() {
    translate([0, 0, BODY_BOTTOM]) slab(BODY_SIZE);
    translate([CABIN_X, 0, BODY_BOTTOM + BODY_SIZE[2] - 1]) slab(CABIN_SIZE);
    for (end = [-1, 1]) {
        x = end * (BODY_SIZE[0] + BUMPER_SIZE[0]) / 2 - end;
        translate([x, 0, BUMPER_BOTTOM]) slab(BUMPER_SIZE);
    }
    for (side = [-1, 1]) {
        // The lights' own color() tints the GUI preview and the pictures only:
        // the exports give a part one colour, the chassis' (car_colours()).
        color("white") translate([BODY_SIZE[0] / 2 - 1, side * HEADLIGHT_Y, HEADLIGHT_Z])
            rotate([0, 90, 0]) cylinder(h = HEADLIGHT_DEPTH, r = HEADLIGHT_RADIUS);
        color("red") translate([-BODY_SIZE[0] / 2 + 1 - TAIL_LIGHT_SIZE[0], side * TAIL_LIGHT_Y - TAIL_LIGHT_SIZE[1] / 2, TAIL_LIGHT_Z])
            cube(TAIL_LIGHT_SIZE);
    }
}

// Drawn only when this is the file opened, not when a scene includes it.
if (is_undef(scene)) car(distance, steer, heading);

// Function: view_box()
// Usage:
//   [low, high] = view_box();
// Description:
//   A box that holds the whole car where distance and heading put it,
//   which the GUI frames. A scene that includes this file defines its own
//   (scad/traffic.scad), which replaces this one.
//   tests/test_view.py holds every part in the view it frames, every shipped pose.
function view_box() = let (c = [distance * cos(heading), distance * sin(heading), 0])
    [c - [125, 125, 0], c + [125, 125, 65]];

// The GUI's view (lib: framing()): view_box(), the whole car where distance and heading put it,
// from front right, above, while the view is the GUI's default or the kit's
// own; undef on the command line and once you turn the view. After the
// file's first `{`: never a Customizer parameter, never in a saved preset.
_framing = framing();        // once, before $vpr changes what framing() sees
$vpr = _framing ? view_rotation() : undef;
$vpt = _framing ? (view_box()[0] + view_box()[1]) / 2 : undef;
$vpd = _framing ? view_distance(view_box()[0], view_box()[1]) : undef;
