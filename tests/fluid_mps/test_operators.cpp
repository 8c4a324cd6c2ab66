// The particle interaction models on a square lattice, where their exact properties hold.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "common/kernel.hpp"
#include "fluid_mps/model.hpp"
#include "fluid_mps/operators.hpp"

namespace {

using namespace mpsfem::mps;

constexpr double kL0 = 0.01;

struct Lattice {
  Particles ps;
  NeighborList nl;
  std::size_t centre = 0;
};

// A (2m+1)^2 block of fluid particles, spaced l0 (or sx l0 by sy l0); the centre's supports are
// full for both radii.
Lattice lattice(int m, double re_list, double sx = 1.0, double sy = 1.0) {
  Lattice l;
  for (int j = -m; j <= m; ++j)
    for (int i = -m; i <= m; ++i) {
      if (i == 0 && j == 0) l.centre = l.ps.size();
      l.ps.add(Kind::Fluid, {0.3 + i * sx * kL0, 0.2 + j * sy * kL0});
    }
  l.nl.configure(re_list, {0.3 - m * sx * kL0, 0.2 - m * sy * kL0},
                 {0.3 + m * sx * kL0, 0.2 + m * sy * kL0});
  l.nl.build(l.ps);
  return l;
}

mpsfem::config::Fluid fluid() {
  mpsfem::config::Fluid f;
  f.set_l0(kL0);
  return f;
}

TEST(Model, NumberDensityMatchesHandComputation) {
  // re = 2.1 l0 covers 4 neighbours at l0, 4 at sqrt(2) l0 and 4 at 2 l0.
  auto w = [](double r) { return 2.1 / (0.85 * r + 0.15 * 2.1) - 1.0; };
  const double n0 = 4.0 * (w(1.0) + w(std::sqrt(2.0)) + w(2.0));
  const Model m = lattice_model(fluid());
  EXPECT_NEAR(m.n0_small, n0, 1e-12);
  EXPECT_NEAR(m.n0_small, 4.91598, 1e-5);
}

TEST(Model, LambdaIsTheWeightedMeanSquareDistance) {
  for (const double re : {2.1, 4.01}) {  // the default radius and the paper's (Table 1)
    mpsfem::config::Fluid cfg = fluid();
    cfg.set_laplacian_radius(re);
    const Model m = lattice_model(cfg);
    double num = 0.0, den = 0.0;  // Eq. 7 by direct enumeration of the lattice within re
    for (int j = -5; j <= 5; ++j)
      for (int i = -5; i <= 5; ++i) {
        const double r = std::hypot(i, j) * kL0;
        if ((i || j) && r < re * kL0) {
          const double w = re * kL0 / (0.85 * r + 0.15 * re * kL0) - 1.0;
          num += w * r * r;
          den += w;
        }
      }
    EXPECT_NEAR(m.lambda, num / den, 1e-15) << "re = " << re;
    EXPECT_NEAR(m.n0_lap, den, 1e-12) << "re = " << re;
    EXPECT_GT(m.lambda / (kL0 * kL0), 1.0) << "re = " << re;
  }
}

TEST(Operators, GradientOfALinearFieldIsExactInTheInterior) {
  const Model m = lattice_model(fluid());
  Lattice l = lattice(6, m.re_lap);
  auto f = [&](std::int32_t j) { return 5.0 + 300.0 * l.ps.r[0][j] - 70.0 * l.ps.r[1][j]; };
  const Vec g = gradient(l.ps, l.nl, l.centre, m.re_small, m.n0_small, f, f(l.centre));
  EXPECT_NEAR(g[0], 300.0, 1e-9);
  EXPECT_NEAR(g[1], -70.0, 1e-9);
}

// Khayyer & Gotoh's corrective matrix: the identity on the lattice, and on a lattice stretched
// to 1.15 l0 by 0.9 l0 (still symmetric about each particle, so the pair sum's extra term
// vanishes) the corrected gradient of a linear field is exact where Eq. 4's is off by the
// anisotropy of the support.
TEST(Operators, CorrectiveMatrixMakesTheGradientExactOnAStretchedLattice) {
  const Model m = lattice_model(fluid());
  const Lattice square = lattice(6, m.re_lap);
  EXPECT_LT((moment_matrix(square.ps, square.nl, square.centre, m.re_small, m.n0_small) -
             Eigen::Matrix<double, kDim, kDim>::Identity())
                .norm(),
            1e-12);
  Lattice l = lattice(6, m.re_lap, 1.15, 0.9);
  auto f = [&](std::int32_t j) { return 5.0 + 300.0 * l.ps.r[0][j] - 70.0 * l.ps.r[1][j]; };
  const Vec g = gradient(l.ps, l.nl, l.centre, m.re_small, m.n0_small, f, f(l.centre));
  const auto c = moment_matrix(l.ps, l.nl, l.centre, m.re_small, m.n0_small);
  const Eigen::Matrix<double, kDim, 1> corrected =
      c.ldlt().solve(Eigen::Map<const Eigen::Matrix<double, kDim, 1>>(g.data()));
  EXPECT_GT(std::fabs(g[0] / 300.0 - 1.0), 0.05);  // uncorrected: off by the stretch
  EXPECT_NEAR(corrected[0], 300.0, 1e-9);
  EXPECT_NEAR(corrected[1], -70.0, 1e-9);
}

// The three gradient forms, (f_j + base) with base f_i (Eq. 4's pair sum), -f_min (Koshizuka &
// Oka) and f_i - 2 f_min (the pair sum above the minimum), differ by base S, with
// S = D / n0 sum r_ij / r^2 W: zero on a full support, not on the half support at a free surface.
// There, on the top row: a uniform pressure c has Eq. 4's gradient 2 c S (the repulsion that
// keeps the surface particles apart) and none in the other two forms; S by hand from the lattice.
TEST(Operators, GradientFormsDifferByTheirBaseAtTheFreeSurface) {
  const Model m = lattice_model(fluid());
  Lattice l = lattice(6, m.re_lap);
  const std::size_t top = l.ps.size() - 7;  // middle of the top row
  Vec S{};
  for (int j = -2; j <= 0; ++j)
    for (int i = -2; i <= 2; ++i) {
      const double r = std::hypot(i, j) * kL0;
      if ((i || j) && r < m.re_small)
        for (int d = 0; d < kDim; ++d)
          S[d] += kDim / m.n0_small * (d == 0 ? i : j) * kL0 / (r * r) *
                  mpsfem::kernel_weight(r, m.re_small);
    }
  ASSERT_LT(S[1], -0.4 / kL0);  // points into the water (-0.49 / l0)
  const double c = 1000.0;
  auto uniform = [&](std::int32_t) { return c; };
  const Vec eq4 = gradient(l.ps, l.nl, top, m.re_small, m.n0_small, uniform, c);
  const Vec ko = gradient(l.ps, l.nl, top, m.re_small, m.n0_small, uniform, -c);
  const Vec above = gradient(l.ps, l.nl, top, m.re_small, m.n0_small, uniform, c - 2.0 * c);
  for (int d = 0; d < kDim; ++d) {
    EXPECT_NEAR(eq4[d], 2.0 * c * S[d], 1e-9 * c / kL0) << d;
    EXPECT_NEAR(ko[d], 0.0, 1e-9 * c / kL0) << d;
    EXPECT_NEAR(above[d], 0.0, 1e-9 * c / kL0) << d;
  }
  // A hydrostatic field below the surface: the forms part by exactly (base - base') S.
  auto hydrostatic = [&](std::int32_t j) {
    return 1000.0 * 9.81 * (l.ps.r[1][top] - l.ps.r[1][j]);
  };
  const double fi = hydrostatic(static_cast<std::int32_t>(top)), fmin = fi;  // 0 at the top
  const Vec a = gradient(l.ps, l.nl, top, m.re_small, m.n0_small, hydrostatic, fi);
  const Vec b = gradient(l.ps, l.nl, top, m.re_small, m.n0_small, hydrostatic, -fmin + 50.0);
  for (int d = 0; d < kDim; ++d) EXPECT_NEAR(a[d] - b[d], (fi + fmin - 50.0) * S[d], 1e-9) << d;
}

TEST(Operators, LaplacianOfAQuadraticFieldIsExactInTheInterior) {
  const Model m = lattice_model(fluid());
  Lattice l = lattice(6, m.re_lap);
  // f = 3 (x^2 + y^2) + x: Laplacian 12; Eq. 6 with lambda of Eq. 7 is exact on the lattice.
  // A second component, -2 x^2 + x y, has the Laplacian -4: the components do not mix.
  auto f = [&](std::int32_t j) {
    const double x = l.ps.r[0][j], y = l.ps.r[1][j];
    return std::array<double, 2>{3.0 * (x * x + y * y) + x, -2.0 * x * x + x * y};
  };
  const auto lap = laplacian<2>(l.ps, l.nl, l.centre, m.re_lap, m.n0_lap, m.lambda, f);
  EXPECT_NEAR(lap[0], 12.0, 1e-8);
  EXPECT_NEAR(lap[1], -4.0, 1e-8);
}

// The PPE's pair coefficients applied as a Laplacian: sum a_ij (f_j - f_i).
double ppe_laplacian(const Model& m, const Lattice& l,
                     const std::function<double(std::int32_t)>& f) {
  double s = 0.0;
  for_each_within(l.ps, l.nl, l.centre, m.re_lap,
                  [&](std::int32_t j, const Vec&, double r, double w) {
                    EXPECT_GT(m.ppe_coefficient(r, w), 0.0);  // an M-matrix, as the multigrid needs
                    s += m.ppe_coefficient(r, w) * (f(j) - f(static_cast<std::int32_t>(l.centre)));
                  });
  return s;
}

TEST(Operators, BothPpeLaplaciansAreExactForAQuadraticFieldOnTheLattice) {
  for (const auto form : {mpsfem::config::Fluid::EQ6, mpsfem::config::Fluid::HIGHER_ORDER})
    for (const double radius : {2.1, 3.1, 4.01}) {
      mpsfem::config::Fluid cfg = fluid();
      cfg.set_laplacian_form(form);
      cfg.set_laplacian_radius(radius);
      const Model m = lattice_model(cfg);
      Lattice l = lattice(6, m.re_lap);
      auto f = [&](std::int32_t j) {  // Laplacian 12
        const double x = l.ps.r[0][j], y = l.ps.r[1][j];
        return 3.0 * (x * x + y * y) + x - 2.0 * y;
      };
      EXPECT_NEAR(ppe_laplacian(m, l, f), 12.0, 1e-8) << form << " at re = " << radius;
      // A saddle's Laplacian is 0 (the lattice's symmetry, x^2 and y^2 alike).
      auto saddle = [&](std::int32_t j) {
        const double x = l.ps.r[0][j], y = l.ps.r[1][j];
        return x * x - y * y + 5.0 * x * y;
      };
      EXPECT_NEAR(ppe_laplacian(m, l, saddle), 0.0, 1e-8) << form << " at re = " << radius;
    }
  // Eq. 6's coefficient is the viscous term's Laplacian's, 2D / (n0 lambda) W.
  mpsfem::config::Fluid eq6 = fluid();
  eq6.set_laplacian_form(mpsfem::config::Fluid::EQ6);
  const Model m = lattice_model(eq6);
  EXPECT_EQ(m.ppe_coefficient(1.3 * m.l0, 0.7), 2.0 * kDim / (m.n0_lap * m.lambda) * 0.7);
}

TEST(Operators, DivergenceOfALinearVelocityField) {
  const Model m = lattice_model(fluid());
  Lattice l = lattice(6, m.re_lap);
  for (std::size_t i = 0; i < l.ps.size(); ++i) {  // u = (2x, -0.5y): divergence 1.5
    l.ps.u[0][i] = 2.0 * l.ps.r[0][i];
    l.ps.u[1][i] = -0.5 * l.ps.r[1][i];
  }
  EXPECT_NEAR(velocity_divergence(l.ps, l.nl, l.centre, m.re_small, m.n0_small), 1.5, 1e-10);
  EXPECT_NEAR(number_density_rate_divergence(l.ps, l.nl, l.centre, m.re_small, m.rate_norm), 1.5,
              1e-10);
}

// The rate form is the time derivative of Eq. 9: with the lattice moved by u over a short dt,
// (n(t + dt) - n(t)) / dt -> Dn/Dt = -rate_norm / D times its divergence (a shear, which keeps
// the lattice's density to first order, has none; a dilatation does).
TEST(Operators, NumberDensityRateIsTheTimeDerivativeOfEq9) {
  const Model m = lattice_model(fluid());
  for (const double shear : {0.0, 1.0}) {
    Lattice l = lattice(6, m.re_lap);
    for (std::size_t i = 0; i < l.ps.size(); ++i) {  // u = (0.7 x + shear y, 0.2 y)
      l.ps.u[0][i] = 0.7 * (l.ps.r[0][i] - 0.3) + shear * (l.ps.r[1][i] - 0.2);
      l.ps.u[1][i] = 0.2 * (l.ps.r[1][i] - 0.2);
    }
    const double div =
        number_density_rate_divergence(l.ps, l.nl, l.centre, m.re_small, m.rate_norm);
    Vec f;
    const double n_before = number_density(l.ps, l.nl, l.centre, m.re_small, m.n0_small, f);
    const double dt = 1e-7;
    for (std::size_t i = 0; i < l.ps.size(); ++i)
      for (int d = 0; d < kDim; ++d) l.ps.r[d][i] += dt * l.ps.u[d][i];
    const double rate =
        (number_density(l.ps, l.nl, l.centre, m.re_small, m.n0_small, f) - n_before) / dt;
    EXPECT_NEAR(rate, -m.rate_norm / kDim * div, 1e-5 * m.rate_norm) << "shear " << shear;
    EXPECT_NEAR(div, 0.9, 1e-9) << "shear " << shear;
  }
}

TEST(Operators, ShiftingDirectionIsZeroOnTheLatticeAndRestoresADisplacedParticle) {
  const Model m = lattice_model(fluid());
  Lattice l = lattice(6, m.re_lap);
  Vec f;
  const Vec R0 = shifting_direction(l.ps, l.nl, l.centre, m.re_small, m.n0_small, f);
  EXPECT_NEAR(std::hypot(f[0], f[1]), 0.0, 1e-12);
  EXPECT_NEAR(R0[0], 0.0, 1e-12);
  EXPECT_NEAR(R0[1], 0.0, 1e-12);
  // Moved by (0.2, -0.1) l0 off its site: pushed back, against the displacement.
  l.ps.r[0][l.centre] += 0.2 * kL0;
  l.ps.r[1][l.centre] -= 0.1 * kL0;
  l.nl.build(l.ps);
  const Vec R = shifting_direction(l.ps, l.nl, l.centre, m.re_small, m.n0_small, f);
  EXPECT_LT(R[0] * 0.2 + R[1] * -0.1, 0.0);
  EXPECT_LT(R[0], 0.0);
  EXPECT_GT(R[1], 0.0);
}

TEST(Operators, FullSupportHasLatticeDensityAndNoAsymmetry) {
  const Model m = lattice_model(fluid());
  Lattice l = lattice(6, m.re_lap);
  Vec f;
  EXPECT_NEAR(number_density(l.ps, l.nl, l.centre, m.re_small, m.n0_small, f), m.n0_small, 1e-12);
  EXPECT_NEAR(std::hypot(f[0], f[1]), 0.0, 1e-12);
  // A particle on the top row sees half a support: its asymmetry is the surface reference |F|0.
  const std::size_t top = l.ps.size() - 7;  // middle of the top row of a 13 x 13 block
  number_density(l.ps, l.nl, top, m.re_small, m.n0_small, f);
  EXPECT_NEAR(std::hypot(f[0], f[1]), m.f0, 1e-12);
}

}  // namespace
