// Stage `hold`: MD at a fixed cell for a given time, recording the mean pressure.
#include "md/engine.hpp"
#include "md/health.hpp"
#include "protocol/recipe.hpp"
#include "protocol/stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granpack::protocol {

namespace {

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    md::Engine engine(p, md_options(c.run, false));
    const md::HealthMonitor health(p, "hold", knobs(c.run));
    const auto steps = static_cast<std::uint64_t>(std::ceil(c.field("time") / engine.dt()));
    const std::uint64_t interval = static_cast<std::uint64_t>(std::max(1, c.run.check_interval));
    double sum = 0.0;
    for (std::uint64_t s = 0; s < steps; ++s) {
        engine.step();
        sum += engine.last_stress().pressure();
        if ((s + 1) % interval == 0) {
            engine.sync_contacts();
            health.check(p);
        }
    }
    engine.sync_contacts();
    health.check(p);
    p.progress.stage_steps = steps;
    return {{"time", c.field("time")},
            {"md_steps", steps},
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
