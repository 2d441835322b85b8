#include "wetgran/interact/batch_virial.hpp"

namespace wetgran {

void add_pair_virials(std::size_t n, const double* fx, const double* fy, const double* fz, const double* dx,
                      const double* dy, const double* dz, BatchVirial& virial) {
  BatchVirial v = virial;
  for (std::size_t c = 0; c < n; ++c) {
    v.v00 += fx[c] * dx[c]; v.v01 += fx[c] * dy[c]; v.v02 += fx[c] * dz[c];
    v.v10 += fy[c] * dx[c]; v.v11 += fy[c] * dy[c]; v.v12 += fy[c] * dz[c];
    v.v20 += fz[c] * dx[c]; v.v21 += fz[c] * dy[c]; v.v22 += fz[c] * dz[c];
  }
  virial = v;
}

}  // namespace wetgran
