// The one relaxation loop (md::relax) and the cell control of the engine seam (md::Dynamics):
// the order of look, checkpoint and renewal; the step budget; a strain-rate-controlled axis
// following its rate exactly while the others stay as they are.
#include "fixtures.hpp"
#include "md/dynamics.hpp"
#include "md/engine.hpp"
#include "md/relax.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

using namespace granpack;

namespace {

/// A frictionless fcc crystal, each contact compressed by 0.01, with small random velocities:
/// a state that moves but stays healthy.
Packing crystal() {
    Packing p = test::compressed_fcc(2, 0.01);
    p.material.kappa = 1000.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        p.v[i] = 1e-3 * Vec3(std::sin(1.0 + i), std::cos(2.0 * i), std::sin(3.0 * i + 0.5));
    return p;
}

md::Options fixed_cell() {
    md::Options o;
    o.stress_control = false;
    return o;
}

} // namespace

TEST(Relax, MaxStepsCutTheLastBlockAndEveryStepIsSeen) {
    Packing p = crystal();
    const auto e = md::make_dynamics(p, fixed_cell());
    const md::HealthMonitor health(p, "test", "");
    std::vector<long> looks;
    long each = 0;
    md::RelaxRule rule;
    rule.block = 7;
    rule.max_steps = 30;
    rule.look = [&](long s) {
        looks.push_back(s);
        return md::Next::go_on;
    };
    rule.each_step = [&](const md::Dynamics&) { ++each; };
    const md::RelaxOutcome out = md::relax(*e, p, health, rule);
    EXPECT_FALSE(out.stopped);
    EXPECT_EQ(out.steps, 30);
    EXPECT_EQ(looks, (std::vector<long>{7, 14, 21, 28, 30}));
    EXPECT_EQ(each, 30);
    EXPECT_EQ(p.steps, 30u);
}

TEST(Relax, TheRuleStopsAndTheCheckpointAndRenewalFollowTheLook) {
    Packing p = crystal();
    std::unique_ptr<md::Dynamics> e = md::make_dynamics(p, fixed_cell());
    const md::HealthMonitor health(p, "test", "");
    std::vector<std::string> log;
    md::RelaxRule rule;
    rule.block = 5;
    rule.max_steps = 1000;
    rule.checkpoint_interval_s = 0.0; // after every look that goes on
    rule.look = [&](long s) {
        log.push_back("look " + std::to_string(s));
        if (s == 15) return md::Next::stop;
        return s == 5 ? md::Next::renew : md::Next::go_on;
    };
    rule.checkpoint = [&] { log.push_back("checkpoint " + std::to_string(p.steps)); };
    rule.renew = [&]() -> md::Dynamics& {
        log.push_back("renew");
        e = md::make_dynamics(p, fixed_cell());
        return *e;
    };
    const md::RelaxOutcome out = md::relax(*e, p, health, rule);
    EXPECT_TRUE(out.stopped);
    EXPECT_EQ(out.steps, 15);
    EXPECT_EQ(log, (std::vector<std::string>{"look 5", "checkpoint 5", "renew", "look 10",
                                             "checkpoint 10", "look 15"}));
    // A renewal without RelaxRule::renew is a caller's error, said so.
    rule.renew = nullptr;
    rule.look = [](long) { return md::Next::renew; };
    EXPECT_THROW(md::relax(*e, p, health, rule), std::logic_error);
}

TEST(Relax, AZeroBudgetRunsNothingAndABadRuleIsRefused) {
    Packing p = crystal();
    const auto e = md::make_dynamics(p, fixed_cell());
    const md::HealthMonitor health(p, "test", "");
    md::RelaxRule rule;
    rule.look = [](long) { return md::Next::go_on; };
    EXPECT_FALSE(md::relax(*e, p, health, rule).stopped);
    EXPECT_EQ(p.steps, 0u);
    rule.block = 0;
    rule.max_steps = 10;
    EXPECT_THROW(md::relax(*e, p, health, rule), std::invalid_argument);
    rule.block = 1;
    rule.look = nullptr;
    EXPECT_THROW(md::relax(*e, p, health, rule), std::invalid_argument);
}

TEST(CellControl, AStrainRateAxisFollowsItsRateAndTheFixedOnesStay) {
    // Leapfrog of L' = r L: each drift multiplies L_z by (1 + r dt), so after n steps
    // L_z = L0 (1 + r dt)^n; the fixed axes keep their bits.
    Packing p = crystal();
    const Vec3 L0 = p.cell.L;
    const auto e = md::make_dynamics(p, fixed_cell());
    const double rate = -2e-3;
    e->set_axis(2, {md::AxisControl::Kind::strain_rate, rate});
    const long n = 400;
    e->run(n);
    EXPECT_EQ(p.cell.L.x(), L0.x());
    EXPECT_EQ(p.cell.L.y(), L0.y());
    const double expected = L0.z() * std::pow(1.0 + rate * e->dt(), static_cast<double>(n));
    EXPECT_NEAR(p.cell.L.z() / expected, 1.0, 1e-12);
    EXPECT_NEAR(p.cell.Ldot.z() / p.cell.L.z(), rate, 1e-15);
    EXPECT_NEAR(e->max_strain_rate(), std::abs(rate), 1e-15);
    // Compressed along z, the crystal pushes harder along z than across.
    const Eigen::Matrix3d s = e->last_stress().total();
    EXPECT_GT(s(2, 2), s(0, 0));
    // Fixed again: the length stays where it is.
    e->set_axis(2, {});
    const double Lz = p.cell.L.z();
    e->run(50);
    EXPECT_EQ(p.cell.L.z(), Lz);
    EXPECT_THROW(e->set_axis(3, {}), std::invalid_argument);
    EXPECT_THROW(e->set_axis(0, {md::AxisControl::Kind::stress, std::nan("")}),
                 std::invalid_argument);
}

TEST(CellControl, StressControlFromTheOptionsIsEveryAxisAtThePressureTarget) {
    Packing p = crystal();
    md::Options o;
    o.stress_control = true;
    const auto e = md::make_dynamics(p, o);
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(e->axis(a).kind, md::AxisControl::Kind::stress);
        EXPECT_EQ(e->axis(a).value, p.pressure_target);
    }
    const auto f = md::make_dynamics(p, fixed_cell());
    for (int a = 0; a < 3; ++a)
        EXPECT_EQ(f->axis(a).kind, md::AxisControl::Kind::fixed);
}
