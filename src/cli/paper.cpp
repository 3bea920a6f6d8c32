#include "cli/paper.hpp"

#include "analysis/report.hpp"
#include "cli/commands.hpp"
#include "cli/prepare.hpp"
#include "cli/progress.hpp"
#include "cli/summary.hpp"
#include "protocol/treatment2.hpp"
#include "rigidity/rigidity.hpp"
#include "study/report.hpp"
#include "study/study.hpp"

#include "protocol/recipe.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace granpack::cli {

namespace {

struct PaperArgs {
    study::StudyOptions study;
    bool rigidity = true;
    bool treatment_II = true;
    bool report = true;
    bool mechanics = false;
} args;

CLI::App* cmd = nullptr;

} // namespace

void add_paper(CLI::App& app) {
    cmd = app.add_subcommand("paper", "The study of the paper: every sample of every state, "
                                      "analyzed; writes DIR/results.json and DIR/report.md");
    cmd->add_option("--n", args.study.n, "spheres per sample, 4 k^3")->capture_default_str();
    cmd->add_option("--samples", args.study.samples, "samples per state")
        ->capture_default_str()
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--states", args.study.states,
                    "states (A, A', B, C, D, Z, QS10, QS100, gas10, ...)")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--out", args.study.out, "output directory")->capture_default_str();
    cmd->add_option("--jobs", args.study.jobs,
                    "samples prepared at once (threads; under mpirun each rank runs one)")
        ->capture_default_str()
        ->check(CLI::Range(1, 256));
    cmd->add_option("--threads", args.study.threads, "OpenMP threads per sample")
        ->capture_default_str();
    cmd->add_option("--seed", args.study.seed, "seed of sample 1 (sample k uses seed + k - 1)")
        ->capture_default_str();
    cmd->add_option("--sizes", args.study.sizes,
                    "finite-size series: the same states and samples also at these n "
                    "(DIR/n<N>/<state>/s<k>.h5; results.json `sizes`, figure phi_vs_n.png)")
        ->delimiter(',');
    cmd->add_flag("!--no-rigidity", args.rigidity, "skip the rigidity analysis");
    cmd->add_flag("!--no-treatment-II", args.treatment_II,
                  "skip treatment II (rattlers pushed onto the frozen backbone) in the analyses");
    cmd->add_flag("!--no-report", args.report, "write results.json only");
    cmd->add_flag("--mechanics", args.mechanics,
                  "also the pressure cycle of every state that has one (cycle_A, cycle_C, "
                  "cycle_D: 10 kPa -> 10 MPa -> 10 kPa) on that state's samples, and its "
                  "mechanics in the report (DIR/mechanics.json, DIR/mech_*.png)");
    cmd->add_flag("--existing-only", args.study.existing_only,
                  "prepare nothing: analyze and report the samples already in DIR");
}

namespace {

/// --mechanics: the states plus the shipped pressure cycle (recipe cycle_<STATE>) of each state
/// that has one. The cycles start from the study's samples of their source state.
std::vector<std::string> with_cycles(const std::vector<std::string>& states) {
    const std::vector<std::string> shipped = protocol::builtin_recipe_names();
    auto has = [](const std::vector<std::string>& v, const std::string& s) {
        return std::find(v.begin(), v.end(), s) != v.end();
    };
    std::vector<std::string> out = states;
    bool any = false;
    for (const auto& s : states) {
        const std::string cycle = "cycle_" + s;
        if (s.rfind("cycle_", 0) == 0) any = true;
        if (!has(shipped, cycle)) continue;
        any = true;
        if (!has(out, cycle)) out.push_back(cycle);
    }
    if (!any) {
        std::string cycles;
        for (const auto& r : shipped)
            if (r.rfind("cycle_", 0) == 0) cycles += (cycles.empty() ? "" : ", ") + r;
        throw UsageError(
            "--mechanics: no state of --states has a pressure cycle (shipped: " + cycles + ")");
    }
    return out;
}

} // namespace

study::SampleWork sample_work(bool rigidity, bool treatment_II, int threads) {
    study::SampleWork work;
    work.display = [](bool shared_screen) {
        return display_hooks({.shared_screen = shared_screen});
    };
    work.analyze = [rigidity, treatment_II, threads](const Packing& p) {
        analysis::Options ao;
        ao.curves = true;
        ao.threads = std::max(1, threads);
        std::optional<analysis::TreatmentII> t2;
        if (treatment_II) t2 = protocol::treatment_II(p, ao); // dynamics: protocol/
        nlohmann::json r = analysis::analyze(p, ao, t2 ? &*t2 : nullptr);
        r["equilibrium"] = equilibrium_json(p);
        if (rigidity) r.update(rigidity::rigidity_json(p));
        return r;
    };
    work.duration = format_duration;
    return work;
}

std::optional<int> run_paper() {
    if (!cmd || !cmd->parsed()) return std::nullopt;
    if (args.mechanics) args.study.states = with_cycles(args.study.states);
    // Only the study commands (paper, sensitivity) initialise MPI, for the whole command.
    const study::MpiRanks ranks;
    const study::SampleWork work =
        sample_work(args.rigidity, args.treatment_II, args.study.threads);
    std::optional<study::StudyResults> done;
    try {
        done = study::run_study(args.study, work, &ranks);
    } catch (const study::StudyError& e) {
        throw UsageError(e.what());
    }
    if (!done) return 0; // an MPI worker rank: rank 0 reports
    fmt::print("paper: wrote {}\n", study::write_results(*done));
    if (args.report) {
        study::write_report(args.study.out);
        if (args.mechanics) study::write_mechanics_report(args.study.out);
        fmt::print("paper: wrote {}/report.md{}\n", args.study.out,
                   args.mechanics ? " (with the mechanics: mechanics.json, mech_*.png)" : "");
    }
    return 0;
}

} // namespace granpack::cli
