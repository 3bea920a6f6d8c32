#include "protocol/treatment2.hpp"

#include "md/dynamics.hpp"
#include "md/health.hpp"
#include "md/relax.hpp"
#include "protocol/recipe.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

namespace granpack::protocol {

using analysis::Backbone;
using analysis::TreatmentII;

TreatmentII treatment_II(const Packing& p, const Backbone& b, const TreatmentIIOptions& opt) {
    TreatmentII t;
    t.n = b.n;
    t.rattler = b.rattler;
    t.n_rattlers = b.n_rattlers;
    t.z = b.z;
    t.x0 = b.x0;
    t.packing = p;
    Packing& q = t.packing;
    q.material.mu = 0.0; // frictionless dynamics (MODEL.md section 7)
    q.v.assign(q.size(), Vec3::Zero());
    q.omega.assign(q.size(), Vec3::Zero());
    q.cell.Ldot = Vec3::Zero();
    // Tangential histories mean nothing without friction.
    for (auto& c : q.contacts)
        c.T = Vec3::Zero();
    t.push = opt.force * (b.mean_force > 0.0 ? b.mean_force : 1.0);

    if (t.n_rattlers > 0) {
        md::Modes modes;
        modes.frozen.assign(q.size(), 0);
        modes.external_force.assign(q.size(), Vec3::Zero());
        std::mt19937_64 rng(opt.seed);
        std::normal_distribution<double> g(0.0, 1.0);
        std::vector<int> moving;
        for (int i = 0; i < t.n; ++i) {
            if (!b.rattler[i]) {
                modes.frozen[i] = 1;
                continue;
            }
            moving.push_back(i);
            Vec3 u;
            do
                u = Vec3(g(rng), g(rng), g(rng));
            while (u.squaredNorm() < 1e-12);
            modes.external_force[i] = t.push * u.normalized();
        }
        // The numerics of every run (time step, skin) at their defaults; the cell is held.
        const auto eng = md::make_dynamics(q, md_options(RecipeParams{}, false), std::move(modes));
        const md::HealthMonitor health(q, "treatment II",
                                       "frictionless, fixed cell, zeta = " +
                                           std::to_string(q.material.zeta));
        std::vector<int> count(q.size());
        md::RelaxRule rule; // until every rattler rests
        rule.block = opt.check_every;
        rule.max_steps = opt.max_steps;
        rule.look = [&](long steps) {
            t.steps = steps;
            std::fill(count.begin(), count.end(), 0);
            for (const auto& c : q.contacts) {
                ++count[c.i];
                ++count[c.j];
            }
            std::vector<int> still;
            for (int i : moving) {
                const double vmax = opt.rest_velocity * std::sqrt(t.push / q.mass(i));
                const Vec3 F = eng->force()[i] + eng->modes().external_force[i];
                if (count[i] >= opt.min_contacts && F.norm() < opt.rest_force * t.push &&
                    q.v[i].norm() < vmax) {
                    eng->freeze(i); // at rest: from now on a support for the others
                    q.v[i].setZero();
                } else {
                    still.push_back(i);
                }
            }
            moving.swap(still);
            return moving.empty() ? md::Next::stop : md::Next::go_on;
        };
        md::relax(*eng, q, health, rule);
        eng->sync_contacts();
        t.n_resting = t.n_rattlers - static_cast<int>(moving.size());
        t.all_rest = moving.empty();
    } else {
        t.all_rest = true;
    }

    analysis::count_treatment_II(p, b, t);
    return t;
}

analysis::TreatmentII treatment_II(const Packing& p, const analysis::Options& ao,
                                   const TreatmentIIOptions& opt) {
    return treatment_II(p, analysis::find_backbone(p, ao.rattler_tolerance, ao.min_contacts), opt);
}

} // namespace granpack::protocol
