// geometry/ owns the periodic cell, the packing state record, lattices and the geometric
// kernels on them (periodic pair search, bond orientation). It may call nothing else.
#include "geometry/pair_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace granpack {

std::vector<Pair> pairs_within(const Cell& cell, const std::vector<Vec3>& r, double rcut) {
    const double Lmin = cell.L.minCoeff();
    if (!(rcut > 0.0) || rcut >= 0.5 * Lmin)
        throw std::invalid_argument("pairs_within: cut-off " + std::to_string(rcut) +
                                    " a must lie in (0, L_min/2 = " + std::to_string(0.5 * Lmin) +
                                    ")");
    std::vector<Pair> out;
    for_each_pair_within(cell, r, rcut, [&](int i, int j, const Vec3& d) {
        out.push_back(Pair{i, j, d, std::sqrt(d.squaredNorm())});
    });
    std::sort(out.begin(), out.end(),
              [](const Pair& a, const Pair& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
    return out;
}

} // namespace granpack
