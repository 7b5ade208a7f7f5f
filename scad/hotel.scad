// Armature: the lecture's hotel of 200 rooms, each holding a bed, a table
// and chairs: instancing at depth. A room is ONE symbol, a group of
// instances (its floor slab, its walls with a door on a hinge, a bed, a
// table and two chairs, each an instance of a symbol of its own), and the
// hotel places that room floors x rooms_per_floor times:
//
//   M_room<f,r> = T(0, r * ROOM_PITCH, f * FLOOR_PITCH)         (the instance transform)
//   M_slab      = M_room                                         (the room group's root)
//   M_walls     = M_slab  * T(0, 0, SLAB - SINK)
//   M_door      = M_walls * T(HINGE_AT) * R_z(door_swing(r))    (the hinge: + opens inwards)
//   M_bed       = M_slab  * T(BED_AT[0], BED_AT[1], SLAB - SINK)
//   M_table     = M_slab  * T(TABLE_AT[0], TABLE_AT[1], SLAB - SINK)
//   M_chair_1   = M_table * T(-CHAIR_OFFSET, 0, 0)               (faces the table, +X)
//   M_chair_2   = M_table * T(CHAIR_OFFSET, 0, 0) * R_z(180)     (faces it from the other side)
//   door_swing(r) = door * sin(clamp(phase - r * DOOR_STEP, 0, 90))
//
// Room r of floor f stands r * ROOM_PITCH along +Y (the corridor) and f
// floors up; every room faces +X, its door in the front wall, on the
// corridor side. The doors open in sequence along each corridor: room r's
// door starts to open as phase passes r * DOOR_STEP and is open to `door`
// degrees 90 degrees of phase later (every floor alike), so animating phase
// from 0 to 90 + (rooms_per_floor - 1) * DOOR_STEP opens every door of the
// hotel, one room after another. Node names are prefixed per room:
// room_3_07_chair_1 is the first chair of room 7 on floor 3 (floors from
// 0, the ground floor; rooms from 00). Rooms stand ROOM_GAP apart, floors
// FLOOR_GAP apart: no two rooms touch, so each is one solid and the hotel's
// union is its rooms' side by side (the kit unions and compares a scene by
// instance pose). The Python twin is py/armature/models/hotel.py, the poses
// poses/hotel.json (scad/hotel.json links to it). Z up, millimetres, degrees.
/* [Scene] */
// Floors of rooms, stacked up Z
floors = 10; // [1:1:20]
// Rooms on each floor, side by side along the corridor (+Y)
rooms_per_floor = 20; // [1:1:30]

/* [Joints] */
// How far the doors open, degrees about their hinges (+ inwards, into the room)
door = 90; // [0:1:90]
// How far the opening has run along the corridor, degrees: room r's door opens as phase passes r * DOOR_STEP
phase = 400; // [0:5:400]

/* [Hidden] */
part = "all";
show_frames = false;

include <lib/armature.scad>

// Dimensions (mm). A room's frame is its slab's back left corner: X from
// the back wall to the front (door) wall, Y along the corridor, Z up.
ROOM_SIZE = [40, 26];          // the slab, back to front (X) and along the corridor (Y)
ROOM_GAP = 2;                  // between two rooms of a floor
ROOM_PITCH = ROOM_SIZE[1] + ROOM_GAP;
SLAB = 2;                      // the floor slab's thickness
WALL = 1.5;                    // the walls' thickness
WALL_HEIGHT = 22;              // from the slab's top (less SINK) up
FLOOR_GAP = 4.5;               // from a room's wall tops to the slab of the room above
FLOOR_PITCH = SLAB - 0.5 + WALL_HEIGHT + FLOOR_GAP;
SINK = 0.5;                    // walls and furniture stand 0.5 mm into the slab: parts overlap, never just touch
DOOR_SIZE = [1, 9, 16];        // the leaf: thickness (X), width (Y), height (Z)
DOOR_LIFT = 0.5;               // the leaf's bottom above the slab
HINGE_Y = 3;                   // the hinge's axis from the room's left side (y = 0)
HINGE_RADIUS = 0.8;            // the hinge pin, set into the wall's jamb
HINGE_AT = [ROOM_SIZE[0] - WALL / 2, HINGE_Y, SINK];   // in the walls' frame: the slab's top
OPENING = [HINGE_Y + 0.3, HINGE_Y + DOOR_SIZE[1] + 0.7, DOOR_SIZE[2] + 1];   // y from, y to, height
HANDLE = [2.4, 2.5, 0.8];      // the handle, through the leaf (X), along it (Y), high (Z)
BED_AT = [2.5, 13];            // the bed's back left corner, on the slab
BED_SIZE = [22, 11, 3];        // its frame
MATTRESS = [21, 10, 2];        // on the frame, sunk 0.5 into it
PILLOW = [3.5, 7, 1.5];        // on the mattress at the head end (the back wall)
HEADBOARD = [1, 11, 7];        // at the head end
TABLE_AT = [15, 7];            // the table's centre, on the slab
TABLE_TOP = [4.5, 1];          // radius, thickness
TABLE_HEIGHT = 8;              // the top's underside above the floor
TABLE_STEM = 1.6;              // the stem, a square post
TABLE_FOOT = [3, 0.8];         // radius, height
CHAIR_OFFSET = 7;              // each chair's centre from the table's
CHAIR_SEAT = [4, 4, 0.8];      // the seat, centred on the chair's frame
SEAT_HEIGHT = 4;               // the seat's underside
CHAIR_LEG = 0.7;               // square legs, at the seat's corners
CHAIR_BACK = [0.8, 4, 5];      // at the seat's back edge (-X)
DOOR_STEP = 10;                // phase (degrees) from one room's door to the next's

// Colours: each symbol's colour, a CSS colour name; node() tints the part
// with it and the Python twin reads this table (armature.hierarchy.colors). One
// ["symbol", "colour"] pair a line.
function hotel_colours() = [
    ["slab", "lightgray"],
    ["walls", "wheat"],
    ["door", "saddlebrown"],
    ["bed", "steelblue"],
    ["table", "sienna"],
    ["chair", "peru"],
];

// Function: door_swing()
// Usage:
//   angle = door_swing(door, phase, r);
// Description:
//   The turn of room r's door about its hinge, degrees, when the doors open
//   to `door` and the opening has run `phase` degrees along the corridor:
//   0 until phase reaches r * DOOR_STEP, then door * sin() up to `door`,
//   reached 90 degrees of phase later, and kept.
// Arguments:
//   door = how far the doors open, degrees.
//   phase = how far the opening has run, degrees.
//   r = the room's place along the corridor, 0 first.
function door_swing(door, phase, r) = door * sin(min(max(phase - r * DOOR_STEP, 0), 90));

// Function: room_name()
// Usage:
//   name = room_name(f, r);
// Description:
//   The node name of room r on floor f: "room_<f>_<rr>", the room's number
//   on two digits ("room_3_07").
// Arguments:
//   f = the floor, 0 the ground floor.
//   r = the room along the corridor, 0 first.
function room_name(f, r) = str("room_", f, "_", r < 10 ? "0" : "", r);

// Module: hotel()
// Usage:
//   hotel(floors, rooms_per_floor, door, phase);
// Description:
//   Node "hotel", the scene's frame (no geometry of its own), and floors x
//   rooms_per_floor rooms, floor by floor: node room_name(f, r) (symbol
//   "room", no geometry of its own) is the instance transform of room r on
//   floor f, and the room group hangs from it with its node names prefixed
//   "<room name>_", its door turned by door_swing(door, phase, r).
// Arguments:
//   floors = number of floors (at least 1).
//   rooms_per_floor = rooms on each floor (at least 1).
//   door = how far the doors open, degrees.
//   phase = how far the opening has run along the corridors, degrees.
// Example:
//   hotel(2, 3, door = 90, phase = 100);
module hotel(floors, rooms_per_floor, door, phase) {
    $colours = hotel_colours();
    node("hotel");
    for (f = [0 : floors - 1], r = [0 : rooms_per_floor - 1])
        translate([0, r * ROOM_PITCH, f * FLOOR_PITCH]) {
            node(room_name(f, r), "room");
            room(door_swing(door, phase, r), str(room_name(f, r), "_"));
        }
}

// Module: room()
// Usage:
//   room(swing, [prefix]);
// Description:
//   The room group, a symbol made of instances: the slab (its root), and
//   on it the walls (the door hanging in them), the bed and the table (the
//   two chairs hanging from it).
// Arguments:
//   swing = the door's turn about its hinge, degrees (+ inwards).
//   prefix = put before every node name ("room_3_07_"). Default: ""
module room(swing, prefix = "") {
    slab(prefix) {
        walls(prefix) room_door(swing, prefix);
        bed(prefix);
        table(prefix) {
            chair(1, prefix);
            chair(2, prefix);
        }
    }
}

// Module: slab()
// Usage:
//   slab(prefix) { walls(); furniture(); }
// Description:
//   Node "slab" (the room's floor slab), at the room's frame. children()
//   hang from the slab's frame.
// Arguments:
//   prefix = put before the node's name.
module slab(prefix = "") {
    node(str(prefix, "slab"), "slab") _slab_shape();
    children();
}

// Module: walls()
// Usage:
//   walls(prefix) room_door();
// Description:
//   Node "walls": the four walls standing on the slab (SINK into it), the
//   door opening in the front wall. children() (the door) hang from the
//   walls' frame, z = 0 SINK below the slab's top.
// Arguments:
//   prefix = put before the node's name.
module walls(prefix = "") {
    translate([0, 0, SLAB - SINK]) {
        node(str(prefix, "walls"), "walls") _walls_shape();
        children();
    }
}

// Module: room_door()
// Usage:
//   room_door(swing, prefix);
// Description:
//   Node "door": the leaf on its hinge pin in the front wall's jamb, turned
//   by swing about the hinge's vertical axis (+ opens into the room).
// Arguments:
//   swing = the turn, degrees.
//   prefix = put before the node's name.
module room_door(swing, prefix = "") {
    translate(HINGE_AT) rotate([0, 0, swing]) node(str(prefix, "door"), "door") _door_shape();
}

// Module: bed()
// Usage:
//   bed(prefix);
// Description:
//   Node "bed", its head against the back wall, on the slab.
// Arguments:
//   prefix = put before the node's name.
module bed(prefix = "") {
    translate([BED_AT[0], BED_AT[1], SLAB - SINK]) node(str(prefix, "bed"), "bed") _bed_shape();
}

// Module: table()
// Usage:
//   table(prefix) chairs();
// Description:
//   Node "table", a round table on the slab. children() (the chairs) hang
//   from its frame: its centre, on the floor.
// Arguments:
//   prefix = put before the node's name.
module table(prefix = "") {
    translate([TABLE_AT[0], TABLE_AT[1], SLAB - SINK]) {
        node(str(prefix, "table"), "table") _table_shape();
        children();
    }
}

// Module: chair()
// Usage:
//   chair(i, prefix);
// Description:
//   Node "chair_<i>" (symbol "chair"): chair 1 behind the table (-X),
//   facing it; chair 2 across it, turned to face it from the other side.
// Arguments:
//   i = 1 or 2.
//   prefix = put before the node's name.
module chair(i, prefix = "") {
    translate([i == 1 ? -CHAIR_OFFSET : CHAIR_OFFSET, 0, 0]) rotate([0, 0, i == 1 ? 0 : 180])
        node(str(prefix, "chair_", i), "chair") _chair_shape();
}

// Module: _slab_shape()
// Usage:
//   _slab_shape();
// Description:
//   The symbol "slab": the room's floor, from its back left corner.
module _slab_shape() {
    cube([ROOM_SIZE[0], ROOM_SIZE[1], SLAB]);
}

// Module: _walls_shape()
// Usage:
//   _walls_shape();
// Description:
//   The symbol "walls": back (x = 0), front (the door's), and the two
//   sides, their corners overlapping; the door's opening cut through the
//   front one, from the floor up.
module _walls_shape() {
    difference() {
        union() {
            cube([WALL, ROOM_SIZE[1], WALL_HEIGHT]);
            translate([ROOM_SIZE[0] - WALL, 0, 0]) cube([WALL, ROOM_SIZE[1], WALL_HEIGHT]);
            cube([ROOM_SIZE[0], WALL, WALL_HEIGHT]);
            translate([0, ROOM_SIZE[1] - WALL, 0]) cube([ROOM_SIZE[0], WALL, WALL_HEIGHT]);
        }
        translate([ROOM_SIZE[0] - WALL - 1, OPENING[0], -1])
            cube([WALL + 2, OPENING[1] - OPENING[0], OPENING[2] + SINK + 1]);
    }
}

// Module: _door_shape()
// Usage:
//   _door_shape();
// Description:
//   The symbol "door" in its hinge's frame: the pin on the axis (set into
//   the wall's jamb, so the door is one solid with the walls at any
//   swing), the leaf from it along +Y (closed: in the front wall's
//   opening), the handle through it near its free edge.
module _door_shape() {
    translate([0, 0, -SINK]) cylinder(h = DOOR_SIZE[2] + 2 * SINK + 1, r = HINGE_RADIUS);
    translate([-DOOR_SIZE[0] / 2, 0, DOOR_LIFT]) cube([DOOR_SIZE[0], DOOR_SIZE[1], DOOR_SIZE[2] - DOOR_LIFT]);
    translate([-HANDLE[0] / 2, DOOR_SIZE[1] - 1 - HANDLE[1], DOOR_SIZE[2] / 2]) cube(HANDLE);
}

// Module: _bed_shape()
// Usage:
//   _bed_shape();
// Description:
//   The symbol "bed" from its back left corner: the frame, the mattress on
//   it, a pillow at the head end and the headboard.
module _bed_shape() {
    cube(BED_SIZE);
    translate([(BED_SIZE[0] - MATTRESS[0]) / 2, (BED_SIZE[1] - MATTRESS[1]) / 2, BED_SIZE[2] - SINK]) cube(MATTRESS);
    translate([HEADBOARD[0] + 0.5, (BED_SIZE[1] - PILLOW[1]) / 2, BED_SIZE[2] + MATTRESS[2] - 2 * SINK]) cube(PILLOW);
    translate([-0.5, 0, 0]) cube(HEADBOARD);
}

// Module: _table_shape()
// Usage:
//   _table_shape();
// Description:
//   The symbol "table" about its centre: a round foot, a square stem and
//   the round top.
module _table_shape() {
    cylinder(h = TABLE_FOOT[1], r = TABLE_FOOT[0]);
    translate([-TABLE_STEM / 2, -TABLE_STEM / 2, 0]) cube([TABLE_STEM, TABLE_STEM, TABLE_HEIGHT + SINK]);
    translate([0, 0, TABLE_HEIGHT]) cylinder(h = TABLE_TOP[1], r = TABLE_TOP[0]);
}

// Module: _chair_shape()
// Usage:
//   _chair_shape();
// Description:
//   The symbol "chair" about its seat's centre, facing +X: four legs, the
//   seat on them, the back at the seat's back edge.
module _chair_shape() {
    half = CHAIR_SEAT[0] / 2 - CHAIR_LEG / 2;
    for (x = [-half, half], y = [-half, half])
        translate([x - CHAIR_LEG / 2, y - CHAIR_LEG / 2, 0]) cube([CHAIR_LEG, CHAIR_LEG, SEAT_HEIGHT + SINK]);
    translate([-CHAIR_SEAT[0] / 2, -CHAIR_SEAT[1] / 2, SEAT_HEIGHT]) cube(CHAIR_SEAT);
    translate([-CHAIR_SEAT[0] / 2, -CHAIR_BACK[1] / 2, SEAT_HEIGHT + CHAIR_SEAT[2] - SINK]) cube(CHAIR_BACK);
}

hotel(floors, rooms_per_floor, door, phase);

// Function: view_box()
// Usage:
//   [low, high] = view_box();
// Description:
//   A box that holds every room, which the GUI frames.
//   tests/test_view.py holds every part in the view it frames, every shipped pose.
function view_box() = [[-2, -2, 0],
                        [ROOM_SIZE[0] + 3, (rooms_per_floor - 1) * ROOM_PITCH + ROOM_SIZE[1] + 2,
                         (floors - 1) * FLOOR_PITCH + SLAB + WALL_HEIGHT]];

// The GUI's view (lib: framing()): view_box(), the whole hotel, from front
// right, above, while the view is the GUI's default or the kit's own;
// undef on the command line and once you turn the view. After the file's
// first `{`: never a Customizer parameter, never in a saved preset.
_framing = framing();        // once, before $vpr changes what framing() sees
$vpr = _framing ? view_rotation() : undef;
$vpt = _framing ? (view_box()[0] + view_box()[1]) / 2 : undef;
$vpd = _framing ? view_distance(view_box()[0], view_box()[1]) : undef;
