#pragma once
// Internal to md/: the drift and the kick of Engine's step on 8 spheres per instruction.
// As touching.hpp: the AVX-512 translation unit includes nothing but this header and
// <immintrin.h>. Positions, velocities, forces and torques are read as 3 doubles a sphere (the
// storage of Vec3). Every result is the scalar loop's, operation for operation (products, sums,
// compares; no fused multiply-add), so the bits are the same; see
// Engine::Kernels (engine.hpp) and its scalar loops.

namespace granpack::md::integrate_detail {

/// Spheres [0, n), none frozen: r = ratio (r + dt v) wrapped into [0, L), v = ratio v.
/// Returns the largest |v|^2 before the scaling (NaN speeds ignored, as std::max does).
double drift_avx512(double* r, double* v, int n, const double ratio[3], const double L[3],
                    double dt);

/// Spheres [0, n), none frozen, no external force: v += dt_over_m F, w += dt_over_I Q, and
/// mvv[a + 3 b] += (m vmid_a) vmid_b in sphere order with vmid = (v_old + v_new) / 2 (mvv is
/// column-major: the storage of an Eigen::Matrix3d).
void kick_avx512(double* v, double* w, const double* F, const double* Q, const double* dt_over_m,
                 const double* dt_over_I, const double* mass, int n, double mvv[9]);

/// Spheres [0, n), none frozen, no external force: the velocity updates of kick_avx512, and
/// each sphere's vmid stored at vmid[3 i .. 3 i + 2] instead of summed.
void kick_store_avx512(double* v, double* w, const double* F, const double* Q,
                       const double* dt_over_m, const double* dt_over_I, int n, double* vmid);

/// mvv[a + 3 b] += (m vmid_a) vmid_b for spheres [0, n) in sphere order, from stored vmid: the
/// sums of kick_avx512.
void kinetic_sum_avx512(const double* vmid, const double* mass, int n, double mvv[9]);

} // namespace granpack::md::integrate_detail
