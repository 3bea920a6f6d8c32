#pragma once
// protocol/ owns the assembling procedures of MODEL.md section 6: recipes made of stages that
// transform a Packing. It may call geometry/, md/, edmd/ and analysis/, never io/ (files are
// written by the caller through the checkpoint hook).
#include "geometry/packing.hpp"
#include "md/dynamics.hpp"
#include "md/equilibrium.hpp"
#include "protocol/parameters.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace granpack::protocol {

/// One stage: its kind and its own fields (MODEL.md section 6 vocabulary).
struct StageSpec {
    std::string kind;
    nlohmann::json fields = nlohmann::json::object(); ///< checked against the kind's schema
    int line = 0;                                     ///< where it starts in the recipe file
};

/// A recipe as data: what a TOML file under recipes/ says.
struct Recipe {
    std::string name;
    std::string description;
    std::string source; ///< state whose packing this recipe starts from ("" for none)
    std::string origin; ///< file it came from, or "builtin:NAME"
    nlohmann::json parameters = nlohmann::json::object();
    std::vector<StageSpec> stages;

    /// Parameters of a run: defaults, then this recipe's [parameters].
    RecipeParams params() const;
    nlohmann::json to_json() const;
};

/// Names of the recipes shipped with granpack (MODEL.md section 6).
std::vector<std::string> builtin_recipe_names();
/// A shipped recipe by name, or a TOML file by path; throws RecipeError.
Recipe load_recipe(const std::string& name_or_path);
/// Whether the recipe, or the recipe its chain of sources starts from, begins with the fcc
/// `lattice` stage (n = 4 k^3, equal spheres) rather than `random_gas` (any n, any sizes).
bool needs_fcc_start(const Recipe& recipe);
/// Throws RecipeError naming the field n, the recipe and the shipped recipes that take any n
/// when the recipe needs the fcc start and params.n is not 4 k^3.
void check_sphere_count(const Recipe& recipe, const RecipeParams& params);
/// Parse and validate recipe text; `origin` names it in errors.
Recipe parse_recipe(const std::string& toml_text, const std::string& origin);

/// What the long stage reports while it runs.
struct Progress {
    std::string stage;
    double phi = 0.0;
    double stress_error = 0.0;
    double kinetic = 0.0;
    double max_force = 0.0;
    double time = 0.0;       ///< simulated, tau
    std::uint64_t steps = 0; ///< MD steps of the stage so far
    double elapsed_s = 0.0;  ///< wall clock
    double eta_s = -1.0;     ///< < 0: unknown
    bool probing = false;
};

struct Hooks {
    std::function<void(const Progress&)> progress;  ///< called at every check
    std::function<void(const Packing&)> checkpoint; ///< called at stage ends and every
    double checkpoint_interval_s = 60.0;            ///< this much wall time
    std::function<void(const std::string&)> note;   ///< one line per finished stage
};

struct RecipeResult {
    md::EquilibriumReport report;
    double wall_s = 0.0;
    std::uint64_t md_steps = 0;
    double max_strain_rate = 0.0; ///< largest |L'/L| seen during equilibrate, 1/tau
};

/// Run (or resume, when `p` carries progress from a checkpoint) the recipe's stages. When the
/// recipe has a source, `p` must hold that source packing with its progress reset. Throws
/// std::runtime_error when equilibrium is not reached within max_time.
RecipeResult run_recipe(const Recipe& recipe, const RecipeParams& params, Packing& p,
                        const Hooks& hooks);

/// The equilibrate stage alone: stress-controlled MD until every MODEL.md section 4 criterion
/// holds and still holds `probe_time` after the velocities were set to zero.
/// The MD engine's options for a run with these parameters (time step, cell mass, strain-rate
/// cap, skin, threads): the one translation, used by equilibrate and the hold stage.
md::Options md_options(const RecipeParams& params, bool stress_control);
/// The run's knobs of the dynamics, for the messages of a failed run ("now dt_factor = 0.1,
/// zeta = 0.98, ...").
std::string knobs(const RecipeParams& params);
/// The same for a run on a packing made elsewhere: its material and pressure, the run's time
/// step and cell mass.
std::string knobs(const Packing& p, const RecipeParams& numerics);
/// Throws RecipeError naming `stage` when zeta = 0 and mu is 0 or inf: no contact dissipates,
/// so an equilibrium can never be reached (the run would only stop at max_time).
void require_dissipation(const RecipeParams& params, const std::string& stage);

RecipeResult equilibrate(const RecipeParams& params, Packing& p, const Hooks& hooks);

} // namespace granpack::protocol
