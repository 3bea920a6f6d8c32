// Stage `random_gas`: the start of a recipe without a source for any n and size distribution
// (MODEL.md sections 1 and 6): random placement at low density, event-driven growth, mixing.
#include "edmd/stages.hpp"
#include "geometry/size_distribution.hpp"
#include "protocol/stage.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace granpack::protocol {

namespace {

/// The diameters of a size file: numbers separated by blanks or newlines, '#' starts a comment.
std::vector<double> read_diameters(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw RecipeError("size_file '" + path + "': cannot be read");
    std::vector<double> d;
    std::string line;
    for (int no = 1; std::getline(in, line); ++no) {
        if (const auto h = line.find('#'); h != std::string::npos) line.resize(h);
        std::istringstream s(line);
        std::string word;
        while (s >> word) {
            std::size_t used = 0;
            double x = 0.0;
            try {
                x = std::stod(word, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != word.size() || !(x > 0.0) || !std::isfinite(x))
                throw RecipeError("size_file '" + path + "': line " + std::to_string(no) + ": '" +
                                  word + "' is not a positive diameter");
            d.push_back(x);
        }
    }
    return d;
}

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    const RecipeParams& run = c.run;
    SizeDistribution dist = run.size_distribution();
    if (dist.kind == "file") {
        dist.diameters = read_diameters(run.size_file);
        if (const std::string bad = size_distribution_problem(dist); !bad.empty())
            throw RecipeError("size_file '" + run.size_file +
                              "': " + bad.substr(bad.find(':') + 2));
    }
    const double phi_start = c.field("phi_start");
    const double phi = std::max(c.field("phi"), phi_start);
    const double kT = c.field("kT");
    const std::vector<double> d = draw_diameters(dist, static_cast<std::size_t>(run.n), run.seed);
    // A new packing: the run's parameters stay, the stage records start over.
    std::vector<NamedValue> parameters = std::move(p.provenance.parameters);
    try {
        p = random_gas(d, phi_start, kT, run.seed);
    } catch (const std::invalid_argument& e) {
        throw RecipeError(std::string("random_gas: field 'phi_start': ") + e.what());
    }
    p.provenance.parameters = std::move(parameters);
    p.material.kappa = run.kappa_value();
    p.material.nu = run.nu;
    p.pressure_kPa = run.P_kPa;
    edmd::GrowOptions go;
    go.target_phi = phi;
    go.gamma = c.field("gamma");
    go.record_history = false;
    const edmd::GrowResult g = edmd::grow(p, go);
    if (!g.reached_target)
        throw std::runtime_error(
            "random_gas: the growth stopped at Phi = " + std::to_string(g.phi) +
            " before phi = " + std::to_string(phi) + " (lower phi or gamma)");
    const edmd::MixResult m = edmd::mix(p, c.field("collisions"), run.seed);
    const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
    return {{"phi_start", phi_start},
            {"phi", p.phi()},
            {"gamma", go.gamma},
            {"kT", kT},
            {"n", static_cast<std::int64_t>(run.n)},
            {"seed", run.seed},
            {"size_dist", dist.kind},
            {"length_unit", std::string("number-mean diameter")},
            {"diameter_min", *lo},
            {"diameter_max", *hi},
            {"grow_collisions_per_sphere", g.collisions_per_sphere},
            {"mix_collisions_per_sphere", m.run.collisions_per_sphere},
            {"reduced_pressure", m.run.reduced_pressure},
            {"recipe_file", c.recipe.origin}};
}

} // namespace

const StageKind& stage_random_gas() {
    static const StageKind k{
        "random_gas",
        "n spheres with the run's size distribution (diameters in units of their number mean, "
        "drawn from the run's seed) placed at random without overlap at solid fraction "
        "`phi_start`, with Maxwell velocities at `kT`; Lubachevsky-Stillinger growth "
        "(MODEL.md section 5, all radii by one factor, so the distribution keeps its shape) at "
        "rate `gamma` to `phi`, radii scaled back to the drawn diameters; then `collisions` "
        "elastic collisions per sphere at fixed volume. Any n and distribution; the start "
        "of the states that do not need the fcc lattice.",
        {stage_field("phi_start", "", 0.2, "(0, 0.3]", "solid fraction of the random placement"),
         stage_field("phi", "", 0.45, "(0, 0.6]", "solid fraction after the growth"),
         stage_field("gamma", "", 0.05, "(0, inf)", "growth rate over v_rms"),
         stage_field("kT", "m a^2/tau^2", 1.0, "(0, inf)", "temperature of the velocities"),
         stage_field("collisions", "per sphere", 50.0, "[0, inf)",
                     "elastic collisions per sphere after the growth")},
        {},
        apply};
    return k;
}

} // namespace granpack::protocol
