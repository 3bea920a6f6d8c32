#include "analysis/structure.hpp"

#include "geometry/pair_search.hpp"

#include <Eigen/Dense>
#include <omp.h>

#include <algorithm>
#include <cmath>

namespace granpack::analysis {

namespace {
bool selected(const std::vector<char>& include, int i) {
    return include.empty() || include[i];
}
int count_selected(const Packing& p, const std::vector<char>& include) {
    if (include.empty()) return static_cast<int>(p.size());
    int n = 0;
    for (char c : include)
        n += c != 0;
    return n;
}
} // namespace

namespace {
/// Every selected pair (i < j) with centre distance below rc, on the OpenMP threads: f(t, i, j,
/// r) with t the thread's index into per-thread accumulators (sized omp_get_max_threads()).
template <class F>
void for_selected_pairs(const Packing& p, double rc, const std::vector<char>& include, F&& f) {
    const PairRows rows(p.cell, p.r, rc);
    const int n = rows.size();
#pragma omp parallel
    {
        const int t = omp_get_thread_num();
#pragma omp for schedule(dynamic, 1024)
        for (int i = 0; i < n; ++i) {
            if (!selected(include, i)) continue;
            rows.row(i, [&](int j, const Vec3& d) {
                if (selected(include, j)) f(t, i, j, std::sqrt(d.squaredNorm()));
            });
        }
    }
}
} // namespace

PairCorrelation pair_correlation(const Packing& p, double r_max, double dr,
                                 const std::vector<char>& include) {
    PairCorrelation g;
    g.n = count_selected(p, include);
    r_max = std::min(r_max, 0.499 * p.cell.L.minCoeff());
    const int bins = std::max(1, static_cast<int>(std::floor(r_max / dr)));
    g.dr = dr;
    r_max = bins * dr;
    g.r.resize(bins);
    g.g.assign(bins, 0.0);
    g.pairs.assign(bins, 0);

    // Species: the distinct radii, when there are 2 to kMaxSpecies of them.
    std::vector<double> radii(p.R.begin(), p.R.end());
    std::sort(radii.begin(), radii.end());
    radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
    const bool mixture = radii.size() >= 2 && radii.size() <= static_cast<std::size_t>(kMaxSpecies);
    const int ns = mixture ? static_cast<int>(radii.size()) : 1;
    std::vector<int> species(p.size(), 0);
    if (mixture) {
        g.radii = radii;
        g.species_n.assign(ns, 0);
        for (std::size_t i = 0; i < p.size(); ++i) {
            species[i] = static_cast<int>(std::lower_bound(radii.begin(), radii.end(), p.R[i]) -
                                          radii.begin());
            if (selected(include, static_cast<int>(i))) ++g.species_n[species[i]];
        }
    }
    const std::size_t cells = static_cast<std::size_t>(ns * ns) * static_cast<std::size_t>(bins);
    std::vector<std::vector<long>> count(static_cast<std::size_t>(omp_get_max_threads()),
                                         std::vector<long>(cells, 0));
    for_selected_pairs(p, r_max, include, [&](int t, int i, int j, double r) {
        const int k = static_cast<int>(r / dr);
        if (k >= bins) return;
        const int a = std::min(species[i], species[j]), b = std::max(species[i], species[j]);
        ++count[static_cast<std::size_t>(t)][static_cast<std::size_t>((a * ns + b) * bins + k)];
    });
    std::vector<long> total(cells, 0);
    for (const auto& c : count)
        for (std::size_t q = 0; q < cells; ++q)
            total[q] += c[q];

    const double V = p.cell.volume();
    std::vector<double> shell(bins);
    for (int k = 0; k < bins; ++k) {
        const double r0 = k * dr, r1 = (k + 1) * dr;
        g.r[k] = 0.5 * (r0 + r1);
        shell[k] = 4.0 / 3.0 * M_PI * (r1 * r1 * r1 - r0 * r0 * r0);
    }
    for (int a = 0; a < ns; ++a)
        for (int b = a; b < ns; ++b)
            for (int k = 0; k < bins; ++k)
                g.pairs[k] += total[static_cast<std::size_t>((a * ns + b) * bins + k)];
    const double n_pairs = 0.5 * g.n * (g.n - 1.0);
    for (int k = 0; k < bins; ++k)
        g.g[k] = n_pairs > 0.0 ? g.pairs[k] / (n_pairs * shell[k] / V) : 0.0;
    if (mixture)
        for (int a = 0; a < ns; ++a)
            for (int b = a; b < ns; ++b) {
                PairCorrelation::Partial part;
                part.a = a;
                part.b = b;
                const double na = g.species_n[a], nb = g.species_n[b];
                const double np = a == b ? 0.5 * na * (na - 1.0) : na * nb;
                part.pairs.assign(total.begin() + (a * ns + b) * bins,
                                  total.begin() + (a * ns + b + 1) * bins);
                part.g.assign(bins, 0.0);
                for (int k = 0; k < bins; ++k)
                    part.g[k] = np > 0.0 ? part.pairs[k] / (np * shell[k] / V) : 0.0;
                g.partials.push_back(std::move(part));
            }
    return g;
}

GapCoordination gap_coordination(const Packing& p, double h_min, double h_max,
                                 int points_per_decade, const std::vector<char>& include) {
    GapCoordination zh;
    zh.n = count_selected(p, include);
    // In a cell only a few diameters wide the nearest image is the only one within
    // L_min / 2: the curve stops there (as g(r) does), and a cell too small for any gap
    // gives none.
    h_max = std::min(h_max, 0.499 * p.cell.L.minCoeff() - 2.0 * p.max_radius());
    if (!(h_max > h_min)) return zh;
    const int points =
        1 + static_cast<int>(std::lround(points_per_decade * std::log10(h_max / h_min)));
    for (int k = 0; k < points; ++k)
        zh.h.push_back(h_min * std::pow(h_max / h_min, points > 1 ? k / (points - 1.0) : 0.0));
    std::vector<std::vector<double>> part(static_cast<std::size_t>(omp_get_max_threads()));
    for_selected_pairs(p, 2.0 * p.max_radius() + h_max, include,
                       [&](int t, int i, int j, double r) {
                           part[static_cast<std::size_t>(t)].push_back(r - p.R[i] - p.R[j]);
                       });
    std::vector<double> gaps;
    for (auto& v : part) {
        gaps.insert(gaps.end(), v.begin(), v.end());
        std::vector<double>().swap(v);
    }
    std::sort(gaps.begin(), gaps.end());
    zh.z.resize(points);
    for (int k = 0; k < points; ++k) {
        const auto below = std::lower_bound(gaps.begin(), gaps.end(), zh.h[k]) - gaps.begin();
        zh.z[k] = zh.n > 0 ? 2.0 * static_cast<double>(below) / zh.n : 0.0;
    }
    return zh;
}

PowerLawFit fit_power_law(const GapCoordination& zh, double h_lo, double h_hi) {
    PowerLawFit fit;
    std::vector<double> x, y;
    for (std::size_t k = 0; k < zh.h.size(); ++k)
        if (zh.h[k] >= h_lo * (1 - 1e-12) && zh.h[k] <= h_hi * (1 + 1e-12)) {
            x.push_back(zh.h[k]);
            y.push_back(zh.z[k]);
        }
    fit.points = static_cast<int>(x.size());
    if (fit.points < 4) return fit; // three parameters need at least one degree of freedom
    fit.h_lo = x.front();
    fit.h_hi = x.back();
    const int m = fit.points;
    Eigen::Map<const Eigen::VectorXd> Y(y.data(), m);

    // Linear least squares in (B, A) at fixed beta; returns the residual sum of squares.
    auto solve_linear = [&](double beta, double& B, double& A) {
        Eigen::MatrixXd J(m, 2);
        for (int k = 0; k < m; ++k) {
            J(k, 0) = 1.0;
            J(k, 1) = std::pow(x[k], beta);
        }
        const Eigen::Vector2d c = J.colPivHouseholderQr().solve(Y);
        B = c[0];
        A = c[1];
        return (J * c - Y).squaredNorm();
    };
    double best = INFINITY;
    for (double beta = 0.02; beta <= 3.0; beta += 0.02) {
        double B, A;
        const double ss = solve_linear(beta, B, A);
        if (ss < best) {
            best = ss;
            fit.beta = beta;
            fit.B = B;
            fit.A = A;
        }
    }
    // Levenberg-Marquardt on (B, A, beta) from the scan's best point.
    Eigen::Vector3d q(fit.B, fit.A, fit.beta);
    auto residual = [&](const Eigen::Vector3d& c) {
        Eigen::VectorXd r(m);
        for (int k = 0; k < m; ++k)
            r[k] = c[0] + c[1] * std::pow(x[k], c[2]) - y[k];
        return r;
    };
    Eigen::VectorXd r = residual(q);
    double ss = r.squaredNorm();
    double lambda = 1e-3;
    for (int it = 0; it < 200; ++it) {
        Eigen::MatrixXd J(m, 3);
        for (int k = 0; k < m; ++k) {
            const double xb = std::pow(x[k], q[2]);
            J(k, 0) = 1.0;
            J(k, 1) = xb;
            J(k, 2) = q[1] * xb * std::log(x[k]);
        }
        const Eigen::Matrix3d JtJ = J.transpose() * J;
        const Eigen::Vector3d g = J.transpose() * r;
        Eigen::Matrix3d Adamp = JtJ;
        Adamp.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-30);
        const Eigen::Vector3d step = Adamp.ldlt().solve(-g);
        const Eigen::Vector3d q_new = q + step;
        const Eigen::VectorXd r_new = residual(q_new);
        const double ss_new = r_new.squaredNorm();
        if (std::isfinite(ss_new) && ss_new <= ss) {
            const bool small =
                step.norm() <= 1e-12 * (q.norm() + 1e-12) || ss - ss_new <= 1e-15 * (ss + 1e-300);
            q = q_new;
            r = r_new;
            ss = ss_new;
            lambda = std::max(lambda / 10.0, 1e-12);
            if (small) {
                fit.converged = true;
                break;
            }
        } else {
            lambda *= 10.0;
            if (lambda > 1e12) {
                fit.converged = true; // no descent left: at a minimum to round-off
                break;
            }
        }
    }
    fit.B = q[0];
    fit.A = q[1];
    fit.beta = q[2];
    const double mean = Y.mean();
    const double ss_tot = (Y.array() - mean).square().sum();
    fit.rms_residual = std::sqrt(ss / m);
    fit.max_residual = r.cwiseAbs().maxCoeff();
    fit.r_squared = ss_tot > 0.0 ? 1.0 - ss / ss_tot : 1.0;
    return fit;
}

} // namespace granpack::analysis
