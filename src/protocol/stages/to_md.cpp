// Stage `to_md`: hand a hard-sphere configuration over to soft-sphere MD.
#include "edmd/stages.hpp"
#include "protocol/stage.hpp"

namespace granpack::protocol {

namespace {

std::vector<NamedValue> apply(const StageContext&, Packing& p) {
    edmd::to_md(p);
    return {};
}

} // namespace

const StageKind& stage_to_md() {
    static const StageKind k{"to_md",
                             "Velocities and angular velocities set to zero, contacts cleared: "
                             "the hand-over to soft-sphere MD.",
                             {},
                             {},
                             apply};
    return k;
}

} // namespace granpack::protocol
