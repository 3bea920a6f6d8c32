// Stage `lattice`: the start of a recipe without a source (MODEL.md section 6).
#include "geometry/lattice.hpp"
#include "protocol/stage.hpp"

namespace granpack::protocol {

namespace {

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    const RecipeParams& run = c.run;
    if (run.size_dist != "mono")
        throw RecipeError("lattice: field 'size_dist': the fcc start is of equal spheres, not " +
                          run.size_dist + " (start with the stage 'random_gas')");
    int k = 0;
    try {
        k = fcc_cells_for(run.n);
    } catch (const std::invalid_argument& e) {
        throw RecipeError(std::string("lattice: field 'n': ") + e.what() +
                          " (the stage 'random_gas' takes any n)");
    }
    const double phi = c.field("phi");
    const double kT = c.field("kT");
    // A new packing: the run's parameters stay, the stage records start over.
    std::vector<NamedValue> parameters = std::move(p.provenance.parameters);
    p = fcc_lattice(k, phi, kT, run.seed);
    p.provenance.parameters = std::move(parameters);
    p.material.kappa = run.kappa_value();
    p.material.nu = run.nu;
    p.pressure_kPa = run.P_kPa;
    return {{"phi", phi},
            {"kT", kT},
            {"n", static_cast<std::int64_t>(run.n)},
            {"seed", run.seed},
            {"recipe_file", c.recipe.origin}};
}

} // namespace

const StageKind& stage_lattice() {
    static const StageKind k{
        "lattice",
        "n = 4 k^3 equal spheres (diameter 1) on an FCC lattice at solid fraction `phi`, "
        "Maxwell velocities at `kT` drawn from the run's seed.",
        {stage_field("phi", "", 0.45, "(0, 0.7405)", "solid fraction of the lattice"),
         stage_field("kT", "m a^2/tau^2", 1.0, "[0, inf)", "temperature of the velocities")},
        {},
        apply};
    return k;
}

} // namespace granpack::protocol
