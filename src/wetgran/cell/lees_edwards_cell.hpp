#pragma once
// The fully periodic cell L1 x L2 x L3 with Lees-Edwards images across the faces normal to
// direction 2 (MODEL.md 2): the image of a grain through the top face is shifted by the image
// offset (gamma L2 when L2 is constant) along x and by gammadot L2 in velocity.
#include <cmath>

#include "wetgran/model/vec3.hpp"

namespace wetgran {

class LeesEdwardsCell {
 public:
  LeesEdwardsCell() = default;
  LeesEdwardsCell(double L1, double L2, double L3) : L1_(L1), L2_(L2), L3_(L3) {}

  [[nodiscard]] double L1() const { return L1_; }
  [[nodiscard]] double L2() const { return L2_; }
  [[nodiscard]] double L3() const { return L3_; }
  [[nodiscard]] double volume() const { return L1_ * L2_ * L3_; }
  [[nodiscard]] double shear_rate() const { return shear_rate_; }
  /// x-offset of the top image, in [0, L1). d(offset)/dt = gammadot L2, so that image positions
  /// and the velocity jump gammadot L2 stay consistent while L2 varies.
  [[nodiscard]] double image_offset() const { return offset_; }
  /// Velocity of the top image relative to the cell: gammadot L2 along x.
  [[nodiscard]] double image_velocity() const { return shear_rate_ * L2_; }

  void set_shear_rate(double gammadot) { shear_rate_ = gammadot; }
  void set_image_offset(double offset) { offset_ = wrap_coordinate(offset, L1_); }
  /// Advance the image offset over a time dt at the current L2.
  void advance(double dt) { offset_ = wrap_coordinate(offset_ + shear_rate_ * L2_ * dt, L1_); }
  void set_lengths(double L1, double L2, double L3) { L1_ = L1; L2_ = L2; L3_ = L3; }
  void set_L2(double L2) { L2_ = L2; }

  /// Nearest image of a separation d = r_i - r_j. image_y receives the number of L2 periods
  /// removed (+1: j was replaced by its image through the top face).
  [[nodiscard]] Vec3 minimum_image(Vec3 d, int& image_y) const {
    const double ny = std::nearbyint(d.y / L2_);
    d.y -= ny * L2_;
    d.x -= ny * offset_;
    d.x -= L1_ * std::nearbyint(d.x / L1_);
    d.z -= L3_ * std::nearbyint(d.z / L3_);
    image_y = static_cast<int>(ny);
    return d;
  }
  /// minimum_image for the separation of two grains inside the cell (|d_a| < L_a): the same
  /// result by compare-and-subtract, without divisions (the pair loop's hot path). Written with
  /// selects, not branches, so that the pair loop's distance pass vectorises.
  [[nodiscard]] Vec3 nearest_image_in_cell(Vec3 d, int& image_y) const {
    const double h1 = 0.5 * L1_, h2 = 0.5 * L2_, h3 = 0.5 * L3_;
    const bool up = d.y > h2, down = d.y < -h2;
    image_y = static_cast<int>(up) - static_cast<int>(down);
    d.y = up ? d.y - L2_ : (down ? d.y + L2_ : d.y);
    d.x = up ? d.x - offset_ : (down ? d.x + offset_ : d.x);
    // After the shift by the offset (in [0, L1)), d.x lies in (-2 L1, 2 L1): two wraps at most.
    // A wrap toward 0 never overshoots past the other half-width (x > h1 gives x - L1 >= -h1).
    d.x = d.x > h1 ? d.x - L1_ : (d.x < -h1 ? d.x + L1_ : d.x);
    d.x = d.x > h1 ? d.x - L1_ : (d.x < -h1 ? d.x + L1_ : d.x);
    d.z = d.z > h3 ? d.z - L3_ : (d.z < -h3 ? d.z + L3_ : d.z);
    return d;
  }
  [[nodiscard]] Vec3 minimum_image(const Vec3& d) const {
    int unused = 0;
    return minimum_image(d, unused);
  }
  /// Velocity difference v_i - v_j corrected for j's image (see minimum_image).
  [[nodiscard]] Vec3 image_velocity_difference(Vec3 dv, int image_y) const {
    dv.x -= image_y * image_velocity();
    return dv;
  }

  /// Bring a grain back into the cell; crossing a face normal to 2 applies the Lees-Edwards shift
  /// to both position and velocity.
  void wrap(Vec3& r, Vec3& v) const {
    if (r.y >= L2_ || r.y < 0.0) {
      double ny = std::floor(r.y / L2_);
      double y = r.y - ny * L2_;
      // Round-off: a grain a hair below 0 lands on L2 itself; it stays at the bottom, unshifted.
      if (y >= L2_) {
        y -= L2_;
        ny += 1.0;
      }
      r.y = y < 0.0 ? 0.0 : y;
      r.x -= ny * offset_;
      v.x -= ny * image_velocity();
    }
    r.x = wrap_coordinate(r.x, L1_);
    r.z = wrap_coordinate(r.z, L3_);
  }

  [[nodiscard]] static double wrap_coordinate(double x, double L) {
    if (x >= L || x < 0.0) {
      x -= L * std::floor(x / L);
      if (x >= L) x = 0.0;
    }
    return x;
  }

 private:
  double L1_ = 1.0, L2_ = 1.0, L3_ = 1.0;
  double shear_rate_ = 0.0;
  double offset_ = 0.0;
};

}  // namespace wetgran
