// The pressure_path stage: a compression-decompression path on a small frictionless
// packing reaches every pressure, moves Phi the right way, follows the Hertz scaling at a
// nearly fixed network, stores a series that reads back unchanged, resumes from a checkpoint
// between steps to the same bits, and refuses a bad path naming file, line and field.
#include "geometry/renumber.hpp"
#include "io/packing_file.hpp"
#include "protocol/recipe.hpp"
#include "protocol/stage.hpp"

#include "fixtures.hpp"
#include "fixtures_prepared.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using namespace granpack;

namespace {

const std::vector<double> kPath{10, 100, 1000, 10000, 1000, 100, 10};

std::string path_recipe(const std::string& pressures) {
    return "name = \"pathtest\"\nsource = \"A\"\n\n[parameters]\nmu = 0.0\nP_kPa = 10.0\n"
           "I_max = 1e-3\n\n[[stage]]\nkind = \"pressure_path\"\npressures = " +
           pressures + "\n";
}

protocol::RecipeParams small(const protocol::Recipe& rec) {
    protocol::RecipeParams par = rec.params();
    par.n = 108;
    par.seed = 1;
    return par;
}

/// A state A packing at n = 108, prepared once for every test here.
const Packing& small_A() {
    static const Packing p = [] {
        Packing q = test::prepare_state("A", 108, 1).p; // the parameters of small(A)
        q.progress = {};
        return q;
    }();
    return p;
}

struct PathRun {
    Packing p;
    protocol::RecipeResult result;
};

/// The 10 kPa -> 10 MPa -> 10 kPa path on small_A(), run once.
const PathRun& cycle() {
    static const PathRun r = [] {
        const protocol::Recipe rec = protocol::parse_recipe(path_recipe("[10, 100, 1000, 10000, "
                                                                        "1000, 100, 10]"),
                                                            "pathtest.toml");
        PathRun out{small_A(), {}};
        out.result = protocol::run_recipe(rec, small(rec), out.p, {});
        return out;
    }();
    return r;
}

const std::vector<double>& column(const StageSeries& s, const std::string& name) {
    for (const auto& c : s.columns)
        if (c.name == name) return c.values;
    ADD_FAILURE() << "no column " << name;
    static const std::vector<double> none;
    return none;
}

/// Least-squares slope of log y against log x over rows [a, b].
double log_slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t a,
                 std::size_t b) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(b - a + 1);
    for (std::size_t k = a; k <= b; ++k) {
        const double lx = std::log(x[k]), ly = std::log(y[k]);
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::string error_of(const std::string& text) {
    try {
        protocol::parse_recipe(text, "bad.toml");
    } catch (const protocol::RecipeError& e) {
        return e.what();
    }
    return "";
}

} // namespace

static void every_pressure_is_reached_in_equilibrium() {
    const PathRun& r = cycle();
    ASSERT_EQ(r.p.provenance.series.size(), 1u);
    const StageSeries& s = r.p.provenance.series.front();
    ASSERT_EQ(s.steps(), kPath.size());
    const protocol::RecipeParams par = small(protocol::load_recipe("A"));
    const auto& P = column(s, "P_kPa");
    const auto& kappa = column(s, "kappa");
    const auto& pressure = column(s, "pressure");
    const auto& stress = column(s, "eq_stress");
    const auto& force = column(s, "eq_force");
    for (std::size_t k = 0; k < kPath.size(); ++k) {
        EXPECT_EQ(P[k], kPath[k]);
        // kappa follows P (giving P resets kappa to the glass value at that pressure).
        EXPECT_DOUBLE_EQ(kappa[k], protocol::glass_kappa(kPath[k])) << "step " << k;
        // Reduced units: the target pressure is 1 at every step.
        EXPECT_LT(std::abs(pressure[k] - 1.0), par.tolerance_stress) << "step " << k;
        EXPECT_LT(stress[k], par.tolerance_stress) << "step " << k;
        EXPECT_LT(force[k], par.tolerance_force) << "step " << k;
    }
    // The final packing is the state at the last pressure.
    EXPECT_EQ(r.p.pressure_kPa, kPath.back());
    EXPECT_DOUBLE_EQ(r.p.material.kappa, protocol::glass_kappa(kPath.back()));
    EXPECT_TRUE(r.result.report.all_met());
}

static void density_rises_under_compression_and_falls_on_the_way_back() {
    const StageSeries& s = cycle().p.provenance.series.front();
    const auto& phi = column(s, "phi");
    for (std::size_t k = 1; k < kPath.size(); ++k) {
        std::printf("P = %6.0f kPa  Phi = %.6f  z* = %.4f  x0 = %.3f  lost %3.0f gained %3.0f\n",
                    kPath[k], phi[k], column(s, "z_star")[k], column(s, "x0")[k],
                    column(s, "contacts_lost")[k], column(s, "contacts_gained")[k]);
        if (kPath[k] > kPath[k - 1])
            EXPECT_GT(phi[k], phi[k - 1]) << "step " << k;
        else
            EXPECT_LT(phi[k], phi[k - 1]) << "step " << k;
    }
}

// Hertz contacts (MODEL.md section 2) at a fixed network: the mean normal force grows as P
// (in reduced units of P a^2 it stays put), the mean deflection as P^(2/3), i.e. as 1/kappa.
// Tested on the way up, 10 kPa to 10 MPa, where the frictionless network changes little.
static void forces_and_deflections_follow_hertz_scaling() {
    const StageSeries& s = cycle().p.provenance.series.front();
    const auto& P = column(s, "P_kPa");
    const auto& N = column(s, "mean_N");
    const auto& h = column(s, "mean_h");
    std::vector<double> force(P.size());
    for (std::size_t k = 0; k < P.size(); ++k)
        force[k] = N[k] * P[k];
    const double force_exponent = log_slope(P, force, 0, 3);
    const double h_exponent = log_slope(P, h, 0, 3);
    std::printf("mean force ~ P^%.4f, mean deflection ~ P^%.4f\n", force_exponent, h_exponent);
    EXPECT_NEAR(force_exponent, 1.0, 0.03);
    EXPECT_NEAR(h_exponent, 2.0 / 3.0, 0.03);
}

static void series_reads_back_as_recorded() {
    const PathRun& r = cycle();
    const auto dir = std::filesystem::temp_directory_path() / "granpack_test_pressure_path";
    std::filesystem::create_directories(dir);
    const std::string f = (dir / "cycle.h5").string();
    io::write_packing(f, r.p);
    const Packing q = io::read_packing(f);
    ASSERT_EQ(q.provenance.series.size(), 1u);
    EXPECT_TRUE(q.provenance.series == r.p.provenance.series);
    EXPECT_TRUE(q.provenance.stages == r.p.provenance.stages);
    // The stage record holds the same columns; each step report is the analysis at that step.
    const StageSeries& s = q.provenance.series.front();
    const StageRecord& rec = q.provenance.stages.back();
    EXPECT_EQ(rec.kind, "pressure_path");
    bool found = false;
    for (const auto& nv : rec.values)
        if (nv.name == "series_z_star") {
            found = true;
            EXPECT_EQ(std::get<std::vector<double>>(nv.value), column(s, "z_star"));
        }
    EXPECT_TRUE(found);
    for (std::size_t k = 0; k < s.steps(); ++k) {
        const auto j = nlohmann::json::parse(s.reports[k]);
        EXPECT_EQ(j.at("z_star").get<double>(), column(s, "z_star")[k]);
        EXPECT_EQ(j.at("phi").get<double>(), column(s, "phi")[k]);
        EXPECT_EQ(j.at("pressure_kPa").get<double>(), kPath[k]);
    }
    // A damaged series is refused naming the field.
    {
        Packing bad = r.p;
        bad.provenance.series.front().reports.pop_back();
        EXPECT_THROW(io::write_packing((dir / "bad.h5").string(), bad), io::FileError);
    }
    std::filesystem::remove_all(dir);
}

// One cycle on the small packing (about 20 s), checked four ways; a single test so that ctest,
// which runs each test in its own process, makes it once.
TEST(PressurePath, CompressionCycleOnASmallFrictionlessPacking) {
    {
        SCOPED_TRACE("every pressure is reached in equilibrium");
        every_pressure_is_reached_in_equilibrium();
    }
    {
        SCOPED_TRACE("Phi rises under compression and falls on the way back");
        density_rises_under_compression_and_falls_on_the_way_back();
    }
    {
        SCOPED_TRACE("Hertz scaling of forces and deflections");
        forces_and_deflections_follow_hertz_scaling();
    }
    {
        SCOPED_TRACE("the series reads back as recorded");
        series_reads_back_as_recorded();
    }
}

TEST(PressurePath, ResumedFromAStepBoundaryEndsBitForBit) {
    const protocol::Recipe rec =
        protocol::parse_recipe(path_recipe("[10, 300, 30]"), "pathtest.toml");
    const auto dir = std::filesystem::temp_directory_path() / "granpack_test_path_resume";
    std::filesystem::create_directories(dir);
    const std::string ckpt = (dir / "mid.h5").string();
    const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string();
    protocol::Hooks hooks;
    hooks.checkpoint_interval_s = 0.0;
    int taken = 0;
    hooks.checkpoint = [&](const Packing& q) {
        if (q.progress.stage == 0 && !q.provenance.series.empty() &&
            q.provenance.series.back().steps() == 2) {
            io::write_packing(ckpt, q);
            ++taken;
        }
    };
    Packing p = small_A();
    protocol::run_recipe(rec, small(rec), p, hooks);
    io::write_packing(a, p);
    ASSERT_EQ(taken, 1) << "one checkpoint between steps 2 and 3 expected";

    Packing q = io::read_packing(ckpt);
    EXPECT_EQ(q.provenance.series.back().steps(), 2u);
    protocol::run_recipe(rec, small(rec), q, {});
    io::write_packing(b, q);
    EXPECT_EQ(p.steps, q.steps);
    EXPECT_TRUE(p.provenance.series == q.provenance.series);
    EXPECT_TRUE(test::file_text(a) == test::file_text(b)) << "the resumed run ends in another file";
    std::filesystem::remove_all(dir);
}

TEST(PressurePath, ASourceInTheEnginesOrderRunsAsInIdOrder) {
    // A source as a checkpoint inside equilibrate holds it (spheres renumbered, with ids): the
    // stage starts from it in id order, so the run, its lost and gained contacts included, is
    // the one from the source in id order, bit for bit.
    const protocol::Recipe rec = protocol::parse_recipe(path_recipe("[10, 30]"), "pathtest.toml");
    Packing in_order = small_A();
    Packing shuffled = small_A();
    renumber(shuffled, spatial_order(shuffled));
    ASSERT_FALSE(std::is_sorted(shuffled.id.begin(), shuffled.id.end()));
    protocol::run_recipe(rec, small(rec), in_order, {});
    protocol::run_recipe(rec, small(rec), shuffled, {});
    EXPECT_TRUE(shuffled.id.empty());
    EXPECT_EQ(shuffled.steps, in_order.steps);
    EXPECT_TRUE(shuffled.r == in_order.r);
    EXPECT_TRUE(shuffled.provenance.series == in_order.provenance.series);
}

TEST(PressurePath, BadPathIsRefusedNamingFileLineAndField) {
    // The pressures line is line 11 of path_recipe().
    for (const char* bad : {"[]", "[10, -5, 10]", "[10, 0]", "\"10\"", "[10, \"x\"]"}) {
        const std::string e = error_of(path_recipe(bad));
        EXPECT_NE(e.find("bad.toml:11: field 'pressures'"), std::string::npos)
            << bad << " -> " << e;
    }
    std::string missing = path_recipe("[10]");
    missing = missing.substr(0, missing.find("pressures"));
    const std::string e = error_of(missing);
    EXPECT_NE(e.find("bad.toml:"), std::string::npos) << e;
    EXPECT_NE(e.find("field 'pressures': missing"), std::string::npos) << e;
    EXPECT_EQ(error_of(path_recipe("[10, 1e4, 10]")), "");
}

// A step that does not reach equilibrium within max_time stops the run naming the step and
// its pressure (no equilibrium in 0.01 tau: the probe alone lasts 2 tau).
TEST(PressurePath, StepWithoutEquilibriumIsNamed) {
    const protocol::Recipe rec =
        protocol::parse_recipe(path_recipe("[10, 1000]\nmax_time = 0.01"), "pathtest.toml");
    Packing p = small_A();
    try {
        protocol::run_recipe(rec, small(rec), p, {});
        FAIL() << "a step cannot reach equilibrium in 0.01 tau";
    } catch (const std::runtime_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("pressure_path: step 1 of 2 (P = 10 kPa): equilibrate: no equilibrium"),
                  std::string::npos)
            << m;
    }
}
