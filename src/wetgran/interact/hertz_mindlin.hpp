#pragma once
// Hertz-Mindlin-Deresiewicz contact, simplified as in MODEL.md 3.1. Reduced units: a = 1, m = 1,
// P = 1; forces in a^2 P, lengths in a, times in t0.
#include <algorithm>
#include <cmath>

#include "wetgran/model/vec3.hpp"

namespace wetgran {

/// History of one contact: what the incremental tangential law needs from the previous step.
struct ContactHistory {
  Vec3 tangential_force;      ///< stored elastic F_T, on grain i, in a^2 P
  double previous_deflection; ///< delta at the previous step (0 at first touch), in a
};

/// Forces of one contact at one step, all on grain i (grain j gets the opposite).
struct ContactForces {
  double normal_elastic;   ///< F_N^e >= 0, along n
  double normal_viscous;   ///< F_N^v after the clip (F_N^e + F_N^v >= 0), along n
  Vec3 tangential;         ///< F_T, orthogonal to n
  bool sliding;            ///< |F_T| was capped at mu F_N^e
};

/// The law before Coulomb's cap (HertzMindlin::trial): what step 4 needs.
struct TrialContact {
  Vec3 tangential;        ///< elastic F_T before the cap
  double normal_elastic;  ///< F_N^e
  double normal_viscous;  ///< F_N^v, clipped
  double limit;           ///< mu F_N^e
};

struct HertzMindlin {
  double etilde;      ///< Etilde = E/(1-nu^2), in P; kappa = (Etilde/P)^(2/3)
  double stiffness_ratio;  ///< K_T/K_N = (2-2nu)/(2-nu)
  double mu;          ///< Coulomb friction coefficient
  double zeta;        ///< normal damping, fraction of critical
  double reduced_mass = 0.5;  ///< m_r = m/2, in m
  double diameter = 1.0;      ///< a

  static HertzMindlin from_material(double kappa, double nu, double mu, double zeta) {
    return HertzMindlin{std::pow(kappa, 1.5), (2.0 - 2.0 * nu) / (2.0 - nu), mu, zeta};
  }

  /// F_N^e = (Etilde sqrt(a)/3) delta^(3/2)
  [[nodiscard]] double normal_elastic_force(double delta) const {
    return etilde * std::sqrt(diameter) / 3.0 * delta * std::sqrt(delta);
  }
  /// K_N = dF_N^e/d delta = (Etilde sqrt(a)/2) delta^(1/2)
  [[nodiscard]] double normal_stiffness(double delta) const {
    return etilde * std::sqrt(diameter) / 2.0 * std::sqrt(delta);
  }
  [[nodiscard]] double tangential_stiffness(double delta) const {
    return stiffness_ratio * normal_stiffness(delta);
  }
  /// c_N = 2 zeta sqrt(m_r K_N)
  [[nodiscard]] double damping_coefficient(double delta) const {
    return 2.0 * zeta * std::sqrt(reduced_mass * normal_stiffness(delta));
  }
  /// Deflection at which F_N^e equals force: the inverse of normal_elastic_force.
  [[nodiscard]] double deflection_at(double force) const {
    return std::cbrt(std::pow(3.0 * force / (etilde * std::sqrt(diameter)), 2.0));
  }

  /// One step of the contact law (MODEL.md 3.1, steps 1-4 in order).
  ///   delta: deflection -h > 0; n: unit normal from j to i; v_rel: relative velocity V at the
  ///   contact point (i with respect to j); spin_n: the pair's mean spin (w_i + w_j)/2 . n;
  ///   dt: time step. history is updated in place.
  /// Branch-free (every condition is a select on values computed anyway), so that the batched
  /// pair loop (interact/contact_batch.hpp) vectorises it; each select gives the same bits as the
  /// branch it replaces. It is the composition of trial (steps 1-3) and coulomb (step 4), which
  /// the batch runs in two loops.
  ContactForces evaluate(double delta, const Vec3& n, const Vec3& v_rel, double spin_n, double dt,
                         ContactHistory& history) const {
    const ContactForces cf = coulomb(trial(delta, n, v_rel, spin_n, dt, history));
    history.tangential_force = cf.tangential;
    history.previous_deflection = delta;
    return cf;
  }

  /// Steps 1-3 of the law and the normal forces: the elastic F_T before Coulomb's cap.
  [[nodiscard]] TrialContact trial(double delta, const Vec3& n, const Vec3& v_rel, double spin_n, double dt,
                                   const ContactHistory& history) const {
    Vec3 ft = history.tangential_force;
    // 1. Objectivity: carry F_T with the pair's rigid motion, keeping its norm: project on the
    //    plane normal to the new n, rotate by the angle spin_n dt about n, rescale to the old
    //    norm. cos and sin by their Taylor series: the angle is ~1e-4, the error ~angle^5.
    //    A zero F_T (a new contact) stays zero through all of it.
    const double ft_norm2 = norm2(ft);
    ft -= dot(ft, n) * n;
    const double angle = spin_n * dt, angle2 = angle * angle;
    const double c = 1.0 - angle2 * (0.5 - angle2 * (1.0 / 24.0)), s = angle * (1.0 - angle2 * (1.0 / 6.0));
    ft = c * ft + s * cross(n, ft);
    const double carried2 = norm2(ft);
    // 2. No spurious energy on unloading: K_T scales as delta^(1/2). The factor is
    //    sqrt(delta / delta_previous) when unloading and exactly 1 otherwise (also at first touch,
    //    where delta_previous = 0, and at delta = delta_previous = 0). It joins the rescaling of
    //    step 1 under one root and one division, the divider being this law's floor. The zeros
    //    are replaced by adding 1 (delta = 0 where loaded = 0), not by selects, which GCC would
    //    split into three divisions.
    const double loaded = std::max(history.previous_deflection, delta);
    const double at_zero_load = loaded > 0.0 ? 0.0 : 1.0;
    const double kept2 = ft_norm2 * (delta + at_zero_load);
    const double carried_loaded2 = (carried2 + (carried2 > 0.0 ? 0.0 : 1.0)) * (loaded + at_zero_load);
    ft *= std::sqrt(kept2 / carried_loaded2);
    const double root = std::sqrt(diameter * delta);  // sqrt(a delta)
    // 3. Incremental elastic tangential displacement.
    const double kn = 0.5 * etilde * root;  // K_N
    const double vn = dot(v_rel, n);
    const Vec3 vt = v_rel - vn * n;
    ft -= (stiffness_ratio * kn * dt) * vt;
    const double fe = etilde / 3.0 * root * delta;  // F_N^e
    const double cn = 2.0 * zeta * std::sqrt(reduced_mass * kn);
    const double fv = std::max(-cn * vn, -fe);  // the repulsive sum stays >= 0
    return TrialContact{ft, fe, fv, mu * fe};
  }

  /// 4. Coulomb, on the elastic normal force only: F_T capped at mu F_N^e.
  [[nodiscard]] static ContactForces coulomb(const TrialContact& t) {
    const double ft2 = norm2(t.tangential), limit = t.limit;
    const bool sliding = ft2 > limit * limit;
    const double cap = limit / std::sqrt(std::max(ft2, limit * limit));  // = limit/|F_T| if sliding
    return ContactForces{t.normal_elastic, t.normal_viscous, t.tangential * (sliding ? cap : 1.0), sliding};
  }

  /// Duration of a contact loaded to force F (linearised at K_N(F)): pi sqrt(m_r / K_N).
  [[nodiscard]] double contact_duration(double force) const {
    return M_PI * std::sqrt(reduced_mass / normal_stiffness(deflection_at(force)));
  }
};

// The contact point is the middle of the overlap, at d/2 = (a - delta)/2 from each centre
// (MODEL.md 3.1 writes a/2: the same to O(delta/a) ~ 1e-4). With d/2 a rigidly moving pair has
// exactly zero relative velocity at the contact (objectivity) and the torques balance the moment
// of the pair forces exactly (angular momentum is conserved); see docs/model-notes.md.

/// Torque on each of i and j from the tangential force F_T on i: -(d/2) n x F_T. `lever` is twice
/// the centre-to-contact distance: the centre distance d of the pair.
inline Vec3 contact_torque(const Vec3& n, const Vec3& ft, double lever = 1.0) {
  return -(0.5 * lever) * cross(n, ft);
}

/// V = v_i - v_j - (d/2)(w_i + w_j) x n: velocity of i's contact point relative to j's; `lever`
/// as in contact_torque.
inline Vec3 contact_point_velocity(const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj,
                                   const Vec3& n, double lever = 1.0) {
  return vi - vj - (0.5 * lever) * cross(wi + wj, n);
}

}  // namespace wetgran
