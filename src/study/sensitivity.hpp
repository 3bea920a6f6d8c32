#pragma once
// study/ owns studies of many samples. `granpack sensitivity`: one recipe, one run parameter
// varied at a time, every row on the same seeds, so that the effect of each value on the
// paper's quantities comes with the standard error of a paired difference.
#include "study/study.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace granpack::study {

/// One parameter of parameters.def and the values it takes in turn.
struct Variation {
    std::string parameter;
    std::vector<std::string> texts;     ///< as the user wrote them (names the rows)
    std::vector<nlohmann::json> values; ///< numbers, or strings ("inf", "lognormal")
};

/// "NAME=v1,v2,...": throws StudyError "--vary TEXT: reason" for a missing '=', an empty
/// value, or a parameter a sensitivity cannot vary (unknown, or state, n, seed, threads: the
/// rows are paired by n and seed, and threads do not change results). NAME may also be
/// KIND.FIELD, a number field of a stage kind (mix.collisions, expand.lambda): the rows then
/// set it in every stage of that kind of the recipe. The values are checked against the
/// parameter's (or field's) range by plan_sensitivity.
Variation parse_variation(const std::string& text);

struct SensitivityOptions {
    std::string recipe;          ///< a shipped recipe or a TOML file
    std::vector<Variation> vary; ///< one at a time, each against the same baseline
    StudyOptions study;          ///< n, samples, seed, jobs, threads, out (states: set here)
};

/// The rows: the recipe as it is (the baseline) and, per value, the recipe with that value in
/// its [parameters], or in its stages of that kind for KIND.FIELD (the name RECIPE@NAME=VALUE). A
/// value equal to the baseline's is the baseline row and is not run twice. The recipe's source
/// state (C from A) is the same for every row: prepared once per sample with its own parameters and
/// shared.
struct SensitivityPlan {
    struct Row {
        std::string parameter;  ///< "" for the baseline
        std::string value_text; ///< as given
        nlohmann::json value;   ///< as the parameter table writes it
        protocol::Recipe recipe;
    };
    std::vector<Row> rows;          ///< the baseline first
    nlohmann::json baseline_values; ///< each varied parameter's baseline value
};

/// Throws StudyError naming --vary (a value out of range, a parameter a stage of the recipe
/// sets for itself, so that the run-wide value would not reach it) or the recipe.
SensitivityPlan plan_sensitivity(const SensitivityOptions& options);

/// The quantities of the table: the keys of results.json's states (table_value).
const std::vector<std::string>& sensitivity_quantities();

/// sensitivity.json (docs/ANALYSIS.md): per row, each quantity's mean, sample std and count,
/// and for the varied rows its paired difference from the baseline (same sample index):
/// mean, standard error (sample std of the differences over sqrt(count)) and count.
nlohmann::json sensitivity_json(const SensitivityOptions& options, const SensitivityPlan& plan,
                                const StudyResults& results);

/// SENSITIVITY.md: that table for a reader, one section per varied parameter.
std::string sensitivity_markdown(const nlohmann::json& sensitivity);

/// Run every row of `plan` (plan_sensitivity(options)) as a study (reusing finished samples,
/// resuming interrupted ones, over threads or MPI ranks), and write DIR/sensitivity.json and
/// DIR/SENSITIVITY.md. Returns the json on the scheduling rank, nullopt on the others.
std::optional<nlohmann::json> run_sensitivity(const SensitivityOptions& options,
                                              const SensitivityPlan& plan, const SampleWork& work,
                                              const MpiRanks* ranks = nullptr);

} // namespace granpack::study
