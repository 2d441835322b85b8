#pragma once
// The typed form of MODEL.md: every parameter of a run, in the reduced units of MODEL.md section 1
// (grain diameter a = 1, grain mass m = 1, prescribed normal stress P = 1, time t0 = sqrt(m/(aP))).
// Values here are already validated (io/config.cpp); the engine trusts them.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace wetgran {

enum class CapillaryLawKind { maugis, soulie, willett };

struct SystemParameters {
  int N = 4000;                ///< number of grains
  std::uint64_t seed = 1;      ///< seed of the random initial gas
  double aspect = 1.0;         ///< L2 / L1 of the initial cell (L1 = L3); 2 doubles L2
};

struct MaterialParameters {
  double kappa = 8400.0;  ///< stiffness number (Etilde/P)^(2/3), dimensionless
  double mu = 0.3;        ///< intergranular Coulomb friction coefficient
  double nu = 0.3;        ///< Poisson ratio, sets K_T/K_N = (2-2nu)/(2-nu)
  double zeta = 0.98;     ///< normal damping as a fraction of critical
};

struct CapillaryParameters {
  double Pstar = 1.0;  ///< reduced pressure a^2 P / F0; +infinity means dry (no bridges)
  double V = 1e-3;     ///< meniscus volume, in a^3
  CapillaryLawKind law = CapillaryLawKind::maugis;
  bool hysteresis = true;  ///< bridge forms at contact only (true) or whenever h <= D0 (false)

  [[nodiscard]] bool dry() const { return Pstar == std::numeric_limits<double>::infinity(); }
  /// F0 = a^2 P / P*, in units a^2 P.
  [[nodiscard]] double F0() const { return dry() ? 0.0 : 1.0 / Pstar; }
  /// Rupture distance D0 = V^(1/3) (contact angle 0), in units a.
  [[nodiscard]] double rupture_distance() const { return dry() ? 0.0 : std::cbrt(V); }
};

struct ShearParameters {
  double I = 0.1;              ///< inertial number gammadot sqrt(m/(aP)); equals gammadot in t0^-1
  double strain = 20.0;        ///< total shear strain to run
  double transient = 5.0;      ///< strain discarded before averaging
  bool transient_auto = false; ///< pick the transient from the data (see docs/measurements.md)
};

struct TimeStepParameters {
  /// dt = (contact duration at the typical force a^2 P (1 + 1/P*)) / safety; MODEL.md 3.3
  double safety = 50.0;
  double dt = 0.0;  ///< if > 0, overrides the computed time step, in t0
};

struct BarostatParameters {
  bool enabled = true;  ///< false: L2 fixed (fixed-volume shear, e.g. to compare with LAMMPS)
  /// Cell "piston" mass per grain at I = reference_I, in m: M_L = mass N (reference_I / I)^2.
  /// With eta_L below, the piston's inertial time M_L / eta_L is then a fixed number of strain
  /// units, 0.027 at the defaults (N = 4000). A light piston follows the stress: with mass 1 and
  /// damping 5 (the defaults until 2026-12-17) it rang on the packing, and sigma_22 fluctuated by
  /// 10-17 % of P about its mean, against MODEL.md's few % (docs/validation.md, servo speed).
  double mass = 0.01;
  static constexpr double reference_I = 0.1;
  /// Piston damping, dimensionless: eta_L = damping x L1 L3 P / (gammadot L2), so that a stress
  /// error sigma_22 - P drives the overdamped cell at the strain rate
  /// dL2/dt / L2 = (gammadot / damping) (sigma_22 - P) / P: the servo relaxes in a number of strain
  /// units that does not depend on I, the stiffness or the piston mass.
  double damping = 1.0;
};

struct NeighborParameters {
  double skin = 0.1;  ///< Verlet skin, in a
};

struct PackingParameters {
  double initial_phi = 0.3;       ///< solid fraction of the random gas that is compressed
  double compression_rate = 0.02; ///< maximal |d ln L / dt| of the isotropic compression, in 1/t0
  double tolerance = 1e-3;        ///< |p/P - 1| and kinetic stress / P below this end compression
  std::string file;               ///< read (or write, if absent) the prepared packing here
};

/// Observers switched on or off ([measure] in the config); see docs/measurements.md.
struct MeasureParameters {
  bool stress_parts = true;    ///< stress split by pair class and by force type
  bool coordination = true;    ///< z(h) curve, rattlers
  bool profiles = true;        ///< slice profiles of velocity and solid fraction, Delta
  bool distributions = true;   ///< force pdfs
  bool lifetimes = true;       ///< contact and bridge lifetimes
  bool clusters = true;        ///< bridge clusters
  bool fabric = true;          ///< fabric tensors
};

struct OutputParameters {
  double every = 0.05;             ///< strain between time-series rows
  double checkpoint_every = 1.0;   ///< strain between checkpoints
  double snapshot_every = 0.0;     ///< strain between VTK snapshots; 0 = only the final state
  double profile_every = 1.0;      ///< strain between instantaneous profiles (profiles_t.csv); 0 = none
};

struct SimulationParameters {
  SystemParameters system;
  MaterialParameters material;
  CapillaryParameters capillary;
  ShearParameters shear;
  TimeStepParameters time_step;
  BarostatParameters barostat;
  NeighborParameters neighbor;
  PackingParameters packing;
  OutputParameters output;
  MeasureParameters measure;
};

}  // namespace wetgran
