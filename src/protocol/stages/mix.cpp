// Stage `mix`: elastic hard-sphere collisions at fixed volume (MODEL.md section 5, "mixing").
#include "edmd/stages.hpp"
#include "protocol/stage.hpp"

namespace granpack::protocol {

namespace {

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    const double n = c.field("collisions");
    const edmd::MixResult m = edmd::mix(p, n, c.run.seed);
    return {{"collisions", n},
            {"run_collisions_per_sphere", m.run.collisions_per_sphere},
            {"run_time", m.run.time},
            {"run_reduced_pressure", m.run.reduced_pressure},
            {"run_mean_free_time", m.run.mean_free_time}};
}

} // namespace

const StageKind& stage_mix() {
    static const StageKind k{
        "mix",
        "Elastic hard-sphere dynamics at fixed volume for `collisions` collisions per sphere "
        "(Maxwell velocities at kT = 1 from the run's seed first if the packing is at rest).",
        {stage_field("collisions", "per sphere", 50.0, "[0, inf)", "collisions per sphere")},
        {},
        apply};
    return k;
}

} // namespace granpack::protocol
