#include "protocol/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granpack::protocol {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(double x) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::ostringstream s;
    s << x;
    return s.str();
}

double bound(const std::string& t) {
    if (t == "inf") return kInf;
    if (t == "-inf") return -kInf;
    return std::stod(t);
}

std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(' ');
    const auto b = s.find_last_not_of(' ');
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

} // namespace

Check Check::parse(Type type, const std::string& spec) {
    Check c;
    c.type = type;
    if (spec.empty()) return c;
    if (type == Type::string) {
        std::string rest = spec;
        for (auto bar = rest.find('|');; bar = rest.find('|')) {
            c.choices.push_back(trim(rest.substr(0, bar)));
            if (bar == std::string::npos) break;
            rest = rest.substr(bar + 1);
        }
        return c;
    }
    std::string iv = spec;
    if (const auto o = spec.find(" or "); o != std::string::npos) {
        c.also = bound(trim(spec.substr(o + 4)));
        iv = trim(spec.substr(0, o));
    }
    const auto comma = iv.find(',');
    if (iv.size() < 5 || comma == std::string::npos || (iv.front() != '(' && iv.front() != '[') ||
        (iv.back() != ')' && iv.back() != ']'))
        throw std::logic_error("bad check '" + spec + "'");
    c.lo_open = iv.front() == '(';
    c.hi_open = iv.back() == ')';
    c.lo = bound(trim(iv.substr(1, comma - 1)));
    c.hi = bound(trim(iv.substr(comma + 1, iv.size() - comma - 2)));
    return c;
}

bool Check::accepts(double x) const {
    if (also && x == *also) return true;
    if (std::isnan(x)) return false;
    const bool above = lo_open ? x > lo : x >= lo;
    const bool below = hi_open ? x < hi : x <= hi;
    return above && below;
}

std::string Check::text() const {
    if (type == Type::string) {
        std::string t;
        for (const auto& c : choices)
            t += (t.empty() ? "" : ", ") + c;
        return t;
    }
    std::string t =
        std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]");
    if (also) t += " or " + fmt(*also);
    return t;
}

std::string Check::type_name() const {
    switch (type) {
    case Type::integer:
        return "integer";
    case Type::string:
        return "string";
    default:
        return std::isinf(hi) && !hi_open ? "real or inf" : "real";
    }
}

double Check::number(const nlohmann::json& v, const std::string& where) const {
    double x = 0.0;
    if (type == Type::integer) {
        if (!v.is_number_integer())
            throw RecipeError(where + ": expected an integer, got " + v.dump());
        x = v.is_number_unsigned() ? static_cast<double>(v.get<std::uint64_t>())
                                   : static_cast<double>(v.get<std::int64_t>());
    } else if (v.is_number()) {
        x = v.get<double>();
    } else if (v.is_string() && (v == "inf" || v == "infinity")) {
        x = kInf;
    } else if (v.is_string() && v == "-inf") {
        x = -kInf;
    } else {
        throw RecipeError(where + ": expected a number" +
                          std::string(std::isinf(hi) && !hi_open ? " or \"inf\"" : "") + ", got " +
                          v.dump());
    }
    if (!accepts(x)) throw RecipeError(where + ": " + fmt(x) + " is outside " + text());
    return x;
}

std::string Check::choice(const nlohmann::json& v, const std::string& where) const {
    if (!v.is_string()) throw RecipeError(where + ": expected a string, got " + v.dump());
    const std::string x = v.get<std::string>();
    if (!choices.empty() && std::find(choices.begin(), choices.end(), x) == choices.end())
        throw RecipeError(where + ": '" + x + "' is not one of " + text());
    return x;
}

void ParameterDef::set(RecipeParams& p, const nlohmann::json& v, const std::string& where) const {
    struct Visit {
        const ParameterDef& d;
        const nlohmann::json& v;
        const std::string& where;
        void operator()(double* x) const { *x = d.check.number(v, where); }
        void operator()(int* x) const { *x = static_cast<int>(d.check.number(v, where)); }
        void operator()(std::uint64_t* x) const {
            d.check.number(v, where);
            *x = v.get<std::uint64_t>();
        }
        void operator()(std::string* x) const { *x = d.check.choice(v, where); }
    };
    std::visit(Visit{*this, v, where}, slot(p));
}

nlohmann::json ParameterDef::get(const RecipeParams& p) const {
    // slot() only hands out a pointer; nothing is written through it here.
    return std::visit(
        [](auto* x) -> nlohmann::json {
            using T = std::remove_pointer_t<decltype(x)>;
            if constexpr (std::is_same_v<T, double>)
                if (std::isinf(*x)) return *x > 0 ? "inf" : "-inf";
            return *x;
        },
        slot(const_cast<RecipeParams&>(p)));
}

void ParameterDef::copy(const RecipeParams& from, RecipeParams& to) const {
    std::visit(
        [&](auto* dst) {
            using T = std::remove_pointer_t<decltype(dst)>;
            *dst = *std::get<T*>(slot(const_cast<RecipeParams&>(from)));
        },
        slot(to));
}

bool ParameterDef::written(const RecipeParams& p) const {
    if (json == JsonForm::omitted) return false;
    if (json != JsonForm::nondefault) return true;
    static const RecipeParams defaults;
    return get(p) != get(defaults);
}

const std::vector<ParameterDef>& parameter_table() {
    using T = Check::Type;
    static const std::vector<ParameterDef> table = [] {
        std::vector<ParameterDef> t;
        auto type_of = [](auto* x) {
            using V = std::remove_pointer_t<decltype(x)>;
            if constexpr (std::is_same_v<V, double>) return T::real;
            if constexpr (std::is_same_v<V, std::string>) return T::string;
            return T::integer;
        };
        auto text_of = [](const auto& x) {
            using V = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<V, std::string>)
                return "\"" + x + "\"";
            else if constexpr (std::is_same_v<V, double>)
                return fmt(x);
            else
                return std::to_string(x);
        };
        const RecipeParams defaults;
#define GRANPACK_PARAMETER(NAME, TYPE, DEF, UNIT, CHECK, FLAG, SCOPE, CARRIED, JSON, DOC)          \
    t.push_back(ParameterDef{#NAME, UNIT, text_of(defaults.NAME),                                  \
                             Check::parse(type_of(static_cast<TYPE*>(nullptr)), CHECK), FLAG,      \
                             Scope::SCOPE, CARRIED, JsonForm::JSON, DOC,                           \
                             [](RecipeParams& p) -> ParameterDef::Slot { return &p.NAME; }});
#include "protocol/parameters.def"
#undef GRANPACK_PARAMETER
        return t;
    }();
    return table;
}

const ParameterDef* find_parameter(const std::string& name) {
    for (const auto& d : parameter_table())
        if (d.name == name) return &d;
    return nullptr;
}

std::string parameter_names() {
    std::string s;
    for (const auto& d : parameter_table())
        s += (s.empty() ? "" : " ") + d.name;
    return s;
}

double glass_kappa(double P_kPa, double nu) {
    const double Et = 70e9 / (1.0 - nu * nu);
    return std::pow(Et / (P_kPa * 1e3), 2.0 / 3.0);
}

double RecipeParams::kappa_value() const {
    return kappa > 0.0 ? kappa : glass_kappa(P_kPa, nu);
}

md::EquilibriumThresholds RecipeParams::thresholds() const {
    md::EquilibriumThresholds t;
    t.force = tolerance_force;
    t.moment = tolerance_moment;
    t.stress = tolerance_stress;
    t.kinetic = tolerance_kinetic;
    return t;
}

nlohmann::json RecipeParams::to_json() const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& d : parameter_table()) {
        if (!d.written(*this)) continue;
        j[d.name] = d.json == JsonForm::kappa ? nlohmann::json(kappa_value()) : d.get(*this);
    }
    return j;
}

std::vector<NamedValue> RecipeParams::to_values() const {
    std::vector<NamedValue> v;
    for (const auto& d : parameter_table()) {
        if (!d.written(*this)) continue;
        if (d.json == JsonForm::kappa) {
            v.push_back({d.name, kappa_value()});
            continue;
        }
        v.push_back({d.name, std::visit(
                                 [](auto* x) -> ProvenanceValue {
                                     using T = std::remove_pointer_t<decltype(x)>;
                                     if constexpr (std::is_same_v<T, int>)
                                         return static_cast<std::int64_t>(*x);
                                     else
                                         return *x;
                                 },
                                 d.slot(const_cast<RecipeParams&>(*this)))});
    }
    return v;
}

void RecipeParams::update(const nlohmann::json& j, const std::string& where) {
    if (!j.is_object()) throw RecipeError(where + ": expected a table of parameters");
    for (const auto& [key, value] : j.items()) {
        const ParameterDef* d = find_parameter(key);
        if (!d) throw RecipeError(where + ": field '" + key + "': unknown parameter");
        d->set(*this, value, where + ": field '" + key + "'");
    }
    // The stiffness follows the pressure (glass) unless it is given with it.
    if (j.contains("P_kPa") && !j.contains("kappa")) kappa = 0.0;
    // The size distribution as a whole: each field was checked against its own range above.
    // A file's diameters are checked by the stage that reads them (random_gas).
    const std::string bad =
        size_dist == "file" ? std::string() : size_distribution_problem(size_distribution());
    if (!bad.empty()) {
        const auto colon = bad.find(':');
        const std::string f = bad.substr(0, colon);
        const std::string field = f == "kind" ? "size_dist" : "size_" + f;
        throw RecipeError(where + ": field '" + field + "'" + bad.substr(colon));
    }
    if (size_dist == "file" && size_file.empty())
        throw RecipeError(where + ": field 'size_file': missing (size_dist = file needs a file "
                                  "of diameters)");
}

SizeDistribution RecipeParams::size_distribution() const {
    SizeDistribution d;
    d.kind = size_dist;
    d.ratio = size_ratio;
    d.fraction = size_fraction;
    d.width = size_width;
    return d;
}

nlohmann::json to_json(const ProvenanceValue& v) {
    return std::visit(
        [](const auto& x) -> nlohmann::json {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, double>)
                if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
            return x;
        },
        v);
}

nlohmann::json to_json(const std::vector<NamedValue>& values) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& nv : values)
        j[nv.name] = to_json(nv.value);
    return j;
}

bool same_parameters(const Packing& p, const RecipeParams& params) {
    return to_json(p.provenance.parameters) == params.to_json();
}

std::string parameters_markdown() {
    std::string t = "| parameter | type | unit | default | accepted | `prepare` option | "
                    "stages may override | carried to a source | meaning |\n"
                    "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& d : parameter_table()) {
        const char* scope = d.scope == Scope::material  ? "material"
                            : d.scope == Scope::loading ? "loading"
                                                        : "";
        t += "| `" + d.name + "` | " + d.check.type_name() + " | " + d.unit + " | " +
             d.default_text + " | " + d.check.text() + " | " +
             (d.flag.empty() ? "" : "`" + d.flag + "`") + " | " + scope + " | " +
             (d.carried ? "yes" : "") + " | " + d.doc + " |\n";
    }
    return t;
}

} // namespace granpack::protocol
