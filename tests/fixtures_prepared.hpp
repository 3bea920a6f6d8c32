#pragma once
// Shared test fixtures that run the shipped recipes (link granpack_protocol): small packings
// prepared from scratch the way `granpack prepare` makes them. Hand-made packings are in
// fixtures.hpp.
#include "geometry/packing.hpp"
#include "protocol/recipe.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>
#include <utility>

namespace granpack::test {

/// A packing made by a shipped recipe, with the run's result (its equilibrium report).
struct Prepared {
    Packing p;
    protocol::RecipeResult result;
};

/// The shipped recipe `state` run from scratch with n spheres and `seed`, its other
/// parameters the recipe's, changed by `edit` where given.
inline Prepared prepare_state(const std::string& state, int n, std::uint64_t seed,
                              const std::function<void(protocol::RecipeParams&)>& edit = {}) {
    const protocol::Recipe rec = protocol::load_recipe(state);
    protocol::RecipeParams par = rec.params();
    par.n = n;
    par.seed = seed;
    if (edit) edit(par);
    Prepared out;
    out.result = protocol::run_recipe(rec, par, out.p, {});
    return out;
}

/// prepare_state's packing; a test failure when the run ended out of equilibrium.
inline Packing equilibrated(const std::string& state, int n, std::uint64_t seed,
                            const std::function<void(protocol::RecipeParams&)>& edit = {}) {
    Prepared prep = prepare_state(state, n, seed, edit);
    EXPECT_TRUE(prep.result.report.all_met())
        << state << " n " << n << " seed " << seed << " not in equilibrium";
    return std::move(prep.p);
}

} // namespace granpack::test
