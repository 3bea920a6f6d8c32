#pragma once
// analysis/ owns every statistic of an equilibrated packing (MODEL.md section 7). It reads a
// Packing and returns numbers; it may call geometry/ and contact/.
#include "analysis/bond_order.hpp"
#include "analysis/forces.hpp"
#include "analysis/treatment2.hpp"
#include "geometry/packing.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace granpack::analysis {

/// Everything `analyze` needs to know; defaults follow MODEL.md section 7. Lengths in a.
struct Options {
    double rattler_tolerance = 1e-4;                  ///< forces below tol <N> do not hold a sphere
    int min_contacts = 0;                             ///< 0: 4 frictionless, 2 frictional
    std::vector<double> dc{1.1, 1.2, 1.3, 1.35, 1.4}; ///< bond cut-offs for bond order
    bool order_voronoi = false; ///< also the bond order of the radical Voronoi neighbours
    std::vector<OrderReference> order_references; ///< extra (Q4, Q6) pairs to classify
    double order_window = 0.05;
    ForceOptions forces;
    double gr_r_max = 3.0; ///< g(r) range (clipped below L_min / 2)
    double gr_dr = 0.02;
    double zh_h_min = 1e-5, zh_h_max = 0.5;
    int zh_points_per_decade = 10;
    double fit_h_min = 1e-4; ///< z(h) power-law fit range
    double fit_h_max = 0.05; ///< paper: 0.3 (A), 0.2 (B), 0.04 (C), 0.05 (D)
    /// false for imported packings: M_1, M_2 are then written as null.
    bool tangential_forces_known = true;
    bool curves = true;         ///< write P(f), g(r), z(h) arrays
    bool divalent_list = false; ///< write every divalent sphere
    /// OpenMP threads of the pair searches, g(r), z(h) and bond order (0: OpenMP's default,
    /// OMP_NUM_THREADS or every core). Every result is the same for any thread count.
    int threads = 0;
    /// Called after each step of analyze() that took at least a second (large packings): the
    /// step, its wall time and the time since analyze() began, in seconds.
    std::function<void(const std::string& step, double seconds, double total)> progress;
};

/// The documented JSON report of one packing (docs/ANALYSIS.md lists every key). With `t2`,
/// the outcome of treatment II on p (protocol::treatment_II: MD on the rattlers, seconds to a
/// minute at n = 4000, run by the caller because analysis/ only reads packings), the report
/// adds "treatment_II" and the II entries of "pair_correlation" and "z_h".
nlohmann::json analyze(const Packing& p, const Options& opt = {}, const TreatmentII* t2 = nullptr);

/// Reports of several packings: {"n_samples", "samples": [...], "mean": {...}, "std": {...}}.
nlohmann::json analyze(const std::vector<Packing>& packings, const Options& opt = {});

/// Mean and sample standard deviation (n - 1 in the denominator; 0 for one sample) of every
/// numeric leaf present in all reports, and element by element of numeric arrays of equal
/// length. Returns {"n_samples", "mean", "std"}.
nlohmann::json aggregate(const std::vector<nlohmann::json>& reports);

/// The key under "order" for a cut-off: shortest decimal form, e.g. 1.4 -> "1.4".
std::string dc_key(double dc);

} // namespace granpack::analysis
