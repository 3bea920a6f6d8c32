#pragma once
// protocol/ owns the assembling procedures of MODEL.md section 6: recipes made of stages that
// transform a Packing. It may call geometry/, md/, edmd/ and analysis/, never io/.
//
// Typed stages behind one registry: every stage kind lives in its own file under stages/
// (stages/KIND.cpp defining `const StageKind& stage_KIND()`); the build lists that folder and
// generates the registry, so adding a stage kind is adding one file.
#include "protocol/recipe.hpp"

#include <string>
#include <vector>

namespace granpack::protocol {

/// One field a stage accepts in a recipe: a real, or (list) a non-empty list of reals each
/// checked against `check`.
struct StageField {
    std::string name;
    std::string unit;
    double default_value = 0.0;
    Check check;
    std::string doc;
    bool list = false; ///< a required list of reals (no default)
};

struct StageKind;

/// What a stage is applied with.
struct StageContext {
    const StageKind& kind;
    const StageSpec& spec;
    const Recipe& recipe;
    const RecipeParams& run;    ///< the run-wide parameters
    const RecipeParams& params; ///< the same with this stage's overrides (material, loading)
    const Hooks& hooks;
    RecipeResult& result;
    bool& equilibrated; ///< set by a stage that leaves result.report filled

    /// The stage's field `name` from the recipe, or its default.
    double field(const std::string& name) const;
    /// The stage's list field `name` (checked when the recipe was read).
    std::vector<double> list(const std::string& name) const;
};

struct StageKind {
    std::string name;
    std::string doc;
    std::vector<StageField> fields;
    std::vector<Scope> overrides; ///< which run parameters the stage may override for itself
    /// Transform the packing; returns the stage's record (inputs and measurements).
    std::vector<NamedValue> (*apply)(const StageContext&, Packing&) = nullptr;

    const StageField* find(const std::string& field) const;
    bool accepts(Scope s) const;
};

/// Convenience for stage files: a field with its check written as in parameters.def.
StageField stage_field(std::string name, std::string unit, double default_value,
                       const std::string& check, std::string doc);

/// A required list field: a non-empty list of reals, each within `check`.
StageField stage_list_field(std::string name, std::string unit, const std::string& check,
                            std::string doc);

/// Every stage kind, by name.
const std::vector<const StageKind*>& stage_registry();
/// A stage kind by name; throws RecipeError naming the known ones.
const StageKind& stage_kind(const std::string& name, const std::string& where);

/// Check one field of a stage (its own field or a run parameter it may override); throws
/// RecipeError "<where>: ..." (with "not a field of stage 'KIND'" for others).
void check_stage_field(const StageKind& kind, const std::string& field, const nlohmann::json& v,
                       const std::string& where);
/// Every required (list) field of the kind is present in `fields`; throws RecipeError
/// "<where>: field 'NAME': missing ...".
void check_required_fields(const StageKind& kind, const nlohmann::json& fields,
                           const std::string& where);
/// A checked stage from its kind and fields (Python's run_stage; recipes go through
/// parse_recipe, which names the line of each field).
StageSpec make_stage(const std::string& kind, const nlohmann::json& fields,
                     const std::string& where);

/// Material and loading of the set and equilibrate stages: mu, zeta, nu, kappa, P on the
/// packing, and a lower friction projected at once (MODEL.md §2).
void set_material(Packing& p, const RecipeParams& q);

/// The markdown table of docs/STAGES.md.
std::string stages_markdown();

} // namespace granpack::protocol
