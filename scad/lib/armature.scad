// LibFile: armature.scad
//   The machinery every Armature model shares: faceting, named nodes (so that
//   one part can be rendered alone, or its frame read back from OpenSCAD's
//   evaluated tree), and the symbols (primitives) the models are built from.
//   Z is up, lengths are millimetres, angles are degrees.
// Usage:
//   Include it AFTER the model's Customizer parameters, so that the Customizer
//   lists only the model's own parameters:
//   include <lib/armature.scad>
// Hidden parameters it reads (set them with -D, or let the kit do it):
//   part = "all";          // render only the node of this name ("all": every node)
//   show_frames = false;   // emit a text(name) marker per node instead of geometry
// And $colours, the model's colour table, which the model's top module sets
// (see symbol_colour()).

// Faceting. The Python side computes its comparison tolerance from the same
// rule (py/armature/faceting.py); a test holds the two equal.
$fn = 0;
$fa = 6;
$fs = 1;

// Module: node()
// Usage:
//   node(name, [symbol]) geometry();
// Description:
//   Marks `children()` as the geometry of the part `name`. The transform chain
//   around it is untouched, so a part rendered alone (`part = name`) sits
//   exactly where it sits in the whole model. With `show_frames = true` the
//   geometry is replaced by `text("<name>@<symbol>")`, which
//   `openscad -o x.csg` writes inside the node's multmatrix chain: that is how
//   the kit reads OpenSCAD's own world matrix of every node. Either is tinted
//   in the symbol's colour (symbol_colour(), tinted()), so the marker sits
//   in the node's color() group too.
// Arguments:
//   name = the node's name, the same in the Python model and the 3MF.
//   symbol = the symbol (prototype) this node instances. Default: name.
// Example:
//   rotate([0, 0, theta]) node("base") cylinder(h = 10, r = 40);
//   translate([60, 30, 0]) node("front_left_wheel", "wheel") wheel();
module node(name, symbol = "") {
    sym = symbol == "" ? name : symbol;
    colour = symbol_colour(sym);
    if (show_frames) tinted(colour) text(str(name, "@", sym));
    else if (part == "all" || part == name) tinted(colour) children();
}

// Function: symbol_colour()
// Usage:
//   colour = symbol_colour(symbol);
// Description:
//   The colour name of `symbol` in the table `$colours` (a list of
//   [symbol, CSS colour name] pairs), or undef when the table has none (a
//   frame without geometry: "car0", "traffic"). A model sets `$colours` in
//   its top module from its table function (`robot_arm_colours()`), so that
//   every node() below it, and only those, reads it, as the matrix stack
//   hands a frame down; a scene of two models gets each model's own colours.
// Arguments:
//   symbol = the symbol's name.
function symbol_colour(symbol) =
    is_undef($colours) ? undef : let (hit = search([symbol], $colours)[0]) hit == [] ? undef : $colours[hit][1];

// Module: tinted()
// Usage:
//   tinted(colour) geometry();
// Description:
//   `color(colour) children()`, or `children()` alone when `colour` is
//   undef. node() tints its part so: the GUI's preview (F5) and
//   `--preview` pictures show each part in the colour its 3MF, glTF, STEP
//   and URDF carry; `-o x.csg` writes it as `color([r, g, b, a])` around the
//   part (tests/test_colors.py holds it equal to the 3MF's and the glTF's).
//   Meshes (STL) carry no colour.
// Arguments:
//   colour = a CSS colour name, or undef.
module tinted(colour) {
    if (is_undef(colour)) children();
    else color(colour) children();
}

// Function: view_rotation()
// Usage:
//   $vpr = _framing ? view_rotation() : undef;
// Description:
//   The kit's view of a model in the GUI, [62, 0, 50]: from front right,
//   above (a three-quarter view, as docs/pictures' iso; the models face +X).
function view_rotation() = [62, 0, 50];

// Function: framing()
// Usage:
//   _framing = framing();
//   $vpr = _framing ? view_rotation() : undef;
//   $vpt = _framing ? (view_box()[0] + view_box()[1]) / 2 : undef;
//   $vpd = _framing ? view_distance(view_box()[0], view_box()[1]) : undef;
// Description:
//   True while the GUI's view is its default one ($vpr [55, 0, 25], $vpt
//   [0, 0, 0], $vpd 140: OpenSCAD 2021.01's view on opening a file, and
//   View > Reset View's) or still turned as the kit turns it
//   (view_rotation()): the model then frames its view_box() (the lines
//   above, at the end of each model's file), and follows it as a preset or
//   a slider moves the model, until you turn the view yourself; from then
//   on $vp* are undef and the GUI keeps your view. The command line's
//   viewport is [0, 0, 0], [0, 0, 0], 500 whatever its --camera: it sees
//   undef, which OpenSCAD takes silently (an assigned $vp* warns there:
//   "Viewall and autocenter disabled in favor of $vp*"). Ask once, before
//   assigning $vpr: the file's own $vpr is what it reads after that.
function framing() =
    !is_undef($vpr) && !is_undef($vpt) && !is_undef($vpd)
    && ((norm($vpr - [55, 0, 25]) < 1e-6 && norm($vpt) < 1e-6 && abs($vpd - 140) < 1e-6)
        || norm($vpr - view_rotation()) < 1e-3);

// Function: view_distance()
// Usage:
//   $vpd = _framing ? view_distance(low, high) : undef;
// Description:
//   A $vpd that holds the box [low, high] whole, seen from any side: its
//   bounding sphere inside a cone of 10 degrees about the view's axis (the
//   GUI's field of view is 22.5 degrees high, so the box stays whole in a
//   3D view at least as wide as 0.88 of its height).
// Arguments:
//   low = [x, y, z], the box's low corner.
//   high = [x, y, z], its high corner.
function view_distance(low, high) = norm(high - low) / 2 / sin(10);

// Module: hub()
// Usage:
//   hub(r, w);
// Description:
//   A joint hub: a cylinder of radius `r` and width `w`, centred on the
//   origin, its axis along Y (the axis the models' hinge joints turn about).
// Arguments:
//   r = radius of the hub.
//   w = width of the hub along Y.
// Example:
//   hub(r = 12, w = 22);
module hub(r, w) {
    rotate([90, 0, 0]) cylinder(h = w, r = r, center = true);
}

// Module: slab()
// Usage:
//   slab([x, y, z]);
// Description:
//   A box centred in X and Y, standing on z = 0: the shape of a link that
//   rises from its joint.
// Arguments:
//   size = [x, y, z] extent of the box.
// Example:
//   slab([16, 20, 100]);
module slab(size) {
    translate([-size[0] / 2, -size[1] / 2, 0]) cube(size);
}

// Module: ellipsoid()
// Usage:
//   ellipsoid([rx, ry, rz]);
// Description:
//   A sphere of radius max(r) scaled to the semi-axes `r`, so that it is
//   faceted by its largest radius (a scaled unit sphere would get 5 facets).
// Arguments:
//   r = [rx, ry, rz] semi-axes.
// Example:
//   ellipsoid([20, 12, 35]);
module ellipsoid(r) {
    big = max(r);
    scale([r[0] / big, r[1] / big, r[2] / big]) sphere(r = big);
}

// Module: linear_array()
// Usage:
//   linear_array(count, spacing, axis = [1, 0, 0]) symbol();
// Description:
//   The lecture's linear array: `count` instances of `children()`, the i-th
//   translated by i * spacing along `axis` (a unit vector).
// Arguments:
//   count = number of instances (at least 1).
//   spacing = distance between neighbours, mm.
//   axis = direction of the array. Default: [1, 0, 0].
// Example:
//   linear_array(3, 20) cube(5);
module linear_array(count, spacing, axis = [1, 0, 0]) {
    for (i = [0 : count - 1]) translate(i * spacing * axis) children();
}

// Module: radial_array()
// Usage:
//   radial_array(count, radius) symbol();
// Description:
//   The lecture's radial array: `count` instances of `children()` spaced
//   evenly about the local Z axis, the i-th moved out by `radius` along +X
//   and then turned by 360 * i / count degrees. Orient the whole array with
//   rotate() to put its axis elsewhere.
// Arguments:
//   count = number of instances (at least 1).
//   radius = distance of each instance from the axis, mm.
// Example:
//   radial_array(5, 10) cube([4, 1, 1], center = true);
module radial_array(count, radius) {
    for (i = [0 : count - 1])
        rotate([0, 0, 360 * i / count]) translate([radius, 0, 0]) children();
}
