#include "geometry/steinhardt.hpp"

#include <stdexcept>

namespace granpack {

using cplx = std::complex<double>;

void spherical_harmonics(int l, const Vec3& n, cplx* Y) {
    if (l < 0 || l > 12) throw std::invalid_argument("spherical_harmonics: need 0 <= l <= 12");
    const double z = n.z();
    const cplx sxy(n.x(), n.y()); // sin(theta) e^{i phi}
    cplx power(1.0, 0.0);         // sin^m(theta) e^{i m phi}
    double pmm = 1.0;             // P_m^m / sin^m(theta) = (-1)^m (2m-1)!!
    double fact_ratio = 1.0;      // (l-m)!/(l+m)! built up below
    for (int m = 0; m <= l; ++m) {
        if (m > 0) {
            pmm *= -(2.0 * m - 1.0);
            power *= sxy;
        }
        // Recursion in l at fixed m for P_l^m / sin^m(theta).
        double p_lm2 = 0.0, p_lm1 = pmm;
        double p = pmm;
        if (l > m) {
            p_lm2 = pmm;
            p_lm1 = z * (2.0 * m + 1.0) * pmm;
            p = p_lm1;
            for (int k = m + 2; k <= l; ++k) {
                p = ((2.0 * k - 1.0) * z * p_lm1 - (k + m - 1.0) * p_lm2) / (k - m);
                p_lm2 = p_lm1;
                p_lm1 = p;
            }
        }
        fact_ratio = 1.0;
        for (int k = l - m + 1; k <= l + m; ++k)
            fact_ratio /= k;
        const double K = std::sqrt((2.0 * l + 1.0) / (4.0 * M_PI) * fact_ratio);
        Y[m] = K * p * power;
    }
}

namespace {

template <std::size_t M>
double global_order(const std::vector<Pair>& bonds) {
    std::array<cplx, M> g{};
    cplx y[M];
    for (const auto& pr : bonds) {
        spherical_harmonics(static_cast<int>(M) - 1, pr.d / pr.r, y);
        for (std::size_t m = 0; m < M; ++m)
            g[m] += y[m];
    }
    return global_order_from_sum(g, bonds.size());
}

} // namespace

double global_bond_order(const std::vector<Pair>& bonds, int l) {
    if (l < 0 || l > 12 || l % 2 != 0)
        throw std::invalid_argument("global_bond_order: l must be even, in 0..12");
    if (bonds.empty()) return 0.0;
    switch (l) {
    case 0:
        return global_order<1>(bonds);
    case 2:
        return global_order<3>(bonds);
    case 4:
        return global_order<5>(bonds);
    case 6:
        return global_order<7>(bonds);
    case 8:
        return global_order<9>(bonds);
    case 10:
        return global_order<11>(bonds);
    default:
        return global_order<13>(bonds);
    }
}

} // namespace granpack
