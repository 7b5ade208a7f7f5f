// The lecture's symbol set, as scad/lib/armature.scad draws it: the picture
// docs/pictures/symbols.png (`armature pictures` renders it with the kit's
// OpenSCAD runner; py/armature/solids/shapes.py has the build123d twin of each).
// Back row: cone, sphere, geosphere, teapot; front row: box, tube, cylinder,
// torus. Each stands on z = 0 with its name on the floor in front of it.

/* [Hidden] */
part = "all";
show_frames = false;

include <../scad/lib/armature.scad>

SPACING = 60;

module label(name) {
    translate([0, -24, 0]) color("dimgray") linear_extrude(1)
        text(name, size = 6, halign = "center", valign = "center", font = "DejaVu Sans");
}

module at(i, j, name, colour) {
    translate([(i - 1.5) * SPACING, (0.5 - j) * 1.3 * SPACING, 0]) {
        color(colour) children();
        label(name);
    }
}

at(0, 0, "cone", "orange") cylinder(h = 36, r1 = 18, r2 = 0);
at(1, 0, "sphere", "royalblue") translate([0, 0, 18]) sphere(r = 18);
at(2, 0, "geosphere", "steelblue") translate([0, 0, 18]) geosphere(r = 18, subdivisions = 1);
at(3, 0, "teapot", "gold") translate([3, 0, 0]) teapot(size = 19);
at(0, 1, "box", "slategray") translate([0, 0, 15]) cube(30, center = true);
at(1, 1, "tube", "bisque") tube(h = 30, r = 16, ir = 11);
at(2, 1, "cylinder", "navy") cylinder(h = 30, r = 16);
at(3, 1, "torus", "gray") translate([0, 0, 6]) torus(r_maj = 16, r_min = 6);
