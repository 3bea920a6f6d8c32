#include "cli/commands.hpp"

#include "analysis/report.hpp"
#include "cli/prepare.hpp"
#include "cli/progress.hpp"
#include "cli/summary.hpp"
#include "edmd/stages.hpp"
#include "geometry/lattice.hpp"
#include "io/formats.hpp"
#include "io/packing_file.hpp"
#include "md/engine.hpp"
#include "md/equilibrium.hpp"
#include "protocol/divalent_test.hpp"
#include "protocol/peer_benchmark.hpp"
#include "protocol/recipe.hpp"
#include "protocol/treatment2.hpp"
#include "rigidity/rigidity.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

namespace granpack::cli {

namespace {

struct PrepareArgs {
    std::string state;
    std::string out;
    std::string from;
    /// Run parameters given on the command line, as typed (options made from the table).
    std::map<std::string, std::string> parameters;
    double checkpoint_s = 60.0;
    bool fresh = false;
    bool quiet = false;
} prepare_args;

struct AnalyzeArgs {
    std::vector<std::string> files;
    bool json = false;
    // Defaults are analysis::Options' own (one declaration).
    double tolerance = analysis::Options{}.rattler_tolerance;
    std::vector<std::string> treatments{"I", "III"};
    std::vector<double> dc = analysis::Options{}.dc;
    double fit_hmax = analysis::Options{}.fit_h_max;
    int threads = analysis::Options{}.threads;
    bool voronoi = analysis::Options{}.order_voronoi;
    bool quiet = false;
    bool rigidity = false;
    bool curves = false;
    bool divalent_list = false;
    std::string format = "auto";
    // For imported LAMMPS dumps: the material and load they stand for.
    double kappa = Material{}.kappa, mu = Material{}.mu, nu = Material{}.nu, P_kPa = 10.0;
    std::string mu_text;
} analyze_args;

struct BenchArgs {
    std::string what;
    int n = 4000;
    long warm = 40000;
    long steps = 20000;
    int threads = 1;
    double skin = 0.1;
    int renumber_interval = protocol::RecipeParams{}.renumber_interval;
    double phi = 0.45;
    long collisions = 2000000;
    std::uint64_t seed = 1;
} bench_args;

/// Range checks for numeric options whose message says plainly what is wanted (CLI11's own
/// print the whole double range).
CLI::Validator number_range(double lo, bool open, const std::string& wanted) {
    return CLI::Validator(
        [lo, open, wanted](std::string& s) -> std::string {
            try {
                std::size_t used = 0;
                const double x = std::stod(s, &used);
                if (used == s.size() && std::isfinite(x) && (open ? x > lo : x >= lo)) return "";
            } catch (const std::exception&) {
            }
            return "'" + s + "' is not " + wanted;
        },
        "");
}
CLI::Validator number_above(double lo, const std::string& wanted) {
    return number_range(lo, true, wanted);
}
CLI::Validator number_at_least(double lo, const std::string& wanted) {
    return number_range(lo, false, wanted);
}

CLI::App* prepare_cmd = nullptr;
CLI::App* analyze_cmd = nullptr;
CLI::App* bench_cmd = nullptr;

double parse_mu(const std::string& s) {
    if (s == "inf" || s == "infinity") return std::numeric_limits<double>::infinity();
    try {
        std::size_t used = 0;
        const double x = std::stod(s, &used);
        if (used != s.size() || !(x >= 0.0)) throw std::invalid_argument(s);
        return x;
    } catch (const std::exception&) {
        throw UsageError("--mu: '" + s + "' is not a friction coefficient (>= 0 or inf)");
    }
}

/// A command-line value of a run parameter as the JSON a recipe would hold ("inf" stays a
/// string: the table's check decides whether it is accepted).
nlohmann::json parameter_value(const protocol::ParameterDef& d, const std::string& text) {
    if (d.check.type == protocol::Check::Type::string) return text;
    if (text == "inf" || text == "infinity") return text;
    try {
        std::size_t used = 0;
        if (d.check.type == protocol::Check::Type::integer) {
            const long long x = std::stoll(text, &used);
            if (used == text.size()) return x;
        } else {
            const double x = std::stod(text, &used);
            if (used == text.size()) return x;
        }
    } catch (const std::exception&) {
    }
    throw UsageError(d.flag + ": '" + text + "' is not " +
                     (d.check.type == protocol::Check::Type::integer ? "an integer" : "a number"));
}

int run_prepare() {
    const auto& a = prepare_args;
    protocol::Recipe recipe;
    protocol::RecipeParams params;
    try {
        recipe = protocol::load_recipe(a.state);
        params = recipe.params();
    } catch (const protocol::RecipeError& e) {
        throw UsageError(std::string("prepare: ") + e.what());
    }
    nlohmann::json given = nlohmann::json::object();
    for (const auto& d : protocol::parameter_table()) {
        if (d.flag.empty() || prepare_cmd->count(d.flag) == 0) continue;
        given[d.name] = parameter_value(d, a.parameters.at(d.name));
        try {
            protocol::RecipeParams probe;
            d.set(probe, given[d.name], d.flag);
        } catch (const protocol::RecipeError& e) {
            throw UsageError(e.what());
        }
    }
    try {
        params.update(given, "command line");
    } catch (const protocol::RecipeError& e) {
        throw UsageError(e.what());
    }
    try {
        protocol::check_sphere_count(recipe, params);
    } catch (const protocol::RecipeError& e) {
        throw UsageError(std::string("--n: ") + e.what());
    }
    if (!a.from.empty() && recipe.source.empty())
        throw UsageError("--from: recipe " + recipe.name + " starts from a lattice, not a file");
    if (!a.from.empty() && !std::filesystem::exists(a.from))
        throw UsageError("--from: " + a.from + ": no such file");
    if (!a.from.empty()) {
        // A state made from a packing keeps its spheres: the run's n is the file's, and a
        // different --n is a mistake to name, not to ignore.
        std::size_t n_from = 0;
        try {
            n_from = io::read_packing(a.from).size();
        } catch (const io::FileError& e) {
            throw UsageError(std::string("--from: ") + e.what());
        }
        if (prepare_cmd->count("--n") && static_cast<std::size_t>(params.n) != n_from)
            throw UsageError(fmt::format("--n {}: the packing given by --from ({}) has {} spheres, "
                                         "and a state made from a packing keeps them; leave --n "
                                         "out or give --n {}",
                                         params.n, a.from, n_from, n_from));
        params.n = static_cast<int>(n_from);
    }
    // At kappa below ~80 (above ~100 MPa for glass) the deflections are no longer small
    // against the radius: allowed (the run stops if spheres interpenetrate), but said.
    if (params.kappa_value() < 50.0)
        fmt::print(stderr,
                   "granpack: warning: kappa = {:.3g}: typical contact deflections are "
                   "~1/kappa = {:.1f} % of the diameter, outside the small-deflection range of "
                   "the Hertz law (kappa >= ~80, P <= ~100 MPa for glass)\n",
                   params.kappa_value(), 100.0 / params.kappa_value());

    const std::filesystem::path out(a.out);
    if (!out.parent_path().empty() && !std::filesystem::exists(out.parent_path()))
        throw UsageError("--out: directory '" + out.parent_path().string() + "' does not exist");
    // Checked before any work: a preparation must never end by failing to write, nor replace
    // its own input.
    if (std::filesystem::is_directory(out))
        throw UsageError("--out: '" + a.out + "' is a directory; give a file name");
    {
        // Writable? Learnt now, not after an hour of dynamics (the file itself is written to
        // a temporary name and renamed at the end).
        const std::filesystem::path dir = out.parent_path().empty() ? "." : out.parent_path();
        const std::filesystem::path probe =
            dir / (".granpack-write-probe-" + out.filename().string());
        std::ofstream f(probe);
        const bool ok = static_cast<bool>(f);
        f.close();
        std::error_code ignore;
        std::filesystem::remove(probe, ignore);
        if (!ok) throw UsageError("--out: cannot write in directory '" + dir.string() + "'");
    }
    std::error_code ec;
    if (!a.from.empty() && std::filesystem::equivalent(a.from, out, ec))
        throw UsageError("--out: '" + a.out +
                         "' is the input given by --from; refusing to "
                         "overwrite it");
    protocol::PrepareOptions po;
    po.from = a.from;
    po.checkpoint_s = a.checkpoint_s;
    po.fresh = a.fresh;
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t steps0 = 0;
    Packing p = prepare_to_file(recipe, params, a.out, po, {.quiet = a.quiet});
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("prepared {} -> {}: {} MD steps, {:.1f} tau in all, wall {}\n", recipe.name, a.out,
               p.steps - steps0, p.time, format_duration(wall));
    analysis::Options ao;
    ao.curves = false;
    ao.threads = std::max(1, params.threads); // the run's own threads
    nlohmann::json report = analysis::analyze(p, ao);
    report["equilibrium"] = equilibrium_json(p);
    fmt::print("{}", text_summary(report));
    return 0;
}

bool is_lammps_dump(const std::string& file, const std::string& format) {
    if (format == "lammps-dump") return true;
    if (format == "h5") return false;
    const std::string ext = std::filesystem::path(file).extension().string();
    return ext == ".dump" || ext == ".lammpstrj" || ext == ".txt";
}

struct DivalentArgs {
    std::string file;
    protocol::DivalentTestOptions opt;
    bool json = false;
};
DivalentArgs divalent_args;
CLI::App* divalent_cmd = nullptr;

int run_divalent_test() {
    auto& a = divalent_args;
    Packing p;
    try {
        p = io::read_packing(a.file);
    } catch (const io::FileError& e) {
        throw UsageError(e.what());
    }
    protocol::DivalentTestResult r;
    try {
        r = protocol::divalent_test(p, a.opt);
    } catch (const std::invalid_argument& e) {
        throw UsageError(a.file + ": " + e.what());
    }
    if (a.json) {
        nlohmann::json j = protocol::to_json(r, a.opt);
        j["file"] = a.file;
        fmt::print("{}\n", j.dump(2));
        return 0;
    }
    fmt::print("{}: {} spheres, {} divalent mechanisms in the backbone, <N> = {:.4g} P a^2\n",
               a.file, r.n, r.divalent, r.mean_N);
    fmt::print("driven along the mechanism, centrifugal force {:g} |F|, {:g} tau of "
               "constant-stress MD; held: stopped (speed <= {:g} of the initial one), "
               "|dPhi| <= {:g}, <= {:g} % of the backbone contacts lost\n",
               a.opt.centrifugal, a.opt.time, a.opt.rest_fraction, a.opt.phi_tolerance,
               100.0 * a.opt.lost_fraction);
    fmt::print("{:>6} {:>7} {:>6} {:>9}  {:>13} {:>6} {:>8} {:>9} {:>9} {:>9} {:>10} {:>5} "
               "{:>6} {:>8}\n",
               "sphere", "|F|/<N>", "tan a", "w0 D", "new contacts", "held", "stopped", "max disp",
               "end disp", "end speed", "dPhi", "lost", "gained", "new slid");
    auto row = [](const protocol::DivalentCase* c, const protocol::DivalentRun& run) {
        fmt::print("{:>6} {:>7} {:>6} {:>9}  {:>13} {:>6} {:>8} {:>9.2e} {:>9.2e} {:>9.2e} "
                   "{:>10.2e} {:>5} {:>6} {:>8}\n",
                   c ? std::to_string(c->sphere) : "ctrl",
                   c ? fmt::format("{:.3f}", c->force) : "-",
                   c ? fmt::format("{:.3f}", c->tan_alpha) : "-",
                   c ? fmt::format("{:.2e}", c->speed) : "0",
                   run.new_contacts ? "allowed" : "forbidden", c ? (run.held ? "yes" : "NO") : "-",
                   c ? (run.rolled_away ? "rolled"
                        : run.stopped   ? "yes"
                                        : "no")
                     : "-",
                   run.max_displacement, run.final_displacement, run.final_speed, run.delta_phi,
                   run.backbone_contacts_lost, run.contacts_gained, run.newly_sliding);
    };
    for (const auto& c : r.cases) {
        row(&c, c.with_new);
        row(&c, c.without_new);
    }
    if (!r.cases.empty()) row(nullptr, r.control);
    if (r.cases.empty()) fmt::print("no divalent mechanism to test\n");
    fmt::print("network held in every run: {}\n", r.all_held() ? "yes" : "no");
    return 0;
}

int run_analyze() {
    const auto& a = analyze_args;
    analysis::Options opt;
    opt.rattler_tolerance = a.tolerance;
    opt.dc = a.dc;
    opt.order_voronoi = a.voronoi;
    opt.fit_h_max = a.fit_hmax;
    opt.curves = a.curves;
    opt.divalent_list = a.divalent_list;
    opt.threads = a.threads;
    bool treatment_II = false;
    for (const auto& t : a.treatments) {
        if (t == "II")
            treatment_II = true;
        else if (t != "I" && t != "III")
            throw UsageError("--treatment: '" + t + "' is not one of I, II, III");
    }
    std::vector<nlohmann::json> reports;
    for (const auto& f : a.files) {
        const auto t0 = std::chrono::steady_clock::now();
        Packing p;
        bool tangential_known = true;
        if (is_lammps_dump(f, a.format)) {
            io::ImportOptions io_opt;
            io_opt.kappa = a.kappa;
            io_opt.mu = a.mu_text.empty() ? a.mu : parse_mu(a.mu_text);
            io_opt.nu = a.nu;
            io_opt.pressure_kPa = a.P_kPa;
            try {
                p = io::read_lammps_dump(f, io_opt).packing;
            } catch (const io::FileError& e) {
                throw UsageError(e.what());
            }
            tangential_known = false;
        } else {
            try {
                p = io::read_packing(f);
            } catch (const io::FileError& e) {
                throw UsageError(e.what());
            }
        }
        analysis::Options o = opt;
        o.tangential_forces_known = tangential_known;
        if (!a.quiet) {
            // Steps of a second or more (packings of ~10^5 spheres and up), on stderr.
            const double read_s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (read_s >= 1.0)
                fmt::print(stderr, "analyze {}: read {} spheres, {} contacts: {:.1f} s\n", f,
                           p.size(), p.contacts.size(), read_s);
            o.progress = [f, read_s](const std::string& step, double s, double total) {
                fmt::print(stderr, "analyze {}: {}: {:.1f} s (total {:.1f} s)\n", f, step, s,
                           read_s + total);
            };
        }
        std::optional<analysis::TreatmentII> t2;
        if (treatment_II) t2 = protocol::treatment_II(p, o); // dynamics: protocol/, not analysis/
        nlohmann::json r = analysis::analyze(p, o, t2 ? &*t2 : nullptr);
        r["file"] = f;
        r["equilibrium"] = equilibrium_json(p);
        if (a.rigidity) {
            rigidity::Options ro;
            if (!a.quiet)
                ro.progress = [f](const std::string& step, double sec) {
                    if (sec >= 1.0)
                        fmt::print(stderr, "analyze {}: rigidity, {}: {:.1f} s\n", f, step, sec);
                };
            r.update(rigidity::rigidity_json(p, ro));
        }
        if (!a.json) fmt::print("{}:\n{}", f, text_summary(r));
        reports.push_back(std::move(r));
    }
    if (a.json) {
        if (reports.size() == 1) {
            fmt::print("{}\n", reports[0].dump(2));
        } else {
            nlohmann::json all = analysis::aggregate(reports);
            all["samples"] = reports;
            fmt::print("{}\n", all.dump(2));
        }
    } else if (reports.size() > 1) {
        const nlohmann::json agg = analysis::aggregate(reports);
        fmt::print("mean over {} files (sample std):\n", reports.size());
        for (const char* k : {"phi", "z", "z_star", "x0"})
            if (agg["mean"].contains(k))
                fmt::print("  {} = {:.5f} +- {:.5f}\n", k, agg["mean"][k].get<double>(),
                           agg["std"][k].get<double>());
    }
    return 0;
}

int run_bench_edmd() {
    const auto& a = bench_args;
    try {
        fcc_cells_for(a.n);
    } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--n: ") + e.what());
    }
    if (!(a.phi > 0.0 && a.phi < 0.6))
        throw UsageError("--phi: must lie in (0, 0.6) for a fluid start");
    const edmd::BenchResult r = edmd::run_benchmark(a.n, a.phi, a.collisions, a.seed);
    fmt::print("n: {}\nphi: {}\ncollisions: {}\nseconds: {:.3f}\n", r.n, r.phi, r.collisions,
               r.seconds);
    fmt::print("Z (Carnahan-Starling): {:.4f}\n", r.Z_carnahan_starling);
    fmt::print("collisions/s: {:.4g}\nZ: {:.4f}\n", r.collisions_per_second, r.Z);
    return 0;
}

int run_bench_iso_compress() {
    const auto& a = bench_args;
    try {
        fcc_cells_for(a.n);
    } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--n: ") + e.what());
    }
    // The system of bench/lammps_iso_compress.in (protocol/peer_benchmark.hpp).
    const protocol::RecipeParams q =
        protocol::peer_params(a.n, a.threads, a.skin, a.renumber_interval);
    Packing p = protocol::peer_gas(q);
    const protocol::PeerTiming t = protocol::run_peer_benchmark(q, p, a.warm, a.steps);
    fmt::print("n: {}\nthreads: {}\nphi: {:.4f}\npressure: {:.4f}\ncontacts: {}\n", a.n, a.threads,
               p.phi(), t.pressure, p.contacts.size());
    fmt::print("neighbour builds in timed phase: {}\nwall: {:.3f} s\n", t.builds, t.wall_s);
    fmt::print("atom-steps/s: {:.4g}\n", static_cast<double>(a.n) * a.steps / t.wall_s);
    fmt::print("digest: {:016x}\n", protocol::positions_digest(p));
    return 0;
}

} // namespace

void add_prepare(CLI::App& app) {
    auto& a = prepare_args;
    std::string states;
    for (const auto& n : protocol::builtin_recipe_names())
        states += " " + n;
    prepare_cmd = app.add_subcommand("prepare", "Prepare an equilibrated packing: a state of "
                                                "MODEL.md section 6 or a recipe file (TOML)");
    prepare_cmd
        ->add_option("state", a.state, "shipped state (" + states.substr(1) + ") or a recipe.toml")
        ->required();
    prepare_cmd->add_option("--from", a.from,
                            "source packing for recipes built from another state (B, C, QS)");
    prepare_cmd->add_option("--out,-o", a.out, "output packing file (HDF5)")->required();
    // One option per run parameter with a flag in protocol/parameters.def.
    for (const auto& d : protocol::parameter_table()) {
        if (d.flag.empty()) continue;
        std::string help = d.doc + (d.unit.empty() ? "" : " (" + d.unit + ")");
        if (!d.check.text().empty()) help += "; " + d.check.text();
        help += "; default: the recipe's, else " + d.default_text;
        const std::string type = d.check.type == protocol::Check::Type::integer  ? "INT"
                                 : d.check.type == protocol::Check::Type::string ? "TEXT"
                                 : d.check.accepts_inf()                         ? "REAL|inf"
                                                                                 : "REAL";
        prepare_cmd->add_option(d.flag, a.parameters[d.name], help)->type_name(type);
    }
    prepare_cmd->add_option("--checkpoint-every", a.checkpoint_s, "seconds between checkpoints")
        ->check(number_above(0.0, "a positive number of seconds"))
        ->capture_default_str();
    prepare_cmd->add_flag("--fresh", a.fresh, "ignore an existing checkpoint");
    prepare_cmd->add_flag("--quiet,-q", a.quiet, "no progress line");
}

void add_analyze(CLI::App& app) {
    auto& a = analyze_args;
    analyze_cmd = app.add_subcommand("analyze", "Analyse packing files (granpack HDF5 or LAMMPS "
                                                "text dumps): MODEL.md section 7");
    analyze_cmd->add_option("files", a.files, "packing files")->required();
    analyze_cmd->add_flag("--json", a.json,
                          "print JSON (docs/ANALYSIS.md); several files: "
                          "mean, std and every sample");
    analyze_cmd->add_option("--tolerance", a.tolerance, "rattler force tolerance, relative to <N>")
        ->check(number_at_least(0.0, "a fraction >= 0"))
        ->capture_default_str();
    analyze_cmd->add_option("--treatment", a.treatments, "rattler treatments: I, II, III")
        ->delimiter(',')
        ->capture_default_str();
    analyze_cmd->add_option("--dc", a.dc, "bond cut-offs for bond order, in a")
        ->check(number_above(0.0, "a positive cut-off in a"))
        ->delimiter(',')
        ->capture_default_str();
    analyze_cmd
        ->add_option("--fit-hmax", a.fit_hmax,
                     "upper end of the z(h) power-law fit, in a (paper: 0.3 A, 0.2 B, "
                     "0.04 C, 0.05 D)")
        ->capture_default_str();
    analyze_cmd->add_flag("--voronoi", a.voronoi,
                          "also the bond order of the radical Voronoi neighbours (voro++), "
                          "JSON order.voronoi");
    analyze_cmd
        ->add_option("--threads", a.threads,
                     "OpenMP threads (0: OMP_NUM_THREADS or every core); results do not depend "
                     "on it")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    analyze_cmd->add_flag("--quiet,-q", a.quiet, "no progress lines (steps of a second or more)");
    analyze_cmd->add_flag("--rigidity", a.rigidity, "rigidity and stiffness (SPQR, CHOLMOD)");
    analyze_cmd->add_flag("--curves", a.curves, "include P(f), g(r), z(h) arrays in the JSON");
    analyze_cmd->add_flag("--divalent-list", a.divalent_list, "list every divalent sphere");
    analyze_cmd->add_option("--format", a.format, "auto, h5 or lammps-dump")
        ->check(CLI::IsMember({"auto", "h5", "lammps-dump"}))
        ->capture_default_str();
    analyze_cmd->add_option("--kappa", a.kappa, "LAMMPS dumps: stiffness number")
        ->capture_default_str();
    analyze_cmd->add_option("--mu", a.mu_text, "LAMMPS dumps: friction coefficient");
    analyze_cmd->add_option("--nu", a.nu, "LAMMPS dumps: Poisson ratio")->capture_default_str();
    analyze_cmd->add_option("--P", a.P_kPa, "LAMMPS dumps: pressure in kPa (metadata)")
        ->capture_default_str();
}

void add_divalent_test(CLI::App& app) {
    auto& a = divalent_args;
    divalent_cmd = app.add_subcommand(
        "divalent-test", "Stability of divalent rolling mechanisms (paper appendix D): drive the "
                         "divalent spheres carrying the largest forces along their mechanism "
                         "and run constant-stress MD with and without new contacts");
    divalent_cmd->add_option("file", a.file, "equilibrated frictional packing (HDF5)")->required();
    divalent_cmd->add_option("--count", a.opt.count, "spheres to test, largest force first")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    divalent_cmd
        ->add_option("--centrifugal", a.opt.centrifugal,
                     "sets w0: centrifugal force of the rolling / contact force")
        ->check(number_above(0.0, "a positive number of seconds"))
        ->capture_default_str();
    divalent_cmd->add_option("--time", a.opt.time, "MD time of each run, tau")
        ->check(number_above(0.0, "a positive number of seconds"))
        ->capture_default_str();
    divalent_cmd
        ->add_option("--max-displacement", a.opt.max_displacement,
                     "rolled away beyond this (a): the run stops, not held")
        ->check(number_above(0.0, "a positive number of seconds"))
        ->capture_default_str();
    divalent_cmd->add_option("--phi-tolerance", a.opt.phi_tolerance, "held: |dPhi| at most this")
        ->check(number_above(0.0, "a positive number of seconds"))
        ->capture_default_str();
    divalent_cmd
        ->add_option("--lost-fraction", a.opt.lost_fraction,
                     "held: at most this fraction of backbone contacts opened")
        ->check(number_above(0.0, "a positive number of seconds"))
        ->capture_default_str();
    divalent_cmd
        ->add_option("--rest", a.opt.rest_fraction, "held: final speed below this x initial")
        ->check(number_above(0.0, "a positive number of seconds"))
        ->capture_default_str();
    divalent_cmd->add_option("--threads", a.opt.threads, "OpenMP threads")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    divalent_cmd->add_flag("--json", a.json, "print JSON");
}

void add_bench(CLI::App& app) {
    auto& a = bench_args;
    bench_cmd = app.add_subcommand("bench", "Timed runs: iso-compress (the LAMMPS peer input), "
                                            "edmd (hard-sphere collisions)");
    bench_cmd->add_option("what", a.what, "iso-compress or edmd")
        ->required()
        ->check(CLI::IsMember({"iso-compress", "edmd"}));
    bench_cmd->add_option("--phi", a.phi, "edmd: solid fraction")->capture_default_str();
    bench_cmd->add_option("--collisions", a.collisions, "edmd: collisions to time")
        ->capture_default_str();
    bench_cmd->add_option("--seed", a.seed, "edmd: random seed")->capture_default_str();
    bench_cmd->add_option("--n", a.n, "spheres")->capture_default_str();
    bench_cmd->add_option("--warm", a.warm, "untimed steps first")->capture_default_str();
    bench_cmd->add_option("--steps", a.steps, "timed steps")->capture_default_str();
    bench_cmd->add_option("--threads", a.threads, "OpenMP threads")->capture_default_str();
    bench_cmd->add_option("--skin", a.skin, "Verlet skin")->capture_default_str();
    bench_cmd
        ->add_option("--renumber-interval", a.renumber_interval,
                     "iso-compress: steps between renumberings of the spheres (0: never), as "
                     "prepare's renumber_interval")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
}

int run_selected(CLI::App& app) {
    (void)app;
    if (prepare_cmd && prepare_cmd->parsed()) return run_prepare();
    if (analyze_cmd && analyze_cmd->parsed()) return run_analyze();
    if (divalent_cmd && divalent_cmd->parsed()) return run_divalent_test();
    if (bench_cmd && bench_cmd->parsed())
        return bench_args.what == "edmd" ? run_bench_edmd() : run_bench_iso_compress();
    throw UsageError("no command given");
}

} // namespace granpack::cli
