// The paper's shell as a Gmsh section, centred 0.363 m above the tank's floor (one l0 above the
// water of the coarse cases): outer radius 55 mm, 2 mm wall, 100 quadrilaterals around and one
// through the wall (structured: transfinite, recombined). The outer face is the physical curve
// "wetted"; its lowest and highest points are "keel" and "top".
SetFactory("Built-in");
ri = 0.053; ro = 0.055; quarter = 25; cy = 0.363;
Point(1) = {0, cy, 0};
Point(2) = {ri, cy, 0}; Point(3) = {0, cy + ri, 0}; Point(4) = {-ri, cy, 0}; Point(5) = {0, cy - ri, 0};
Point(6) = {ro, cy, 0}; Point(7) = {0, cy + ro, 0}; Point(8) = {-ro, cy, 0}; Point(9) = {0, cy - ro, 0};
Circle(1) = {2, 1, 3}; Circle(2) = {3, 1, 4}; Circle(3) = {4, 1, 5}; Circle(4) = {5, 1, 2};
Circle(5) = {6, 1, 7}; Circle(6) = {7, 1, 8}; Circle(7) = {8, 1, 9}; Circle(8) = {9, 1, 6};
Line(9) = {2, 6}; Line(10) = {3, 7}; Line(11) = {4, 8}; Line(12) = {5, 9};
Curve Loop(1) = {9, 5, -10, -1}; Plane Surface(1) = {1};
Curve Loop(2) = {10, 6, -11, -2}; Plane Surface(2) = {2};
Curve Loop(3) = {11, 7, -12, -3}; Plane Surface(3) = {3};
Curve Loop(4) = {12, 8, -9, -4}; Plane Surface(4) = {4};
Transfinite Curve{1:8} = quarter + 1;
Transfinite Curve{9:12} = 2;
Transfinite Surface{1:4};
Recombine Surface{1:4};
Physical Curve("wetted") = {5, 6, 7, 8};
Physical Point("keel") = {9};
Physical Point("top") = {7};
Physical Surface("wall") = {1, 2, 3, 4};
