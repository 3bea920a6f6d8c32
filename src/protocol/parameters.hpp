#pragma once
// protocol/ owns the assembling procedures of MODEL.md section 6: recipes made of stages that
// transform a Packing. It may call geometry/, md/, edmd/ and analysis/, never io/.
//
// The run parameters, declared once in parameters.def: everything else (the struct, its JSON,
// parsing, validation, the command-line options, the Python keywords, docs/PARAMETERS.md) is
// derived from that table.
#include "geometry/packing.hpp"
#include "geometry/size_distribution.hpp"
#include "md/equilibrium.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace granpack::protocol {

/// A recipe that cannot be used: the message names the file, the line and the field.
struct RecipeError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The values a parameter or a stage field accepts: an interval of reals or integers (a
/// closed end at inf accepts inf itself), optionally one value besides, any string, or one of
/// a list of strings ("mono | bidisperse").
struct Check {
    enum class Type { real, integer, string };
    Type type = Type::real;
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = true, hi_open = true;
    std::optional<double> also;       ///< accepted besides the interval (I_max = -1: no cap)
    std::vector<std::string> choices; ///< strings: the accepted ones (empty: any)

    /// Parse "(0, 0.3]", "[0, inf]", "(0, inf] or -1"; for strings "" is any string and
    /// "a | b | c" one of those.
    static Check parse(Type type, const std::string& spec);
    bool accepts(double x) const;
    bool accepts_inf() const { return type == Type::real && std::isinf(hi) && !hi_open; }
    /// The interval as written in the docs and in error messages.
    std::string text() const;
    /// "real", "real or inf", "integer", "string".
    std::string type_name() const;
    /// A string value checked against the choices; throws RecipeError "<where>: <reason>".
    std::string choice(const nlohmann::json& v, const std::string& where) const;
    /// A JSON value (number; for reals also "inf") checked against this; throws RecipeError
    /// "<where>: <reason>".
    double number(const nlohmann::json& v, const std::string& where) const;
};

/// Which stages may override a run parameter for themselves.
enum class Scope { none, material, loading };
/// What RecipeParams::to_json writes for a parameter (nondefault: the value only when it
/// differs from the default, so that files made before the parameter existed compare equal).
enum class JsonForm { stored, omitted, kappa, nondefault };

struct RecipeParams;

/// One row of parameters.def.
struct ParameterDef {
    using Slot = std::variant<double*, int*, std::uint64_t*, std::string*>;
    std::string name;
    std::string unit;
    std::string default_text; ///< as the docs show it
    Check check;
    std::string flag; ///< `granpack prepare` option ("" none)
    Scope scope = Scope::none;
    bool carried = false; ///< run-wide numerics a source recipe takes from the run
    JsonForm json = JsonForm::stored;
    std::string doc;
    Slot (*slot)(RecipeParams&) = nullptr;

    /// Set the member from a JSON value (number, "inf", integer, string), checked.
    void set(RecipeParams& p, const nlohmann::json& v, const std::string& where) const;
    /// The member's value as JSON (infinite reals as "inf", as recipes write them).
    nlohmann::json get(const RecipeParams& p) const;
    /// Copy this member from one RecipeParams to another.
    void copy(const RecipeParams& from, RecipeParams& to) const;
    /// Whether to_json and to_values write this member of p.
    bool written(const RecipeParams& p) const;
};

/// The run-wide inputs of a preparation (a recipe's [parameters] table plus command-line or
/// keyword overrides). Stages may override the material and loading fields for themselves.
/// One member per line of parameters.def, with its default.
struct RecipeParams {
#define GRANPACK_PARAMETER(name, type, def, ...) type name = def;
#include "protocol/parameters.def"
#undef GRANPACK_PARAMETER

    /// kappa, or the glass value at P_kPa when kappa is 0.
    double kappa_value() const;
    md::EquilibriumThresholds thresholds() const;
    /// The size distribution of the run (size_dist, size_ratio, size_fraction, size_width;
    /// the diameters of size_file are read by the stage that draws them).
    SizeDistribution size_distribution() const;
    /// Every stored parameter (docs/PARAMETERS.md), the same keys and values as the
    /// checkpoints of earlier versions hold.
    nlohmann::json to_json() const;
    /// The same as typed values, for the packing's provenance.
    std::vector<NamedValue> to_values() const;
    /// Set the fields of j (checked against the table); absent ones keep their values,
    /// unknown keys are an error. Giving P_kPa without kappa resets kappa to 0 (from the
    /// new pressure): the one place that rule lives. The size distribution is checked as a
    /// whole (a width beyond its kind's range, size_dist = file without size_file), naming
    /// the field. `where` starts every error message.
    void update(const nlohmann::json& j, const std::string& where);
};

/// Every parameter, in the order of parameters.def.
const std::vector<ParameterDef>& parameter_table();
/// A parameter by name, nullptr if none.
const ParameterDef* find_parameter(const std::string& name);
/// Names of all parameters, space separated (for "unknown parameter" messages).
std::string parameter_names();

/// A JSON value of a recipe or keyword as typed provenance data, and back (infinite reals as
/// "inf", so parameters read from a file compare equal to RecipeParams::to_json).
nlohmann::json to_json(const ProvenanceValue& v);
nlohmann::json to_json(const std::vector<NamedValue>& values);
/// Whether the packing was made with these parameters (checkpoint and sample reuse).
bool same_parameters(const Packing& p, const RecipeParams& params);

/// Kappa of glass beads (E = 70 GPa, nu = 0.3) at pressure P (kPa): (Et/P)^(2/3).
double glass_kappa(double P_kPa, double nu = 0.3);

/// The markdown table of docs/PARAMETERS.md.
std::string parameters_markdown();

} // namespace granpack::protocol
