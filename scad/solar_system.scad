// Armature: a solar system (the lecture's "a bunch of moons and planets
// orbiting around in a solar system"), a desk orrery of PLA driven by one
// crank, the joint day.
//
//   M_orbit = M_parent_orbit * rotate([inclination, 0, ascending_node])
//             * R_z(day * 360 / period) * T(radius, 0, 0)       (<body>_orbit: at the body's centre)
//   M_body  = M_orbit * R_y(axial_tilt) * R_z(day * 360 / spin)    (the body, spinning)
//
// Each body has two frames: its orbit frame (<body>_orbit, no part: the orbit
// plane tilted, then turned about its normal by day * 360 / period, then out
// along the radius to the body's centre) and its spin frame (the body itself,
// a leaf: its axis tilted, then turned about it by day * 360 / spin). A moon's
// orbit hangs from its planet's orbit frame, not from the spinning planet, so
// that a spin turns its own body alone (hung from the planet, a moon's orbit
// would be the planet's spin plus its own):
//
//   ecliptic -> sun
//            -> earth_orbit  -> earth, moon_orbit -> moon
//            -> mars_orbit   -> mars, phobos_orbit -> phobos, deimos_orbit -> deimos
//            -> saturn_orbit -> saturn, saturn_ring, titan_orbit -> titan
//
// Every period is in days and counts in its parent's frame. The ecliptic is
// the earth's orbit plane (inclination 0): a year of 360 days, so the earth
// turns about the sun one degree a day and its orbit is the joint day itself;
// every other turn is driven by day at its own ratio, 360 / period degrees a
// day, as the car's distance drives its wheels (the URDF's mimic joints). The
// periods are this orrery's gear ratios, not nature's: each chosen so that a
// turn shows in the poses and the animation (the orbits' tilts are
// exaggerated too), and a moon's spin divides its period, so that after one
// period it is back where it was. Bodies are geospheres (the same polyhedron
// in both implementations), the ring a tube; no two bodies ever meet (each
// moon's reach stays clear of its planet, its ring and the next orbit).
// The same tree is py/armature/models/solar_system.py; the poses are
// poses/solar_system.json (scad/solar_system.json links to it).
// Z up, millimetres, degrees, days.

/* [Joints] */
// Days since day 0 (a year is 360): turns every orbit and every spin by its period
day = 0; // [0:1:360]

/* [Hidden] */
part = "all";
show_frames = false;

include <lib/armature.scad>

// Orbits: [inclination, ascending node, radius (mm), period (days)]. The
// orbit plane is tilted by the inclination about X, that tilt turned about Z
// by the ascending node (degrees), then the body goes round it.
EARTH_ORBIT = [0, 0, 32, 360];     // the ecliptic: one degree a day, the joint day
MOON_ORBIT = [10, 30, 10.5, 30];
MARS_ORBIT = [8, 40, 64, 720];
PHOBOS_ORBIT = [12, 0, 8.5, 20];
DEIMOS_ORBIT = [-15, 60, 13.5, 40];
SATURN_ORBIT = [12, -30, 107, 1440];
TITAN_ORBIT = [8, 0, 21, 24];

// Bodies: radius (mm), axial tilt about Y (degrees), spin period (days).
SUN = [16, 7, 25];
EARTH = [6, 23, 12];
MOON = [2.5, 0, 15];
MARS = [5.5, 25, 10];
MOONLET_RADIUS = 2;                // phobos and deimos: one symbol, "moonlet"
PHOBOS = [MOONLET_RADIUS, 0, 10];
DEIMOS = [MOONLET_RADIUS, 0, 20];
SATURN = [9, 27, 16];
TITAN = [3, 0, 12];
SATURN_RING = [16, 11.5, 0.8];   // outer radius, inner radius, thickness: in saturn's equator
// Geosphere subdivisions: 320 faces for the sun and the planets, 80 for the moons.
BODY_SUBDIVISIONS = 2;
MOON_SUBDIVISIONS = 1;

// Material: the density of every part, kg/m^3 (PLA): the URDF's and the MJCF's
// masses (the Python twin's DENSITY must equal it). An orrery is a mechanism of
// one degree of freedom: its crank day and a gear train (the mimic joints).
DENSITY = 1240;

// Colours: each symbol's colour, a CSS colour name, one ["symbol", "colour"]
// pair a line; node() tints the part with it and the Python twin reads it
// (armature.hierarchy.colors). The orbit frames draw nothing and have none.
function solar_system_colours() = [
    ["sun", "gold"],
    ["earth", "royalblue"],
    ["moon", "lightgray"],
    ["mars", "orangered"],
    ["moonlet", "rosybrown"],
    ["saturn", "burlywood"],
    ["saturn_ring", "wheat"],
    ["titan", "sandybrown"],
];

// Module: solar_system()
// Usage:
//   solar_system(day);
// Description:
//   The whole system on day `day`: the sun, and each planet's orbit frame
//   carrying the planet and its moons' orbit frames.
// Arguments:
//   day = days since day 0.
module solar_system(day) {
    $colours = solar_system_colours();
    ecliptic() {
        body("sun", SUN, day) _sun_shape();
        orbit("earth", EARTH_ORBIT, day) {
            body("earth", EARTH, day) _earth_shape();
            orbit("moon", MOON_ORBIT, day) body("moon", MOON, day) _moon_shape();
        }
        orbit("mars", MARS_ORBIT, day) {
            body("mars", MARS, day) _mars_shape();
            orbit("phobos", PHOBOS_ORBIT, day) body("phobos", PHOBOS, day, "moonlet") _moonlet_shape();
            orbit("deimos", DEIMOS_ORBIT, day) body("deimos", DEIMOS, day, "moonlet") _moonlet_shape();
        }
        orbit("saturn", SATURN_ORBIT, day) {
            body("saturn", SATURN, day) _saturn_shape();
            saturn_ring();
            orbit("titan", TITAN_ORBIT, day) body("titan", TITAN, day) _titan_shape();
        }
    }
}

// Module: ecliptic()
// Usage:
//   ecliptic() { sun and orbits }
// Description:
//   Node "ecliptic": the root frame (no part), the sun's centre, the earth's
//   orbit plane. children() hang from it.
module ecliptic() {
    node("ecliptic");
    children();
}

// Module: orbit()
// Usage:
//   orbit(name, [inclination, node, radius, period], day) { the body, its moons' orbits }
// Description:
//   Node "<name>_orbit" (no part): the orbit plane tilted by the inclination
//   about X and that tilt turned by the ascending node about Z, then turned
//   about the plane's normal by day * 360 / period, then out along the radius
//   to the body's centre. children() hang from the body's centre, turning with
//   its orbit (the body spins in it; its moons' orbits hang from it).
// Arguments:
//   name = the body's name.
//   o = [inclination, ascending node, radius, period]: degrees, degrees, mm, days.
//   day = days since day 0.
module orbit(name, o, day) {
    rotate([o[0], 0, o[1]]) rotate([0, 0, day * 360 / o[3]]) translate([o[2], 0, 0]) {
        node(str(name, "_orbit"));
        children();
    }
}

// Module: body()
// Usage:
//   body(name, [radius, tilt, spin], day, [symbol]) _<symbol>_shape();
// Description:
//   Node "<name>" (symbol `symbol`, default the name): the body at its orbit
//   frame's origin, its axis tilted by the axial tilt about Y, spun about it
//   by day * 360 / spin. children() is its shape; nothing hangs from a spin.
// Arguments:
//   name = the body's name.
//   b = [radius, axial tilt, spin period]: mm, degrees, days.
//   day = days since day 0.
//   symbol = the symbol it instances. Default: the name
module body(name, b, day, symbol = "") {
    rotate([0, b[1], 0]) rotate([0, 0, day * 360 / b[2]]) node(name, symbol) children();
}

// Module: saturn_ring()
// Usage:
//   saturn_ring();
// Description:
//   Node "saturn_ring": fixed in saturn's orbit frame, in its equator (tilted
//   as saturn's axis); a ring looks the same however far it has turned, so it
//   does not spin.
module saturn_ring() {
    rotate([0, SATURN[1], 0]) node("saturn_ring") _saturn_ring_shape();
}

module _sun_shape() {
    geosphere(r = SUN[0], subdivisions = BODY_SUBDIVISIONS);
}

module _earth_shape() {
    geosphere(r = EARTH[0], subdivisions = BODY_SUBDIVISIONS);
}

module _moon_shape() {
    geosphere(r = MOON[0], subdivisions = MOON_SUBDIVISIONS);
}

module _mars_shape() {
    geosphere(r = MARS[0], subdivisions = BODY_SUBDIVISIONS);
}

module _moonlet_shape() {
    geosphere(r = MOONLET_RADIUS, subdivisions = MOON_SUBDIVISIONS);
}

module _saturn_shape() {
    geosphere(r = SATURN[0], subdivisions = BODY_SUBDIVISIONS);
}

module _saturn_ring_shape() {
    tube(h = SATURN_RING[2], r = SATURN_RING[0], ir = SATURN_RING[1], center = true);
}

module _titan_shape() {
    geosphere(r = TITAN[0], subdivisions = MOON_SUBDIVISIONS);
}

solar_system(day);

// Function: view_box()
// Usage:
//   [low, high] = view_box();
// Description:
//   A box that holds the whole system on every day (saturn's orbit and
//   titan's reach about it), which the GUI frames.
//   tests/test_view.py holds every part in the view it frames, every shipped pose.
function view_box() = [[-135, -135, -50], [135, 135, 50]];

// The GUI's view (lib: framing()): view_box(), the whole system on every day,
// from front right, above, while the view is the GUI's default or the kit's
// own; undef on the command line and once you turn the view. After the
// file's first `{`: never a Customizer parameter, never in a saved preset.
_framing = framing();        // once, before $vpr changes what framing() sees
$vpr = _framing ? view_rotation() : undef;
$vpt = _framing ? (view_box()[0] + view_box()[1]) / 2 : undef;
$vpd = _framing ? view_distance(view_box()[0], view_box()[1]) : undef;
