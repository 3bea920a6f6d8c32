#pragma once
// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "rigidity/framework.hpp"
#include "rigidity/mechanisms.hpp"
#include "rigidity/stiffness.hpp"
#include "rigidity/suitesparse.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace granpack::rigidity {

struct Options {
    double rank_tolerance = -1.0;    ///< SPQR column tolerance; < 0: 20 (m+n) eps max|G_j|
    double rattler_tolerance = 1e-4; ///< find_backbone's relative force tolerance (x <N>)
    double kernel_tolerance = 1e-9;  ///< a divalent vector is a mechanism if |Gv| below this
    double pivot_tolerance = 1e-12;  ///< positive definite: min pivot > this x max diagonal
    bool whole_packing = true;       ///< also rank the whole packing (rattlers included)
    bool stability = true;           ///< Cholesky of K1 and K1 + sym(K2) on the backbone
    /// Called after each step of analyze() (backbone rank, whole-packing rank, stability) with
    /// its wall time in seconds: large packings take minutes (docs/PERFORMANCE.md, "Scale").
    std::function<void(const std::string& step, double seconds)> progress;
};

/// Counts of one framework. k = N_f - rank G, h = rows - rank G from one SPQR rank;
/// k_geometric the independent count; identity_holds when the two agree (and the count is
/// determined), i.e. N_f + h = 3 N_c + k (frictionless N_c + k) with k counted from geometry.
struct FrameworkCounts {
    int spheres = 0;
    int Nc = 0;
    int Nf = 0;
    int rows = 0;
    long rank = 0;
    long k = 0;
    long h = 0;
    double rank_tolerance = 0.0;
    double rank_seconds = 0.0;
    MechanismCount geometric;
    bool identity_holds = false;
};

/// Ranks and independent mechanism count of a framework.
FrameworkCounts count_framework(const Packing& p, const Framework& f, const Options& o = {});

struct Report {
    bool frictional = false;
    int n = 0;
    int n_backbone = 0;
    double x0 = 0.0, x2 = 0.0;    ///< rattler fraction; fraction of all n with 2 backbone contacts
    int x2n = 0;                  ///< x_2 n
    double z = 0.0, z_star = 0.0; ///< 2 N_c(backbone)/n and z/(1 - x0)
    double z_double_star = 0.0;   ///< z* + 2 x2 / (3 (1 - x0))
    double z0_star = 0.0;         ///< 4 - 2 x2 / (3 (1 - x0))
    double z0 = 0.0;              ///< 4 (1 - x0) - 2 x2 / 3
    double Nf_star = 0.0;         ///< 6 n (1 - x0) + 3 (frictionless 3 n (1 - x0) + 3)
    double h_predicted = 0.0;     ///< (3/2) n_b (z** - 4); frictionless n_b (z* - 6) / 2
    bool h_formula_exact = false; ///< backbone h equals h_predicted exactly
    double h_over_Nf_star = 0.0;
    double Z53 = 0.0; ///< <N^(5/3)> / <N>^(5/3) over force-carrying contacts
    double phi = 0.0;
    double delta_phi = 0.0; ///< 3^(5/3) Phi^(1/3) Z(5/3) (pi/z)^(2/3) / kappa
    FrameworkCounts backbone;
    FrameworkCounts whole;
    bool has_whole = false;
    StabilityResult K1;   ///< Cholesky of K1 (translations held, divalent blocked)
    StabilityResult K1K2; ///< same for K1 + (K2 + K2^T)/2
    bool has_stability = false;
    double stiffness_seconds = 0.0; ///< assembling K1, K2 and both factorisations
};

/// The rigidity analysis of MODEL.md section 7 on a packing with its contact list.
Report analyze(const Packing& p, const Options& o = {});

/// {"rigidity": {...}}: every key documented in docs/RIGIDITY.md.
nlohmann::json to_json(const Report& r);
nlohmann::json rigidity_json(const Packing& p, const Options& o = {});

} // namespace granpack::rigidity
