#include "cli/sensitivity.hpp"

#include "cli/commands.hpp"
#include "cli/paper.hpp"
#include "study/sensitivity.hpp"

#include <fmt/core.h>

namespace granpack::cli {

namespace {

struct SensitivityArgs {
    study::SensitivityOptions options;
    std::vector<std::string> vary;
    bool rigidity = false;
} args;

CLI::App* cmd = nullptr;

} // namespace

void add_sensitivity(CLI::App& app) {
    // Its own defaults (before the options capture them for --help): n = 1372, 3 samples.
    args.options.study.n = 1372;
    args.options.study.samples = 3;
    cmd = app.add_subcommand(
        "sensitivity",
        "How much a recipe's packings depend on its knobs: its samples with each value of "
        "each --vary parameter in turn (one at a time, the same seeds in every row); writes "
        "DIR/sensitivity.json and DIR/SENSITIVITY.md");
    cmd->add_option("recipe", args.options.recipe, "shipped recipe (A, C, D, ...) or TOML file")
        ->required();
    cmd->add_option("--vary", args.vary,
                    "NAME=v1,v2,...: a run parameter (docs/PARAMETERS.md), or KIND.FIELD, a "
                    "field of the recipe's stages of that kind (mix.collisions), and its values; "
                    "repeat for more parameters, each varied alone")
        ->required();
    cmd->add_option("--n", args.options.study.n, "spheres per sample")->capture_default_str();
    cmd->add_option("--samples", args.options.study.samples, "samples per row (seeds)")
        ->capture_default_str()
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--seed", args.options.study.seed,
                    "seed of sample 1 (sample k uses seed + k - 1)")
        ->capture_default_str();
    cmd->add_option("--out", args.options.study.out, "output directory")->required();
    cmd->add_option("--jobs", args.options.study.jobs,
                    "samples prepared at once (threads; under mpirun each rank runs one)")
        ->capture_default_str()
        ->check(CLI::Range(1, 256));
    cmd->add_option("--threads", args.options.study.threads, "OpenMP threads per sample")
        ->capture_default_str()
        ->check(CLI::Range(1, 256));
    cmd->add_flag("--rigidity", args.rigidity, "also the rigidity analysis of every sample");
}

std::optional<int> run_sensitivity() {
    if (!cmd || !cmd->parsed()) return std::nullopt;
    // The --vary list and the recipe are checked before MPI starts (a refused input exits 2
    // with nothing initialised).
    study::SensitivityPlan plan;
    try {
        args.options.vary.clear();
        for (const auto& v : args.vary)
            args.options.vary.push_back(study::parse_variation(v));
        plan = study::plan_sensitivity(args.options);
    } catch (const study::StudyError& e) {
        throw UsageError(e.what());
    }
    const study::MpiRanks ranks;
    std::optional<nlohmann::json> done;
    try {
        done = study::run_sensitivity(args.options, plan,
                                      sample_work(args.rigidity, false, args.options.study.threads),
                                      &ranks);
    } catch (const study::StudyError& e) {
        throw UsageError(e.what());
    }
    if (!done) return 0; // an MPI worker rank
    fmt::print("sensitivity: wrote {0}/sensitivity.json and {0}/SENSITIVITY.md\n",
               args.options.study.out);
    return 0;
}

} // namespace granpack::cli
