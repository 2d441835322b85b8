#pragma once
// The virial sum over pairs, sum of F_a d_b (MODEL.md 4), as the pair loop adds it up: per
// batch and per stretch of the list, the stretches' sums in the order of the loop's walk.
#include <cstddef>

namespace wetgran {

struct BatchVirial {
  double v00 = 0, v01 = 0, v02 = 0, v10 = 0, v11 = 0, v12 = 0, v20 = 0, v21 = 0, v22 = 0;
  BatchVirial& operator+=(const BatchVirial& o) {
    v00 += o.v00; v01 += o.v01; v02 += o.v02;
    v10 += o.v10; v11 += o.v11; v12 += o.v12;
    v20 += o.v20; v21 += o.v21; v22 += o.v22;
    return *this;
  }
};

/// sum += v, as a 3x3 matrix.
inline void add_virial(double (&sum)[3][3], const BatchVirial& v) {
  sum[0][0] += v.v00; sum[0][1] += v.v01; sum[0][2] += v.v02;
  sum[1][0] += v.v10; sum[1][1] += v.v11; sum[1][2] += v.v12;
  sum[2][0] += v.v20; sum[2][1] += v.v21; sum[2][2] += v.v22;
}

/// Adds f[c] d[c] for c < n to `virial`, in order (the distant bridges of a stretch). Compiled
/// once, out of line: inlined into each instance of the pair loop, the compiler may fuse its
/// multiply-adds differently in each (it did, -march with FMA), and the 1-thread and threaded
/// loops would then part by round-off.
void add_pair_virials(std::size_t n, const double* fx, const double* fy, const double* fz, const double* dx,
                      const double* dy, const double* dz, BatchVirial& virial);

}  // namespace wetgran
