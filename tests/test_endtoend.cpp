// Small end-to-end packings checked against the paper's figures: frictionless
// samples at kappa = 39000 (state A) and mu = 0.3 samples at kappa = 181000 (state D).
#include "analysis/backbone.hpp"
#include "md/equilibrium.hpp"
#include "protocol/recipe.hpp"

#include "fixtures_prepared.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace granpack;

namespace {

/// An equilibrated sample of 500 spheres of state A at kappa = 39000 or D at 181000.
Packing prepare(const std::string& state, std::uint64_t seed) {
    return test::equilibrated(state, 500, seed, [&](protocol::RecipeParams& par) {
        par.kappa = state == "A" ? 39000.0 : 181000.0;
    });
}

} // namespace

TEST(EndToEnd, FrictionlessSamplesAreIsostaticNearRandomClosePacking) {
    double phi_sum = 0.0;
    for (std::uint64_t seed : {1, 2, 3}) {
        const Packing p = prepare("A", seed);
        const auto b = analysis::find_backbone(p);
        std::printf("A n=500 seed %llu: Phi = %.5f  z* = %.4f  x0 = %.2f %%\n",
                    static_cast<unsigned long long>(seed), p.phi(), b.z_star, 100 * b.x0);
        // z* < 6 would mean a rattler or tolerance bug; above 6.15 the packing is not the
        // nearly isostatic one of the rigid limit.
        EXPECT_GE(b.z_star, 6.0) << "seed " << seed;
        EXPECT_LE(b.z_star, 6.15) << "seed " << seed;
        phi_sum += p.phi();
    }
    const double phi_mean = phi_sum / 3.0;
    EXPECT_GE(phi_mean, 0.62);
    EXPECT_LE(phi_mean, 0.645);
}

TEST(EndToEnd, FrictionalSamplesAreLoose) {
    for (std::uint64_t seed : {1, 2}) {
        const Packing p = prepare("D", seed);
        const auto b = analysis::find_backbone(p);
        std::printf("D n=500 seed %llu: Phi = %.5f  z* = %.4f  x0 = %.2f %%\n",
                    static_cast<unsigned long long>(seed), p.phi(), b.z_star, 100 * b.x0);
        EXPECT_GE(p.phi(), 0.575) << "seed " << seed;
        EXPECT_LE(p.phi(), 0.605) << "seed " << seed;
    }
}
