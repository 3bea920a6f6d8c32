// Run-health checks (md/health, geometry/state_check): a diverging or impossible run stops with
// a message naming what broke, never with a crash or a silent non-physical result.
#include "edmd/stages.hpp"
#include "fixtures.hpp"
#include "geometry/lattice.hpp"
#include "geometry/renumber.hpp"
#include "geometry/state_check.hpp"
#include "md/engine.hpp"
#include "md/equilibrium.hpp"
#include "md/health.hpp"
#include "protocol/recipe.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

using namespace granpack;

namespace {

/// The message of the BlowUp that `f` throws ("" when it throws none).
template <class F>
std::string blow_up_message(F&& f) {
    try {
        f();
    } catch (const BlowUp& e) {
        return e.what();
    }
    return "";
}

/// A dense frictionless fcc crystal (every neighbour overlapping by h = 0.01 a), shaken.
Packing shaken_crystal() {
    Packing p = test::compressed_fcc(3, 0.01);
    p.material.kappa = 1000.0;
    p.material.zeta = 0.0;
    maxwell_velocities(p, 1e-4, 3);
    return p;
}

} // namespace

TEST(StateCheck, ConsistentContactsOfACompressedCrystal) {
    const Packing p = test::compressed_fcc(2, 0.01);
    const GeometryCheck g = check_geometry(p);
    EXPECT_NEAR(g.max_overlap, 0.02, 1e-12) << "h / R = 0.01 / 0.5";
    EXPECT_EQ(g.overlapping_pairs, 6 * p.size());
    EXPECT_TRUE(g.contacts_consistent()) << g.first_inconsistency;
    EXPECT_FALSE(g.gave_up);
}

TEST(StateCheck, StaleDeflectionMissingContactAndSeparatedPairAreFound) {
    Packing p = test::compressed_fcc(2, 0.01);
    p.contacts[5].h *= 1.5;
    EXPECT_EQ(check_geometry(p).stored_inconsistent, 1u);
    p = test::compressed_fcc(2, 0.01);
    p.contacts.erase(p.contacts.begin() + 3);
    EXPECT_EQ(check_geometry(p).touching_not_stored, 1u);
    EXPECT_EQ(check_geometry(p).stored_inconsistent, 0u);
    p = test::compressed_fcc(2, 0.01);
    // Scale the crystal open: no pair touches any more, every stored contact is stale.
    for (auto& r : p.r)
        r *= 1.1;
    p.cell.L *= 1.1;
    const GeometryCheck g = check_geometry(p);
    EXPECT_EQ(g.stored_inconsistent, p.contacts.size());
    EXPECT_NE(g.first_inconsistency.find("do not touch"), std::string::npos);
}

TEST(StateCheck, SpheresPiledOntoOnePointAreGivenUpOn) {
    Packing p = test::compressed_fcc(3, 0.01);
    for (auto& r : p.r)
        r = Vec3(1.0, 1.0, 1.0);
    const GeometryCheck g = check_geometry(p);
    EXPECT_TRUE(g.gave_up) << "n (n - 1) / 2 overlapping pairs is no packing";
}

TEST(StateCheck, FirstNonFiniteNamesTheField) {
    Packing p = test::compressed_fcc(2, 0.01);
    EXPECT_EQ(first_non_finite(p), "");
    p.omega[4].y() = std::numeric_limits<double>::infinity();
    EXPECT_EQ(first_non_finite(p), "angular velocity of sphere 4");
    p.cell.L.z() = std::nan("");
    EXPECT_EQ(first_non_finite(p), "cell length L_z");
}

TEST(Health, HealthyStatePasses) {
    const Packing p = shaken_crystal();
    const md::HealthMonitor m(p, "test", "knobs");
    EXPECT_EQ(blow_up_message([&] { m.check(p); }), "");
}

TEST(Health, NonFiniteVelocityStopsNamingTheSphereAndTheCure) {
    Packing p = shaken_crystal();
    const md::HealthMonitor m(p, "test", "now dt_factor = 0.1");
    p.v[3].x() = std::nan("");
    const std::string msg = blow_up_message([&] { m.check(p); });
    EXPECT_NE(msg.find("velocity of sphere 3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("lower dt_factor"), std::string::npos) << msg;
    EXPECT_NE(msg.find("now dt_factor = 0.1"), std::string::npos) << msg;
}

TEST(Health, InterpenetratingSpheresStop) {
    // Neighbours overlapping by 0.3 a = 0.6 R: beyond kOverlapRefused.
    const Packing deep = test::compressed_fcc(2, 0.3);
    const md::HealthMonitor m(deep, "test", "");
    const std::string msg = blow_up_message([&] { m.check(deep); });
    EXPECT_NE(msg.find("overlap by 0.6 of the smaller radius"), std::string::npos) << msg;
    EXPECT_NE(msg.find("raise kappa"), std::string::npos) << msg;
    const Packing fine = test::compressed_fcc(2, 0.2); // 0.4 R: allowed
    EXPECT_EQ(blow_up_message([&] { m.check(fine); }), "");
    // Renumbered (as inside equilibrate), the message names the spheres' ids too.
    Packing renumbered = deep;
    std::vector<int> reversed(deep.size());
    for (std::size_t k = 0; k < reversed.size(); ++k)
        reversed[k] = static_cast<int>(reversed.size() - 1 - k);
    renumber(renumbered, reversed);
    const std::string named = blow_up_message([&] { m.check(renumbered); });
    EXPECT_NE(named.find("(ids "), std::string::npos) << named;
    Packing bad = renumbered;
    bad.v[3].x() = std::nan("");
    const std::string which = blow_up_message([&] { m.check(bad); });
    EXPECT_NE(which.find("velocity of sphere 3 (id " + std::to_string(bad.id[3]) + ")"),
              std::string::npos)
        << which;
}

TEST(Health, CollapsingCellAndRunawayKineticEnergyStop) {
    Packing p = shaken_crystal();
    const md::HealthMonitor m(p, "test", "");
    Packing q = p;
    q.cell.L.y() *= 0.05;
    EXPECT_NE(blow_up_message([&] { m.check(q); }).find("cell length L_y"), std::string::npos);
    q = p;
    for (auto& v : q.v)
        v = Vec3(100.0, 0.0, 0.0); // 0.5 m v^2 = 5000 P a^3 per sphere
    EXPECT_NE(blow_up_message([&] { m.check(q); }).find("kinetic energy"), std::string::npos);
}

TEST(Health, UnstableTimeStepIsStoppedBeforeItCrashes) {
    // Leapfrog is unstable beyond omega dt = 2: ten times the default step puts the stiffest
    // modes of this crystal far past it. The run must end in a BlowUp naming the step, never
    // in non-finite positions handed to the pair search or a crash. The control run, at the
    // default step, stays healthy for as many steps.
    for (const double factor : {1.0, 0.1}) {
        Packing p = shaken_crystal();
        md::Options o;
        o.stress_control = false;
        o.dt_factor = factor;
        md::Engine e(p, o);
        const md::HealthMonitor m(p, "test", "");
        const std::string msg = blow_up_message([&] {
            for (int block = 0; block < 50; ++block)
                m.run(e, p, 100);
        });
        if (factor > 0.5) {
            EXPECT_NE(msg.find("blew up at MD step"), std::string::npos) << msg;
        } else {
            EXPECT_EQ(msg, "");
            EXPECT_TRUE(first_non_finite(p).empty());
        }
    }
}

TEST(Health, EquilibrateRefusesARunWithoutDissipation) {
    // zeta = 0 and mu = 0 (no damping, nothing slides) or mu = inf (nothing can slide): the
    // energy is conserved, so the kinetic criterion could never be met.
    const protocol::Recipe rec = protocol::load_recipe("A");
    for (const double mu : {0.0, std::numeric_limits<double>::infinity()}) {
        protocol::RecipeParams q = rec.params();
        q.zeta = 0.0;
        q.mu = mu;
        Packing p = shaken_crystal();
        EXPECT_THROW(protocol::equilibrate(q, p, {}), protocol::RecipeError) << "mu = " << mu;
    }
    protocol::RecipeParams q = rec.params();
    q.zeta = 0.0;
    q.mu = 0.3; // sliding dissipates: allowed
    EXPECT_NO_THROW(protocol::require_dissipation(q, "test"));
}

TEST(Health, EventDrivenStageWithANonFiniteVelocityStops) {
    // A NaN velocity makes every collision time NaN: the event loop must neither hang nor hand
    // the state on; the stage names the field.
    Packing p = fcc_lattice(2, 0.45, 1.0, 5);
    p.v[2].z() = std::nan("");
    const std::string msg = blow_up_message([&] { edmd::mix(p, 2.0, 1); });
    EXPECT_NE(msg.find("of sphere 2 is not finite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("mix"), std::string::npos) << msg;
}
