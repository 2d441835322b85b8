// Integration tests of the dynamics: conservation laws and the servo, on small systems.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "support/test_systems.hpp"
#include "wetgran/engine/numerical_blow_up.hpp"
#include "wetgran/engine/simulation.hpp"
#include "wetgran/measure/stress.hpp"

using namespace wetgran;
using wetgran::testing::small_packing;
using wetgran::testing::small_parameters;

namespace {

/// Kinetic (translation + rotation) plus Hertz elastic energy: U = (2/5) F_N^e delta
/// = (2 Etilde sqrt(a) / 15) delta^(5/2) per contact.
double total_energy(const Simulation& sim) {
  double e = 0.0;
  const Particles& g = sim.grains();
  for (std::size_t a = 0; a < g.size(); ++a)
    e += 0.5 * Particles::mass * norm2(g.velocity[a]) + 0.5 * Particles::moment_of_inertia * norm2(g.spin[a]);
  const double etilde = sim.model().contact.etilde;
  for (std::size_t k = 0; k < sim.pairs().size(); ++k) {
    const Vec3 r = sim.cell().minimum_image(g.position[sim.pairs().i[k]] - g.position[sim.pairs().j[k]]);
    const double delta = 1.0 - norm(r);
    if (delta > 0) e += 2.0 * etilde / 15.0 * std::pow(delta, 2.5);
  }
  return e;
}

}  // namespace

TEST(Dynamics, FrictionlessUndampedGasConservesEnergy) {
  // A dry, frictionless, undamped gas with random velocities at Phi = 0.35, fixed cell, no shear.
  SimulationParameters p = small_parameters(300, std::numeric_limits<double>::infinity(), 0.0);
  p.material.mu = 0.0;
  p.material.zeta = 0.0;
  Packing gas = random_gas(300, 0.35, 1.0, 7);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.0, 0.3);
  for (auto& v : gas.grains.velocity) v = Vec3{gauss(rng), gauss(rng), gauss(rng)};
  Simulation sim(p, gas.grains, gas.cell, SimulationOptions{false, 0.05, false});
  const double e0 = total_energy(sim);
  long collisions_seen = 0;
  for (int s = 0; s < 4000; ++s) {
    sim.step();
    for (auto f : sim.pairs().flags) collisions_seen += (f & PairFlag::touching) ? 1 : 0;
  }
  ASSERT_GT(collisions_seen, 1000) << "the gas must actually collide for the test to mean anything";
  // Velocity Verlet at dt = tau_c/50: the energy error is bounded, of order (dt/tau_c)^2.
  EXPECT_NEAR(total_energy(sim) / e0, 1.0, 2e-3);
}

namespace {

void expect_peculiar_momentum_conserved(bool servo) {
  // Wet, frictional shear: pair forces cancel, a Lees-Edwards wrap changes v_1 by gammadot L2
  // exactly as x_2 changes by L2, and the servo's rescaling of x_2 carries v_1 with it, so
  // sum_i m vf_i stays at its initial value.
  SimulationParameters p = small_parameters(200, 1.0, 0.3);
  Simulation sim(p, small_packing(200).grains, small_packing(200).cell, SimulationOptions{servo});
  const auto peculiar_momentum = [&] {
    Vec3 m{};
    for (std::size_t a = 0; a < sim.grains().size(); ++a) m += fluctuating_velocity(sim.grains(), sim.cell(), a);
    return m;
  };
  const Vec3 m0 = peculiar_momentum();
  const double L2_0 = sim.cell().L2();
  double vy_sum = 0.0;
  for (const Vec3& v : sim.grains().velocity) vy_sum += v.y;
  ASSERT_NEAR(vy_sum, 0.0, 1e-9);
  int wraps = 0;
  std::vector<double> y_before(sim.grains().size());
  for (int s = 0; s < 3000; ++s) {
    for (std::size_t a = 0; a < y_before.size(); ++a) y_before[a] = sim.grains().position[a].y;
    sim.step();
    for (std::size_t a = 0; a < y_before.size(); ++a)
      wraps += std::abs(sim.grains().position[a].y - y_before[a]) > 0.5 * sim.cell().L2();
  }
  ASSERT_GT(wraps, 0) << "some grain must cross a Lees-Edwards face";
  if (servo) {
    ASSERT_GT(std::abs(sim.cell().L2() / L2_0 - 1.0), 1e-3) << "the servo must move L2";
  }
  const Vec3 m1 = peculiar_momentum();
  EXPECT_NEAR(m1.x, m0.x, 1e-8);
  EXPECT_NEAR(m1.y, m0.y, 1e-8);
  EXPECT_NEAR(m1.z, m0.z, 1e-8);
}

}  // namespace

TEST(Dynamics, ShearConservesPeculiarMomentumAcrossLeesEdwardsWraps) {
  expect_peculiar_momentum_conserved(false);
}

TEST(Dynamics, ShearConservesPeculiarMomentumAcrossWrapsWhileTheServoMovesL2) {
  expect_peculiar_momentum_conserved(true);
}

TEST(Dynamics, ServoRescalingCarriesTheMeanFlowWithTheCell) {
  // A dilute sheared gas far below P: the servo contracts L2 by ~2 % in 400 steps, and no two
  // grains touch. With v_2 = 0 no grain crosses streamlines by its own motion, so each grain's
  // fluctuating velocity v - gammadot (x_2 - L2/2) e_1 must stay what it was. Rescaling x_2 without the mean flow left the old profile in the new
  // cell: a jump of gammadot dL2 at the Lees-Edwards face, which made a dilute, fast-sheared
  // layer there at large I.
  const int n = 60;
  SimulationParameters p = small_parameters(n, std::numeric_limits<double>::infinity(), 0.562);
  p.barostat.mass = 1.0;  // a heavy, slow piston: L2 moves by ~2 % and the gas stays free
  p.barostat.damping = 5.0;
  Packing gas = random_gas(n, 0.01, 1.0, 11);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 0.02);
  for (std::size_t a = 0; a < gas.grains.size(); ++a)  // the mean flow at I = 0.562, plus agitation
    gas.grains.velocity[a] =
        Vec3{0.562 * (gas.grains.position[a].y - 0.5 * gas.cell.L2()) + gauss(rng), 0.0, gauss(rng)};
  const LeesEdwardsCell start = gas.cell;
  Simulation sim(p, gas.grains, gas.cell, SimulationOptions{true, 0.05, false});
  std::vector<Vec3> fluctuating(n);
  for (std::size_t a = 0; a < fluctuating.size(); ++a) fluctuating[a] = fluctuating_velocity(sim.grains(), sim.cell(), a);
  std::vector<std::uint32_t> id(sim.grains().id.begin(), sim.grains().id.end());
  for (int s = 0; s < 400; ++s) sim.step();
  for (auto f : sim.pairs().flags) ASSERT_EQ(f, 0) << "the gas must stay free for the test to be exact";
  ASSERT_LT(sim.cell().L2(), 0.98 * start.L2()) << "the servo must move L2 for the test to mean anything";
  const Particles& g = sim.grains();
  for (std::size_t a = 0; a < g.size(); ++a) {
    const std::size_t first = static_cast<std::size_t>(std::find(id.begin(), id.end(), g.id[a]) - id.begin());
    const Vec3 now = fluctuating_velocity(g, sim.cell(), a);
    EXPECT_NEAR(now.x, fluctuating[first].x, 1e-12) << "grain " << g.id[a];
    EXPECT_NEAR(now.y, fluctuating[first].y, 1e-12) << "grain " << g.id[a];
    EXPECT_NEAR(now.z, fluctuating[first].z, 1e-12) << "grain " << g.id[a];
  }
}

TEST(Dynamics, CompressionEndsInAnIsotropicPackingAtRestAtP) {
  // MODEL.md 2: a random gas of frictionless grains compressed isotropically to P ends near random
  // close packing, with an isotropic stress equal to P, and in equilibrium: the net force on each
  // grain is small against the contact forces.
  SimulationParameters p = small_parameters(400, std::numeric_limits<double>::infinity(), 0.1);
  p.packing.tolerance = 1e-3;
  Packing packing = random_gas(400, 0.3, 1.0, 3);
  compress_isotropically(p, packing);
  EXPECT_NEAR(packing.pressure, 1.0, 1e-3);
  // Renumbered along the bins during the compression, the grains end with ids in index order, as
  // load_packing gives them: a run from this packing and one from its file are the same run.
  for (std::size_t a = 0; a < packing.grains.size(); ++a) ASSERT_EQ(packing.grains.id[a], a);
  const double phi = 400 * M_PI / 6.0 / packing.cell.volume();
  EXPECT_GT(phi, 0.62);
  EXPECT_LT(phi, 0.65);
  p.material.mu = 0.0;
  p.shear.I = 1e-12;  // the packing as it is: grains at rest, no mean flow
  Simulation sim(p, packing.grains, packing.cell, SimulationOptions{false, 0.05, false});
  const StressParts s = measure_stress(sim.grains(), sim.pairs(), sim.cell());
  // Diagonal: P, up to the packing's random anisotropy (~0.05 P at N = 400; see below).
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.total[a][a], 1.0, 0.15) << "sigma_" << a + 1 << a + 1;
  // Off-diagonal: the random anisotropy of a packing of 400 grains, ~0.05 P; a sheared state would
  // give |sigma_12| ~ 0.3 P and more.
  EXPECT_NEAR(s.total[0][1], 0.0, 0.15);
  EXPECT_NEAR(s.total[1][2], 0.0, 0.15);
  EXPECT_NEAR(s.total[0][2], 0.0, 0.15);
  double net = 0.0, normal = 0.0;
  long contacts = 0;
  for (const Vec3& f : sim.grains().force) net += norm(f);
  for (std::size_t k = 0; k < sim.pairs().size(); ++k)
    if (sim.pairs().flags[k] & PairFlag::touching) {
      normal += sim.pairs().normal_elastic[k];
      ++contacts;
    }
  ASSERT_GT(contacts, 400 * 2) << "a jammed packing has z > 4 (rattlers aside)";
  EXPECT_LT(net / 400, 0.05 * normal / contacts) << "mean net force against the mean contact force";
}

TEST(Dynamics, TotalForceAndTorqueBalance) {
  SimulationParameters p = small_parameters(200, 1.0, 0.1);
  Simulation sim(p, small_packing(200).grains, small_packing(200).cell);
  for (int s = 0; s < 500; ++s) sim.step();
  Vec3 f{}, t{};
  const Particles& g = sim.grains();
  double scale = 0.0;
  for (std::size_t a = 0; a < g.size(); ++a) {
    f += g.force[a];
    scale += norm(g.force[a]);
  }
  EXPECT_LT(norm(f), 1e-10 * scale);
  // Angular momentum balance: the torques on i and j are equal, -(d/2) n x F_T each, and cancel
  // the moment r_ij x F_T of the pair force: sum_i T_i = -sum_pairs r_ij x F_T.
  Vec3 expected{};
  for (std::size_t k = 0; k < sim.pairs().size(); ++k) {
    if (!(sim.pairs().flags[k] & PairFlag::touching)) continue;
    const Vec3 r = sim.cell().minimum_image(g.position[sim.pairs().i[k]] - g.position[sim.pairs().j[k]]);
    expected -= cross(r, sim.pairs().tangential_force[k]);
  }
  for (std::size_t a = 0; a < g.size(); ++a) t += g.torque[a];
  EXPECT_NEAR(t.x, expected.x, 1e-9);
  EXPECT_NEAR(t.y, expected.y, 1e-9);
  EXPECT_NEAR(t.z, expected.z, 1e-9);
}

TEST(Dynamics, ServoHoldsSigma22AtP) {
  // Small wet system sheared at I = 0.1 for 3 strain units: after the first strain unit the mean
  // sigma_22 sits at P within a few %, and the cell has dilated from the packing. The default
  // servo also keeps the fluctuations of sigma_22 small (MODEL.md 2): at N = 400 their standard
  // deviation is ~0.06 P, against ~0.3 P with the heavy, slow piston of the first defaults (mass 1,
  // damping 5), which rang on the packing (docs/validation.md).
  SimulationParameters p = small_parameters(400, 1.0, 0.1);
  Simulation sim(p, small_packing(400).grains, small_packing(400).cell);
  const double L2_start = sim.cell().L2();
  double sum = 0.0, sum2 = 0.0;
  long n = 0;
  while (sim.strain() < 3.0) {
    sim.step();
    if (sim.strain() > 1.0 && sim.steps() % 50 == 0) {
      const double s22 = measure_stress(sim.grains(), sim.pairs(), sim.cell()).total[1][1];
      sum += s22;
      sum2 += s22 * s22;
      ++n;
    }
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 1.0, 0.04);
  EXPECT_LT(std::sqrt(sum2 / n - mean * mean), 0.12) << "sigma_22 fluctuates by more than a few % of P";
  EXPECT_GT(sim.cell().L2(), L2_start * 1.02) << "a sheared dense packing dilates";
}

TEST(Dynamics, ServoHoldsSigma22AtPAtTheLargestInertialNumber) {
  // At I = 0.562 the start of the shear from the static packing makes a stress spike of ~100 P.
  // A piston whose inertial time is many strain units long there (a mass not scaled with I) was
  // thrown to Phi ~ 0.2 and still drifting after 15 strain units; the servo must instead bring the
  // dry flow back to sigma_22 = P and to a dense state (REFERENCE.md: Phi(0.562) = 0.50) within a
  // few strain units.
  SimulationParameters p = small_parameters(400, std::numeric_limits<double>::infinity(), 0.562);
  Simulation sim(p, small_packing(400).grains, small_packing(400).cell);
  double sum = 0.0, phi = 0.0;
  long n = 0;
  while (sim.strain() < 6.0) {
    sim.step();
    if (sim.strain() > 3.0 && sim.steps() % 20 == 0) {
      sum += measure_stress(sim.grains(), sim.pairs(), sim.cell()).total[1][1];
      phi += 400 * M_PI / 6.0 / sim.cell().volume();
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 1.0, 0.1);
  EXPECT_GT(phi / n, 0.45);
  EXPECT_LT(phi / n, 0.56);
}

namespace {

/// The blow-up of a run with far too large a time step, on `threads` threads.
NumericalBlowUp blow_up_of(int threads) {
  SimulationParameters p = small_parameters(200, 1.0, 0.1);
  p.time_step.dt = 0.05;  // a hundred times the contact resolution
  SimulationOptions options;
  options.threads = threads;
  Simulation sim(p, small_packing(200).grains, small_packing(200).cell, options);
  try {
    for (int s = 0; s < 2000; ++s) sim.step();
  } catch (const NumericalBlowUp& e) {
    return e;
  }
  ADD_FAILURE() << "the run should have blown up";
  return NumericalBlowUp(-1, 0, "");
}

}  // namespace

TEST(Dynamics, TooLargeTimeStepIsReportedAsBlowUp) {
  const NumericalBlowUp e = blow_up_of(1);
  EXPECT_NE(std::string(e.what()).find("time step"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("grain"), std::string::npos) << e.what();
  EXPECT_LT(e.grain(), 200u);
}

TEST(Dynamics, TwoThreadsReportTheBlowUpOfOneThread) {
  // The 2-thread step kicks inside the pair loop's region: its report must still name the grain
  // and step that the 1-thread step names (the velocities the tracking saw).
  const NumericalBlowUp one = blow_up_of(1), two = blow_up_of(2);
  EXPECT_EQ(two.step(), one.step());
  EXPECT_EQ(two.grain(), one.grain());
  EXPECT_EQ(std::string(two.what()).substr(0, 60), std::string(one.what()).substr(0, 60));
}
