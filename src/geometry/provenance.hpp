#pragma once
// geometry/ owns the periodic cell, the packing state record and lattices.
// It may call nothing else in granpack.
//
// Provenance as typed data: the run parameters and one record per stage that made a packing
// (docs/FORMAT.md, "Provenance"). The readable history is made from them, not stored.
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace granpack {

/// One value: a flag, a count, a real (inf allowed), a name, or a series of reals.
using ProvenanceValue =
    std::variant<bool, std::int64_t, std::uint64_t, double, std::string, std::vector<double>>;

struct NamedValue {
    std::string name;
    ProvenanceValue value;
    bool operator==(const NamedValue&) const = default;
};

/// What one stage of a recipe did and measured.
struct StageRecord {
    std::string recipe;             ///< the recipe it belongs to
    int index = 0;                  ///< its place in that recipe, from 0
    std::string kind;               ///< lattice, melt, ...
    std::vector<NamedValue> values; ///< its inputs and measurements, by name
    bool operator==(const StageRecord&) const = default;
};

/// One quantity of a series, one value per step.
struct SeriesColumn {
    std::string name;
    std::vector<double> values;
    bool operator==(const SeriesColumn&) const = default;
};

/// What a stage measured step by step (the pressure_path stage: one step per pressure): the
/// same columns for every step, and per step a JSON report (the analysis at that step). A
/// stage appends to its series while it runs, so a checkpoint taken between two steps holds
/// the steps done and the stage resumes after them.
struct StageSeries {
    std::string recipe; ///< the recipe and stage that made it, as in StageRecord
    int index = 0;
    std::string kind;
    /// Place in Provenance::stages of the record of the stage that made it: the series is
    /// still being filled while that record does not exist yet.
    int record = 0;
    std::vector<SeriesColumn> columns;
    std::vector<std::string> reports; ///< one JSON text per step
    std::size_t steps() const { return reports.size(); }
    bool operator==(const StageSeries&) const = default;
};

struct Provenance {
    std::vector<NamedValue> parameters; ///< every run parameter of the recipe that made it
    std::vector<StageRecord> stages;    ///< in the order they ran (a source's stages first)
    std::vector<StageSeries> series;    ///< series measured by stages, in the order they ran
    bool operator==(const Provenance&) const = default;
};

/// A value as the history text shows it.
inline std::string to_text(const ProvenanceValue& v) {
    std::ostringstream s;
    struct Visit {
        std::ostringstream& s;
        void operator()(bool b) const { s << (b ? "true" : "false"); }
        void operator()(std::int64_t x) const { s << x; }
        void operator()(std::uint64_t x) const { s << x; }
        void operator()(double x) const { s << x; }
        void operator()(const std::string& x) const { s << x; }
        void operator()(const std::vector<double>& x) const {
            s << '[';
            for (std::size_t k = 0; k < x.size(); ++k)
                s << (k ? " " : "") << x[k];
            s << ']';
        }
    };
    std::visit(Visit{s}, v);
    return s.str();
}

/// "kind name=value name=value": one stage of the readable history.
inline std::string to_text(const StageRecord& r) {
    std::string t = r.kind;
    for (const auto& nv : r.values)
        t += " " + nv.name + "=" + to_text(nv.value);
    return t;
}

/// The readable history: where the packing began, then every stage record, recipe by recipe.
inline std::string history(const std::string& origin, const Provenance& pv) {
    std::string t = origin;
    std::string recipe = "\x01";
    for (const auto& r : pv.stages) {
        // Records without a recipe come from format-1 files, whose origin text already
        // tells their stages.
        if (r.recipe.empty()) continue;
        if (!t.empty()) t += "; ";
        if (r.recipe != recipe) {
            t += "recipe " + r.recipe + ": ";
            recipe = r.recipe;
        }
        t += to_text(r);
    }
    return t;
}

} // namespace granpack
