// Stage `grow`: Lubachevsky-Stillinger compression of hard spheres at fixed cell.
#include "edmd/stages.hpp"
#include "protocol/stage.hpp"

namespace granpack::protocol {

namespace {

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    edmd::GrowOptions go;
    go.target_phi = c.field("phi");
    go.gamma = c.field("gamma");
    go.max_reduced_pressure = c.field("max_pressure");
    go.record_history = false;
    const edmd::GrowResult g = edmd::grow(p, go);
    std::vector<double> lo, hi, complete, coll;
    for (const auto& x : g.intervals) {
        lo.push_back(x.phi_lo);
        hi.push_back(x.phi_hi);
        complete.push_back(x.complete ? 1.0 : 0.0);
        coll.push_back(x.collisions_per_sphere);
    }
    return {{"gamma", go.gamma},
            {"phi", g.phi},
            {"jammed", g.jammed},
            {"reduced_pressure", g.reduced_pressure},
            {"collisions_per_sphere", g.collisions_per_sphere},
            {"interval_phi_lo", lo},
            {"interval_phi_hi", hi},
            {"interval_complete", complete},
            {"interval_collisions_per_sphere", coll}};
}

} // namespace

const StageKind& stage_grow() {
    static const edmd::GrowOptions defaults;
    static const StageKind k{
        "grow",
        "Lubachevsky-Stillinger compression (MODEL.md section 5): all radii grow at "
        "d sigma/dt = `gamma` v_rms until Phi = `phi` or the reduced pressure exceeds "
        "`max_pressure` (jammed); radii are then scaled back to 1/2. The record counts the "
        "collisions per sphere in each Phi interval (0.49, 0.58, 0.61).",
        {stage_field("phi", "", defaults.target_phi, "(0, 0.7405]", "target solid fraction"),
         stage_field("gamma", "", defaults.gamma, "(0, inf)", "growth rate over v_rms"),
         stage_field("max_pressure", "", defaults.max_reduced_pressure, "(0, inf)",
                     "reduced pressure Z at which the run counts as jammed")},
        {},
        apply};
    return k;
}

} // namespace granpack::protocol
