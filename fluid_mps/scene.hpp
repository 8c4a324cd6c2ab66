#pragma once
// Builds the particle scene of a case: tank walls (one wall layer and two ghost layers), water
// blocks on an l0 lattice, and the coupled body as rings of wall and ghost particles.
#include <vector>

#include "case.pb.h"
#include "fluid_mps/particles.hpp"

namespace mpsfem::mps {

struct Scene {
  Particles particles;
  std::array<double, kDim> lower{}, upper{};  // extent of every particle, for the cell grid
  // The coupling interface: the body's wall particles, indices first_body + k.
  std::size_t interface_count = 0;
  std::vector<double> interface_reference, interface_normals, interface_areas;
};

// Throws UserError (naming the case file and field) when the body leaves the tank or the
// resulting scene has no fluid.
Scene build_scene(const config::Case& cfg, const std::string& case_file);

}  // namespace mpsfem::mps
