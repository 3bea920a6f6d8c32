// The peer benchmark's one definition (protocol/peer_benchmark.hpp): its engine options come
// from the parameter table through md_options and are those the benchmark always ran with
// (dt = 2.5e-4 exactly, as the peer inputs; M = the total particle mass; no strain-rate cap).
#include "md/engine.hpp"
#include "protocol/peer_benchmark.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace granpack;

TEST(PeerBenchmark, OptionsAreTheInputsOnes) {
    const protocol::RecipeParams q = protocol::peer_params(500, 2, 0.1, 5000);
    Packing p = protocol::peer_gas(q);
    const md::Options o = protocol::peer_options(q);
    EXPECT_EQ(o.dt, protocol::peer_dt); // the peers' step itself, derived from md_options
    EXPECT_EQ(o.dt_factor, protocol::RecipeParams{}.dt_factor);
    EXPECT_TRUE(o.stress_control);
    EXPECT_EQ(o.cell_mass, 0.0);
    EXPECT_EQ(o.cell_mass_factor, 1.0);
    EXPECT_TRUE(std::isinf(o.I_max));
    EXPECT_EQ(o.skin, 0.1);
    EXPECT_EQ(o.threads, 2);
    EXPECT_EQ(p.size(), 500u);
    EXPECT_EQ(p.material.mu, 0.3);
    EXPECT_EQ(p.material.nu, 0.3);
    EXPECT_EQ(p.material.zeta, 0.98);
    EXPECT_EQ(p.material.kappa, std::cbrt(7.70e6 * 7.70e6));
    EXPECT_TRUE(p.material.paper_tangential_law());
    const md::Engine e(p, o);
    EXPECT_EQ(e.dt(), protocol::peer_dt);
}

TEST(PeerBenchmark, RejectsACountThatIsNotFcc) {
    EXPECT_THROW(protocol::peer_params(501, 1, 0.1, 0), std::invalid_argument);
}
