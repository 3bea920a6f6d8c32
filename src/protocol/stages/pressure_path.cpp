// Stage `pressure_path`: a quasi-static pressure path (companion paper II): the pressure changed
// step by step along a list, each change made gradually at the strain-rate cap I_max as the QS
// states are made, and the packing equilibrated and analysed at every step.
#include "analysis/report.hpp"
#include "md/equilibrium.hpp"
#include "protocol/recipe.hpp"
#include "protocol/stage.hpp"
#include "rigidity/moduli.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <typeinfo>
#include <utility>

namespace granpack::protocol {

namespace {

/// The full analysis of one step: what `granpack analyze` and the study record (treatment I of
/// the rattlers, and the other defaults of analysis::Options).
nlohmann::json step_report(Packing& p) {
    // The report of the state alone: the series being filled (which analyze would copy into
    // the report) is set aside meanwhile; swapping keeps references to its elements valid.
    std::vector<StageSeries> series;
    std::swap(series, p.provenance.series);
    nlohmann::json report = analysis::analyze(p);
    std::swap(series, p.provenance.series);
    // The elastic moduli at each pressure (companion paper III; docs/ANALYSIS.md "Elastic
    // moduli"): the static tensor of the backbone, contacts at the Coulomb limit elastic.
    try {
        report.update(rigidity::to_json(rigidity::elastic_moduli(p)));
        // Wall time is not state: equal states give equal files (a resumed path included).
        report["moduli"].erase("seconds");
    } catch (const std::invalid_argument& e) {
        report["moduli"] = {{"solved", false}, {"failure", e.what()}};
    }
    return report;
}

using Pairs = std::vector<std::pair<int, int>>;

/// The contacts (pairs that touch), sorted, to count those lost and gained between two steps.
Pairs contact_pairs(const Packing& p) {
    Pairs out;
    out.reserve(p.contacts.size());
    for (const auto& c : p.contacts)
        if (c.h > 0.0) out.emplace_back(std::min(c.i, c.j), std::max(c.i, c.j));
    std::sort(out.begin(), out.end());
    return out;
}

std::size_t missing_from(const Pairs& a, const Pairs& b) {
    Pairs d;
    std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(d));
    return d.size();
}

/// One row of the series: the pressure and the state reached at it.
std::vector<std::pair<std::string, double>> step_row(const Packing& p, const RecipeParams& q,
                                                     const md::EquilibriumReport& eq,
                                                     const nlohmann::json& report,
                                                     const Pairs& before, const Pairs& after) {
    double sum_N = 0.0, sum_h = 0.0;
    for (const auto& c : p.contacts) {
        sum_N += c.N;
        sum_h += c.h;
    }
    const double nc = p.contacts.empty() ? 1.0 : static_cast<double>(p.contacts.size());
    std::vector<std::pair<std::string, double>> row{
        {"P_kPa", q.P_kPa},
        {"kappa", p.material.kappa},
        {"phi", p.phi()},
        {"z", report.at("z").get<double>()},
        {"z_star", report.at("z_star").get<double>()},
        {"x0", report.at("x0").get<double>()},
        {"n_rattlers", report.at("n_rattlers").get<double>()},
        {"n_contacts", static_cast<double>(after.size())},
        {"contacts_lost", static_cast<double>(missing_from(before, after))},
        {"contacts_gained", static_cast<double>(missing_from(after, before))},
        // Reduced units: forces in P a^2, deflections in a; the physical mean force is
        // mean_N P a^2 (Hertz at a fixed network: mean_N constant, mean_h ~ 1 / kappa).
        {"mean_N", sum_N / nc},
        {"mean_h", sum_h / nc},
        {"pressure", report.at("pressure").get<double>()}};
    // B, G and their Voigt estimates (units of P, the relaxed K1 + K2 tensor; 0 when the
    // tensor could not be solved).
    const nlohmann::json* m = report.contains("moduli") ? &report.at("moduli") : nullptr;
    for (const char* k : {"B", "G", "B_voigt", "G_voigt"}) {
        double v = 0.0;
        if (m && m->value("solved", false) && m->contains(k)) v = m->at(k).get<double>();
        row.emplace_back(k, v);
    }
    for (const auto& c : eq.criteria)
        row.emplace_back("eq_" + c.name, c.value);
    row.emplace_back("md_steps", static_cast<double>(p.progress.stage_steps));
    row.emplace_back("time", p.time);
    return row;
}

/// This stage's series in p's provenance: the one still being filled (a resumed stage), or a
/// new one.
StageSeries& open_series(const StageContext& c, Packing& p) {
    const int record = static_cast<int>(p.provenance.stages.size());
    auto& all = p.provenance.series;
    if (!all.empty() && all.back().record == record && all.back().recipe == c.recipe.name &&
        all.back().index == p.progress.stage && all.back().kind == c.kind.name)
        return all.back();
    StageSeries s;
    s.recipe = c.recipe.name;
    s.index = p.progress.stage;
    s.kind = c.kind.name;
    s.record = record;
    all.push_back(std::move(s));
    return all.back();
}

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    const std::vector<double> path = c.list("pressures");
    StageSeries& series = open_series(c, p);
    const std::size_t first = series.steps();
    if (first > path.size())
        throw std::runtime_error("pressure_path: the packing holds " + std::to_string(first) +
                                 " steps of this stage, more than its " +
                                 std::to_string(path.size()) + " pressures");
    // Checkpoints between steps only: the contacts at the end of a step are the reference of
    // the next step's lost/gained counts, and a resumed step starts from them.
    Hooks hooks = c.hooks;
    hooks.checkpoint = nullptr;
    RecipeResult last;
    for (std::size_t k = first; k < path.size(); ++k) {
        // The pressure of this step over the stage's parameters; giving P resets kappa to the
        // glass value at the new pressure (parameters.def), so the cell squeezes or swells
        // under stress control, no faster than I_max.
        RecipeParams q = c.params;
        q.update({{"P_kPa", path[k]}},
                 c.recipe.origin + ":" + std::to_string(c.spec.line) + ": field 'pressures'");
        const Pairs before = contact_pairs(p);
        set_material(p, q);
        std::ostringstream label;
        label << "pressure_path " << k + 1 << "/" << path.size() << " P=" << path[k] << "kPa";
        if (c.hooks.progress)
            hooks.progress = [&, name = label.str()](const Progress& pr) {
                Progress x = pr;
                x.stage = name;
                c.hooks.progress(x);
            };
        try {
            last = equilibrate(q, p, hooks);
        } catch (const std::exception& e) {
            std::ostringstream m;
            m << "pressure_path: step " << k + 1 << " of " << path.size() << " (P = " << path[k]
              << " kPa): ";
            // A run that found no equilibrium within max_time (a plain runtime_error) is told
            // with the step; errors of other types (a refused recipe, a blown-up run) keep their
            // type, and so their exit code, and the step goes to the notes.
            if (typeid(e) == typeid(std::runtime_error))
                throw std::runtime_error(m.str() + e.what());
            if (c.hooks.note) c.hooks.note(m.str() + "stopped");
            throw;
        }
        c.result.max_strain_rate = std::max(c.result.max_strain_rate, last.max_strain_rate);
        const nlohmann::json report = step_report(p);
        const auto row = step_row(p, q, last.report, report, before, contact_pairs(p));
        if (series.columns.empty())
            for (const auto& [name, v] : row)
                series.columns.push_back({name, {}});
        for (std::size_t j = 0; j < row.size(); ++j)
            series.columns[j].values.push_back(row[j].second);
        series.reports.push_back(report.dump());
        if (c.hooks.note) {
            std::ostringstream m;
            m << label.str() << ": phi=" << p.phi() << " z*=" << report.at("z_star").get<double>()
              << " x0=" << report.at("x0").get<double>()
              << " stress=" << last.report.get("stress").value
              << " steps=" << p.progress.stage_steps;
            c.hooks.note(m.str());
        }
        // A step boundary: what a resumed run starts from.
        p.progress.stage_steps = 0;
        p.progress.probe_start = -1;
        if (c.hooks.checkpoint && k + 1 < path.size()) c.hooks.checkpoint(p);
    }
    c.result.report =
        first < path.size() ? last.report : md::check_equilibrium(p, c.params.thresholds());
    c.equilibrated = true;
    std::vector<NamedValue> record{
        {"pressures_kPa", path}, {"I_max", c.params.I_max},
        {"mu", c.params.mu},     {"steps", static_cast<std::uint64_t>(path.size())},
        {"time", p.time},        {"phi", p.phi()}};
    for (const auto& col : series.columns)
        if (col.name != "P_kPa") record.push_back({"series_" + col.name, col.values});
    return record;
}

} // namespace

const StageKind& stage_pressure_path() {
    static const StageKind k{
        "pressure_path",
        "A quasi-static pressure path: for each pressure of `pressures` in turn, P is set "
        "(kappa follows it: the glass value at that P) and the packing equilibrated to the "
        "MODEL.md section 4 criteria under stress control, the change made gradually when "
        "I_max caps the strain rate (as for the QS states); each step may take `max_time`. "
        "After each step the state is analysed (`granpack analyze`, treatment I) and a row "
        "stored in the file's series (docs/FORMAT.md): P, kappa, Phi, z, z*, x0, contacts "
        "lost and gained since the previous step, mean normal force and deflection, the "
        "equilibrium criteria, MD steps. The packing ends at the last pressure.",
        {stage_list_field("pressures", "kPa", "(0, inf)",
                          "the pressures of the path in order, e.g. [10, 100, 1000, 100, 10]")},
        {Scope::material, Scope::loading},
        apply};
    return k;
}

} // namespace granpack::protocol
