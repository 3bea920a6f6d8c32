// Stage `equilibrate`: stress-controlled MD to the MODEL.md section 4 criteria.
#include "protocol/stage.hpp"

#include <algorithm>

namespace granpack::protocol {

namespace {

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    const RecipeParams& q = c.params;
    // A resumed stage has its material already.
    if (p.progress.stage_steps == 0) set_material(p, q);
    const RecipeResult r = equilibrate(q, p, c.hooks);
    c.result.report = r.report;
    c.result.max_strain_rate = std::max(c.result.max_strain_rate, r.max_strain_rate);
    c.equilibrated = true;
    return {{"P_kPa", q.P_kPa}, {"kappa", q.kappa_value()},
            {"mu", q.mu},       {"I_max", q.I_max},
            {"zeta", q.zeta},   {"md_steps", p.progress.stage_steps},
            {"time", p.time},   {"phi", p.phi()}};
}

} // namespace

const StageKind& stage_equilibrate() {
    static const StageKind k{
        "equilibrate",
        "Stress-controlled MD at the run's material and loading (or this stage's) until every "
        "MODEL.md section 4 criterion holds and still holds `probe_time` after the velocities were "
        "set to zero; fails past `max_time`.",
        {},
        {Scope::material, Scope::loading},
        apply};
    return k;
}

} // namespace granpack::protocol
