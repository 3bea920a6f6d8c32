// study/ owns studies of many samples: `granpack sensitivity`, one run parameter varied at a
// time over paired samples. It may call protocol/, io/ and the layers below.
#include "study/sensitivity.hpp"

#include "protocol/stage.hpp"
#include "study/report.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

namespace granpack::study {

namespace fs = std::filesystem;

Variation parse_variation(const std::string& text) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw StudyError("--vary " + text + ": expected NAME=v1,v2,... (a run parameter)");
    Variation v;
    v.parameter = text.substr(0, eq);
    const auto dot = v.parameter.find('.');
    if (dot != std::string::npos) { // KIND.FIELD: a field of the recipe's stages of that kind
        const std::string kind_name = v.parameter.substr(0, dot);
        const std::string field = v.parameter.substr(dot + 1);
        const protocol::StageKind* kind = nullptr;
        try {
            kind = &protocol::stage_kind(kind_name, "--vary " + text);
        } catch (const protocol::RecipeError& e) {
            throw StudyError(e.what());
        }
        const protocol::StageField* f = kind->find(field);
        if (!f || f->list) {
            std::string names;
            for (const auto& g : kind->fields)
                if (!g.list) names += (names.empty() ? "" : ", ") + g.name;
            throw StudyError("--vary " + text + ": stage '" + kind_name +
                             "' has no number field '" + field +
                             "' (its fields: " + (names.empty() ? "none" : names) + ")");
        }
    }
    const auto* def = dot == std::string::npos ? protocol::find_parameter(v.parameter) : nullptr;
    if (!def && dot == std::string::npos) {
        std::string names;
        for (const auto& d : protocol::parameter_table())
            names += (names.empty() ? "" : ", ") + d.name;
        throw StudyError("--vary " + text + ": no run parameter " + v.parameter +
                         " (docs/PARAMETERS.md: " + names + ")");
    }
    for (const char* fixed : {"state", "n", "seed", "threads"})
        if (v.parameter == fixed)
            throw StudyError("--vary " + text + ": " + v.parameter +
                             " cannot be varied (rows are paired by n and seed; threads do "
                             "not change results; vary a recipe by running it)");
    std::string rest = text.substr(eq + 1);
    std::size_t start = 0;
    for (;;) {
        const auto comma = rest.find(',', start);
        const std::string tok =
            rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (tok.empty()) throw StudyError("--vary " + text + ": an empty value");
        nlohmann::json value;
        if (def && def->check.type == protocol::Check::Type::string) {
            value = tok;
        } else {
            // A number as JSON reads it; anything else ("inf") is checked as text by the table.
            value = nlohmann::json::parse(tok, nullptr, false);
            if (value.is_discarded() || !value.is_number()) value = tok;
        }
        v.texts.push_back(tok);
        v.values.push_back(value);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return v;
}

namespace {

/// The rows of a KIND.FIELD variation: the field set in every stage of that kind of the recipe
/// (the recipe's own stages; its source state is shared by every row).
void plan_stage_variation(const protocol::Recipe& base, const Variation& v, SensitivityPlan& plan) {
    const auto dot = v.parameter.find('.');
    const std::string kind_name = v.parameter.substr(0, dot), field = v.parameter.substr(dot + 1);
    const protocol::StageKind& kind = protocol::stage_kind(kind_name, "--vary " + v.parameter);
    std::vector<std::size_t> where;
    for (std::size_t s = 0; s < base.stages.size(); ++s)
        if (base.stages[s].kind == kind_name) where.push_back(s);
    if (where.empty())
        throw StudyError(fmt::format(
            "--vary {}: recipe {} has no stage '{}' of its own{}", v.parameter, base.name,
            kind_name,
            base.source.empty() ? "" : " (its source " + base.source + " is shared by every row)"));
    // The baseline: the recipe's value, which must be the same in all those stages.
    const protocol::StageField* f = kind.find(field);
    nlohmann::json baseline;
    for (std::size_t s : where) {
        const auto& fields = base.stages[s].fields;
        const nlohmann::json b =
            fields.contains(field) ? fields[field] : nlohmann::json(f->default_value);
        if (!baseline.is_null() && b.get<double>() != baseline.get<double>())
            throw StudyError(fmt::format("--vary {}: the stages '{}' of recipe {} set different "
                                         "values of {}; vary a copy of the recipe instead",
                                         v.parameter, kind_name, base.name, field));
        baseline = b;
    }
    plan.baseline_values[v.parameter] = baseline;
    std::set<double> values_seen;
    for (std::size_t k = 0; k < v.values.size(); ++k) {
        const std::string at = "--vary " + v.parameter + "=" + v.texts[k];
        if (!v.values[k].is_number()) throw StudyError(at + ": expected a number");
        try {
            protocol::check_stage_field(kind, field, v.values[k], at);
        } catch (const protocol::RecipeError& e) {
            throw StudyError(e.what());
        }
        const double value = v.values[k].get<double>();
        if (!values_seen.insert(value).second)
            throw StudyError(at + ": this value is listed twice");
        if (value == baseline.get<double>()) continue; // the baseline row
        SensitivityPlan::Row row{v.parameter, v.texts[k], value, base};
        for (std::size_t s : where)
            row.recipe.stages[s].fields[field] = value;
        row.recipe.name = base.name + "@" + v.parameter + "=" + v.texts[k];
        row.recipe.description = base.description + " (" + v.parameter + " = " + v.texts[k] + ")";
        plan.rows.push_back(std::move(row));
    }
}

} // namespace

SensitivityPlan plan_sensitivity(const SensitivityOptions& o) {
    SensitivityPlan plan;
    protocol::Recipe base;
    try {
        base = protocol::load_recipe(o.recipe);
    } catch (const protocol::RecipeError& e) {
        throw StudyError(std::string("RECIPE: ") + e.what());
    }
    const protocol::RecipeParams base_params = base.params();
    plan.rows.push_back({"", "", nullptr, base});
    plan.baseline_values = nlohmann::json::object();
    std::set<std::string> seen;
    for (const auto& v : o.vary) {
        if (!seen.insert(v.parameter).second)
            throw StudyError("--vary " + v.parameter + ": given twice (list its values once)");
        if (v.parameter.find('.') != std::string::npos) {
            plan_stage_variation(base, v, plan);
            continue;
        }
        const auto* def = protocol::find_parameter(v.parameter);
        for (std::size_t s = 0; s < base.stages.size(); ++s)
            if (base.stages[s].fields.contains(v.parameter))
                throw StudyError(fmt::format(
                    "--vary {}: stage {} ({}) of recipe {} sets {} for itself, so a run-wide "
                    "value would not reach it; vary a copy of the recipe instead",
                    v.parameter, s + 1, base.stages[s].kind, base.name, v.parameter));
        plan.baseline_values[v.parameter] = def->get(base_params);
        std::set<std::string> values_seen;
        for (std::size_t k = 0; k < v.values.size(); ++k) {
            protocol::RecipeParams q = base_params;
            const std::string where = "--vary " + v.parameter + "=" + v.texts[k];
            try {
                q.update(nlohmann::json{{v.parameter, v.values[k]}}, where);
            } catch (const protocol::RecipeError& e) {
                throw StudyError(e.what());
            }
            const nlohmann::json value = def->get(q);
            if (!values_seen.insert(value.dump()).second)
                throw StudyError(where + ": this value is listed twice");
            if (value == def->get(base_params)) continue; // the baseline row
            SensitivityPlan::Row row{v.parameter, v.texts[k], value, base};
            row.recipe.parameters[v.parameter] = value;
            row.recipe.name = base.name + "@" + v.parameter + "=" + v.texts[k];
            row.recipe.description =
                base.description + " (" + v.parameter + " = " + v.texts[k] + ")";
            plan.rows.push_back(std::move(row));
        }
    }
    return plan;
}

const std::vector<std::string>& sensitivity_quantities() {
    static const std::vector<std::string> q = {"phi", "z_star", "x0", "x2", "Z2",
                                               "M1",  "M2",     "N2", "N3"};
    return q;
}

namespace {

/// Each quantity's value per sample index of one row (sample k -> value), from the analyses.
std::map<std::string, std::map<int, double>> row_values(const StudyResults& st,
                                                        const std::string& state) {
    std::map<std::string, std::map<int, double>> out;
    for (std::size_t i = 0; i < st.samples.size(); ++i) {
        if (st.samples[i].state != state || st.samples[i].n != st.options.n) continue;
        for (const auto& q : sensitivity_quantities())
            if (const auto v = table_value(st.results[i].report, q))
                out[q][st.samples[i].sample] = *v;
    }
    return out;
}

} // namespace

nlohmann::json sensitivity_json(const SensitivityOptions& o, const SensitivityPlan& plan,
                                const StudyResults& st) {
    nlohmann::json j;
    j["recipe"] = plan.rows.front().recipe.name;
    j["n"] = o.study.n;
    j["samples"] = o.study.samples;
    j["seed"] = o.study.seed;
    j["baseline_values"] = plan.baseline_values;
    const auto base = row_values(st, plan.rows.front().recipe.name);
    j["rows"] = nlohmann::json::array();
    for (const auto& row : plan.rows) {
        nlohmann::json r;
        r["name"] = row.recipe.name;
        r["parameter"] = row.parameter;
        r["value"] = row.parameter.empty() ? nlohmann::json(nullptr) : row.value;
        r["value_text"] = row.value_text;
        const auto vals = row.parameter.empty() ? base : row_values(st, row.recipe.name);
        for (const auto& q : sensitivity_quantities()) {
            const auto it = vals.find(q);
            if (it == vals.end()) continue;
            std::vector<double> x;
            for (const auto& [k, v] : it->second)
                x.push_back(v);
            r["quantities"][q] = sample_stats(x);
            if (row.parameter.empty()) continue;
            const auto b = base.find(q);
            if (b == base.end()) continue;
            std::vector<double> d;
            for (const auto& [k, v] : it->second)
                if (const auto bk = b->second.find(k); bk != b->second.end())
                    d.push_back(v - bk->second);
            nlohmann::json diff = sample_stats(d);
            const double se =
                d.size() > 1 ? diff["std"].get<double>() / std::sqrt(static_cast<double>(d.size()))
                             : 0.0;
            r["paired_difference"][q] = {
                {"mean", diff["mean"]}, {"standard_error", se}, {"samples", d.size()}};
        }
        j["rows"].push_back(r);
    }
    return j;
}

namespace {

/// How many decimals a quantity is shown with; x0 and x2 as percentages.
struct Shown {
    const char* header;
    double scale;
    int decimals;
};
Shown shown(const std::string& q) {
    if (q == "phi") return {"Phi", 1.0, 4};
    if (q == "z_star") return {"z*", 1.0, 3};
    if (q == "x0") return {"x0 %", 100.0, 2};
    if (q == "x2") return {"x2 %", 100.0, 2};
    if (q == "Z2") return {"Z(2)", 1.0, 3};
    if (q == "M1") return {"M1", 1.0, 4};
    if (q == "M2") return {"M2", 1.0, 4};
    if (q == "N2") return {"N^(2)", 1.0, 3};
    if (q == "N3") return {"N^(3)", 1.0, 3};
    return {"?", 1.0, 4};
}

std::string value_cell(const nlohmann::json& row, const std::string& q) {
    if (!row.contains("quantities") || !row["quantities"].contains(q)) return "-";
    const auto& s = row["quantities"][q];
    const Shown f = shown(q);
    std::string cell = fmt::format("{:.{}f} ± {:.{}f}", f.scale * s["mean"].get<double>(),
                                   f.decimals, f.scale * s["std"].get<double>(), f.decimals);
    if (row.contains("paired_difference") && row["paired_difference"].contains(q)) {
        const auto& d = row["paired_difference"][q];
        const double m = f.scale * d["mean"].get<double>();
        const double se = f.scale * d["standard_error"].get<double>();
        cell += fmt::format(" (Δ {:+.{}f} ± {:.{}f}", m, f.decimals, se, f.decimals);
        if (d["samples"].get<int>() > 1 && m != 0.0 && std::abs(m) > 2.0 * se) cell += " *";
        cell += ")";
    }
    return cell;
}

} // namespace

std::string sensitivity_markdown(const nlohmann::json& j) {
    std::string md = fmt::format(
        "# Sensitivity of {} (n = {}, {} samples per row, seeds {}..{})\n\n",
        j["recipe"].get<std::string>(), j["n"].get<int>(), j["samples"].get<int>(),
        j["seed"].get<std::uint64_t>(),
        j["seed"].get<std::uint64_t>() + static_cast<std::uint64_t>(j["samples"].get<int>()) - 1);
    md += "Each cell: mean ± sample std over the row's samples; in brackets the paired "
          "difference from the baseline (the same seeds), mean ± its standard error, marked * "
          "beyond two standard errors. x0, x2 in % of the spheres; Z(2) = <N²>/<N>²; M1, M2 = "
          "mean |T|/N above, below <N>; N^(2), N^(3) mean normal force of the contacts of 2- "
          "and 3-coordinated backbone spheres, P a². The recipe's source state, when it has "
          "one, is the same packing in every row.\n";
    std::vector<std::string> params;
    for (const auto& r : j["rows"]) {
        const auto p = r["parameter"].get<std::string>();
        if (!p.empty() && std::find(params.begin(), params.end(), p) == params.end())
            params.push_back(p);
    }
    const auto& base = j["rows"][0];
    for (const auto& p : params) {
        md += fmt::format("\n## {} (baseline {})\n\n| {} |", p, j["baseline_values"][p].dump(), p);
        for (const auto& q : sensitivity_quantities())
            md += fmt::format(" {} |", shown(q).header);
        md += "\n|---|";
        for (std::size_t k = 0; k < sensitivity_quantities().size(); ++k)
            md += "---|";
        md += "\n";
        auto line = [&](const nlohmann::json& r, const std::string& label) {
            md += fmt::format("| {} |", label);
            for (const auto& q : sensitivity_quantities())
                md += fmt::format(" {} |", value_cell(r, q));
            md += "\n";
        };
        line(base, j["baseline_values"][p].dump() + " (baseline)");
        for (const auto& r : j["rows"])
            if (r["parameter"] == p) line(r, r["value_text"].get<std::string>());
    }
    if (params.empty()) md += "\nEvery value given is the baseline's: only the baseline ran.\n";
    return md;
}

std::optional<nlohmann::json> run_sensitivity(const SensitivityOptions& options,
                                              const SensitivityPlan& plan, const SampleWork& work,
                                              const MpiRanks* ranks) {
    StudyOptions so = options.study;
    so.command = "sensitivity";
    so.states.clear();
    so.recipes.clear();
    for (const auto& r : plan.rows) {
        so.states.push_back(r.recipe.name);
        so.recipes.push_back(r.recipe);
    }
    const auto st = run_study(so, work, ranks);
    if (!st) return std::nullopt;
    nlohmann::json j = sensitivity_json(options, plan, *st);
    write_json_file((fs::path(so.out) / "sensitivity.json").string(), j);
    const std::string md = (fs::path(so.out) / "SENSITIVITY.md").string();
    { std::ofstream(md + ".tmp") << sensitivity_markdown(j); }
    fs::rename(md + ".tmp", md);
    return j;
}

} // namespace granpack::study
