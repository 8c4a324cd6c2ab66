#pragma once
// The structure's finite element mesh, generated from the case: a ring around the body (the
// cylindrical shell) or a clamped beam, of frame or plane elements, or frames along a strip's
// mid-line held by supports.
#include <array>
#include <vector>

#include "case.pb.h"

namespace mpsfem::fem {

struct Mesh {
  int dofs_per_node = 3;                   // 3 for frames (u, v, theta), 2 for plane elements
  std::vector<double> x, y;                // reference node positions
  std::vector<std::array<int, 2>> frames;  // node pairs
  std::vector<std::array<int, 4>> quads;   // counter-clockwise
  std::vector<int> fixed_dofs;
  double thickness = 0.0;  // of the ring's wall or the beam's section
  // The wetted surface: points in order along it, each riding on a node at a fixed reference
  // offset (frames: from the mid-line out to the face, turning with the node; plane elements:
  // none, the node lies on the face), with outward normals, wetted length per point, and
  // segments (pairs of point indices) that carry the pressure.
  std::vector<int> interface;
  std::vector<double> interface_offsets;
  std::vector<double> interface_normals, interface_areas;
  std::vector<unsigned> segments;
  // Nodes through which the ring's diameters are measured (0, 90, 180, 270 degrees), or -1.
  std::array<int, 4> diameter_nodes{-1, -1, -1, -1};
  std::vector<int> tip_nodes;  // free end of a beam
  // Displacement probes: the node nearest to each, and the direction of dn there (a strip's
  // mid-line's left normal; a Gmsh mesh's outward normal on its outline, zero inside).
  std::vector<int> probe_nodes;
  std::vector<double> probe_normals;
  double min_edge = 0.0;  // shortest element edge, for Eq. 21

  int nodes() const { return static_cast<int>(x.size()); }
  int dofs() const { return nodes() * dofs_per_node; }
};

Mesh build_mesh(const config::Case& cfg);

}  // namespace mpsfem::fem
