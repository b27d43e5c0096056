#pragma once
// Cross and dot products on three doubles in place, for the element kernels that keep their
// vectors in plain arrays (the compiler keeps them in registers; no Eigen temporaries).
namespace sutura::raw {

inline void cross(const double* u, const double* v, double* w) {
  w[0] = u[1] * v[2] - u[2] * v[1];
  w[1] = u[2] * v[0] - u[0] * v[2];
  w[2] = u[0] * v[1] - u[1] * v[0];
}

inline double dot(const double* u, const double* v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }

}  // namespace sutura::raw
