// Stage `hold`: MD at a fixed cell for a given time, recording the mean pressure.
#include "md/dynamics.hpp"
#include "md/health.hpp"
#include "md/relax.hpp"
#include "protocol/recipe.hpp"
#include "protocol/stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granpack::protocol {

namespace {

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    const auto engine = md::make_dynamics(p, md_options(c.run, false));
    const md::HealthMonitor health(p, "hold", knobs(c.run));
    const auto steps = static_cast<long>(std::ceil(c.field("time") / engine->dt()));
    double sum = 0.0;
    md::RelaxRule rule; // the hold's rule: its time, nothing else
    rule.block = std::max(1, c.run.check_interval);
    rule.max_steps = steps;
    rule.look = [](long) { return md::Next::go_on; };
    rule.each_step = [&](const md::Dynamics& e) { sum += e.last_stress().pressure(); };
    md::relax(*engine, p, health, rule);
    p.progress.stage_steps = static_cast<std::uint64_t>(steps);
    return {{"time", c.field("time")},
            {"md_steps", static_cast<std::uint64_t>(steps)},
            {"mean_pressure", steps ? sum / static_cast<double>(steps) : 0.0}};
}

} // namespace

const StageKind& stage_hold() {
    static const StageKind k{
        "hold",
        "MD at a fixed cell (no stress control) with the packing's material for `time`; "
        "records the mean pressure over the hold (units of P).",
        {stage_field("time", "tau", 1.0, "(0, inf)", "duration of the hold")},
        {},
        apply};
    return k;
}

} // namespace granpack::protocol
