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

// Section: Faceting
//   One rule for every curved face of every model, the rule the comparison's tolerances come from.

// Faceting. The Python side computes its comparison tolerance from the same
// rule (py/armature/meshes/faceting.py); a test holds the two equal.
$fn = 0;
$fa = 6;
$fs = 1;

// Section: Nodes and colours
//   A node marks its part (to render it alone, or read its frame back); each part takes its symbol's colour.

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

// Section: The GUI's view
//   How a model's file frames it when the GUI opens it: the four lines at its end call these.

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

// Section: Symbols
//   The shapes the models are made of, beside OpenSCAD's own cube, cylinder and sphere; each has its
//   build123d twin of the same name and arguments (py/armature/solids/shapes.py).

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

// Module: tube()
// Usage:
//   tube(h, r, ir, [center]);
// Description:
//   A cylinder with a bore: the cylinder of radius `r` along Z, from z = 0 to
//   `h` (or centred on z = 0), with a coaxial hole of radius `ir` right
//   through it. Both circles are faceted by their own radius.
// Arguments:
//   h = height, mm (> 0).
//   r = outer radius, mm.
//   ir = inner radius (the bore), mm; 0 < ir < r.
//   center = centre it on z = 0 instead. Default: false
// Example:
//   tube(h = 20, r = 10, ir = 8);
module tube(h, r, ir, center = false) {
    assert(h > 0 && ir > 0 && ir < r, str("tube(h = ", h, ", r = ", r, ", ir = ", ir, "): need h > 0 and 0 < ir < r"));
    translate([0, 0, center ? -h / 2 : 0]) difference() {
        cylinder(h = h, r = r);
        translate([0, 0, -1]) cylinder(h = h + 2, r = ir);
    }
}

// Module: torus()
// Usage:
//   torus(r_maj, r_min);
// Description:
//   A ring about the Z axis, centred on the origin: the circle of radius
//   `r_min` at distance `r_maj` from the axis, swept round it by
//   rotate_extrude(). OpenSCAD facets the tube's circle by `r_min` and the
//   sweep by the outline's largest X, `r_maj + r_min` (checked against
//   OpenSCAD 2021.01 and 2025: fragments(r_maj + r_min) steps round the axis).
// Arguments:
//   r_maj = distance of the tube's centre from the axis, mm.
//   r_min = radius of the tube, mm; 0 < r_min < r_maj.
// Example:
//   torus(r_maj = 20, r_min = 4);
module torus(r_maj, r_min) {
    assert(r_min > 0 && r_min < r_maj, str("torus(r_maj = ", r_maj, ", r_min = ", r_min, "): need 0 < r_min < r_maj"));
    rotate_extrude() translate([r_maj, 0]) circle(r = r_min);
}

// Function: geosphere_triangles()
// Usage:
//   tris = geosphere_triangles(r, subdivisions);
// Description:
//   The triangles of an icosphere: the regular icosahedron (its 12 corners
//   (0, +-1, +-phi) and their cyclic permutations, on the unit sphere), each
//   triangle split into four `subdivisions` times at the midpoints of its
//   edges pushed out onto the unit sphere, then scaled by `r`.
//   20 * 4^subdivisions triangles, each [a, b, c] counter-clockwise seen from
//   outside. py/armature/solids/shapes.py builds the same points in the same order.
// Arguments:
//   r = radius of the sphere through every corner, mm.
//   subdivisions = how many times each triangle is split (0: the icosahedron).
function geosphere_triangles(r, subdivisions) =
    [for (t = _geo_split(_ICOSAHEDRON_TRIANGLES, subdivisions)) [for (p = t) r * p]];

_GOLDEN = (1 + sqrt(5)) / 2;
_ICOSAHEDRON_CORNERS = [for (p = [[-1, _GOLDEN, 0], [1, _GOLDEN, 0], [-1, -_GOLDEN, 0], [1, -_GOLDEN, 0],
                                  [0, -1, _GOLDEN], [0, 1, _GOLDEN], [0, -1, -_GOLDEN], [0, 1, -_GOLDEN],
                                  [_GOLDEN, 0, -1], [_GOLDEN, 0, 1], [-_GOLDEN, 0, -1], [-_GOLDEN, 0, 1]])
                        p / norm(p)];
_ICOSAHEDRON_FACES = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
                      [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
                      [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
                      [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]];
_ICOSAHEDRON_TRIANGLES = [for (f = _ICOSAHEDRON_FACES) [for (i = f) _ICOSAHEDRON_CORNERS[i]]];

function _geo_unit(v) = v / norm(v);
function _geo_split(tris, n) = n <= 0 ? tris : _geo_split(
    [for (t = tris) let(a = t[0], b = t[1], c = t[2],
                        ab = _geo_unit(a + b), bc = _geo_unit(b + c), ca = _geo_unit(c + a))
        each [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]], n - 1);

// Module: geosphere()
// Usage:
//   geosphere(r, [subdivisions]);
// Description:
//   An icosphere: the polyhedron of geosphere_triangles(r, subdivisions),
//   centred on the origin, every corner on the sphere of radius `r`. It is a
//   polyhedron, not a faceted sphere: $fn, $fa and $fs do not change it, and
//   build123d's twin (shapes.geosphere) is the same polyhedron, plane for
//   plane. Corners shared by neighbouring triangles are computed the same way
//   (a + b is b + a), so the faces close.
// Arguments:
//   r = radius, mm (> 0).
//   subdivisions = 0 (the icosahedron, 20 faces) to 5 (20480). Default: 2 (320 faces)
// Example:
//   geosphere(r = 10, subdivisions = 3);
module geosphere(r, subdivisions = 2) {
    assert(r > 0 && subdivisions >= 0 && subdivisions <= 5 && subdivisions == floor(subdivisions),
           str("geosphere(r = ", r, ", subdivisions = ", subdivisions, "): need r > 0 and a whole 0 to 5"));
    tris = geosphere_triangles(r, subdivisions);
    // polyhedron() wants each face clockwise seen from outside: [a, c, b].
    polyhedron(points = [for (t = tris) each t], faces = [for (i = [0 : len(tris) - 1]) [3 * i, 3 * i + 2, 3 * i + 1]]);
}

// Module: teapot()
// Usage:
//   teapot(size);
// Description:
//   A teapot standing on z = 0, its spout toward +X and its handle toward -X,
//   built from the other symbols (`size` is the body's radius, s):
//   a foot cylinder(h = 0.12 s, r = 0.6 s); the body, ellipsoid([s, s, 0.75 s])
//   centred at z = 0.8 s; the spout, a cone (r 0.2 s to 0.08 s, 0.95 s long)
//   from (0.6 s, 0, 0.55 s) tilted 50 degrees toward +X; the handle, a torus
//   (r_maj 0.4 s, r_min 0.08 s) upright in the XZ plane centred at
//   (-0.9 s, 0, 0.8 s), cut at x = -0.75 s so that only its outer part shows
//   (a torus segment; its cut ends lie inside the body); the lid, a disc
//   (r 0.56 s, 0.06 s thick) at z = 1.45 s and a cone (r 0.45 s to 0.2 s)
//   from z = 1.5 s into the disc up to 1.61 s; the knob, a sphere (r 0.1 s) at
//   z = 1.66 s. Pieces that meet overlap, never just touch (a touching face
//   is an exact float equality that holds at one size and not another).
//   The whole is 1.72 s high, 2.7 s long, 2 s wide.
// Arguments:
//   size = the body's radius, mm (> 0).
// Example:
//   teapot(size = 20);
module teapot(size) {
    assert(size > 0, str("teapot(size = ", size, "): the size must be positive"));
    s = size;
    cylinder(h = 0.12 * s, r = 0.6 * s);
    translate([0, 0, 0.8 * s]) ellipsoid([s, s, 0.75 * s]);
    translate([0.6 * s, 0, 0.55 * s]) rotate([0, 50, 0]) cylinder(h = 0.95 * s, r1 = 0.2 * s, r2 = 0.08 * s);
    intersection() {
        translate([-0.9 * s, 0, 0.8 * s]) rotate([90, 0, 0]) torus(r_maj = 0.4 * s, r_min = 0.08 * s);
        translate([-1.5 * s, -0.1 * s, 0.3 * s]) cube([0.75 * s, 0.2 * s, s]);
    }
    translate([0, 0, 1.45 * s]) cylinder(h = 0.06 * s, r = 0.56 * s);
    translate([0, 0, 1.5 * s]) cylinder(h = 0.11 * s, r1 = 0.45 * s, r2 = 0.2 * s);  // 0.01 s into the disc
    translate([0, 0, 1.66 * s]) sphere(r = 0.1 * s);
}
