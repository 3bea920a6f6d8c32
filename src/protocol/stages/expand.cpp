// Stage `expand`: dilate an MD packing and hand it to hard-sphere dynamics.
#include "edmd/stages.hpp"
#include "protocol/stage.hpp"

namespace granpack::protocol {

namespace {

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    const double lambda = c.field("lambda");
    const double kT = c.field("kT");
    edmd::from_md(p, lambda, kT, c.run.seed);
    return {{"lambda", lambda}, {"kT", kT}};
}

} // namespace

const StageKind& stage_expand() {
    static const StageKind k{
        "expand",
        "Positions and cell times `lambda` (which must open every contact), contacts "
        "cleared, Maxwell velocities at `kT` from the run's seed: the hand-over of an MD "
        "packing to hard spheres.",
        {stage_field("lambda", "", 1.005, "(1, inf)", "expansion factor"),
         stage_field("kT", "m a^2/tau^2", 1.0, "(0, inf)", "temperature of the velocities")},
        {},
        apply};
    return k;
}

} // namespace granpack::protocol
