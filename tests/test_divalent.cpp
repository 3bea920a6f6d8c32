// The divalent stability test of the paper's appendix D: the MD switch that forbids
// new contacts, and a small frictional packing whose divalent spheres are driven along their
// rolling mechanism.
#include "analysis/backbone.hpp"
#include "md/engine.hpp"
#include "protocol/divalent_test.hpp"
#include "protocol/recipe.hpp"

#include "fixtures.hpp"
#include "fixtures_prepared.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace granpack;

namespace {

/// Two equal spheres on the x axis in a large fixed cell, `gap` apart, approaching at v0.
Packing approaching_pair(double gap, double v0) {
    return test::head_on_pair(gap, v0, 1000.0, 0.3, 0.0);
}

double separating_speed_after(Packing p, bool no_new, double time) {
    md::Options o;
    o.stress_control = false;
    o.dt = 1e-3;
    o.skin = 0.3;
    {
        md::Engine first(p, o);
        first.step(); // contacts that touch at the start now carry a history
        first.sync_contacts();
    }
    md::Modes modes;
    modes.no_new_contacts = no_new;
    md::Engine e(p, o, modes); // seeded from p.contacts: the touching pair keeps its history
    e.run(static_cast<long>(time / o.dt) - 1);
    return p.v[1].x() - p.v[0].x();
}

} // namespace

TEST(NoNewContacts, ApproachingSpheresPassThroughButTouchingOnesStillRepel) {
    // 0.05 a apart, closing at 0.1 a/tau: they meet at t = 0.5 tau.
    const Packing apart = approaching_pair(0.05, 0.1);
    // Elastic bounce: the closing speed 0.1 becomes an opening speed 0.1.
    EXPECT_NEAR(separating_speed_after(apart, false, 3.0), 0.1, 1e-3);
    // No new contact: they pass through each other untouched.
    EXPECT_DOUBLE_EQ(separating_speed_after(apart, true, 3.0), -0.1);
    // Touching at the start (overlap 1e-3 a, at rest): the contact exists and pushes them
    // apart even when new contacts are forbidden.
    const Packing touching = approaching_pair(-1e-3, 0.0);
    EXPECT_GT(separating_speed_after(touching, true, 1.0), 1e-3);
}

TEST(DivalentTest, DrivenSphereRollsFreelyAlongItsMechanismAndTheRunsReport) {
    test::Prepared prep = test::prepare_state("D", 256, 3);
    ASSERT_TRUE(prep.result.report.all_met());
    Packing& p = prep.p;

    protocol::DivalentTestOptions o;
    o.count = 2;
    o.time = 1.0;
    o.trace_interval = 0.1;
    const protocol::DivalentTestResult r = protocol::divalent_test(p, o);
    ASSERT_GT(r.divalent, 0) << "this sample should have divalent spheres";
    ASSERT_EQ(static_cast<int>(r.cases.size()), std::min(2, r.divalent));
    if (r.cases.size() == 2) {
        EXPECT_GE(r.cases[0].force, r.cases[1].force);
    }
    for (const auto& c : r.cases) {
        // w0 from the centrifugal force: 2 m w0^2 D = 1e-4 |F|.
        const double m = p.mass(c.sphere);
        EXPECT_NEAR(2.0 * m * c.w0 * c.w0 * c.D / (c.force * r.mean_N), o.centrifugal, 1e-12);
        EXPECT_NEAR(c.speed, c.w0 * c.D, 1e-12 * c.speed);
        // A mechanism costs nothing to first order: the sphere coasts at w0 D at first. A
        // motion the contacts resist would be turned back within the period of a contact
        // (~0.03 tau here), leaving a displacement far below speed x t.
        const auto& run = c.without_new;
        ASSERT_GE(run.trace_t.size(), 4u);
        for (std::size_t k = 1; k < 4; ++k) {
            const double coast = c.speed * run.trace_t[k];
            EXPECT_NEAR(run.trace_displacement[k], coast, 0.1 * coast)
                << "sphere " << c.sphere << " at t = " << run.trace_t[k];
        }
        EXPECT_EQ(run.contacts_gained, 0) << "no contact may form when they are forbidden";
        EXPECT_FALSE(run.new_contacts);
        EXPECT_TRUE(c.with_new.new_contacts);
        EXPECT_LT(std::abs(run.delta_phi), 1e-6);
    }
    // The control run is not driven: the sphere stays where it was.
    EXPECT_FALSE(r.control.driven);
    EXPECT_LT(r.control.max_displacement, 0.01 * r.cases[0].speed * o.time);
    const nlohmann::json j = protocol::to_json(r, o);
    EXPECT_EQ(j["cases"].size(), r.cases.size());
    EXPECT_TRUE(j["cases"][0]["without_new_contacts"].contains("held"));
}

TEST(DivalentTest, FrictionlessPackingIsRefusedWithAReason) {
    Packing p = approaching_pair(0.05, 0.0);
    p.material.mu = 0.0;
    try {
        protocol::divalent_test(p);
        FAIL() << "a frictionless packing has no rolling mechanisms";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("frictionless"), std::string::npos);
    }
}
