#include "fluid_mps/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/clock.hpp"
#include "common/error.hpp"
#include "common/kernel.hpp"
#include "fluid_mps/operators.hpp"

namespace mpsfem::mps {

namespace {

bool is_boundary(Kind k) {
  return k != Kind::Fluid;
}

}  // namespace

Solver::Solver(const config::Case& cfg, Scene scene)
    : cfg_(cfg),
      scene_(std::move(scene)),
      ps_(scene_.particles),
      model_(lattice_model(cfg.fluid())),
      pressure_solver_(cfg.fluid().ppe_preconditioner()),
      tank_(cfg) {
  double height = 0.0;
  for (const config::Rectangle& w : cfg.fluid().water())
    height = std::max(height, w.upper().y() - cfg.fluid().tank().lower().y());
  reference_speed_ = std::sqrt(2.0 * std::hypot(cfg.gravity().x(), cfg.gravity().y()) * height);
  scene_speed_ = std::max(reference_speed_, std::hypot(cfg.body().initial_velocity().x(),
                                                       cfg.body().initial_velocity().y()));
  runaway_speed_ =
      cfg.fluid().max_velocity() > 0.0 ? cfg.fluid().max_velocity() : 10.0 * scene_speed_;
  neighbors_.configure(model_.re_lap, scene_.lower, scene_.upper);
  for (auto& s : scratch_) s.resize(ps_.size());
  row_of_.resize(ps_.size());
  body_normals_ = scene_.interface_normals;
  for (std::size_t i = ps_.first_body; i < ps_.first_fluid; ++i)
    for (int d = 0; d < kDim; ++d) {
      body_reference_.push_back(ps_.r[d][i]);
      ps_.u[d][i] = d == 0 ? cfg.body().initial_velocity().x() : cfg.body().initial_velocity().y();
    }
}

double Solver::max_speed() const {
  double u2 = 0.0;
  const std::size_t n = ps_.size();
#pragma omp parallel for reduction(max : u2) schedule(static)
  for (std::size_t i = ps_.first_body; i < n; ++i) {
    double s = 0.0;
    for (int d = 0; d < kDim; ++d) s += ps_.u[d][i] * ps_.u[d][i];
    u2 = std::max(u2, s);
  }
  return std::sqrt(u2);
}

double Solver::step_over(double time, double dt) const {
  // time is in l0 / U; 0, or a scene with nothing to set U (no gravity, no body speed), leaves
  // the per-step weights
  return time > 0.0 && scene_speed_ > 0.0 ? dt * scene_speed_ / (time * model_.l0)
                                          : std::numeric_limits<double>::infinity();
}

double Solver::stable_dt() const {
  const double c = cfg_.fluid().cfl(), l0 = model_.l0;
  // Eq. 20, with u_max no lower than the free-fall speed over the water's height: a still scene
  // (u = 0) must not take steps that the coming motion cannot. A droplet with no particle in
  // its support (n = 0 at the last step) only has to stay from jumping past the support's edge
  // in one step: it moves at most l0, not C l0, which keeps one stray droplet from setting the
  // step of the whole scene.
  double speed = 0.0, droplet = 0.0;
  const std::size_t n = ps_.size();
#pragma omp parallel for reduction(max : speed, droplet) schedule(static)
  for (std::size_t i = ps_.first_body; i < n; ++i) {
    double u2 = 0.0;
    for (int d = 0; d < kDim; ++d) u2 += ps_.u[d][i] * ps_.u[d][i];
    if (i >= ps_.first_fluid && neighbors_built_ && ps_.n[i] == 0.0)
      droplet = std::max(droplet, u2);
    else
      speed = std::max(speed, u2);
  }
  speed = std::sqrt(speed);
  droplet = std::sqrt(droplet);
  const double dt =
      std::min(c * l0 / std::max(speed, reference_speed_),
               droplet > 0.0 ? l0 / droplet : std::numeric_limits<double>::infinity());
  const double fixed = cfg_.fluid().fixed_dt();
  if (fixed > 0.0) {
    if (fixed > dt) {
      std::ostringstream os;
      os << "fluid.fixed_dt = " << fixed << " exceeds the CFL limit " << dt
         << " of Eq. 20 (C = " << c << ", u_max = " << speed << " m/s) at t = " << time_;
      throw UserError(os.str());
    }
    return fixed;
  }
  return dt;
}

void Solver::set_body_motion(std::span<const double> displacement, std::span<const double> velocity,
                             double lead) {
  // Wall particles take their own value; ghosts interpolate between the two they follow.
  for (std::size_t i = ps_.first_body; i < ps_.first_fluid; ++i) {
    const std::size_t b = i - ps_.first_body;
    const bool wall = ps_.kind[i] == Kind::Wall;
    const std::size_t ka = wall ? b : ps_.parent_a[i] - ps_.first_body;
    const std::size_t kb = wall ? b : ps_.parent_b[i] - ps_.first_body;
    const double w = wall ? 0.0 : ps_.parent_weight[i];
    for (int d = 0; d < kDim; ++d) {
      ps_.u[d][i] = (1.0 - w) * velocity[ka * kDim + d] + w * velocity[kb * kDim + d];
      ps_.r[d][i] = body_reference_[b * kDim + d] + (1.0 - w) * displacement[ka * kDim + d] +
                    w * displacement[kb * kDim + d] - lead * ps_.u[d][i];
    }
  }
  // Each normal turns by the angle its surface chord has turned.
  for (std::size_t k = 0; turning_normals_ && k < scene_.interface_count; ++k) {
    const std::size_t a = scene_.interface_neighbors[2 * k];
    const std::size_t b = scene_.interface_neighbors[2 * k + 1];
    const double x0 = body_reference_[b * kDim] - body_reference_[a * kDim];
    const double y0 = body_reference_[b * kDim + 1] - body_reference_[a * kDim + 1];
    const double x1 = ps_.r[0][ps_.first_body + b] - ps_.r[0][ps_.first_body + a];
    const double y1 = ps_.r[1][ps_.first_body + b] - ps_.r[1][ps_.first_body + a];
    const double turn = std::atan2(x0 * y1 - y0 * x1, x0 * x1 + y0 * y1);
    const double c = std::cos(turn), s = std::sin(turn);
    const double nx = scene_.interface_normals[k * kDim];
    const double ny = scene_.interface_normals[k * kDim + 1];
    body_normals_[k * kDim] = c * nx - s * ny;
    body_normals_[k * kDim + 1] = s * nx + c * ny;
  }
}

void Solver::explicit_step(double dt) {
  const double nu = cfg_.fluid().kinematic_viscosity();
  const std::size_t n = ps_.size();
  // Viscous term by Eq. 6 on the neighbour lists of the previous step (skipped when nu = 0).
  if (nu > 0.0 && neighbors_built_) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = ps_.first_fluid; i < n; ++i) {
      const Vec lap = laplacian<kDim>(ps_, neighbors_, i, model_.re_lap, model_.n0_lap,
                                      model_.lambda, [&](std::int32_t j) {
                                        Vec u;
                                        for (int d = 0; d < kDim; ++d) u[d] = ps_.u[d][j];
                                        return u;
                                      });
      for (int d = 0; d < kDim; ++d) scratch_[d][i] = nu * lap[d];
    }
  } else {
    for (auto& s : scratch_) std::fill(s.begin() + ps_.first_fluid, s.end(), 0.0);
  }
  // Gravity, and in a moving tank the frame's forces (common/tank_motion.hpp), at the step's
  // start; only a rolling tank's depend on the particle.
  static_assert(kDim == 2, "the tank's roll is the plane's rotation");
  const TankMotion::Frame frame = tank_.frame(time_);
  const bool rolling = frame.omega != 0.0 || frame.alpha != 0.0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = ps_.first_fluid; i < n; ++i) {
    const auto f = rolling
                       ? frame.body_force({ps_.r[0][i], ps_.r[1][i]}, {ps_.u[0][i], ps_.u[1][i]})
                       : frame.uniform;
    for (int d = 0; d < kDim; ++d) {
      ps_.u[d][i] += dt * (scratch_[d][i] + f[d]);
      ps_.r[d][i] += dt * ps_.u[d][i];
    }
  }
  // The body moves with the velocity the structure prescribed for this step.
  for (std::size_t i = ps_.first_body; i < ps_.first_fluid; ++i)
    for (int d = 0; d < kDim; ++d) ps_.r[d][i] += dt * ps_.u[d][i];
}

void Solver::collide(double dt) {
  const double reach = cfg_.fluid().collision_distance() * model_.l0, reach2 = reach * reach;
  const double e = cfg_.fluid().collision_restitution();
  const std::size_t n = ps_.size();
  // Pairs closer than `reach` and approaching lose their approach velocity (partly, e):
  // fluid pairs share the impulse, a boundary particle takes none of it.
#pragma omp parallel for schedule(static)
  for (std::size_t i = ps_.first_fluid; i < n; ++i) {
    double du[kDim] = {};
    for (const std::int32_t* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
      const std::int32_t j = *jp;
      double dx[kDim], r2 = 0.0, vn = 0.0;
      for (int d = 0; d < kDim; ++d) {
        dx[d] = ps_.r[d][j] - ps_.r[d][i];
        r2 += dx[d] * dx[d];
      }
      if (r2 >= reach2 || r2 == 0.0) continue;
      for (int d = 0; d < kDim; ++d) vn += (ps_.u[d][i] - ps_.u[d][j]) * dx[d];
      if (vn <= 0.0) continue;  // separating
      const double share = is_boundary(ps_.kind[j]) ? 1.0 : 0.5;
      for (int d = 0; d < kDim; ++d) du[d] -= share * (1.0 + e) * vn / r2 * dx[d];
    }
    for (int d = 0; d < kDim; ++d) scratch_[d][i] = du[d];
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = ps_.first_fluid; i < n; ++i)
    for (int d = 0; d < kDim; ++d) {
      ps_.u[d][i] += scratch_[d][i];
      ps_.r[d][i] += dt * scratch_[d][i];
    }
}

void Solver::number_density_and_surface() {
  const config::Fluid& f = cfg_.fluid();
  const std::size_t n = ps_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec asymmetry;
    ps_.n[i] = number_density(ps_, neighbors_, i, model_.re_small, model_.n0_small, asymmetry);
    if (ps_.kind[i] == Kind::Ghost) continue;
    const double ratio = ps_.n[i] / model_.n0_small;
    bool surface = ratio < f.surface_density();  // Eq. 10
    if (!surface && ratio <= f.interior_density()) {
      double f2 = 0.0;
      for (int d = 0; d < kDim; ++d) f2 += asymmetry[d] * asymmetry[d];
      surface = std::sqrt(f2) > f.surface_asymmetry() * model_.f0;  // Eq. 11
    }
    ps_.surface[i] = surface;
  }
}

void Solver::assemble_ppe(double dt) {
  const config::Fluid& f = cfg_.fluid();
  const std::size_t n = ps_.size();
  // Rows in cell order, the walls' particles among the fluid's as they lie, so that a row's
  // neighbours are near it in the numbering: the matrix's bandwidth is then about two rows of
  // cells (in particle order the walls, stored first, reach the last fluid rows).
  std::int32_t rows = 0;
  particle_of_row_.resize(n);  // its first `rows` entries are used
  for (const std::int32_t i : neighbors_.by_cell()) {
    const bool unknown = ps_.kind[i] != Kind::Ghost && !ps_.surface[i];
    row_of_[i] = unknown ? rows : -1;
    if (unknown) particle_of_row_[rows++] = i;
  }
  ppe_.row.resize(rows + 1);
  rhs_.resize(rows);
  unknowns_.resize(rows);
  // The matrix is symmetric: only its upper triangle is stored. Row sizes first: the diagonal
  // plus every unknown neighbour within the Laplacian radius with a later row.
#pragma omp parallel for schedule(static)
  for (std::int32_t row = 0; row < rows; ++row) {
    std::int64_t count = 1;
    for_each_within(ps_, neighbors_, particle_of_row_[row], model_.re_lap,
                    [&](std::int32_t j, const Vec&, double, double) { count += row_of_[j] > row; });
    ppe_.row[row + 1] = count;
  }
  ppe_.row[0] = 0;
  for (std::int32_t row = 0; row < rows; ++row) ppe_.row[row + 1] += ppe_.row[row];
  ppe_.col.resize(ppe_.row[rows]);
  ppe_.val.resize(ppe_.row[rows]);

  // The Laplacian (negated, so that the matrix is positive definite) and the mixed source of Eq. 8,
  // with its two weights per unit time below their per-step ceilings. A step takes the velocity
  // divergence to D = (1 - alpha) D* + gamma e / dt, e = (n - n0) / n0 and de/dt = -D: with
  // alpha = dt / tau and gamma = (dt / tau_n)^2 that is a step of the damped oscillator
  // e'' = -e' / tau - e / tau_n^2, whose rates do not depend on the step.
  const double rho = f.density(),
               alpha = std::min(f.divergence_relaxation(),
                                step_over(f.divergence_relaxation_time(), dt)),
               gamma = std::min(f.gamma(), std::pow(step_over(f.density_relaxation_time(), dt), 2));
  const bool number_density_rate = f.source_divergence() == config::Fluid::NUMBER_DENSITY_RATE;
  const bool compensating = f.error_compensating_source();
#pragma omp parallel for schedule(static)
  for (std::int32_t row = 0; row < rows; ++row) {
    const std::size_t i = particle_of_row_[row];
    const std::int64_t begin = ppe_.row[row] + 1, end = ppe_.row[row + 1];
    std::int64_t k = begin;
    double diag = 0.0;
    // Eq. 6 coefficients (or the higher-order Laplacian's); ghosts are not in the PPE (their
    // pressure is interpolated afterwards).
    for_each_within(ps_, neighbors_, i, model_.re_lap,
                    [&](std::int32_t j, const Vec&, double r, double w) {
                      if (ps_.kind[j] == Kind::Ghost) return;
                      const float a = static_cast<float>(model_.ppe_coefficient(r, w));
                      diag += a;  // the sum of the stored coefficients: row sums stay exact
                      if (row_of_[j] > row) {
                        ppe_.col[k] = row_of_[j];
                        ppe_.val[k++] = -a;
                      }
                    });
    ppe_.col[begin - 1] = row;
    ppe_.val[begin - 1] = dominant_diagonal(diag);
    // Sort the row by column (insertion sort: rows are short and nearly sorted).
    for (std::int64_t a = begin + 1; a < end; ++a) {
      const std::int32_t c = ppe_.col[a];
      const float v = ppe_.val[a];
      std::int64_t b = a;
      for (; b > begin && ppe_.col[b - 1] > c; --b) {
        ppe_.col[b] = ppe_.col[b - 1];
        ppe_.val[b] = ppe_.val[b - 1];
      }
      ppe_.col[b] = c;
      ppe_.val[b] = v;
    }
    const double div =
        number_density_rate
            ? number_density_rate_divergence(ps_, neighbors_, i, model_.re_small, model_.rate_norm)
            : velocity_divergence(ps_, neighbors_, i, model_.re_small, model_.n0_small);
    const double e = (ps_.n[i] - model_.n0_small) / model_.n0_small;
    // Eq. 8's weights, or Khayyer & Gotoh 2011's error-compensating ones (ECS), per particle.
    const double divergence_weight = compensating ? 1.0 + std::fabs(e) : alpha * (1.0 - gamma),
                 density_weight = compensating ? std::fabs(dt * div) : gamma;
    const double source = divergence_weight * rho / dt * div - density_weight * rho / (dt * dt) * e;
    rhs_[row] = -source;
    unknowns_[row] = ps_.p[i];  // warm start
  }
}

void Solver::solve_ppe() {
  const config::Fluid& f = cfg_.fluid();
  stats_ = pressure_solver_.solve(ppe_, rhs_, unknowns_, f.ppe_tolerance(), f.ppe_max_iterations());
  if (!stats_.converged) {
    std::ostringstream os;
    os << "pressure Poisson equation did not converge at step " << steps_ << ", t = " << time_
       << ": residual " << stats_.residual << " after " << stats_.iterations
       << " iterations (fluid.ppe_max_iterations = " << f.ppe_max_iterations() << ")";
    throw UserError(os.str());
  }
  // Water holds no tension here: negative pressures (from under-dense particles near the
  // surface) are set to zero, the usual MPS practice, which also keeps Eq. 4 repulsive.
  const std::size_t n = ps_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (ps_.kind[i] != Kind::Ghost)
      ps_.p[i] = row_of_[i] >= 0 ? std::max(unknowns_[row_of_[i]], 0.0) : 0.0;
}

void Solver::ghost_pressure() {
  const double rho = cfg_.fluid().density();
  const std::size_t n = ps_.size();
  // Kernel average of the wall and fluid pressures around, carried to the ghost's depth by the
  // hydrostatic gradient rho f (f: gravity, and the frame's forces on the ghost at rest in the
  // tank's frame).
  const TankMotion::Frame frame = tank_.frame(time_);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (ps_.kind[i] != Kind::Ghost) continue;
    const auto f = frame.body_force({ps_.r[0][i], ps_.r[1][i]}, {0.0, 0.0});
    double sum = 0.0, wsum = 0.0;
    for (const std::int32_t* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
      const std::int32_t j = *jp;
      if (ps_.kind[j] == Kind::Ghost) continue;
      double dx[kDim], r2 = 0.0, hydro = 0.0;
      for (int d = 0; d < kDim; ++d) {
        dx[d] = ps_.r[d][i] - ps_.r[d][j];
        r2 += dx[d] * dx[d];
        hydro += rho * f[d] * dx[d];
      }
      const double w = kernel_weight(std::sqrt(r2), model_.re_small);
      sum += w * (ps_.p[j] + hydro);
      wsum += w;
    }
    ps_.p[i] = wsum > 0.0 ? std::max(sum / wsum, 0.0) : 0.0;
  }
}

void Solver::correct(double dt) {
  const double rho = cfg_.fluid().density();
  const std::size_t n = ps_.size();
  // Eq. 4 with the pair sum p_j + p_i, with p_j - min(p) of the support, or with the pair sum
  // above that minimum, p_j + p_i - 2 min(p); with fluid.gradient_correction times Khayyer &
  // Gotoh's corrective matrix wherever the support is well posed.
  const auto form = cfg_.fluid().gradient_form();
  const bool corrected = cfg_.fluid().gradient_correction();
  const double well_posed = cfg_.fluid().gradient_correction_determinant();
  auto pressure = [&](std::int32_t j) { return ps_.p[j]; };
#pragma omp parallel for schedule(static)
  for (std::size_t i = ps_.first_fluid; i < n; ++i) {
    double lowest = ps_.p[i];
    if (form != config::Fluid::PAIR_SUM)
      for_each_within(
          ps_, neighbors_, i, model_.re_small,
          [&](std::int32_t j, const Vec&, double, double) { lowest = std::min(lowest, ps_.p[j]); });
    const double base = form == config::Fluid::PAIR_SUM           ? ps_.p[i]
                        : form == config::Fluid::MINIMUM_PRESSURE ? -lowest
                                                                  : ps_.p[i] - 2.0 * lowest;
    Vec g = gradient(ps_, neighbors_, i, model_.re_small, model_.n0_small, pressure, base);
    if (corrected && !ps_.surface[i]) {
      const auto m = moment_matrix(ps_, neighbors_, i, model_.re_small, model_.n0_small);
      if (m.determinant() > well_posed) {
        Eigen::Map<Eigen::Matrix<double, kDim, 1>> v(g.data());
        v = m.ldlt().solve(Eigen::Matrix<double, kDim, 1>(v));
      }
    }
    for (int d = 0; d < kDim; ++d) scratch_[d][i] = g[d];
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = ps_.first_fluid; i < n; ++i)
    for (int d = 0; d < kDim; ++d) {
      const double du = -dt / rho * scratch_[d][i];
      ps_.u[d][i] += du;
      ps_.r[d][i] += dt * du;
    }
}

void Solver::reorder_fluid() {
  neighbors_.cell_order(ps_, ps_.first_fluid, ps_.size(), order_);
  const std::size_t first = ps_.first_fluid, count = order_.size();
  std::vector<double>& buffer = scratch_[0];  // free between the step's phases
  for_each_state_field(ps_, [&](const char*, std::vector<double>& v) {
    for (std::size_t k = 0; k < count; ++k) buffer[k] = v[order_[k]];
    std::copy(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(count),
              v.begin() + first);
  });
  // kind, surface and parents are uniform over the fluid range, or recomputed each step.
}

void Solver::fail(const char* who, std::size_t i, const std::string& what) const {
  std::ostringstream os;
  os << who << " " << i << " at (" << ps_.r[0][i] << ", " << ps_.r[1][i] << "): " << what
     << " at step " << steps_ << ", t = " << time_;
  throw UserError(os.str());
}

void Solver::check_health() const {
  const auto& t = cfg_.fluid().tank();
  const double l0 = model_.l0;
  // Through a wall or the floor (fluid cannot be: keep_in_tank puts it back); spray that flies
  // out over the top of a wall is drained.
  auto outside = [&](double x, double y) {
    return ((x < t.lower().x() - l0 || x > t.upper().x() + l0) && y < t.upper().y()) ||
           y < t.lower().y() - l0;
  };
  // The body's wall particles must stay inside the tank.
  for (std::size_t k = 0; k < scene_.interface_count; ++k) {
    const std::size_t i = ps_.first_body + k;
    if (!std::isfinite(ps_.r[0][i]) || !std::isfinite(ps_.r[1][i]) ||
        outside(ps_.r[0][i], ps_.r[1][i]))
      fail("body particle", i, "the body left the tank");
  }
  // The first fluid particle (lowest index, whatever the thread count) that is not finite, and
  // the first faster than the runaway limit (reported last: a body or tank breach usually flings
  // particles too, and is the better diagnosis).
  const std::size_t n = ps_.size();
  const double limit2 = runaway_speed_ * runaway_speed_;
  auto finite = [&](std::size_t i) {
    return std::isfinite(ps_.r[0][i]) && std::isfinite(ps_.r[1][i]) && std::isfinite(ps_.u[0][i]) &&
           std::isfinite(ps_.u[1][i]) && std::isfinite(ps_.p[i]);
  };
  std::size_t broken = n, runaway = n;
#pragma omp parallel for schedule(static) reduction(min : broken, runaway)
  for (std::size_t i = ps_.first_fluid; i < n; ++i) {
    const double u = ps_.u[0][i], v = ps_.u[1][i];
    if (!finite(i)) broken = std::min(broken, i);
    if (u * u + v * v > limit2) runaway = std::min(runaway, i);
  }
  if (broken < n) fail("fluid particle", broken, "a non-finite value");
  // Inside a closed solid (an obstacle or the body): nearer to one of its ghosts than to any of
  // its wall particles, which are its outermost layer.
  const std::size_t closed = scene_.first_closed, solids_end = ps_.first_fluid;
  std::int64_t inside = -1, solid = -1;
  if (closed < solids_end) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = ps_.first_fluid; i < n; ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      std::int32_t which = -1;
      for (const std::int32_t* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
        const std::size_t j = *jp;
        if (j < closed || j >= solids_end) continue;
        const double dx = ps_.r[0][j] - ps_.r[0][i], dy = ps_.r[1][j] - ps_.r[1][i];
        const double r2 = dx * dx + dy * dy;
        if (r2 < nearest) {
          nearest = r2;
          which = *jp;
        }
      }
      if (which >= 0 && ps_.kind[which] == Kind::Ghost) {
#pragma omp critical(inside_solid)
        if (inside < 0 || static_cast<std::int64_t>(i) < inside) {
          inside = static_cast<std::int64_t>(i);
          solid = which;
        }
      }
    }
  }
  if (inside >= 0)
    fail("fluid particle", static_cast<std::size_t>(inside),
         static_cast<std::size_t>(solid) >= ps_.first_body ? "got inside the body"
                                                           : "got inside an obstacle");
  if (runaway < n)
    fail("fluid particle", runaway,
         "speed " + std::to_string(std::hypot(ps_.u[0][runaway], ps_.u[1][runaway])) +
             " m/s above the runaway limit " + std::to_string(runaway_speed_) +
             " m/s (fluid.max_velocity, or 10 times the scene's reference speed)");
}

void Solver::save(CheckpointWriter& w) const {
  for_each_state_field(ps_,
                       [&](const char* name, const std::vector<double>& v) { w.put(name, v); });
  w.put("time", time_);
  w.put("steps", static_cast<double>(steps_));
  std::vector<std::int64_t> offsets;
  std::vector<std::int32_t> indices;
  neighbors_.compact(offsets, indices);
  w.put("neighbor_offsets", std::vector<double>(offsets.begin(), offsets.end()));
  w.put("neighbor_indices", std::vector<double>(indices.begin(), indices.end()));
}

void Solver::load(const CheckpointReader& r) {
  // The run may have lost fluid through an outflow since the scene was built.
  const std::size_t n = r.get("x").size();
  if (n > ps_.size() || n <= ps_.first_fluid)
    r.refuse("x", std::to_string(n) + " particles, the case builds " + std::to_string(ps_.size()) +
                      " (" + std::to_string(ps_.first_fluid) + " of them solid)");
  std::vector<std::vector<double>> fields;  // read and checked before any of the state changes
  for_each_state_field(
      ps_, [&](const char* name, std::vector<double>&) { fields.push_back(r.get(name, n)); });
  const double time = r.scalar("time");
  const unsigned long steps = r.count("steps");
  // The neighbour lists (CSR): none, or n + 1 non-decreasing offsets from 0 to the number of
  // indices, each index a particle.
  const auto indices = r.indices("neighbor_indices", static_cast<std::int64_t>(n));
  const auto offsets = r.indices("neighbor_offsets", static_cast<std::int64_t>(indices.size()) + 1);
  if (!offsets.empty() && (offsets.size() != n + 1 || offsets.front() != 0 ||
                           offsets.back() != static_cast<std::int64_t>(indices.size()) ||
                           !std::is_sorted(offsets.begin(), offsets.end())))
    r.refuse("neighbor_offsets", "not the offsets of " + std::to_string(n) + " particles' lists");
  ps_.resize(n);
  std::size_t k = 0;
  for_each_state_field(ps_,
                       [&](const char*, std::vector<double>& v) { v = std::move(fields[k++]); });
  time_ = time;
  steps_ = steps;
  neighbors_.restore(offsets, std::vector<std::int32_t>(indices.begin(), indices.end()));
  neighbors_built_ = !offsets.empty();
}

void Solver::restore_last_good() {
  ps_ = start_.particles;
  time_ = start_.time;
}

void Solver::repeat_step() {
  ps_ = start_.particles;
  neighbors_ = start_.neighbors;
  neighbors_built_ = start_.neighbors_built;
  time_ = start_.time;
  steps_ = start_.steps;
  wall_returns_ = start_.wall_returns;
}

void Solver::drain() {
  const auto& t = cfg_.fluid().tank();
  const double x_out = cfg_.fluid().outflow_x();
  std::size_t kept = ps_.first_fluid;
  for (std::size_t i = ps_.first_fluid; i < ps_.size(); ++i) {
    const double x = ps_.r[0][i], y = ps_.r[1][i];
    const bool over_a_wall = y > t.upper().y() && (x < t.lower().x() || x > t.upper().x());
    if ((x_out != 0.0 && x > x_out) || over_a_wall) continue;
    if (kept != i)
      for_each_state_field(ps_, [&](const char*, std::vector<double>& v) { v[kept] = v[i]; });
    ++kept;
  }
  if (kept == ps_.size()) return;
  ps_.resize(kept);
  neighbors_built_ = false;  // the last lists name particles that are gone: no viscosity now
}

void Solver::step(double dt) {
  double t0 = wall_seconds();
  // The state at the start of the step (copies into storage kept from the last step).
  start_.particles = ps_;
  start_.time = time_;
  start_.steps = steps_;
  start_.wall_returns = wall_returns_;
  if (repeatable_) {
    start_.neighbors = neighbors_;
    start_.neighbors_built = neighbors_built_;
  }
  auto seconds_of = [](auto&& work) {
    const double start = wall_seconds();
    work();
    return wall_seconds() - start;
  };
  const bool reorder = steps_ % cfg_.fluid().reorder_every() == 0;
  double reordering = reorder ? seconds_of([&] { drain(); }) : 0.0;
  explicit_step(dt);
  if (reorder) reordering += seconds_of([&] { reorder_fluid(); });
  double t1 = wall_seconds();
  neighbors_.build(ps_);
  neighbors_built_ = true;
  double t2 = wall_seconds();
  collide(dt);
  number_density_and_surface();
  double t3 = wall_seconds();
  assemble_ppe(dt);
  double t4 = wall_seconds();
  solve_ppe();
  double t5 = wall_seconds();
  ghost_pressure();
  correct(dt);
  shift(dt);
  keep_in_tank();
  keep_out_of_body();
  time_ += dt;
  ++steps_;
  check_health();
  double t6 = wall_seconds();
  times_.neighbors = t2 - t1;
  times_.surface = t3 - t2;
  times_.assembly = t4 - t3;
  times_.setup = stats_.setup_seconds;
  times_.solve = t5 - t4 - stats_.setup_seconds;
  times_.reorder = reordering;
  times_.rest = (t1 - t0) - reordering + (t6 - t5);
}

void Solver::keep_in_tank() {
  // The tank's walls and floor are planes the water cannot cross. Spray flying at a wall can
  // slip between two of its particles: they are l0 apart, so on the line between them it is
  // l0 / 2 from both, just outside the collision's reach, and a lone spray particle carries no
  // pressure to push it back. One that has passed the tank's face is mirrored back across it,
  // its velocity through the face reversed and scaled by the restitution, as a collision would.
  // Over the top of a side wall it is free to go (drain()); the last axis is the vertical.
  const auto& lower = scene_.tank_lower;
  const auto& upper = scene_.tank_upper;
  constexpr int up = kDim - 1;
  const double e = cfg_.fluid().collision_restitution();
  const std::size_t n = ps_.size();
  unsigned long returned = 0;
#pragma omp parallel for schedule(static) reduction(+ : returned)
  for (std::size_t i = ps_.first_fluid; i < n; ++i) {
    bool back = false;
    for (int d = 0; d < kDim; ++d)  // the side walls' lower faces and the floor
      if (ps_.r[d][i] < lower[d]) {
        ps_.r[d][i] = 2.0 * lower[d] - ps_.r[d][i];
        if (ps_.u[d][i] < 0.0) ps_.u[d][i] *= -e;
        back = true;
      }
    for (int d = 0; d < up; ++d)  // the side walls' upper faces, below their top
      if (ps_.r[d][i] > upper[d] && ps_.r[up][i] < upper[up]) {
        ps_.r[d][i] = 2.0 * upper[d] - ps_.r[d][i];
        if (ps_.u[d][i] > 0.0) ps_.u[d][i] *= -e;
        back = true;
      }
    returned += back;
  }
  wall_returns_ += returned;
}

void Solver::keep_out_of_body() {
  // The body's wall layer is l0 apart like the tank's, and fast spray slips between two of its
  // particles as between the tank's (keep_in_tank): at 30 m/s into water, 5 mm particles, the
  // elastic wedge's jet root put one into its panel. A fluid particle nearer to one of the body's
  // ghosts than to any of its wall particles has crossed the wetted face: it is mirrored back
  // across the face of the nearest wall particle (its current normal, its depth inside), its
  // velocity into the body relative to that particle's reversed and scaled by the restitution.
  // One the mirror does not take out (past a corner) is left for check_health to report.
  const std::size_t first = ps_.first_body, walls = first + scene_.interface_count;
  const std::size_t n = ps_.size();
  if (walls == first) return;
  const double e = cfg_.fluid().collision_restitution();
  // Only fluid within the support's reach of the body's box can be nearer to its particles.
  std::array<double, kDim> lo, hi;
  for (int d = 0; d < kDim; ++d) {
    const auto [a, b] =
        std::minmax_element(ps_.r[d].begin() + static_cast<std::ptrdiff_t>(first),
                            ps_.r[d].begin() + static_cast<std::ptrdiff_t>(ps_.first_fluid));
    lo[d] = *a - model_.re_lap;
    hi[d] = *b + model_.re_lap;
  }
  unsigned long returned = 0;
#pragma omp parallel for schedule(static) reduction(+ : returned)
  for (std::size_t i = ps_.first_fluid; i < n; ++i) {
    bool near = true;
    for (int d = 0; d < kDim; ++d) near = near && ps_.r[d][i] >= lo[d] && ps_.r[d][i] <= hi[d];
    if (!near) continue;
    double nearest = std::numeric_limits<double>::infinity(), nearest_wall = nearest;
    std::size_t which = 0, wall = 0;
    for (const std::int32_t* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
      const auto j = static_cast<std::size_t>(*jp);
      if (j < first || j >= ps_.first_fluid) continue;
      double r2 = 0.0;
      for (int d = 0; d < kDim; ++d)
        r2 += (ps_.r[d][j] - ps_.r[d][i]) * (ps_.r[d][j] - ps_.r[d][i]);
      if (r2 < nearest) {
        nearest = r2;
        which = j;
      }
      if (j < walls && r2 < nearest_wall) {
        nearest_wall = r2;
        wall = j;
      }
    }
    if (nearest == std::numeric_limits<double>::infinity() || which < walls ||
        nearest_wall == std::numeric_limits<double>::infinity())
      continue;
    const std::size_t k = wall - first;
    double depth = 0.0, vn = 0.0;  // below the face (< 0 inside), and the speed along n
    for (int d = 0; d < kDim; ++d) {
      const double normal = body_normals_[k * kDim + d];
      depth += (ps_.r[d][i] - ps_.r[d][wall] - scene_.interface_depths[k] * normal) * normal;
      vn += (ps_.u[d][i] - ps_.u[d][wall]) * normal;
    }
    if (depth >= 0.0) continue;
    for (int d = 0; d < kDim; ++d) {
      const double normal = body_normals_[k * kDim + d];
      ps_.r[d][i] -= 2.0 * depth * normal;
      if (vn < 0.0) ps_.u[d][i] -= (1.0 + e) * vn * normal;
    }
    ++returned;
  }
  wall_returns_ += returned;
}

void Solver::shift(double dt) {
  const double c = cfg_.fluid().particle_shifting();
  if (c <= 0.0) return;
  const bool own = cfg_.fluid().shifting_speed() == config::Fluid::OWN;
  const double fastest = own ? 0.0 : max_speed() * dt;  // Xu et al. 2009: alpha = u_max dt
  const std::size_t n = ps_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = ps_.first_fluid; i < n; ++i) {
    for (int d = 0; d < kDim; ++d) scratch_[d][i] = 0.0;
    if (ps_.surface[i]) continue;
    double alpha = fastest;
    if (own) {
      double speed2 = 0.0;
      for (int d = 0; d < kDim; ++d) speed2 += ps_.u[d][i] * ps_.u[d][i];
      alpha = std::sqrt(speed2) * dt;
    }
    // Near the free surface (a support a quarter as lopsided as a surface particle's, Eq. 11's
    // asymmetry F) only the part of the shift along the surface is kept (Lind et al. 2012), so
    // that particles are not pushed up into the surface.
    Vec F;
    Vec R = shifting_direction(ps_, neighbors_, i, model_.re_small, model_.n0_small, F);
    double f2 = 0.0, along = 0.0;
    for (int d = 0; d < kDim; ++d) f2 += F[d] * F[d];
    if (f2 > 0.0625 * model_.f0 * model_.f0) {
      for (int d = 0; d < kDim; ++d) along += R[d] * F[d];
      for (int d = 0; d < kDim; ++d) R[d] -= along / f2 * F[d];
    }
    for (int d = 0; d < kDim; ++d) scratch_[d][i] = c * alpha * R[d];
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = ps_.first_fluid; i < n; ++i)
    for (int d = 0; d < kDim; ++d) ps_.r[d][i] += scratch_[d][i];
}

double Solver::face_pressure(std::size_t k, const TankMotion::Frame& frame) const {
  // The wall particle sits depth inside the face: carried out to it by the normal gradient of
  // the still water's pressure, rho f . n (f: gravity and the frame's forces), without which a
  // submerged body loses rho g depth of the pressure difference across it, per unit of its
  // horizontal projection (the buoyancy of a plate two particles thick by half). The wall's own
  // acceleration, the rest of dp/dn at a moving wall, is not known to the fluid and is left out.
  const std::size_t i = ps_.first_body + k;
  const auto f = frame.body_force({ps_.r[0][i], ps_.r[1][i]}, {ps_.u[0][i], ps_.u[1][i]});
  double f_n = 0.0;
  for (int d = 0; d < kDim; ++d) f_n += f[d] * body_normals_[k * kDim + d];
  const double p = ps_.p[i] + cfg_.fluid().density() * f_n * scene_.interface_depths[k];
  return ps_.p[i] > 0.0 ? std::max(p, 0.0) : 0.0;  // a dry wall particle stays unloaded
}

void Solver::interface_pressure(std::span<double> out) const {
  const TankMotion::Frame frame = tank_.frame(time_);
  for (std::size_t k = 0; k < scene_.interface_count; ++k) out[k] = face_pressure(k, frame);
}

std::array<double, kDim> Solver::body_force() const {
  const TankMotion::Frame frame = tank_.frame(time_);
  std::array<double, kDim> f{};
  for (std::size_t k = 0; k < scene_.interface_count; ++k) {
    const double p = face_pressure(k, frame);
    for (int d = 0; d < kDim; ++d)
      f[d] -= p * body_normals_[k * kDim + d] * scene_.interface_areas[k];
  }
  return f;
}

double Solver::probe_pressure(double x, double y) const {
  double sum = 0.0, wsum = 0.0;
  neighbors_.near(x, y, [&](std::int32_t j) {
    if (ps_.kind[j] == Kind::Ghost) return;
    const double w = kernel_weight(std::hypot(ps_.r[0][j] - x, ps_.r[1][j] - y), model_.re_small);
    sum += w * ps_.p[j];
    wsum += w;
  });
  return wsum > 0.0 ? sum / wsum : 0.0;
}

double Solver::front_x() const {
  const auto& t = cfg_.fluid().tank();
  double front = 0.0;
  for (std::size_t i = ps_.first_fluid; i < ps_.size(); ++i)
    if (ps_.r[1][i] - t.lower().y() < 2.0 * model_.l0)
      front = std::max(front, ps_.r[0][i] - t.lower().x());
  return front;
}

double Solver::level(double x) const {
  const double floor = cfg_.fluid().tank().lower().y();
  double top = floor;
  for (std::size_t i = ps_.first_fluid; i < ps_.size(); ++i)
    if (std::fabs(ps_.r[0][i] - x) < model_.l0) top = std::max(top, ps_.r[1][i]);
  return top - floor;
}

}  // namespace mpsfem::mps
