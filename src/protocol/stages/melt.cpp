// Stage `melt`: event-driven hard spheres at fixed volume until the crystal is gone.
#include "edmd/stages.hpp"
#include "protocol/stage.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace granpack::protocol {

namespace {

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    edmd::MeltOptions mo;
    // The global Q6 of a liquid is not 0 but ~ 1/sqrt(bonds) (~4 n bonds at d_c = 1.4,
    // Phi = 0.45): small samples stop at three times that noise level.
    mo.q6_liquid = std::max(c.field("q6"), 3.0 / std::sqrt(4.0 * static_cast<double>(p.size())));
    mo.bond_cutoff = c.field("dc");
    // At least this many collisions per sphere, whatever Q6 says: a small sample's Q6 can dip
    // to the noise level while crystalline patches survive and regrow.
    mo.min_collisions_per_sphere = c.field("min_collisions");
    mo.max_collisions_per_sphere = c.field("max_collisions");
    const edmd::MeltResult m = edmd::melt(p, mo);
    if (!m.melted) {
        std::ostringstream msg;
        msg << "melt: global Q6 still " << m.q6 << " after " << m.collisions_per_sphere
            << " collisions per sphere";
        throw std::runtime_error(msg.str());
    }
    return {{"q6_initial", m.q6_initial},
            {"q6", m.q6},
            {"collisions_per_sphere", m.collisions_per_sphere},
            {"reduced_pressure", m.last.reduced_pressure}};
}

} // namespace

const StageKind& stage_melt() {
    static const edmd::MeltOptions defaults;
    static const StageKind k{
        "melt",
        "Elastic hard-sphere dynamics at fixed volume (MODEL.md section 5) until the global Q6 "
        "falls below `q6` (at least three times its noise level 1/sqrt(4 n)) after at least "
        "`min_collisions` collisions per sphere; fails past `max_collisions`.",
        {stage_field("q6", "", defaults.q6_liquid, "[0, 1]", "global Q6 of the liquid"),
         stage_field("dc", "a", defaults.bond_cutoff, "(0, inf)", "bond cut-off of Q6"),
         stage_field("min_collisions", "per sphere", 50.0, "[0, inf)",
                     "collisions per sphere at least"),
         stage_field("max_collisions", "per sphere", defaults.max_collisions_per_sphere, "(0, inf)",
                     "give up beyond this")},
        {},
        apply};
    return k;
}

} // namespace granpack::protocol
