#include "geometry/size_distribution.hpp"

#include "geometry/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

namespace granpack {

namespace {

std::string text(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

} // namespace

std::string size_distribution_problem(const SizeDistribution& d) {
    const std::string& k = d.kind;
    if (k == "mono") return "";
    if (k == "bidisperse") {
        if (!(d.ratio >= 1.0 && d.ratio <= 10.0))
            return "ratio: " + text(d.ratio) + " is outside [1, 10]";
        if (!(d.fraction >= 0.0 && d.fraction <= 1.0))
            return "fraction: " + text(d.fraction) + " is outside [0, 1]";
        return "";
    }
    if (k == "uniform" || k == "gaussian" || k == "lognormal") {
        // Uniform: the smallest diameter 1 - sqrt(3) w must stay positive; Gaussian: the
        // truncation at 3 w must stay above a tenth of the mean; lognormal: a spread of sizes
        // beyond w = 1 makes cells of the neighbour grids mostly empty.
        const double hi = k == "uniform" ? 0.5 : k == "gaussian" ? 0.3 : 1.0;
        if (!(d.width >= 0.0 && d.width <= hi))
            return "width: " + text(d.width) + " is outside [0, " + text(hi) + "] for " + k;
        return "";
    }
    if (k == "file") {
        if (d.diameters.empty()) return "diameters: the file lists no diameter";
        for (double x : d.diameters)
            if (!(x > 0.0 && std::isfinite(x)))
                return "diameters: " + text(x) + " is not a positive finite diameter";
        const auto [lo, hi] = std::minmax_element(d.diameters.begin(), d.diameters.end());
        if (*hi > 10.0 * *lo)
            return "diameters: largest over smallest " + text(*hi / *lo) + " exceeds 10";
        return "";
    }
    return "kind: '" + k + "' is not one of " + kSizeKinds;
}

std::vector<double> draw_diameters(const SizeDistribution& d, std::size_t n, std::uint64_t seed) {
    if (const std::string bad = size_distribution_problem(d); !bad.empty())
        throw std::invalid_argument("size distribution: " + bad);
    std::vector<double> x(n, 1.0);
    if (n == 0 || d.kind == "mono") return x;
    std::mt19937_64 rng(seed);
    if (d.kind == "bidisperse") {
        const auto n_small = static_cast<std::size_t>(std::llround(d.fraction * double(n)));
        for (std::size_t i = n_small; i < n; ++i)
            x[i] = d.ratio;
    } else if (d.kind == "uniform") {
        std::uniform_real_distribution<double> u(1.0 - std::sqrt(3.0) * d.width,
                                                 1.0 + std::sqrt(3.0) * d.width);
        for (auto& xi : x)
            xi = u(rng);
    } else if (d.kind == "gaussian") {
        std::normal_distribution<double> g(0.0, 1.0);
        for (auto& xi : x) {
            double z = g(rng);
            while (std::abs(z) > 3.0)
                z = g(rng);
            xi = 1.0 + d.width * z;
        }
    } else if (d.kind == "lognormal") {
        const double s2 = std::log1p(d.width * d.width);
        std::normal_distribution<double> g(-0.5 * s2, std::sqrt(s2));
        for (auto& xi : x)
            xi = std::exp(g(rng));
    } else { // file
        if (d.diameters.size() == n) {
            x = d.diameters;
        } else {
            std::uniform_int_distribution<std::size_t> pick(0, d.diameters.size() - 1);
            for (auto& xi : x)
                xi = d.diameters[pick(rng)];
        }
    }
    const double mean = std::accumulate(x.begin(), x.end(), 0.0) / double(n);
    for (auto& xi : x)
        xi /= mean;
    return x;
}

Packing random_gas(const std::vector<double>& diameters, double phi, double kT,
                   std::uint64_t seed) {
    const std::size_t n = diameters.size();
    if (n == 0) throw std::invalid_argument("random_gas: no spheres");
    if (!(phi > 0.0 && phi < 0.74))
        throw std::invalid_argument("random_gas: phi outside (0, 0.74)");
    Packing p;
    p.R.resize(n);
    double vs = 0.0, dmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        p.R[i] = 0.5 * diameters[i];
        vs += M_PI / 6.0 * diameters[i] * diameters[i] * diameters[i];
        dmax = std::max(dmax, diameters[i]);
    }
    const double L = std::cbrt(vs / phi);
    p.cell.L = Vec3(L, L, L);
    // A grid of cells at least dmax wide: a sphere overlaps only spheres of its 27 cells.
    const int m = std::max(1, static_cast<int>(std::floor(L / dmax)));
    const double w = L / m;
    std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(m) * m * m);
    const auto cell_of = [&](double c) {
        return std::min(m - 1, std::max(0, static_cast<int>(std::floor(c / w))));
    };
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return diameters[a] > diameters[b]; });
    std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
    std::uniform_real_distribution<double> u(0.0, L);
    p.r.assign(n, Vec3::Zero());
    constexpr int kTries = 100000;
    for (std::size_t i : order) {
        bool placed = false;
        for (int t = 0; t < kTries && !placed; ++t) {
            const Vec3 x(u(rng), u(rng), u(rng));
            const int cx = cell_of(x.x()), cy = cell_of(x.y()), cz = cell_of(x.z());
            // The 27 cells around x (fewer, once each, in a grid under 3 cells wide).
            std::vector<std::size_t> near;
            for (int a = -1; a <= 1; ++a)
                for (int b = -1; b <= 1; ++b)
                    for (int c = -1; c <= 1; ++c)
                        near.push_back(static_cast<std::size_t>(
                            (((cx + a + m) % m) * m + (cy + b + m) % m) * m + (cz + c + m) % m));
            std::sort(near.begin(), near.end());
            near.erase(std::unique(near.begin(), near.end()), near.end());
            bool free = true;
            for (std::size_t idx : near) {
                for (std::size_t j : grid[idx]) {
                    const double s = p.R[i] + p.R[j];
                    if (p.cell.branch(x, p.r[j]).squaredNorm() < s * s) {
                        free = false;
                        break;
                    }
                }
                if (!free) break;
            }
            if (!free) continue;
            p.r[i] = x;
            grid[static_cast<std::size_t>((cx * m + cy) * m + cz)].push_back(i);
            placed = true;
        }
        if (!placed)
            throw std::invalid_argument("random_gas: no place found for sphere " +
                                        std::to_string(i) + " after " + std::to_string(kTries) +
                                        " tries at phi = " + text(phi) + ": lower the phi");
    }
    p.omega.assign(n, Vec3::Zero());
    p.seed = seed;
    maxwell_velocities(p, kT, seed);
    p.recipe = "random gas n=" + std::to_string(n) + " phi=" + text(phi);
    return p;
}

} // namespace granpack
