#include "protocol/recipe.hpp"

#include "md/health.hpp"

#include "geometry/renumber.hpp"
#include "md/dynamics.hpp"
#include "md/relax.hpp"
#include "protocol/builtin_recipes.hpp"
#include "protocol/stage.hpp"

#include <toml++/toml.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace granpack::protocol {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Estimated wall seconds until the worst criterion reaches its threshold, from the slope of
/// log(value/threshold) over the recent checks; < 0 when it is not decreasing.
class EtaEstimator {
  public:
    double update(double wall, double worst_log) {
        hist_.push_back({wall, worst_log});
        while (hist_.size() > 50)
            hist_.pop_front();
        if (worst_log <= 0.0) return 0.0;
        if (hist_.size() < 5) return -1.0;
        const auto& a = hist_.front();
        const auto& b = hist_.back();
        const double slope = (b.worst - a.worst) / (b.wall - a.wall);
        return slope < 0.0 ? worst_log / -slope : -1.0;
    }

  private:
    struct Point {
        double wall, worst;
    };
    std::deque<Point> hist_;
};

nlohmann::json from_toml(const toml::node& node) {
    if (auto t = node.as_table()) {
        nlohmann::json j = nlohmann::json::object();
        for (const auto& [k, v] : *t)
            j[std::string(k.str())] = from_toml(v);
        return j;
    }
    if (auto a = node.as_array()) {
        nlohmann::json j = nlohmann::json::array();
        for (const auto& v : *a)
            j.push_back(from_toml(v));
        return j;
    }
    if (auto v = node.as_integer()) return v->get();
    if (auto v = node.as_floating_point()) return v->get();
    if (auto v = node.as_boolean()) return v->get();
    if (auto v = node.as_string()) return v->get();
    return nullptr;
}

} // namespace

RecipeParams Recipe::params() const {
    RecipeParams p;
    p.state = name;
    p.update(parameters, origin + " [parameters]");
    return p;
}

nlohmann::json Recipe::to_json() const {
    nlohmann::json st = nlohmann::json::array();
    for (const auto& s : stages) {
        nlohmann::json e = s.fields;
        e["kind"] = s.kind;
        st.push_back(e);
    }
    return {{"name", name}, {"source", source}, {"origin", origin}, {"stages", st}};
}

std::vector<std::string> builtin_recipe_names() {
    std::vector<std::string> names;
    for (const auto& r : builtin_recipes())
        names.push_back(r.name);
    return names;
}

Recipe parse_recipe(const std::string& text, const std::string& origin) {
    toml::table doc;
    try {
        doc = toml::parse(text, origin);
    } catch (const toml::parse_error& e) {
        std::ostringstream m;
        m << origin << ":" << e.source().begin.line << ": " << e.description();
        throw RecipeError(m.str());
    }
    auto line_of = [&](const toml::node& n) { return static_cast<int>(n.source().begin.line); };
    auto where = [&](const toml::node& n, const std::string& field) {
        return origin + ":" + std::to_string(line_of(n)) + ": field '" + field + "'";
    };
    Recipe r;
    r.origin = origin;
    for (const auto& [k, v] : doc) {
        const std::string key(k.str());
        if (key == "name" || key == "description" || key == "source") {
            if (!v.is_string()) throw RecipeError(where(v, key) + ": expected a string");
            const std::string s = *v.value<std::string>();
            (key == "name" ? r.name : key == "description" ? r.description : r.source) = s;
        } else if (key == "parameters") {
            if (!v.is_table()) throw RecipeError(where(v, key) + ": expected a table");
            for (const auto& [pk, pv] : *v.as_table()) {
                RecipeParams probe;
                probe.update({{std::string(pk.str()), from_toml(pv)}},
                             origin + ":" + std::to_string(line_of(pv)));
            }
            r.parameters = from_toml(v);
        } else if (key == "stage") {
            if (!v.is_array_of_tables())
                throw RecipeError(where(v, key) + ": expected [[stage]] tables");
            for (const auto& sn : *v.as_array()) {
                const auto& t = *sn.as_table();
                StageSpec st;
                st.line = line_of(sn);
                const auto* kind = t.get("kind");
                if (!kind || !kind->is_string())
                    throw RecipeError(origin + ":" + std::to_string(st.line) +
                                      ": stage without a 'kind' string");
                st.kind = *kind->value<std::string>();
                const StageKind& sk = stage_kind(st.kind, where(*kind, "kind"));
                for (const auto& [fk, fv] : t) {
                    const std::string field(fk.str());
                    if (field == "kind") continue;
                    st.fields[field] = from_toml(fv);
                    check_stage_field(sk, field, st.fields[field], where(fv, field));
                }
                check_required_fields(sk, st.fields, origin + ":" + std::to_string(st.line));
                r.stages.push_back(st);
            }
        } else {
            throw RecipeError(where(v, key) + ": unknown key (name, description, source, "
                                              "parameters, stage)");
        }
    }
    if (r.name.empty()) throw RecipeError(origin + ": field 'name': missing");
    if (r.stages.empty()) throw RecipeError(origin + ": no [[stage]]");
    const std::string& first = r.stages.front().kind;
    if (r.source.empty() && first != "lattice" && first != "random_gas")
        throw RecipeError(origin + ":" + std::to_string(r.stages.front().line) +
                          ": the first stage must be 'lattice' or 'random_gas' unless the recipe "
                          "has a source");
    return r;
}

bool needs_fcc_start(const Recipe& recipe) {
    const Recipe* r = &recipe;
    Recipe source;
    // A chain of sources ends at a recipe without one (a cycle would be refused by prepare).
    for (int depth = 0; !r->source.empty() && depth < 32; ++depth) {
        source = load_recipe(r->source);
        r = &source;
    }
    return !r->stages.empty() && r->stages.front().kind == "lattice";
}

void check_sphere_count(const Recipe& recipe, const RecipeParams& params) {
    if (!needs_fcc_start(recipe)) return;
    const int k = static_cast<int>(std::lround(std::cbrt(params.n / 4.0)));
    if (k >= 1 && 4 * k * k * k == params.n) return;
    std::string any;
    for (const auto& name : builtin_recipe_names())
        if (!needs_fcc_start(load_recipe(name))) any += " " + name;
    throw RecipeError(
        "field 'n': recipe " + recipe.name + " starts from the fcc lattice (stage " +
        "'lattice'), so n must be 4 k^3 (500, 1372, 4000, ...), not " + std::to_string(params.n) +
        "; the shipped recipes that take any n:" + (any.empty() ? std::string(" none") : any));
}

Recipe load_recipe(const std::string& name_or_path) {
    for (const auto& b : builtin_recipes())
        if (b.name == name_or_path || b.file == name_or_path)
            return parse_recipe(b.text, "builtin:" + b.file);
    std::ifstream in(name_or_path);
    if (!in) {
        std::string names;
        for (const auto& n : builtin_recipe_names())
            names += " " + n;
        throw RecipeError("'" + name_or_path + "' is neither a shipped recipe (" + names.substr(1) +
                          ") nor a readable recipe file");
    }
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_recipe(ss.str(), name_or_path);
}

md::Options md_options(const RecipeParams& params, bool stress_control) {
    md::Options mo;
    mo.dt_factor = params.dt_factor;
    mo.stress_control = stress_control;
    mo.cell_mass = params.cell_mass;
    mo.cell_mass_factor = params.cell_mass_factor;
    mo.I_max = params.I_max < 0.0 ? std::numeric_limits<double>::infinity() : params.I_max;
    mo.skin = params.skin;
    mo.threads = params.threads;
    return mo;
}

std::string knobs(const RecipeParams& q) {
    std::ostringstream s;
    s << "now dt_factor = " << q.dt_factor << ", zeta = " << q.zeta << ", mu = " << q.mu
      << ", kappa = " << q.kappa_value() << ", P_kPa = " << q.P_kPa
      << ", I_max = " << (q.I_max < 0.0 ? std::string("none") : std::to_string(q.I_max))
      << ", cell_mass = " << q.cell_mass << ", cell_mass_factor = " << q.cell_mass_factor;
    return s.str();
}

std::string knobs(const Packing& p, const RecipeParams& numerics) {
    RecipeParams q = numerics;
    q.zeta = p.material.zeta;
    q.mu = p.material.mu;
    q.kappa = p.material.kappa;
    q.P_kPa = p.pressure_kPa;
    return knobs(q);
}

void require_dissipation(const RecipeParams& q, const std::string& stage) {
    // Without viscous damping, only sliding dissipates: at mu = 0 or mu = inf no contact
    // slides, energy is conserved and the kinetic criterion can never be met.
    if (q.zeta == 0.0 && (q.mu == 0.0 || std::isinf(q.mu)))
        throw RecipeError(stage + ": zeta = 0 with mu = " + (q.mu == 0.0 ? "0" : "inf") +
                          " leaves the dynamics without any dissipation (no damping, no "
                          "sliding): the kinetic energy cannot decay and no equilibrium can be "
                          "reached; give zeta > 0 (the paper's 0.98) or a finite mu > 0");
}

namespace {

/// The first multiple of `block` steps whose time exceeds max_time (the block after which a run
/// that has not stopped fails); the largest long for an infinite max_time.
long step_limit(double max_time, double dt, long block) {
    if (!(max_time / dt < 1e17)) return std::numeric_limits<long>::max();
    auto k = static_cast<long>(max_time / dt) / block;
    while (k > 1 && static_cast<double>((k - 1) * block) * dt > max_time)
        --k;
    while (!(static_cast<double>(k * block) * dt > max_time))
        ++k;
    return k * block;
}

RecipeResult equilibrate_renumbered(const RecipeParams& params, Packing& p, const Hooks& hooks) {
    require_dissipation(params, "equilibrate");
    // Renumbering the spheres (a function of the state alone) at fixed stage steps, the engine
    // made anew after it as a resumed run makes it: a run resumed from a checkpoint (which
    // holds the spheres in the engine's order, with their ids) repeats the uninterrupted one.
    // equilibrate() puts the spheres back in id order.
    const int interval = std::max(1, params.check_interval);
    auto renumber_due = [&](std::uint64_t s) {
        const auto every = static_cast<std::uint64_t>(params.renumber_interval);
        const auto block = static_cast<std::uint64_t>(interval);
        return every > 0 && (s == 0 || (s >= block && s / every != (s - block) / every));
    };
    std::unique_ptr<md::Dynamics> engine;
    double max_rate = 0.0;
    auto make_engine = [&]() -> md::Dynamics& { // the packing holds the whole state
        if (engine) max_rate = std::max(max_rate, engine->max_strain_rate());
        engine.reset(); // the old engine no longer writes the packing
        if (renumber_due(p.progress.stage_steps)) renumber(p, spatial_order(p));
        engine = md::make_dynamics(p, md_options(params, true));
        return *engine;
    };
    make_engine();
    const double dt = engine->dt();
    const auto t0 = Clock::now();
    const std::uint64_t steps_at_start = p.steps;
    EtaEstimator eta;
    RecipeResult res;
    const auto probe_steps = static_cast<std::int64_t>(std::ceil(params.probe_time / dt));
    const md::HealthMonitor health(p, "equilibrate", knobs(params));

    md::RelaxRule rule;
    rule.block = interval;
    const long limit = step_limit(params.max_time, dt, interval);
    const auto done_steps = static_cast<long>(p.progress.stage_steps);
    rule.max_steps = limit > done_steps ? limit - done_steps : 0;
    rule.look = [&](long steps) {
        p.progress.stage_steps = static_cast<std::uint64_t>(done_steps + steps);
        res.report = md::check_equilibrium(p, params.thresholds());
        const bool met = res.report.all_met();
        // Static criteria: forces, moments, stress. The kinetic one alone can be held up by
        // a rattler that flies or spins freely in its cage (nothing damps a free rotation).
        bool static_met = true;
        for (const auto& c : res.report.criteria)
            if (c.name != "kinetic" && !c.met()) static_met = false;
        bool done = false;
        if (p.progress.probe_start >= 0) {
            if (!met)
                p.progress.probe_start = -1;
            else if (static_cast<std::int64_t>(p.progress.stage_steps) - p.progress.probe_start >=
                     probe_steps)
                done = true;
        } else if (static_met) {
            // Velocities to zero (MODEL.md §4); every criterion, kinetic energy included, must then
            // survive probe_time of the dynamics that follows.
            for (auto& x : p.v)
                x.setZero();
            for (auto& x : p.omega)
                x.setZero();
            p.cell.Ldot.setZero();
            p.progress.probe_start = static_cast<std::int64_t>(p.progress.stage_steps);
        }
        if (hooks.progress) {
            Progress pr;
            pr.stage = "equilibrate";
            pr.phi = p.phi();
            pr.stress_error = res.report.get("stress").value;
            pr.kinetic = res.report.get("kinetic").value;
            pr.max_force = res.report.get("force").value;
            pr.time = p.time;
            pr.steps = p.progress.stage_steps;
            pr.elapsed_s = seconds_since(t0);
            double worst = 0.0;
            for (const auto& c : res.report.criteria)
                worst = std::max(worst, std::log10(std::max(c.value, 1e-300) / c.threshold));
            pr.eta_s = eta.update(pr.elapsed_s, worst);
            pr.probing = p.progress.probe_start >= 0;
            hooks.progress(pr);
        }
        if (done) return md::Next::stop;
        return renumber_due(p.progress.stage_steps) ? md::Next::renew : md::Next::go_on;
    };
    if (hooks.checkpoint) rule.checkpoint = [&] { hooks.checkpoint(p); };
    rule.checkpoint_interval_s = hooks.checkpoint_interval_s;
    rule.renew = make_engine; // after the checkpoint
    if (!md::relax(*engine, p, health, rule).stopped) {
        std::ostringstream msg;
        msg << "equilibrate: no equilibrium after " << params.max_time << " tau ("
            << p.progress.stage_steps << " steps); criteria:";
        for (const auto& c : res.report.criteria)
            msg << ' ' << c.name << '=' << c.value << " (< " << c.threshold << ')';
        msg << ". A larger max_time (--max-time) allows more; a kinetic energy that does "
               "not decay needs more damping (zeta), a stress that oscillates a finite "
               "I_max or a larger cell_mass ("
            << knobs(params) << ")";
        throw std::runtime_error(msg.str());
    }
    res.wall_s = seconds_since(t0);
    res.md_steps = p.steps - steps_at_start;
    res.max_strain_rate = std::max(max_rate, engine->max_strain_rate());
    return res;
}

} // namespace

RecipeResult equilibrate(const RecipeParams& params, Packing& p, const Hooks& hooks) {
    // The spheres leave in id order, the run ended or failed (a checkpoint taken inside keeps
    // the engine's order; a resume reads it from its file).
    try {
        RecipeResult r = equilibrate_renumbered(params, p, hooks);
        renumber_by_id(p);
        return r;
    } catch (...) {
        renumber_by_id(p);
        throw;
    }
}

RecipeResult run_recipe(const Recipe& recipe, const RecipeParams& params, Packing& p,
                        const Hooks& hooks) {
    const auto t0 = Clock::now();
    RecipeResult res;
    const std::uint64_t steps0 = p.steps;
    bool equilibrated = false;
    while (p.progress.stage < static_cast<int>(recipe.stages.size())) {
        const StageSpec& s = recipe.stages[p.progress.stage];
        const auto ts = Clock::now();
        const StageKind& kind = stage_kind(s.kind, recipe.origin);
        // The stage's overrides of run parameters (material, loading), over the run's.
        RecipeParams q = params;
        nlohmann::json overrides = nlohmann::json::object();
        for (const auto& [key, value] : s.fields.items())
            if (!kind.find(key)) overrides[key] = value;
        q.update(overrides, recipe.origin + ":" + std::to_string(s.line));
        // A stage starts with the spheres in id order (a source taken from a checkpoint inside
        // equilibrate holds the engine's order); not when resuming inside a stage.
        if (p.progress.stage_steps == 0) renumber_by_id(p);
        const StageContext ctx{kind, s, recipe, params, q, hooks, res, equilibrated};
        StageRecord record{recipe.name, p.progress.stage, s.kind, kind.apply(ctx, p)};
        if (hooks.note) hooks.note(to_text(record));
        // Wall time goes to the notes, not to the file: equal states give equal files.
        if (hooks.note && seconds_since(ts) > 1.0) {
            std::ostringstream m;
            m << s.kind << " took " << std::round(seconds_since(ts)) << " s";
            hooks.note(m.str());
        }
        p.provenance.stages.push_back(std::move(record));
        ++p.progress.stage;
        p.progress.stage_steps = 0;
        p.progress.probe_start = -1;
        if (hooks.checkpoint) hooks.checkpoint(p);
    }
    if (!equilibrated) res.report = md::check_equilibrium(p, params.thresholds());
    res.wall_s = seconds_since(t0);
    res.md_steps = p.steps - steps0;
    return res;
}

} // namespace granpack::protocol
