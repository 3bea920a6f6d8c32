// Tests of study/: the task graph runs in dependency order (C from the A of the same sample
// index, each source done before its user starts), finished samples and analyses are reused,
// results.json holds each quantity's mean, sample std and count, and state names map to
// directories by the one rule (A' -> Ap). The work on a sample is a stand-in that records what
// the scheduler asked for, so no dynamics run here.
#include "geometry/lattice.hpp"
#include "io/packing_file.hpp"
#include "protocol/state_name.hpp"
#include "study/report.hpp"
#include "study/sensitivity.hpp"
#include "study/study.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include <unistd.h>

using namespace granpack;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
    const fs::path d = test::scratch_dir("study") / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

/// What the scheduler asked for, in order: "start STATE sK from SOURCE", "end STATE sK",
/// "analyse STATE seed".
struct Recorder {
    std::mutex m;
    std::vector<std::string> log;
    void add(const std::string& s) {
        std::lock_guard<std::mutex> lk(m);
        log.push_back(s);
    }
    long index(const std::string& s) const {
        const auto it = std::find(log.begin(), log.end(), s);
        return it == log.end() ? -1 : it - log.begin();
    }
    std::size_t count(const std::string& prefix) const {
        return static_cast<std::size_t>(std::count_if(
            log.begin(), log.end(), [&](auto& l) { return l.rfind(prefix, 0) == 0; }));
    }
};

/// A stand-in preparation: a small lattice written to the sample's file with the parameters it
/// was asked for (as prepare_to_file does), after a pause that lets a dependent sample start
/// early if the scheduler were wrong. Its analysis: phi = 0.6 + 0.01 seed.
study::SampleWork stand_in(Recorder& rec) {
    study::SampleWork w;
    w.prepare = [&rec](const protocol::Recipe&, const protocol::RecipeParams& par,
                       const study::Sample& s, const std::string& from, bool) {
        const std::string from_name = from.empty()
                                          ? "-"
                                          : fs::path(from).parent_path().filename().string() + "/" +
                                                fs::path(from).filename().string();
        rec.add("start " + s.label + " from " + from_name);
        if (!from.empty() && !fs::exists(from)) throw std::runtime_error("source not there");
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        Packing p = fcc_lattice(2, 0.5, 0.0, par.seed);
        p.seed = par.seed;
        p.provenance.parameters = par.to_values();
        io::write_packing(s.file, p);
        rec.add("end " + s.label);
        return p;
    };
    w.analyze = [&rec](const Packing& p) {
        rec.add("analyze seed " + std::to_string(p.seed));
        return nlohmann::json{{"phi", 0.6 + 0.01 * static_cast<double>(p.seed)}};
    };
    return w;
}

} // namespace

TEST(Study, StateFileStemSpellsQuotesAsP) {
    EXPECT_EQ(protocol::state_file_stem("A'"), "Ap");
    EXPECT_EQ(protocol::state_file_stem("A''"), "App");
    EXPECT_EQ(protocol::state_file_stem("QS10"), "QS10");
}

TEST(Study, RunsSourcesFirstReusesFinishedSamplesAndAggregates) {
    const fs::path dir = fresh_dir("graph");
    study::StudyOptions o;
    o.n = 108;
    o.samples = 2;
    o.states = {"C", "A'"}; // C needs A, which is added before it
    o.out = dir.string();
    o.jobs = 3;
    Recorder rec;
    const auto r = study::run_study(o, stand_in(rec));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->order, (std::vector<std::string>{"A", "C", "A'"}));
    EXPECT_EQ(r->requested, 2u);
    ASSERT_EQ(r->samples.size(), 6u);
    for (int k = 1; k <= 2; ++k) {
        const std::string s = "s" + std::to_string(k);
        // Each C starts from the A of its own index, once that A is finished.
        const long a_end = rec.index("end A " + s);
        const long c_start = rec.index("start C " + s + " from A/" + s + ".h5");
        ASSERT_GE(a_end, 0);
        ASSERT_GE(c_start, 0) << ::testing::PrintToString(rec.log);
        EXPECT_LT(a_end, c_start);
        EXPECT_GE(rec.index("start A' " + s + " from -"), 0);
        EXPECT_TRUE(fs::exists(dir / "Ap" / (s + ".h5")));
        EXPECT_TRUE(fs::exists(dir / "Ap" / (s + ".json")));
        EXPECT_TRUE(fs::exists(dir / "C" / (s + ".h5.wall.json")));
    }
    // Sample k has seed k: phi 0.61 and 0.62 for every state.
    const nlohmann::json res = study::results_json(*r);
    EXPECT_EQ(res["n"], 108);
    EXPECT_EQ(res["samples_per_state"], 2);
    for (const char* s : {"A", "C", "A'"}) {
        const auto& phi = res["states"][s]["phi"];
        EXPECT_EQ(phi["samples"], 2) << s;
        EXPECT_NEAR(phi["mean"].get<double>(), 0.615, 1e-12) << s;
        EXPECT_NEAR(phi["std"].get<double>(), 0.01 / std::sqrt(2.0), 1e-12) << s;
        EXPECT_EQ(res["states"][s]["wall_s"]["samples"], 2) << s;
    }
    // The analyses carry what the report script finds the directories by.
    EXPECT_EQ(r->results[r->samples.size() - 1].report["state"], "A'");

    // Again: every file was made with these parameters, so nothing is prepared or analysed.
    Recorder again;
    const auto r2 = study::run_study(o, stand_in(again));
    ASSERT_TRUE(r2);
    EXPECT_TRUE(again.log.empty()) << ::testing::PrintToString(again.log);
    EXPECT_EQ(study::results_json(*r2)["states"], res["states"]);

    // Another seed changes the parameters: every sample is prepared again.
    o.seed = 5;
    Recorder other;
    ASSERT_TRUE(study::run_study(o, stand_in(other)));
    EXPECT_EQ(other.count("start "), 6u);
    EXPECT_EQ(other.count("analyze "), 6u);
}

TEST(Study, ExistingOnlyAndBadPlans) {
    const fs::path dir = fresh_dir("existing");
    study::StudyOptions o;
    o.n = 108;
    o.samples = 1;
    o.states = {"A"};
    o.out = dir.string();
    Recorder rec;
    ASSERT_TRUE(study::run_study(o, stand_in(rec)));
    // Three samples asked for, one there: only that one, and nothing prepared.
    o.samples = 3;
    o.existing_only = true;
    Recorder none;
    const auto r = study::run_study(o, stand_in(none));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->samples.size(), 1u);
    EXPECT_TRUE(none.log.empty());

    o.n = 100;
    EXPECT_THROW(study::run_study(o, stand_in(none)), study::StudyError);
    o.n = 108;
    o.states = {"no-such-state"};
    try {
        study::run_study(o, stand_in(none));
        FAIL() << "no error";
    } catch (const study::StudyError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("--states: ", 0), 0u) << e.what();
    }
}

TEST(Study, AFailedSourceFailsItsUsersAndNamesTheSample) {
    const fs::path dir = fresh_dir("failure");
    study::StudyOptions o;
    o.n = 108;
    o.samples = 1;
    o.states = {"C"};
    o.out = dir.string();
    Recorder rec;
    study::SampleWork w = stand_in(rec);
    w.prepare = [&rec](const protocol::Recipe&, const protocol::RecipeParams&,
                       const study::Sample& s, const std::string&, bool) -> Packing {
        rec.add("start " + s.label);
        throw std::runtime_error("it blew up");
    };
    try {
        study::run_study(o, w);
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), "paper: A s1: it blew up");
    }
    EXPECT_EQ(rec.log, (std::vector<std::string>{"start A s1"})); // C never started
}

namespace {

/// The stand-in with an analysis that depends on the run's zeta (carried to the analysis by the
/// packing's material) as well as on the seed: phi = 0.6 + 0.01 seed + 0.1 zeta, z* = 4 + seed.
study::SampleWork zeta_stand_in(Recorder& rec) {
    study::SampleWork w = stand_in(rec);
    const auto prepare = w.prepare;
    w.prepare = [prepare](const protocol::Recipe& r, const protocol::RecipeParams& par,
                          const study::Sample& s, const std::string& from, bool sh) {
        Packing p = prepare(r, par, s, from, sh);
        p.material.zeta = par.zeta;
        return p;
    };
    w.analyze = [&rec](const Packing& p) {
        rec.add("analyze seed " + std::to_string(p.seed));
        const double seed = static_cast<double>(p.seed);
        return nlohmann::json{{"phi", 0.6 + 0.01 * seed + 0.1 * p.material.zeta},
                              {"z_star", 4.0 + seed}};
    };
    return w;
}

} // namespace

TEST(Sensitivity, RowsArePairedBySeedAndShareTheSource) {
    const fs::path dir = fresh_dir("sensitivity");
    study::SensitivityOptions o;
    o.recipe = "C"; // zeta 0.98, from A
    o.vary = {study::parse_variation("zeta=0.5,0.98,0.2")};
    o.study.n = 108;
    o.study.samples = 3;
    o.study.out = dir.string();
    o.study.jobs = 2;
    const study::SensitivityPlan plan = study::plan_sensitivity(o);
    ASSERT_EQ(plan.rows.size(), 3u); // the baseline, 0.5, 0.2 (0.98 is the baseline)
    EXPECT_EQ(plan.rows[1].recipe.name, "C@zeta=0.5");
    EXPECT_EQ(plan.rows[2].recipe.parameters["zeta"], 0.2);
    EXPECT_EQ(plan.baseline_values["zeta"], 0.98);
    Recorder rec;
    const auto j = study::run_sensitivity(o, plan, zeta_stand_in(rec));
    ASSERT_TRUE(j);
    // A is prepared once per sample and every row starts from it.
    EXPECT_EQ(rec.count("start A "), 3u);
    EXPECT_EQ(rec.count("start C"), 9u);
    for (int k = 1; k <= 3; ++k)
        EXPECT_GE(rec.index("start C@zeta=0.2 s" + std::to_string(k) + " from A/s" +
                            std::to_string(k) + ".h5"),
                  0)
            << ::testing::PrintToString(rec.log);
    const auto& rows = (*j)["rows"];
    ASSERT_EQ(rows.size(), 3u);
    // phi varies by 0.01 between seeds, so its sample std is 0.01; the paired difference
    // removes that and leaves the effect of zeta, 0.1 (0.5 - 0.98), with a zero error.
    EXPECT_NEAR(rows[0]["quantities"]["phi"]["std"].get<double>(), 0.01, 1e-12);
    const auto& d = rows[1]["paired_difference"]["phi"];
    EXPECT_NEAR(d["mean"].get<double>(), 0.1 * (0.5 - 0.98), 1e-12);
    EXPECT_NEAR(d["standard_error"].get<double>(), 0.0, 1e-12);
    EXPECT_EQ(d["samples"], 3);
    EXPECT_NEAR(rows[2]["paired_difference"]["phi"]["mean"].get<double>(), 0.1 * (0.2 - 0.98),
                1e-12);
    EXPECT_NEAR(rows[1]["paired_difference"]["z_star"]["mean"].get<double>(), 0.0, 1e-12);
    EXPECT_FALSE(rows[0].contains("paired_difference"));
    // The files a reader gets.
    EXPECT_TRUE(fs::exists(dir / "sensitivity.json"));
    std::ifstream md(dir / "SENSITIVITY.md");
    const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("## zeta (baseline 0.98)"), std::string::npos) << text;
    EXPECT_NE(text.find("| 0.5 | 0.6700 ± 0.0100 (Δ -0.0480 ± 0.0000 *) |"), std::string::npos)
        << text;
    // Run again: every sample is reused.
    Recorder again;
    ASSERT_TRUE(study::run_sensitivity(o, plan, zeta_stand_in(again)));
    EXPECT_EQ(again.count("start "), 0u) << ::testing::PrintToString(again.log);
}

TEST(Sensitivity, StageFieldsAreVariedInEveryStageOfTheirKind) {
    study::SensitivityOptions o;
    o.recipe = "C"; // expand (lambda 1.005), mix (50 collisions), to_md, equilibrate; from A
    o.vary = {study::parse_variation("mix.collisions=10,50,200"),
              study::parse_variation("expand.lambda=1.002")};
    const study::SensitivityPlan plan = study::plan_sensitivity(o);
    ASSERT_EQ(plan.rows.size(), 4u); // the baseline, 10, 200 collisions, lambda 1.002
    EXPECT_EQ(plan.baseline_values["mix.collisions"], 50.0);
    EXPECT_EQ(plan.baseline_values["expand.lambda"], 1.005);
    const auto field = [](const protocol::Recipe& r, const std::string& kind,
                          const std::string& name) -> nlohmann::json {
        for (const auto& s : r.stages)
            if (s.kind == kind) return s.fields.contains(name) ? s.fields[name] : nullptr;
        return "no stage";
    };
    EXPECT_EQ(plan.rows[1].recipe.name, "C@mix.collisions=10");
    EXPECT_EQ(field(plan.rows[1].recipe, "mix", "collisions"), 10.0);
    EXPECT_EQ(field(plan.rows[2].recipe, "mix", "collisions"), 200.0);
    EXPECT_EQ(field(plan.rows[3].recipe, "expand", "lambda"), 1.002);
    // The other stages, the parameters and the source are the baseline's.
    EXPECT_EQ(field(plan.rows[3].recipe, "mix", "collisions"),
              field(plan.rows[0].recipe, "mix", "collisions"));
    EXPECT_EQ(plan.rows[1].recipe.parameters, plan.rows[0].recipe.parameters);
    EXPECT_EQ(plan.rows[1].recipe.source, "A");
    EXPECT_EQ(plan.rows[0].recipe.stages.size(), plan.rows[1].recipe.stages.size());
}

TEST(Sensitivity, BadVariationsNameTheOptionAndTheReason) {
    auto message = [](const std::function<void()>& f) -> std::string {
        try {
            f();
        } catch (const study::StudyError& e) {
            return e.what();
        }
        return "no error";
    };
    auto starts = [](const std::string& s, const std::string& prefix) {
        return s.rfind(prefix, 0) == 0;
    };
    EXPECT_TRUE(starts(message([] { study::parse_variation("zeta"); }), "--vary zeta: expected"));
    EXPECT_TRUE(starts(message([] { study::parse_variation("=1"); }), "--vary =1: expected"));
    EXPECT_TRUE(starts(message([] { study::parse_variation("zeta=0.5,,1"); }),
                       "--vary zeta=0.5,,1: an empty value"));
    EXPECT_TRUE(starts(message([] { study::parse_variation("zetta=1"); }),
                       "--vary zetta=1: no run parameter zetta"));
    EXPECT_TRUE(starts(message([] { study::parse_variation("seed=1,2"); }),
                       "--vary seed=1,2: seed cannot be varied"));
    study::SensitivityOptions o;
    o.recipe = "D";
    o.vary = {study::parse_variation("zeta=0.5,2")};
    const std::string range = message([&] { study::plan_sensitivity(o); });
    EXPECT_TRUE(starts(range, "--vary zeta=2")) << range;
    o.vary = {study::parse_variation("I_max=inf,1e-3,abc")};
    EXPECT_TRUE(starts(message([&] { study::plan_sensitivity(o); }), "--vary I_max=abc"));
    o.vary = {study::parse_variation("mu=0.1"), study::parse_variation("mu=0.2")};
    EXPECT_TRUE(starts(message([&] { study::plan_sensitivity(o); }), "--vary mu: given twice"));
    o.vary = {study::parse_variation("mu=0.1,0.10")};
    EXPECT_NE(message([&] { study::plan_sensitivity(o); }).find("listed twice"), std::string::npos);
    o.recipe = "no-such-recipe";
    EXPECT_TRUE(starts(message([&] { study::plan_sensitivity(o); }), "RECIPE: "));
    // A stage that sets the parameter for itself would not see the run-wide value.
    const fs::path dir = fresh_dir("sensitivity_stage");
    const fs::path toml = dir / "mine.toml";
    std::ofstream(toml) << "name = \"mine\"\n[parameters]\nmu = 0.3\n[[stage]]\nkind = "
                           "\"lattice\"\nphi = 0.45\n[[stage]]\nkind = \"to_md\"\n[[stage]]\n"
                           "kind = \"set\"\nmu = 0.1\n[[stage]]\nkind = \"equilibrate\"\n";
    o.recipe = toml.string();
    o.vary = {study::parse_variation("mu=0,0.5")};
    const std::string stage = message([&] { study::plan_sensitivity(o); });
    EXPECT_TRUE(starts(stage, "--vary mu: stage 3 (set) of recipe mine sets mu")) << stage;
    o.vary = {study::parse_variation("zeta=0.5")};
    EXPECT_EQ(message([&] { study::plan_sensitivity(o); }), "no error");
    // Stage fields: an unknown kind or field, a list field, a stage the recipe lacks (its source
    // is shared, not varied), a value outside the field's range, a text.
    EXPECT_TRUE(starts(message([] { study::parse_variation("mixx.collisions=1"); }),
                       "--vary mixx.collisions=1: unknown stage 'mixx'"));
    EXPECT_TRUE(starts(message([] { study::parse_variation("mix.colisions=1"); }),
                       "--vary mix.colisions=1: stage 'mix' has no number field 'colisions' "
                       "(its fields: collisions)"));
    o.recipe = "C";
    o.vary = {study::parse_variation("melt.min_collisions=10")};
    EXPECT_TRUE(starts(message([&] { study::plan_sensitivity(o); }),
                       "--vary melt.min_collisions: recipe C has no stage 'melt' of its own (its "
                       "source A is shared by every row)"));
    o.vary = {study::parse_variation("mix.collisions=-1")};
    EXPECT_TRUE(starts(message([&] { study::plan_sensitivity(o); }), "--vary mix.collisions=-1"));
    o.vary = {study::parse_variation("expand.lambda=big")};
    EXPECT_EQ(message([&] { study::plan_sensitivity(o); }),
              "--vary expand.lambda=big: expected a number");
}
