#pragma once
// geometry/ owns the periodic cell, the packing state record, lattices and the geometric
// kernels on them (periodic pair search, bond orientation). It may call nothing else.
#include "geometry/pair_search.hpp"

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <vector>

namespace granpack {

/// Spherical harmonics Y_lm(n) for m = 0 .. l of the unit vector n (Condon-Shortley phase,
/// orthonormal on the sphere), written into Y[0 .. l]. Y_l,-m = (-1)^m conj(Y_lm) gives the
/// rest. Built from the associated Legendre recursion with the sin^m(theta) factor carried
/// as (n_x + i n_y)^m, so no trigonometric call and no division by sin(theta). 0 <= l <= 12.
/// The one Y_lm of granpack: local and global bond order (analysis/) and the melt test
/// (edmd/) all go through it.
void spherical_harmonics(int l, const Vec3& n, std::complex<double>* Y);

/// sum over m = -l..l of |q_lm|^2 from the m >= 0 half q[0 .. l] (|q_l,-m| = |q_lm|).
template <std::size_t M>
double norm2_full(const std::array<std::complex<double>, M>& q) {
    double s = std::norm(q[0]);
    for (std::size_t m = 1; m < M; ++m)
        s += 2.0 * std::norm(q[m]);
    return s;
}

/// sum over m = -l..l of a_m conj(b_m); real because a_-m conj(b_-m) = conj(a_m conj(b_m)).
template <std::size_t M>
double dot_full(const std::array<std::complex<double>, M>& a,
                const std::array<std::complex<double>, M>& b) {
    double s = (a[0] * std::conj(b[0])).real();
    for (std::size_t m = 1; m < M; ++m)
        s += 2.0 * (a[m] * std::conj(b[m])).real();
    return s;
}

/// Steinhardt invariant Q_l = [4 pi / (2l + 1) sum_m |q_lm|^2]^(1/2), l = M - 1.
template <std::size_t M>
double steinhardt(const std::array<std::complex<double>, M>& q) {
    const int l = static_cast<int>(M) - 1;
    return std::sqrt(4.0 * M_PI / (2.0 * l + 1.0) * norm2_full(q));
}

/// Q_l of the mean of Y_lm over `bonds` bonds, from their sum (m >= 0 half, l = M - 1): the
/// normalisation of global_bond_order, for callers that hold the harmonics already. 0 without
/// bonds.
template <std::size_t M>
double global_order_from_sum(std::array<std::complex<double>, M> sum, std::size_t bonds) {
    if (bonds == 0) return 0.0;
    for (auto& c : sum)
        c /= static_cast<double>(bonds);
    return steinhardt(sum);
}

/// Global Steinhardt order Q_l (even l <= 12, MODEL.md section 7): q_lm = mean of Y_lm(d/r) over
/// the bonds, summed in their order, Q_l = [4 pi/(2l+1) sum_m |q_lm|^2]^(1/2). Even l: Y_lm(-n)
/// = Y_lm(n), so each bond counts once whatever its orientation. Returns 0 without bonds.
double global_bond_order(const std::vector<Pair>& bonds, int l);

/// Same over the bonds of a configuration: pairs with centre distance < d_c (a), which must
/// be below L_min / 2 (pairs_within). Perfect fcc with d_c between the first and second
/// neighbour shells: Q_4 = 0.190941, Q_6 = 0.574524; an isotropic liquid: O(1/sqrt(bonds)).
inline double global_bond_order(const Cell& cell, const std::vector<Vec3>& r, int l, double d_c) {
    return global_bond_order(pairs_within(cell, r, d_c), l);
}
inline double global_bond_order(const Packing& p, int l, double d_c) {
    return global_bond_order(p.cell, p.r, l, d_c);
}

} // namespace granpack
