#pragma once
// Capillary force laws of a pendular bridge between two grains of diameter a (MODEL.md 3.2).
// Each returns F_cap <= 0 (attraction along n) as a function of the surface gap h, for a bridged
// pair; for h <= 0 (touching grains) the force is exactly its value at contact, force(0), which
// the pair loop evaluates once for all contacts. Units: forces in a^2 P,
// lengths in a; F0 = pi Gamma a = a^2 P / P*.
#include <cmath>
#include <variant>

namespace wetgran {

/// Maugis 1987, in the Derjaguin approximation for two equal spheres of radius R = a/2 (Pitois et
/// al. 2000; the law of Richefeu et al. and Khamseh et al. 2015):
///   F = -F0 for h <= 0,  -F0 [1 - 1/sqrt(1 + 2V/(pi R h^2))] for 0 < h <= D0, F0 = 2 pi Gamma R.
/// In diameter units the gap term is 4V/(pi a h^2); MODEL.md 3.2 writes 2V/(pi a h^2), which is
/// the same formula with a read as the radius (derivation and evidence: docs/model-notes.md).
struct Maugis {
  double F0;        ///< tensile strength pi Gamma a
  double V;         ///< meniscus volume, a^3
  double diameter = 1.0;

  [[nodiscard]] double force(double h) const {
    if (h <= 0.0) return -F0;
    // 1/sqrt(1 + 2V/(pi R h^2)) = h / sqrt(h^2 + 2V/(pi R)), R = a/2: one division instead of two.
    return -F0 * (1.0 - h / std::sqrt(h * h + 4.0 * V / (M_PI * diameter)));
  }
};

/// Soulie et al. 2006, contact angle 0, equal radii R = a/2, vr = V/R^3:
/// F = -pi Gamma R [exp(A h/R + B) + C].
struct Soulie {
  double F0;
  double V;
  double diameter = 1.0;

  [[nodiscard]] double force(double h) const {
    const double R = 0.5 * diameter;
    const double vr = V / (R * R * R);
    const double A = -1.1 * std::pow(vr, -0.53);
    const double B = -0.0082 * std::log(vr) + 0.48;
    const double C = 0.0018 * std::log(vr) + 0.078;
    const double gamma = F0 / (M_PI * diameter);
    const double hh = h > 0.0 ? h : 0.0;
    return -M_PI * gamma * R * (std::exp(A * hh / R + B) + C);
  }
};

/// Willett et al. 2000, closed form: F = -2 pi R Gamma / (1 + 2.1 s + 10 s^2), s = (h/2)/sqrt(V/R).
struct Willett {
  double F0;
  double V;
  double diameter = 1.0;

  [[nodiscard]] double force(double h) const {
    const double R = 0.5 * diameter;
    const double gamma = F0 / (M_PI * diameter);
    const double s = h > 0.0 ? 0.5 * h / std::sqrt(V / R) : 0.0;
    return -2.0 * M_PI * R * gamma / (1.0 + 2.1 * s + 10.0 * s * s);
  }
};

using CapillaryLaw = std::variant<Maugis, Soulie, Willett>;

/// Whether a pair is bridged after this step, given whether it was before and its gap h
/// (MODEL.md 3.2). Hysteretic rule: a bridge forms on touching (h <= 0) and breaks as soon as
/// h > D0; without hysteresis a bridge exists whenever h <= D0.
struct BridgeRule {
  double rupture_distance;  ///< D0 = V^(1/3), in a
  bool hysteresis = true;

  [[nodiscard]] bool bridged_after(bool bridged_before, double h) const {
    if (h > rupture_distance) return false;
    if (!hysteresis) return true;
    return bridged_before || h <= 0.0;
  }
};

}  // namespace wetgran
