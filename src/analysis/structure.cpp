#include "analysis/structure.hpp"

#include "geometry/pair_search.hpp"

#include <Eigen/Dense>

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
    for (const auto& pr : pairs_within(p, r_max)) {
        if (!selected(include, pr.i) || !selected(include, pr.j)) continue;
        const int k = static_cast<int>(pr.r / dr);
        if (k < bins) ++g.pairs[k];
    }
    const double V = p.cell.volume();
    const double n_pairs = 0.5 * g.n * (g.n - 1.0);
    for (int k = 0; k < bins; ++k) {
        const double r0 = k * dr, r1 = (k + 1) * dr;
        g.r[k] = 0.5 * (r0 + r1);
        const double shell = 4.0 / 3.0 * M_PI * (r1 * r1 * r1 - r0 * r0 * r0);
        g.g[k] = n_pairs > 0.0 ? g.pairs[k] / (n_pairs * shell / V) : 0.0;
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
    std::vector<double> gaps;
    for (const auto& pr : pairs_within(p, 2.0 * p.max_radius() + h_max)) {
        if (!selected(include, pr.i) || !selected(include, pr.j)) continue;
        gaps.push_back(pr.r - p.R[pr.i] - p.R[pr.j]);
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
