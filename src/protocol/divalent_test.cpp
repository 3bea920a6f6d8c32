// protocol/ owns the assembling procedures of MODEL.md section 6 as recipes of stages, and the
// numerical experiments that drive a packing (the divalent stability test of appendix D).
#include "protocol/divalent_test.hpp"

#include "analysis/backbone.hpp"
#include "analysis/forces.hpp"
#include "md/dynamics.hpp"
#include "md/equilibrium.hpp"
#include "md/health.hpp"
#include "md/relax.hpp"
#include "protocol/recipe.hpp"
#include "rigidity/framework.hpp"
#include "rigidity/mechanisms.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

namespace granpack::protocol {

namespace {

using PairSet = std::set<std::pair<int, int>>;

PairSet touching_pairs(const Packing& p) {
    PairSet s;
    for (const auto& c : p.contacts)
        if (c.h > 0.0) s.emplace(c.i, c.j);
    return s;
}

PairSet sliding_pairs(const Packing& p) {
    PairSet s;
    for (const auto& c : p.contacts)
        if (analysis::at_coulomb_limit(c, p.material.mu)) s.emplace(c.i, c.j);
    return s;
}

/// What every run is compared with: the contacts of the packing before any drive.
struct StartContacts {
    PairSet backbone; ///< force-carrying backbone contacts
    PairSet touching; ///< every contact
    PairSet sliding;  ///< at the Coulomb limit
};

DivalentRun drive(const Packing& start, const StartContacts& s0,
                  const rigidity::DivalentMechanism& m, double w0, bool new_contacts,
                  const DivalentTestOptions& o) {
    DivalentRun run;
    run.new_contacts = new_contacts;
    run.driven = w0 > 0.0;
    Packing p = start;
    const int i = m.sphere;
    p.v[i] += w0 * m.velocity;
    p.omega[i] += w0 * m.rotation;
    run.sliding_start = static_cast<int>(s0.sliding.size());
    const double phi0 = p.phi();
    const Vec3 r0 = p.r[i];
    const auto& ca = p.contacts[m.contact_a];
    const auto& cb = p.contacts[m.contact_b];
    const std::pair<int, int> own[2] = {{ca.i, ca.j}, {cb.i, cb.j}};

    RecipeParams rp; // the recipes' numerics (cell mass included), this test's time step
    rp.dt_factor = o.dt_factor;
    rp.threads = o.threads;
    md::Modes modes;
    modes.no_new_contacts = !new_contacts;
    const auto engine = md::make_dynamics(p, md_options(rp, true), modes);
    const md::HealthMonitor health(p, "divalent test", knobs(p, rp));
    const int every = std::max(1, o.check_every);
    double next_trace = 0.0;
    md::RelaxRule rule; // for the test's time, or until the sphere has rolled off
    rule.block = every;
    rule.max_steps = static_cast<long>(std::ceil(o.time / engine->dt()));
    rule.look = [&](long steps) {
        run.steps = steps;
        const double d = p.cell.branch(r0, p.r[i]).norm();
        run.max_displacement = std::max(run.max_displacement, d);
        run.final_displacement = d;
        const double t = static_cast<double>(run.steps) * engine->dt();
        if (t >= next_trace) {
            run.trace_t.push_back(t);
            run.trace_displacement.push_back(d);
            next_trace += o.trace_interval;
        }
        // Rolled off: no need to follow it further.
        run.rolled_away = run.max_displacement > o.max_displacement;
        return run.rolled_away ? md::Next::stop : md::Next::go_on;
    };
    md::relax(*engine, p, health, rule);
    run.final_speed = p.v[i].norm();
    const double speed0 = w0 * m.velocity.norm();
    run.stopped = !run.rolled_away && run.final_speed <= o.rest_fraction * speed0;
    engine->sync_contacts();
    const PairSet end = touching_pairs(p);
    run.contacts_kept = end.count(own[0]) && end.count(own[1]);
    for (const auto& b : s0.backbone)
        run.backbone_contacts_lost += !end.count(b);
    for (const auto& e : end)
        run.contacts_gained += !s0.touching.count(e);
    const PairSet sliding1 = sliding_pairs(p);
    run.sliding_end = static_cast<int>(sliding1.size());
    for (const auto& s : sliding1)
        run.newly_sliding += !s0.sliding.count(s);
    run.delta_phi = p.phi() - phi0;
    run.kinetic_end = md::kinetic_energy_per_particle(p);
    run.held =
        run.stopped && std::abs(run.delta_phi) <= o.phi_tolerance &&
        run.backbone_contacts_lost <= o.lost_fraction * static_cast<double>(s0.backbone.size());
    return run;
}

} // namespace

DivalentTestResult divalent_test(const Packing& p, const DivalentTestOptions& o) {
    if (p.material.frictionless())
        throw std::invalid_argument(
            "divalent-test: the packing is frictionless; divalent rolling needs friction");
    if (o.count < 1) throw std::invalid_argument("divalent-test: --count must be at least 1");
    if (!(o.centrifugal > 0.0))
        throw std::invalid_argument("divalent-test: --centrifugal must be positive");
    DivalentTestResult r;
    r.n = static_cast<int>(p.size());
    const analysis::Backbone b = analysis::find_backbone(p);
    r.mean_N = b.mean_force;
    const rigidity::Framework f = rigidity::backbone_framework(p, b);
    const rigidity::SparseMatrix G = rigidity::rigidity_matrix(p, f);
    const rigidity::MechanismCount mc = rigidity::count_mechanisms(p, f, G);
    r.divalent = mc.divalent;

    StartContacts s0;
    for (std::size_t k = 0; k < p.contacts.size(); ++k)
        if (b.contact_in_backbone[k] && p.contacts[k].N > 0.0)
            s0.backbone.emplace(p.contacts[k].i, p.contacts[k].j);
    s0.touching = touching_pairs(p);
    s0.sliding = sliding_pairs(p);

    // Candidates: mechanisms in ker G, by decreasing contact force.
    auto force_of = [&](const rigidity::DivalentMechanism& m) {
        const auto& a = p.contacts[m.contact_a];
        const auto& c = p.contacts[m.contact_b];
        return std::max(std::hypot(a.N, a.T.norm()), std::hypot(c.N, c.T.norm()));
    };
    std::vector<const rigidity::DivalentMechanism*> cand;
    for (const auto& m : mc.mechanisms)
        if (m.in_kernel) cand.push_back(&m);
    std::stable_sort(cand.begin(), cand.end(),
                     [&](auto* x, auto* y) { return force_of(*x) > force_of(*y); });
    if (static_cast<int>(cand.size()) > o.count) cand.resize(o.count);

    for (const auto* m : cand) {
        DivalentCase c;
        c.sphere = m->sphere;
        const auto& ca = p.contacts[m->contact_a];
        const auto& cb = p.contacts[m->contact_b];
        c.neighbours[0] = ca.i == m->sphere ? ca.j : ca.i;
        c.neighbours[1] = cb.i == m->sphere ? cb.j : cb.i;
        const double F = force_of(*m);
        c.force = r.mean_N > 0.0 ? F / r.mean_N : 0.0;
        c.tan_alpha = m->tan_alpha;
        c.D = m->D;
        // Centrifugal force of the rolling: the centre turns at 2 w0 about the line of the
        // contact points, at distance D/2, so m (w0 D)^2 / (D/2) = 2 m w0^2 D.
        c.w0 = std::sqrt(o.centrifugal * F / (2.0 * p.mass(m->sphere) * m->D));
        c.speed = c.w0 * m->velocity.norm();
        c.with_new = drive(p, s0, *m, c.w0, true, o);
        c.without_new = drive(p, s0, *m, c.w0, false, o);
        r.cases.push_back(c);
    }
    if (!cand.empty()) r.control = drive(p, s0, *cand.front(), 0.0, true, o);
    return r;
}

namespace {
nlohmann::json run_json(const DivalentRun& r) {
    return {{"new_contacts", r.new_contacts},
            {"driven", r.driven},
            {"held", r.held},
            {"stopped", r.stopped},
            {"rolled_away", r.rolled_away},
            {"final_speed", r.final_speed},
            {"trace", {{"t", r.trace_t}, {"displacement", r.trace_displacement}}},
            {"contacts_kept", r.contacts_kept},
            {"max_displacement", r.max_displacement},
            {"final_displacement", r.final_displacement},
            {"delta_phi", r.delta_phi},
            {"backbone_contacts_lost", r.backbone_contacts_lost},
            {"contacts_gained", r.contacts_gained},
            {"sliding_start", r.sliding_start},
            {"sliding_end", r.sliding_end},
            {"newly_sliding", r.newly_sliding},
            {"kinetic_end", r.kinetic_end},
            {"steps", r.steps}};
}
} // namespace

nlohmann::json to_json(const DivalentTestResult& r, const DivalentTestOptions& o) {
    nlohmann::json cases = nlohmann::json::array();
    for (const auto& c : r.cases)
        cases.push_back({{"sphere", c.sphere},
                         {"neighbours", {c.neighbours[0], c.neighbours[1]}},
                         {"force_over_meanN", c.force},
                         {"tan_alpha", c.tan_alpha},
                         {"D", c.D},
                         {"w0", c.w0},
                         {"speed", c.speed},
                         {"with_new_contacts", run_json(c.with_new)},
                         {"without_new_contacts", run_json(c.without_new)}});
    return {{"n", r.n},
            {"divalent_mechanisms", r.divalent},
            {"mean_N", r.mean_N},
            {"all_held", r.all_held()},
            {"control", run_json(r.control)},
            {"options",
             {{"count", o.count},
              {"centrifugal", o.centrifugal},
              {"time", o.time},
              {"max_displacement", o.max_displacement},
              {"phi_tolerance", o.phi_tolerance},
              {"lost_fraction", o.lost_fraction},
              {"rest_fraction", o.rest_fraction}}},
            {"cases", cases}};
}

} // namespace granpack::protocol
