#pragma once
// A structure's section meshed by Gmsh, read through Gmsh's own API: a .msh file, or a .geo
// script that Gmsh meshes in 2D on reading. Plane elements need quadrilaterals (Recombine in the
// .geo); physical groups name the wetted boundary and the supports.
#include <array>
#include <map>
#include <string>
#include <vector>

namespace mpsfem {

struct SectionMesh {
  std::vector<double> x, y;               // nodes
  std::vector<std::array<int, 4>> quads;  // counter-clockwise
  // The outer boundary's nodes in counter-clockwise order (edges of one quad only, the loop of
  // largest area): the body's wetted outline.
  std::vector<int> outline;
  // Nodes of each named physical group of points or curves.
  std::map<std::string, std::vector<int>> groups;
};

// Throws UserError naming `path` (and `field`, the case field that named it) for a file Gmsh
// cannot read, a mesh without quadrilaterals or with other 2D elements, or one whose boundary is
// not one closed outer loop.
SectionMesh read_section_mesh(const std::string& path, const std::string& field);

// `field` names a file relative to the case file at `case_path`: the path to open.
std::string beside_case(const std::string& case_path, const std::string& file);

}  // namespace mpsfem
