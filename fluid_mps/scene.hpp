#pragma once
// Builds the particle scene of a case: tank walls (one wall layer and two ghost layers), fixed
// obstacles (blocks and outlines), water blocks on an l0 lattice, and the coupled body (a circle,
// a plate or a polygon) as a wall layer on its wetted surface with ghosts inside.
#include <vector>

#include "case.pb.h"
#include "fluid_mps/particles.hpp"

namespace mpsfem::mps {

struct Scene {
  Particles particles;
  std::array<double, kDim> lower{}, upper{};  // extent of every particle, for the cell grid
  // The tank's inner faces where its wall layer lies: the lower corner, and the upper one
  // rounded to whole l0 from it (its wall layer sits l0 / 2 outside them; the top is open).
  std::array<double, kDim> tank_lower{}, tank_upper{};
  // Particles [first_closed, first_fluid) belong to closed solids (obstacles and the body): a
  // fluid particle nearer to one of their ghosts than to their wall layer got inside.
  std::size_t first_closed = 0;
  // The coupling interface: the body's wall particles, indices first_body + k.
  std::size_t interface_count = 0;
  std::vector<double> interface_reference, interface_normals, interface_areas;
  // How far inside the wetted face each interface particle sits, along its normal.
  std::vector<double> interface_depths;
  // Per interface particle, its two neighbours along the surface (itself at an open end): the
  // chord between them turns with the surface and turns the normal with it.
  std::vector<std::int32_t> interface_neighbors;
};

// The number of particles build_scene makes (water blocks, and the three boundary layers of the
// tank and the solids), from the case alone: to refuse a scene that cannot fit before building.
double estimated_particles(const config::Case& cfg);

// Throws UserError (naming the case file and field) when the body leaves the tank or the
// resulting scene has no fluid.
Scene build_scene(const config::Case& cfg, const std::string& case_file);

}  // namespace mpsfem::mps
