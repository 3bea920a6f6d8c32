// Recipes as data: every shipped recipe parses, and a bad recipe is refused with a message
// naming the file, the line and the field.
#include "geometry/lattice.hpp"
#include "io/packing_file.hpp"
#include "protocol/recipe.hpp"
#include "protocol/stage.hpp"

#include "fixtures.hpp"
#include "generated_docs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

using namespace granpack;

namespace {

std::string error_of(const std::string& text) {
    try {
        protocol::parse_recipe(text, "r.toml");
    } catch (const protocol::RecipeError& e) {
        return e.what();
    }
    return "";
}

/// The message of RecipeParams::update refusing `fields` from "here" (empty if it takes them).
std::string update_error(const nlohmann::json& fields) {
    protocol::RecipeParams p;
    try {
        p.update(fields, "here");
    } catch (const protocol::RecipeError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(Recipe, EveryShippedStateParses) {
    const auto names = protocol::builtin_recipe_names();
    for (const char* s : {"A", "A'", "B", "C", "D", "Z", "QS10", "QS100", "gas10", "gas100",
                          "gas10-zeta", "gas10-imax"})
        EXPECT_NE(std::find(names.begin(), names.end(), s), names.end()) << s;
    // The paper's D-variant rows change one thing each against gas10 (zeta 0.98, I_max 1e-3).
    const protocol::RecipeParams zeta = protocol::load_recipe("gas10-zeta").params();
    EXPECT_EQ(zeta.zeta, 0.098);
    EXPECT_EQ(zeta.I_max, 1e-3);
    const protocol::RecipeParams imax = protocol::load_recipe("gas10-imax").params();
    EXPECT_EQ(imax.zeta, 0.98);
    EXPECT_EQ(imax.I_max, 0.1);
    for (const auto& n : names) {
        const protocol::Recipe r = protocol::load_recipe(n);
        EXPECT_EQ(r.name, n);
        EXPECT_FALSE(r.stages.empty());
        // Every state ends in equilibrium (a pressure path equilibrates at each of its steps).
        EXPECT_TRUE(r.stages.back().kind == "equilibrate" ||
                    r.stages.back().kind == "pressure_path")
            << n << ": " << r.stages.back().kind;
    }
    EXPECT_TRUE(std::isinf(protocol::load_recipe("Z").params().mu));
    EXPECT_EQ(protocol::load_recipe("C").source, "A");
    EXPECT_EQ(protocol::load_recipe("B").params().I_max, 1e-4);
    // 10 kPa glass: kappa ~ 38960 (MODEL.md section 1).
    EXPECT_NEAR(protocol::load_recipe("A").params().kappa_value(), 38968.0, 1.0);
}

TEST(Recipe, ErrorsNameLineAndField) {
    const std::string head = "name = \"x\"\n[[stage]]\nkind = \"lattice\"\n";
    EXPECT_EQ(error_of(head + "[[stage]]\nkind = \"equilibrate\"\nPkPa = 3\n"),
              "r.toml:6: field 'PkPa': not a field of stage 'equilibrate'");
    EXPECT_NE(error_of(head + "[[stage]]\nkind = \"boil\"\n")
                  .find("r.toml:5: field 'kind': unknown "
                        "stage 'boil'"),
              std::string::npos);
    EXPECT_NE(error_of(head + "[parameters]\nmu = \"lots\"\n").find("r.toml:5: field 'mu'"),
              std::string::npos);
    EXPECT_NE(error_of("name = \"x\"\n[[stage]]\nkind = \"melt\"\n").find("first stage must be"),
              std::string::npos);
    EXPECT_NE(error_of("name = \n").find("r.toml:1:"), std::string::npos);
    EXPECT_THROW(protocol::load_recipe("/no/such/recipe.toml"), protocol::RecipeError);
}

// The parameter table: every rule of the brief's ranges holds, and the JSON of the shipped
// recipes is what checkpoints of earlier versions hold (the same keys and values), plus
// renumber_interval: renumbering changes the bits, so files made before it (without the key)
// are not taken as made with today's defaults.
TEST(Parameters, JsonKeysAreTheCheckpointOnes) {
    const nlohmann::json j = protocol::load_recipe("Z").params().to_json();
    std::vector<std::string> keys;
    for (const auto& [k, v] : j.items())
        keys.push_back(k);
    const std::vector<std::string> expected = {"I_max",
                                               "P_kPa",
                                               "cell_mass",
                                               "cell_mass_factor",
                                               "check_interval",
                                               "dt_factor",
                                               "kappa",
                                               "max_time",
                                               "mu",
                                               "n",
                                               "nu",
                                               "probe_time",
                                               "renumber_interval",
                                               "seed",
                                               "skin",
                                               "state",
                                               "tolerance_force",
                                               "tolerance_kinetic",
                                               "tolerance_moment",
                                               "tolerance_stress",
                                               "zeta"};
    EXPECT_EQ(keys, expected);
    EXPECT_EQ(j["mu"], "inf");
    EXPECT_EQ(j["I_max"], 1e-3);
    EXPECT_EQ(j["state"], "Z");
    EXPECT_EQ(j["n"], 500);
    EXPECT_EQ(j["seed"], 1u);
    EXPECT_EQ(j["kappa"], protocol::glass_kappa(1.0));
    EXPECT_EQ(j["tolerance_kinetic"], 1e-8);
    // Typed values of the provenance give the same JSON.
    EXPECT_EQ(protocol::to_json(protocol::load_recipe("Z").params().to_values()), j);
}

TEST(Parameters, RangesAreChecked) {
    protocol::RecipeParams p;
    auto bad = [&](const char* key, nlohmann::json v) {
        try {
            p.update({{key, v}}, "here");
        } catch (const protocol::RecipeError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(bad("dt_factor", 0.31), "here: field 'dt_factor': 0.31 is outside (0, 0.3]");
    EXPECT_NE(bad("dt_factor", 0.0), "");
    EXPECT_EQ(bad("dt_factor", 0.3), "");
    EXPECT_NE(bad("skin", 0.0), "");
    EXPECT_NE(bad("zeta", 1.01), "");
    EXPECT_EQ(bad("zeta", 1.0), "");
    EXPECT_NE(bad("mu", -0.1), "");
    EXPECT_EQ(bad("mu", "inf"), "");
    EXPECT_TRUE(std::isinf(p.mu));
    EXPECT_NE(bad("P_kPa", "inf"), "");
    EXPECT_NE(bad("P_kPa", 0.0), "");
    EXPECT_NE(bad("kappa", "inf"), "");
    EXPECT_NE(bad("kappa", -1.0), "");
    EXPECT_NE(bad("n", 0), "");
    EXPECT_NE(bad("n", 2.5), "");
    EXPECT_NE(bad("check_interval", 0), "");
    EXPECT_NE(bad("max_time", "inf"), "");
    EXPECT_NE(bad("probe_time", -1.0), "");
    EXPECT_EQ(bad("probe_time", 0.0), "");
    EXPECT_EQ(bad("I_max", "inf"), "");
    EXPECT_EQ(bad("I_max", -1.0), "");
    EXPECT_NE(bad("I_max", 0.0), "");
    EXPECT_NE(bad("state", 3), "");
    EXPECT_EQ(bad("temperature", 3), "here: field 'temperature': unknown parameter");
}

// "Giving P resets kappa": in [parameters], in stage overrides, on the command line and in
// Python all go through RecipeParams::update.
TEST(Parameters, PressureResetsKappaUnlessGiven) {
    protocol::RecipeParams p;
    p.update({{"kappa", 5000.0}}, "x");
    EXPECT_EQ(p.kappa_value(), 5000.0);
    p.update({{"P_kPa", 100.0}}, "x");
    EXPECT_EQ(p.kappa, 0.0);
    EXPECT_EQ(p.kappa_value(), protocol::glass_kappa(100.0));
    p.update({{"P_kPa", 1.0}, {"kappa", 7000.0}}, "x");
    EXPECT_EQ(p.kappa_value(), 7000.0);
}

TEST(Parameters, RenumberIntervalIsANonNegativeInteger) {
    for (const nlohmann::json& bad :
         {nlohmann::json(-1), nlohmann::json(2.5), nlohmann::json("x")}) {
        const std::string e = update_error({{"renumber_interval", bad}});
        EXPECT_NE(e.find("renumber_interval"), std::string::npos) << bad << ": " << e;
    }
    protocol::RecipeParams p;
    p.update({{"renumber_interval", 0}}, "here");
    EXPECT_EQ(p.renumber_interval, 0);
}

TEST(Parameters, EveryParameterHasAFlagOrIsTheState) {
    for (const auto& d : protocol::parameter_table()) {
        EXPECT_FALSE(d.doc.empty()) << d.name;
        if (d.name != "state") {
            EXPECT_EQ(d.flag.substr(0, 2), "--") << d.name;
        }
    }
    // Today's spellings keep working.
    for (const char* f : {"--mu", "--P", "--kappa", "--zeta", "--imax", "--dt-factor",
                          "--cell-mass", "--max-time", "--threads", "--n", "--seed"}) {
        bool found = false;
        for (const auto& d : protocol::parameter_table())
            found = found || d.flag == f;
        EXPECT_TRUE(found) << f;
    }
}

namespace {

/// docs/NAME must equal the text generated from the code; the test only reads the tree.
void check_doc(const test::GeneratedDoc& doc) {
    const std::string path = std::string(GRANPACK_SOURCE_DIR) + "/docs/" + doc.name;
    EXPECT_EQ(test::file_text(path), doc.text)
        << path << " is out of date: run " << test::kRegenDocsCommand << " and commit it";
}

} // namespace

TEST(Docs, ParametersTableIsGenerated) {
    check_doc(test::parameters_doc());
}

TEST(Docs, StagesTableIsGenerated) {
    check_doc(test::stages_doc());
}

TEST(Stages, RegistryHasEveryKindAndChecksFields) {
    std::vector<std::string> names;
    for (const auto* k : protocol::stage_registry())
        names.push_back(k->name);
    for (const char* k :
         {"lattice", "melt", "grow", "to_md", "expand", "mix", "set", "equilibrate"})
        EXPECT_NE(std::find(names.begin(), names.end(), k), names.end()) << k;
    const std::string head = "name = \"x\"\n[[stage]]\nkind = \"lattice\"\n";
    EXPECT_EQ(error_of(head + "phi = 0.9\n"), "r.toml:4: field 'phi': 0.9 is outside (0, 0.7405)");
    EXPECT_EQ(error_of(head + "[[stage]]\nkind = \"set\"\nP_kPa = 3\n"),
              "r.toml:6: field 'P_kPa': not a field of stage 'set'");
    EXPECT_EQ(error_of(head + "[[stage]]\nkind = \"equilibrate\"\nzeta = 2\n"),
              "r.toml:6: field 'zeta': 2 is outside [0, 1]");
    EXPECT_EQ(error_of(head + "[[stage]]\nkind = \"equilibrate\"\nP_kPa = 3\nmu = \"inf\"\n"), "");
    EXPECT_THROW(protocol::make_stage("melt", {{"q6", "x"}}, "py"), protocol::RecipeError);
    EXPECT_EQ(protocol::make_stage("melt", {{"q6", 0.1}}, "py").fields["q6"], 0.1);
}

namespace {

/// A compressed FCC crystal (phi 0.75 > close packing, so every neighbour pair overlaps):
/// by symmetry every sphere is in equilibrium.
Packing squeezed_crystal(double kT) {
    Packing p = fcc_lattice(2, 0.7, kT, 7);
    const double c = std::cbrt(0.7 / 0.75);
    for (auto& r : p.r)
        r *= c;
    p.cell.L *= c;
    p.material.kappa = 1000.0;
    p.material.mu = 0.3;
    p.material.zeta = 0.98;
    return p;
}

double kinetic(const Packing& p) {
    double k = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        k += 0.5 * p.mass(i) * p.v[i].squaredNorm() + 0.5 * p.inertia(i) * p.omega[i].squaredNorm();
    return k;
}

protocol::RecipeResult hold(Packing& p, double time) {
    const protocol::Recipe r = protocol::parse_recipe(
        "name = \"h\"\nsource = \"x\"\n[[stage]]\nkind = \"hold\"\ntime = " + std::to_string(time) +
            "\n",
        "hold.toml");
    p.progress = {};
    return protocol::run_recipe(r, r.params(), p, {});
}

} // namespace

// The hold stage: MD at a fixed cell. The cell does not move (not one bit), a packing in
// equilibrium stays where it is, kinetic energy is damped, and the record holds the mean
// pressure of the hold.
TEST(Stages, HoldKeepsTheCellAndAnEquilibrium) {
    Packing p = squeezed_crystal(0.0);
    const Vec3 L = p.cell.L;
    const std::vector<Vec3> r0 = p.r;
    hold(p, 5.0);
    EXPECT_EQ(p.cell.L[0], L[0]);
    EXPECT_EQ(p.cell.L[1], L[1]);
    EXPECT_EQ(p.cell.L[2], L[2]);
    double moved = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        moved = std::max(moved, p.cell.branch(r0[i], p.r[i]).norm());
    EXPECT_LT(moved, 1e-9);
    EXPECT_LT(kinetic(p), 1e-20);
    ASSERT_EQ(p.provenance.stages.size(), 1u);
    const auto& rec = p.provenance.stages.back();
    EXPECT_EQ(rec.kind, "hold");
    double mean = -1.0;
    for (const auto& nv : rec.values)
        if (nv.name == "mean_pressure") mean = std::get<double>(nv.value);
    EXPECT_GT(mean, 0.0); // every pair overlaps: a repulsive, positive pressure
    EXPECT_EQ(p.contacts.size(), 6 * p.size());

    Packing hot = squeezed_crystal(1e-3);
    const Vec3 Lh = hot.cell.L;
    const double k0 = kinetic(hot);
    hold(hot, 20.0);
    EXPECT_EQ(hot.cell.L[0], Lh[0]);
    EXPECT_EQ(hot.cell.L[2], Lh[2]);
    EXPECT_LT(kinetic(hot), 0.01 * k0); // damped, not grown
}

// Provenance through the file: every kind of typed value comes back as it went in.
TEST(Provenance, RoundTripsThroughTheFile) {
    Packing p = squeezed_crystal(0.0);
    p.recipe = "made here";
    p.provenance.parameters = protocol::load_recipe("Z").params().to_values();
    p.provenance.stages.push_back({"Z",
                                   3,
                                   "grow",
                                   {{"jammed", true},
                                    {"md_steps", std::uint64_t{123456789012345}},
                                    {"count", std::int64_t{-4}},
                                    {"cap", std::numeric_limits<double>::infinity()},
                                    {"phi", 0.6123456789012345},
                                    {"file", std::string("builtin:Z")},
                                    {"series", std::vector<double>{0.49, 0.58}},
                                    {"empty", std::vector<double>{}}}});
    p.provenance.stages.push_back({"Z", 4, "to_md", {}});
    const std::string path = std::string(GRANPACK_BINARY_DIR) + "/provenance_rt.h5";
    io::write_packing(path, p);
    const Packing q = io::read_packing(path);
    EXPECT_EQ(q.recipe, "made here");
    ASSERT_EQ(q.provenance.stages.size(), 2u);
    // The same values in the same order (the file keeps the order they were written in).
    EXPECT_EQ(q.provenance, p.provenance);
    EXPECT_EQ(q.provenance.stages[0].index, 3);
    EXPECT_TRUE(protocol::same_parameters(q, protocol::load_recipe("Z").params()));
    EXPECT_FALSE(protocol::same_parameters(q, protocol::load_recipe("D").params()));
    EXPECT_NE(q.history().find("made here; recipe Z: grow jammed=true md_steps=123456789012345"),
              std::string::npos)
        << q.history();
    std::remove(path.c_str());
}

// A file of format 1 (made by granpack before the provenance was typed: C from A, n = 32,
// seed 2) still reads, and today's code makes the same packing bit for bit with the settings
// it was made with. Those include the cell mass of the time (M = the total mass, before
// cell_mass_factor existed): with today's default (0.3) its parameters differ, so its
// checkpoints and samples are not taken for a run of today's defaults.
TEST(Provenance, ReadsFormat1AndRemakesItBitForBit) {
    const Packing old =
        io::read_packing(std::string(GRANPACK_SOURCE_DIR) + "/tests/data/format1_C32.h5");
    protocol::RecipeParams c = protocol::load_recipe("C").params();
    c.update({{"n", 32}, {"seed", 2}}, "test");
    EXPECT_FALSE(protocol::same_parameters(old, c));
    c.cell_mass_factor = 1.0;
    // Made before the runs renumbered their spheres: its parameters lack renumber_interval,
    // which today's are stored with, so it is not taken as made with today's defaults.
    EXPECT_FALSE(protocol::to_json(old.provenance.parameters).contains("renumber_interval"));
    EXPECT_TRUE(c.to_json().contains("renumber_interval"));
    c.renumber_interval = 0;
    std::vector<std::string> kinds;
    for (const auto& r : old.provenance.stages)
        kinds.push_back(r.kind);
    EXPECT_EQ(kinds, (std::vector<std::string>{"lattice", "melt", "to_md", "equilibrate", "expand",
                                               "mix", "to_md", "equilibrate"}));
    bool mix_time = false;
    for (const auto& nv : old.provenance.stages[5].values)
        mix_time = mix_time || (nv.name == "run_time" && std::get<double>(nv.value) > 0.0);
    EXPECT_TRUE(mix_time);
    EXPECT_NE(old.recipe.find("then recipe C"), std::string::npos);
    EXPECT_EQ(old.history(), old.recipe); // its text already tells the stages

    const protocol::Recipe ra = protocol::load_recipe("A");
    protocol::RecipeParams a = ra.params();
    a.update({{"n", 32}, {"seed", 2}, {"cell_mass_factor", 1.0}, {"renumber_interval", 0}}, "test");
    Packing p;
    protocol::run_recipe(ra, a, p, {});
    p.progress = {};
    protocol::run_recipe(protocol::load_recipe("C"), c, p, {});
    ASSERT_EQ(p.size(), old.size());
    EXPECT_EQ(p.steps, old.steps);
    EXPECT_EQ(p.time, old.time);
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(p.r[i][k], old.r[i][k]);
            EXPECT_EQ(p.v[i][k], old.v[i][k]);
        }
    ASSERT_EQ(p.contacts.size(), old.contacts.size());
    for (std::size_t k = 0; k < p.contacts.size(); ++k) {
        EXPECT_EQ(p.contacts[k].N, old.contacts[k].N);
        EXPECT_EQ(p.contacts[k].T[0], old.contacts[k].T[0]);
    }
}

// Size distributions as run parameters: each field range-checked and named; the distribution
// checked as a whole; the monodisperse default writes no size key (files of earlier versions
// compare equal), the bidisperse recipe writes them.
TEST(Parameters, SizeDistributionIsCheckedAndNamed) {
    EXPECT_EQ(update_error({{"size_dist", "bimodal"}}),
              "here: field 'size_dist': 'bimodal' is not one of mono, bidisperse, uniform, "
              "gaussian, lognormal, file");
    EXPECT_EQ(update_error({{"size_ratio", 0.9}}),
              "here: field 'size_ratio': 0.9 is outside [1, 10]");
    EXPECT_EQ(update_error({{"size_fraction", 1.5}}),
              "here: field 'size_fraction': 1.5 is outside [0, 1]");
    EXPECT_EQ(update_error({{"size_dist", "gaussian"}, {"size_width", 0.4}}),
              "here: field 'size_width': 0.4 is outside [0, 0.3] for gaussian");
    EXPECT_EQ(update_error({{"size_dist", "file"}}).rfind("here: field 'size_file': missing", 0),
              0u);
    EXPECT_EQ(update_error({{"size_dist", "lognormal"}, {"size_width", 0.4}}), "");
    const nlohmann::json mono = protocol::load_recipe("A").params().to_json();
    EXPECT_FALSE(mono.contains("size_dist"));
    const protocol::RecipeParams bi = protocol::load_recipe("bidisperse").params();
    EXPECT_EQ(bi.size_dist, "bidisperse");
    EXPECT_EQ(bi.size_ratio, 1.4);
    EXPECT_EQ(bi.size_fraction, 0.5);
    const nlohmann::json j = bi.to_json();
    EXPECT_EQ(j["size_dist"], "bidisperse");
    EXPECT_EQ(protocol::to_json(bi.to_values()), j);
}

// Any n for the recipes that start from a random gas; the fcc ones say they need 4 k^3 and
// name the recipes that take any n.
TEST(Recipe, SphereCountOfFccAndGasStarts) {
    protocol::RecipeParams q;
    q.n = 1000;
    EXPECT_TRUE(protocol::needs_fcc_start(protocol::load_recipe("A")));
    EXPECT_TRUE(protocol::needs_fcc_start(protocol::load_recipe("C"))); // through its source A
    EXPECT_FALSE(protocol::needs_fcc_start(protocol::load_recipe("bidisperse")));
    EXPECT_NO_THROW(protocol::check_sphere_count(protocol::load_recipe("bidisperse"), q));
    try {
        protocol::check_sphere_count(protocol::load_recipe("A"), q);
        ADD_FAILURE() << "n = 1000 accepted for A";
    } catch (const protocol::RecipeError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("field 'n': recipe A starts from the fcc lattice"), std::string::npos);
        EXPECT_NE(m.find("not 1000"), std::string::npos);
        EXPECT_NE(m.find("bidisperse"), std::string::npos) << m;
    }
    q.n = 500;
    EXPECT_NO_THROW(protocol::check_sphere_count(protocol::load_recipe("A"), q));
    // random_gas may start a recipe.
    EXPECT_EQ(error_of("name = \"x\"\n[[stage]]\nkind = \"random_gas\"\n"), "");
}

// The random_gas stage: any n, the run's distribution (mean diameter 1), the growth to phi.
TEST(Stages, RandomGasMakesAnyNOfTheDistribution) {
    const protocol::Recipe r = protocol::parse_recipe(
        "name = \"g\"\n[parameters]\nn = 123\nsize_dist = \"bidisperse\"\nsize_ratio = 1.4\n"
        "[[stage]]\nkind = \"random_gas\"\nphi = 0.4\ncollisions = 5\n",
        "g.toml");
    Packing p;
    protocol::run_recipe(r, r.params(), p, {});
    ASSERT_EQ(p.size(), 123u);
    EXPECT_NEAR(p.phi(), 0.4, 1e-9);
    double mean = 0.0;
    for (double R : p.R)
        mean += 2.0 * R / 123.0;
    EXPECT_NEAR(mean, 1.0, 1e-12);
    EXPECT_NEAR(p.max_radius() / *std::min_element(p.R.begin(), p.R.end()), 1.4, 1e-12);
    const protocol::Recipe lat =
        protocol::parse_recipe("name = \"l\"\n[parameters]\nn = 500\nsize_dist = \"bidisperse\"\n"
                               "[[stage]]\nkind = \"lattice\"\n",
                               "l.toml");
    Packing q;
    try {
        protocol::run_recipe(lat, lat.params(), q, {});
        ADD_FAILURE() << "a bidisperse lattice";
    } catch (const protocol::RecipeError& e) {
        EXPECT_NE(std::string(e.what()).find("field 'size_dist'"), std::string::npos);
    }
}
