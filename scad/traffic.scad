// Armature: a traffic queue, the lecture's linear array of one symbol, the car.
//
//   M_car<i>          = T(i * spacing * QUEUE_AXIS)      (the instance transform)
//   M_car<i>_chassis  = M_car<i> * R_z(heading) * T(distance, 0, 0)
//   M_car<i>_<wheel>  = M_car<i>_chassis * (the car's wheel transforms)
//
// count cars in a queue along -X (car0 leads), every car driven by the same
// joints. The car itself is scad/car.scad, included after the Scene
// parameters (its view lines read them) and before the joints, so that the
// joints below override its own (a main file may override an included
// one without a warning) and `scene = true` keeps car.scad from drawing a car
// of its own. Node names are prefixed per car: car0_chassis,
// car0_front_left_wheel, ... The Python twin is py/armature/models/traffic.py,
// the poses poses/traffic.json (scad/traffic.json links to it).
// Front is +X. Z up, millimetres, degrees.
/* [Scene] */
// Number of cars in the queue
count = 3; // [1:1:30]
// Distance from one car's centre to the next one's, along the queue, mm
spacing = 260; // [220:5:600]

// The Scene's parameters come before the include: the view below needs them
// where the included file assigns $vpt and $vpd.
include <car.scad>

/* [Joints] */
// Distance every car has driven along its heading (+X forward), mm; spins every wheel
distance = 0; // [-1000:1:1000]
// Steering of every car's front wheels, degrees; positive turns left (+Y)
steer = 0; // [-35:1:35]
// Heading: every car turned about Z at its own place in the queue, degrees
heading = 0; // [-180:1:180]

/* [Hidden] */
part = "all";
show_frames = false;
scene = true;                  // car.scad: draw nothing of your own

include <lib/armature.scad>

// The direction of the queue: car i stands i * spacing behind car 0.
QUEUE_AXIS = [-1, 0, 0];

// Module: traffic()
// Usage:
//   traffic(count, spacing, distance = 0, steer = 0, heading = 0);
// Description:
//   Node "traffic", the scene's frame (no geometry of its own), and count
//   cars in a linear array along QUEUE_AXIS: node "car<i>" (symbol "car",
//   no geometry of its own) is the i-th instance transform, and the car
//   hangs from it with its node names prefixed "car<i>_".
// Arguments:
//   count = number of cars (at least 1).
//   spacing = distance between neighbouring cars, mm.
//   distance = distance every car has driven along its heading, mm. Default: 0
//   steer = front wheel steering of every car, degrees. Default: 0
//   heading = turn of every car about Z at its place, degrees. Default: 0
// Example:
//   traffic(3, 260, distance = 100);
module traffic(count, spacing, distance = 0, steer = 0, heading = 0) {
    node("traffic");
    _indexed_linear_array(count, spacing, QUEUE_AXIS) {
        node(str("car", $i), "car");
        car(distance, steer, heading, prefix = str("car", $i, "_"));
    }
}

// Module: _indexed_linear_array()
// Usage:
//   _indexed_linear_array(count, spacing, axis = [1, 0, 0]) symbol();
// Description:
//   linear_array() of the lib, with the instance's index in `$i`, so that
//   each instance can name its nodes (`str("car", $i)`).
// Arguments:
//   count = number of instances (at least 1).
//   spacing = distance between neighbours, mm.
//   axis = direction of the array (a unit vector). Default: [1, 0, 0].
module _indexed_linear_array(count, spacing, axis = [1, 0, 0]) {
    for ($i = [0 : count - 1]) translate($i * spacing * axis) children();
}

traffic(count, spacing, distance, steer, heading);

// Function: view_box()
// Usage:
//   [low, high] = view_box();
// Description:
//   A box that holds the whole queue, count cars spacing apart, where
//   distance and heading put them, which the GUI frames (car.scad's view
//   lines call it: a function defined again replaces the included one).
//   tests/test_view.py holds every part in the view it frames, every shipped pose.
function view_box() = let (c = [distance * cos(heading), distance * sin(heading), 0])
    [c - [(count - 1) * spacing + 125, 125, 0], c + [125, 125, 65]];
