#pragma once
// fluid_mps results: OUTPUT/fluid_series.csv (+ .h5), particle snapshots in OUTPUT/fluid.h5 with
// fluid.xdmf beside it, and with a body the pressure along its wetted surface at each snapshot
// (OUTPUT/surface.h5 and surface.xdmf: the interface particles as a polyline, with the arc
// length s along the outline, the face pressure p and the outward normal).
#include <memory>
#include <string>
#include <vector>

#include "common/snapshots.hpp"
#include "common/time_series.hpp"
#include "fluid_mps/solver.hpp"

namespace mpsfem::mps {

class Output {
 public:
  Output(const config::Case& cfg, const Scene& scene, const std::string& dir);
  void record(const Solver& s, double dt);
  void snapshot(const Solver& s);
  void flush() { series_->flush(); }

 private:
  const config::Case& cfg_;
  std::unique_ptr<TimeSeries> series_;
  Snapshots snapshots_;
  std::unique_ptr<Snapshots> surface_;  // with a body
  std::vector<double> arc_;  // s of each interface particle, at the middle of its stretch
  // Per pressure sensor, the interface particles it averages over.
  std::vector<std::vector<std::size_t>> sensors_;
  std::vector<double> face_pressure_;  // workspace: the interface's face pressure
  std::vector<double> row_, field_;
  std::vector<int> ints_;
  std::array<std::vector<double>, kDim> normal_;  // snapshot workspace: interface normals
};

}  // namespace mpsfem::mps
