// geometry/ owns the periodic cell, the packing state record, lattices and the geometric
// kernels on them (periodic pair search, radical Voronoi neighbours, bond orientation). It
// may call nothing else.
#include "geometry/voronoi.hpp"

#include <voro++/voro++.hh>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace granpack {

std::vector<Pair> radical_voronoi_pairs(const Cell& cell, const std::vector<Vec3>& r,
                                        const std::vector<double>& R) {
    const int n = static_cast<int>(r.size());
    if (R.size() != r.size())
        throw std::invalid_argument("radical_voronoi_pairs: " + std::to_string(r.size()) +
                                    " positions but " + std::to_string(R.size()) + " radii");
    if (n < 2) throw std::invalid_argument("radical_voronoi_pairs: need at least 2 spheres");
    const std::vector<Vec3> s = detail::scaled_positions(cell, r);
    // About 5 spheres per block, voro++'s recommended filling.
    const double per_length = std::cbrt(n / 5.0 / cell.volume());
    int blocks[3];
    for (int a = 0; a < 3; ++a)
        blocks[a] = std::max(1, static_cast<int>(std::lround(cell.L[a] * per_length)));
    voro::container_poly con(0.0, cell.L.x(), 0.0, cell.L.y(), 0.0, cell.L.z(), blocks[0],
                             blocks[1], blocks[2], true, true, true, 8);
    for (int i = 0; i < n; ++i) {
        const Vec3 x = s[i].cwiseProduct(cell.L);
        con.put(i, x.x(), x.y(), x.z(), R[i]);
    }
    std::vector<Pair> out;
    voro::c_loop_all loop(con);
    voro::voronoicell_neighbor c;
    std::vector<int> neighbours;
    std::vector<double> areas;
    if (loop.start()) do {
            if (!con.compute_cell(c, loop)) continue;
            const int i = loop.pid();
            c.neighbors(neighbours);
            c.face_areas(areas);
            for (std::size_t f = 0; f < neighbours.size(); ++f) {
                const int j = neighbours[f];
                if (j <= i || !(areas[f] > 0.0)) continue;
                const Vec3 d = cell.minimum_image_scaled(s[j] - s[i]);
                out.push_back(Pair{i, j, d, std::sqrt(d.squaredNorm())});
            }
        } while (loop.inc());
    std::sort(out.begin(), out.end(),
              [](const Pair& a, const Pair& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
    out.erase(std::unique(out.begin(), out.end(),
                          [](const Pair& a, const Pair& b) { return a.i == b.i && a.j == b.j; }),
              out.end());
    return out;
}

} // namespace granpack
