// Stage `set`: change the material (friction, damping, Poisson ratio) of a packing at once.
#include "protocol/stage.hpp"

namespace granpack::protocol {

namespace {

std::vector<NamedValue> apply(const StageContext& c, Packing& p) {
    set_material(p, c.params);
    return {{"mu", c.params.mu}, {"zeta", c.params.zeta}, {"nu", c.params.nu}};
}

} // namespace

const StageKind& stage_set() {
    static const StageKind k{
        "set",
        "The material of the run (or of this stage's mu, zeta, nu) on the packing; a lower "
        "friction projects the tangential forces onto the new Coulomb circle at once (MODEL.md "
        "§2).",
        {},
        {Scope::material},
        apply};
    return k;
}

} // namespace granpack::protocol
