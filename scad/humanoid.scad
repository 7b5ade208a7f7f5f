// Armature: the humanoid of the lecture (CPT205, hierarchical modelling).
//
// Ten nodes, the torso the root. Head, upper arms and upper legs hang from
// the torso; each lower limb hangs from its upper limb:
//
//   M_t   = T(0, 0, HIP_HEIGHT) * R_z(torso_turn)
//   M_h   = M_t   * T(0, 0, NECK_HEIGHT) * R_z(head_turn) * R_y(head_nod)
//   M_lua = M_t   * T(0,  SHOULDER_OFFSET, SHOULDER_HEIGHT) * rotate([ left_shoulder_raise,  left_shoulder, 0])
//   M_rua = M_t   * T(0, -SHOULDER_OFFSET, SHOULDER_HEIGHT) * rotate([-right_shoulder_raise, right_shoulder, 0])
//   M_lla = M_lua * T(0, 0, -UPPER_ARM_LENGTH) * R_y(-left_elbow)      (likewise right)
//   M_lul = M_t   * T(0,  HIP_OFFSET, 0) * rotate([ left_hip_raise,  left_hip, 0])
//   M_rul = M_t   * T(0, -HIP_OFFSET, 0) * rotate([-right_hip_raise, right_hip, 0])
//   M_lll = M_lul * T(0, 0, -UPPER_LEG_LENGTH) * R_y(left_knee)        (likewise right)
//
// rotate([a, b, 0]) is OpenSCAD's extrinsic order, R_y(b) * R_x(a): the limb
// is first raised sideways about X, then swung forward or back about the
// torso's Y. The Python twin (py/armature/models/humanoid.py) uses the same
// order through armature.hierarchy.frames.rotate, never build123d's intrinsic Rot.
//
// Sign conventions (the figure faces +X; its left is +Y; Z is up):
//   torso_turn   + turns the whole figure to its left (counter-clockwise seen from above).
//   head_nod     + tips the face down (chin to chest), - looks up.
//   head_turn    + turns the face to the figure's left.
//   *_shoulder   - swings the arm forward (and up, -180 is straight overhead), + back.
//   *_shoulder_raise  + lifts the arm sideways, away from the body (90: level
//                with the shoulder, 170: nearly overhead); the same sign on both sides.
//                With the raise at 90 the swing turns the arm about its own
//                length, which sets the plane the elbow bends in.
//   *_elbow      + bends the forearm forward (flexion), 0 is straight.
//   *_hip        - swings the leg forward (-90: thigh horizontal), + back.
//   *_hip_raise  + spreads the leg sideways, away from the body, both sides.
//   *_knee       + bends the lower leg backwards, 0 is straight.
//
// The left and right limbs instance one symbol each (upper_arm, lower_arm,
// upper_leg, lower_leg): their geometry is symmetric about the limb's XZ plane.
// The poses are poses/humanoid.json (scad/humanoid.json links to it).
// Standing (all joints 0) it is 180 mm tall with its soles on z = 0.
// Z up, millimetres, degrees.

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
right_elbow = 0; // [0:1:150]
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

/* [Hidden] */
part = "all";
show_frames = false;

include <lib/armature.scad>

// Dimensions (mm). The torso frame's origin is midway between the hip joints.
HIP_HEIGHT = 94;               // hip joints above the soles when standing
HIP_OFFSET = 9;                // each hip joint beside the middle, in Y
PELVIS_RADIUS = 7.5;           // the pelvis: a cylinder across Y through both hip joints
PELVIS_WIDTH = 34;
CHEST_CENTER = 28;             // chest ellipsoid centre above the hip joints
CHEST_RADII = [12, 17, 28];
SHOULDER_HEIGHT = 51;          // shoulder joints above the hip joints
SHOULDER_OFFSET = 20;          // each shoulder joint beside the middle, in Y
COLLAR_RADIUS = 5;             // the collar bar across Y, from shoulder to shoulder
NECK_BASE = 48;                // where the neck leaves the chest
NECK_HEIGHT = 66;              // the head's pivot (the top of the neck) above the hip joints
NECK_RADIUS = 4.5;
HEAD_CENTER = 8;               // head ellipsoid centre above the pivot: the pivot is inside the head
HEAD_RADII = [10.5, 9, 12];    // top of the head: 94 + 66 + 8 + 12 = 180
NOSE_POSITION = [10.5, 0, 7];
NOSE_RADIUS = 2;
UPPER_ARM_LENGTH = 34;         // shoulder to elbow
SHOULDER_BALL_RADIUS = 5.5;
UPPER_ARM_RADII = [3.6, 4.6];  // at the elbow, at the shoulder
ELBOW_BALL_RADIUS = 4;
LOWER_ARM_LENGTH = 27;         // elbow to wrist
LOWER_ARM_RADII = [2.8, 3.5];  // at the wrist, at the elbow
HAND_RADIUS = 4;
HAND_CENTER = 3;               // hand ball centre below the wrist
UPPER_LEG_LENGTH = 44;         // hip to knee
UPPER_LEG_RADII = [4.6, 6.5];  // at the knee, at the hip
KNEE_BALL_RADIUS = 5;
LOWER_LEG_LENGTH = 44;         // knee to ankle
LOWER_LEG_RADII = [3.4, 4.6];  // at the ankle, at the knee
FOOT_SIZE = [22, 9, 6];        // a block: the sole is at z = 0 when standing
FOOT_HEEL = 6;                 // the foot reaches this far behind the ankle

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
function humanoid_colours() = [
    ["torso", "steelblue"],
    ["head", "bisque"],
    ["upper_arm", "steelblue"],
    ["lower_arm", "bisque"],
    ["upper_leg", "navy"],
    ["lower_leg", "navy"],
];

// Module: humanoid()
// Usage:
//   humanoid([torso_turn], [head_nod], [head_turn], ...);
// Description:
//   The whole figure: the torso, and hanging from it the head, two arms and
//   two legs, each limb an upper and a lower node, one inside the other.
//   The arguments are the joints of the Customizer, with the same names.
// Arguments:
//   torso_turn = turn of the whole figure about Z, degrees. Default: 0
//   head_nod = head nod, degrees. Default: 0
//   head_turn = head turn, degrees. Default: 0
//   left_shoulder = left arm swing, degrees. Default: 0
//   left_shoulder_raise = left arm sideways raise, degrees. Default: 0
//   left_elbow = left elbow bend, degrees. Default: 0
//   right_shoulder = right arm swing, degrees. Default: 0
//   right_shoulder_raise = right arm sideways raise, degrees. Default: 0
//   right_elbow = right elbow bend, degrees. Default: 0
//   left_hip = left leg swing, degrees. Default: 0
//   left_hip_raise = left leg sideways spread, degrees. Default: 0
//   left_knee = left knee bend, degrees. Default: 0
//   right_hip = right leg swing, degrees. Default: 0
//   right_hip_raise = right leg sideways spread, degrees. Default: 0
//   right_knee = right knee bend, degrees. Default: 0
//   prefix = put before every node name (`"figure0_"`), so that a scene of
//     several figures has unique node names. Default: ""
// Example:
//   humanoid(right_shoulder = -90, right_shoulder_raise = 90, right_elbow = 60);
module humanoid(torso_turn = 0, head_nod = 0, head_turn = 0,
                left_shoulder = 0, left_shoulder_raise = 0, left_elbow = 0,
                right_shoulder = 0, right_shoulder_raise = 0, right_elbow = 0,
                left_hip = 0, left_hip_raise = 0, left_knee = 0,
                right_hip = 0, right_hip_raise = 0, right_knee = 0, prefix = "") {
    $colours = humanoid_colours();
    torso(torso_turn, prefix) {
        head(head_nod, head_turn, prefix);
        left_upper_arm(left_shoulder, left_shoulder_raise, prefix) left_lower_arm(left_elbow, prefix);
        right_upper_arm(right_shoulder, right_shoulder_raise, prefix) right_lower_arm(right_elbow, prefix);
        left_upper_leg(left_hip, left_hip_raise, prefix) left_lower_leg(left_knee, prefix);
        right_upper_leg(right_hip, right_hip_raise, prefix) right_lower_leg(right_knee, prefix);
    }
}

// Module: torso()
// Usage:
//   torso(turn) { head(...); left_upper_arm(...) ...; ... }
// Description:
//   Node "torso", the root (the lecture's M_t): lifted so that the standing
//   figure's soles are on z = 0 and turned about Z. Its origin is midway
//   between the hip joints. A pelvis, a chest, a shoulder girdle and the
//   neck. children() hang from the torso's frame.
// Arguments:
//   turn = turn about the vertical axis, degrees; positive turns left.
//   prefix = put before the node's name (a scene's "figure0_"). Default: ""
module torso(turn, prefix = "") {
    translate([0, 0, HIP_HEIGHT]) rotate([0, 0, turn]) {
        node(str(prefix, "torso"), "torso") _torso_shape();
        children();
    }
}

// Module: head()
// Usage:
//   head(nod, turn);
// Description:
//   Node "head": on the neck pivot, turned about the neck's vertical axis,
//   then nodded about the turned Y axis (turn, then nod:
//   R_z(turn) * R_y(nod), as a real neck does). children() hang from its frame.
// Arguments:
//   nod = nod about Y, degrees; positive tips the face down.
//   turn = turn about Z, degrees; positive looks to the figure's left.
//   prefix = put before the node's name (a scene's "figure0_"). Default: ""
module head(nod, turn, prefix = "") {
    translate([0, 0, NECK_HEIGHT]) rotate([0, 0, turn]) rotate([0, nod, 0]) {
        node(str(prefix, "head"), "head") _head_shape();
        children();
    }
}

// Module: left_upper_arm()
// Usage:
//   left_upper_arm(swing, raise) left_lower_arm(...);
// Description:
//   Node "left_upper_arm" (symbol "upper_arm"): on the left shoulder (+Y),
//   raised sideways about X, then swung about Y: rotate([raise, swing, 0]).
//   The arm hangs along -Z. children() hang from its frame.
// Arguments:
//   swing = swing about Y, degrees; negative swings the arm forward.
//   raise = raise about X, degrees; positive lifts it away from the body.
//   prefix = put before the node's name (a scene's "figure0_"). Default: ""
module left_upper_arm(swing, raise, prefix = "") {
    translate([0, SHOULDER_OFFSET, SHOULDER_HEIGHT]) rotate([raise, swing, 0]) {
        node(str(prefix, "left_upper_arm"), "upper_arm") _upper_arm_shape();
        children();
    }
}

// Module: left_lower_arm()
// Usage:
//   left_lower_arm(elbow);
// Description:
//   Node "left_lower_arm" (symbol "lower_arm"): the forearm and hand, at the
//   elbow, the lower end of the upper arm, bent about Y. children() hang from
//   its frame.
// Arguments:
//   elbow = elbow bend, degrees; positive bends the forearm forward.
//   prefix = put before the node's name (a scene's "figure0_"). Default: ""
module left_lower_arm(elbow, prefix = "") {
    translate([0, 0, -UPPER_ARM_LENGTH]) rotate([0, -elbow, 0]) {
        node(str(prefix, "left_lower_arm"), "lower_arm") _lower_arm_shape();
        children();
    }
}

// Module: right_upper_arm()
// Usage:
//   right_upper_arm(swing, raise) right_lower_arm(...);
// Description:
//   Node "right_upper_arm" (symbol "upper_arm"): the mirror image of the left
//   one, on the right shoulder (-Y): rotate([-raise, swing, 0]), so that a
//   positive raise lifts this arm away from the body too.
// Arguments:
//   swing = swing about Y, degrees; negative swings the arm forward.
//   raise = raise, degrees; positive lifts it away from the body (towards -Y).
//   prefix = put before the node's name (a scene's "figure0_"). Default: ""
module right_upper_arm(swing, raise, prefix = "") {
    translate([0, -SHOULDER_OFFSET, SHOULDER_HEIGHT]) rotate([-raise, swing, 0]) {
        node(str(prefix, "right_upper_arm"), "upper_arm") _upper_arm_shape();
        children();
    }
}

// Module: right_lower_arm()
// Usage:
//   right_lower_arm(elbow);
// Description:
//   Node "right_lower_arm" (symbol "lower_arm"): the right forearm and hand,
//   at the elbow, bent about Y. children() hang from its frame.
// Arguments:
//   elbow = elbow bend, degrees; positive bends the forearm forward.
//   prefix = put before the node's name (a scene's "figure0_"). Default: ""
module right_lower_arm(elbow, prefix = "") {
    translate([0, 0, -UPPER_ARM_LENGTH]) rotate([0, -elbow, 0]) {
        node(str(prefix, "right_lower_arm"), "lower_arm") _lower_arm_shape();
        children();
    }
}

// Module: left_upper_leg()
// Usage:
//   left_upper_leg(swing, raise) left_lower_leg(...);
// Description:
//   Node "left_upper_leg" (symbol "upper_leg"): the thigh, on the left hip
//   joint (+Y), spread sideways about X, then swung about Y:
//   rotate([raise, swing, 0]). The leg hangs along -Z. children() hang from
//   its frame.
// Arguments:
//   swing = swing about Y, degrees; negative swings the leg forward.
//   raise = spread about X, degrees; positive moves the leg away from the body.
//   prefix = put before the node's name (a scene's "figure0_"). Default: ""
module left_upper_leg(swing, raise, prefix = "") {
    translate([0, HIP_OFFSET, 0]) rotate([raise, swing, 0]) {
        node(str(prefix, "left_upper_leg"), "upper_leg") _upper_leg_shape();
        children();
    }
}

// Module: left_lower_leg()
// Usage:
//   left_lower_leg(knee);
// Description:
//   Node "left_lower_leg" (symbol "lower_leg"): the shin and foot, at the
//   knee, the lower end of the thigh, bent about Y. children() hang from its
//   frame.
// Arguments:
//   knee = knee bend, degrees; positive bends the lower leg backwards.
//   prefix = put before the node's name (a scene's "figure0_"). Default: ""
module left_lower_leg(knee, prefix = "") {
    translate([0, 0, -UPPER_LEG_LENGTH]) rotate([0, knee, 0]) {
        node(str(prefix, "left_lower_leg"), "lower_leg") _lower_leg_shape();
        children();
    }
}

// Module: right_upper_leg()
// Usage:
//   right_upper_leg(swing, raise) right_lower_leg(...);
// Description:
//   Node "right_upper_leg" (symbol "upper_leg"): the mirror image of the left
//   thigh, on the right hip joint (-Y): rotate([-raise, swing, 0]).
// Arguments:
//   swing = swing about Y, degrees; negative swings the leg forward.
//   raise = spread, degrees; positive moves the leg away from the body (-Y).
//   prefix = put before the node's name (a scene's "figure0_"). Default: ""
module right_upper_leg(swing, raise, prefix = "") {
    translate([0, -HIP_OFFSET, 0]) rotate([-raise, swing, 0]) {
        node(str(prefix, "right_upper_leg"), "upper_leg") _upper_leg_shape();
        children();
    }
}

// Module: right_lower_leg()
// Usage:
//   right_lower_leg(knee);
// Description:
//   Node "right_lower_leg" (symbol "lower_leg"): the right shin and foot, at
//   the knee, bent about Y. children() hang from its frame.
// Arguments:
//   knee = knee bend, degrees; positive bends the lower leg backwards.
//   prefix = put before the node's name (a scene's "figure0_"). Default: ""
module right_lower_leg(knee, prefix = "") {
    translate([0, 0, -UPPER_LEG_LENGTH]) rotate([0, knee, 0]) {
        node(str(prefix, "right_lower_leg"), "lower_leg") _lower_leg_shape();
        children();
    }
}

// Module: _torso_shape()
// Usage:
//   _torso_shape();
// Description:
//   The torso's geometry in its own frame: the pelvis, a cylinder across Y
//   through both hip joints; the chest ellipsoid; the collar bar across Y
//   from shoulder joint to shoulder joint; and the neck, up to the head's pivot.
module _torso_shape() {
    hub(r = PELVIS_RADIUS, w = PELVIS_WIDTH);
    translate([0, 0, CHEST_CENTER]) ellipsoid(CHEST_RADII);
    translate([0, 0, SHOULDER_HEIGHT]) hub(r = COLLAR_RADIUS, w = 2 * SHOULDER_OFFSET);
    translate([0, 0, NECK_BASE]) cylinder(h = NECK_HEIGHT - NECK_BASE, r = NECK_RADIUS);
}

// Module: _head_shape()
// Usage:
//   _head_shape();
// Description:
//   The head's geometry in its own frame (origin on the neck pivot, inside
//   the head): the skull ellipsoid and a nose that shows which way the face
//   looks (+X).
module _head_shape() {
    translate([0, 0, HEAD_CENTER]) ellipsoid(HEAD_RADII);
    translate(NOSE_POSITION) sphere(r = NOSE_RADIUS);
}

// Module: _upper_arm_shape()
// Usage:
//   _upper_arm_shape();
// Description:
//   The symbol "upper_arm", hanging from the shoulder along -Z: a shoulder
//   ball, a tapered cylinder and the elbow ball.
module _upper_arm_shape() {
    sphere(r = SHOULDER_BALL_RADIUS);
    _limb(UPPER_ARM_LENGTH, UPPER_ARM_RADII);
    translate([0, 0, -UPPER_ARM_LENGTH]) sphere(r = ELBOW_BALL_RADIUS);
}

// Module: _lower_arm_shape()
// Usage:
//   _lower_arm_shape();
// Description:
//   The symbol "lower_arm", hanging from the elbow along -Z: a tapered
//   forearm and a ball of a hand.
module _lower_arm_shape() {
    _limb(LOWER_ARM_LENGTH, LOWER_ARM_RADII);
    translate([0, 0, -(LOWER_ARM_LENGTH + HAND_CENTER)]) sphere(r = HAND_RADIUS);
}

// Module: _upper_leg_shape()
// Usage:
//   _upper_leg_shape();
// Description:
//   The symbol "upper_leg", hanging from the hip joint along -Z: a tapered
//   thigh, whose top end turns inside the pelvis cylinder, and the knee ball.
module _upper_leg_shape() {
    _limb(UPPER_LEG_LENGTH, UPPER_LEG_RADII);
    translate([0, 0, -UPPER_LEG_LENGTH]) sphere(r = KNEE_BALL_RADIUS);
}

// Module: _lower_leg_shape()
// Usage:
//   _lower_leg_shape();
// Description:
//   The symbol "lower_leg", hanging from the knee along -Z: a tapered shin
//   and a block of a foot under the ankle, pointing forward (+X).
module _lower_leg_shape() {
    _limb(LOWER_LEG_LENGTH, LOWER_LEG_RADII);
    translate([-FOOT_HEEL, -FOOT_SIZE[1] / 2, -(LOWER_LEG_LENGTH + FOOT_SIZE[2])]) cube(FOOT_SIZE);
}

// Module: _limb()
// Usage:
//   _limb(length, [r_low, r_high]);
// Description:
//   A limb segment hanging from its joint: a cylinder (a cone when the radii
//   differ) from z = -length up to z = 0.
// Arguments:
//   length = length of the segment, mm.
//   radii = [radius at the lower end, radius at the joint].
module _limb(length, radii) {
    translate([0, 0, -length]) cylinder(h = length, r1 = radii[0], r2 = radii[1]);
}

// Drawn only when this is the file opened, not when a scene includes it.
if (is_undef(scene))
    humanoid(torso_turn, head_nod, head_turn,
             left_shoulder, left_shoulder_raise, left_elbow,
             right_shoulder, right_shoulder_raise, right_elbow,
             left_hip, left_hip_raise, left_knee,
             right_hip, right_hip_raise, right_knee);

// Function: view_box()
// Usage:
//   [low, high] = view_box();
// Description:
//   A box that holds the whole figure in every shipped pose, which the
//   GUI frames.
//   tests/test_view.py holds every part in the view it frames, every shipped pose.
function view_box() = [[-55, -90, 0], [60, 60, 205]];

// The GUI's view (lib: framing()): view_box(), the whole figure in every shipped pose,
// from front right, above, while the view is the GUI's default or the kit's
// own; undef on the command line and once you turn the view. After the
// file's first `{`: never a Customizer parameter, never in a saved preset.
_framing = framing();        // once, before $vpr changes what framing() sees
$vpr = _framing ? view_rotation() : undef;
$vpt = _framing ? (view_box()[0] + view_box()[1]) / 2 : undef;
$vpd = _framing ? view_distance(view_box()[0], view_box()[1]) : undef;
