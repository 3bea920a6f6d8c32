// edmd/ owns event-driven hard-sphere dynamics (MODEL.md section 5) and its stages.
// It may call geometry/ only.
#include "edmd/stages.hpp"

#include "edmd/event_driven.hpp"
#include "geometry/lattice.hpp"
#include "geometry/state_check.hpp"
#include "geometry/steinhardt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace granpack::edmd {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The event-driven run is exact, so a non-finite number or an overlap means a round-off
/// failure (typically collisions piling up in a jammed growth) or a corrupt input: stop with
/// what happened and what to change rather than hand a broken state to the next stage.
void check_state(const Packing& p, const char* stage, std::uint64_t collisions, bool overlaps) {
    const std::string bad = first_non_finite(p);
    std::string what, cure;
    if (!bad.empty()) {
        what = "the " + bad + " is not finite";
        cure = "Exact dynamics makes no NaN from finite data: check the velocities and positions "
               "the stage started from (their file, or the stage before)";
    } else if (overlaps) {
        const double o = max_relative_overlap(p);
        if (o > 1e-6) what = "spheres overlap by " + std::to_string(o) + " of the contact distance";
        cure = "Collisions pile up near jamming and round-off accumulates there: lower the growth "
               "rate (gamma) or the target phi, or stop earlier (max_reduced_pressure)";
    }
    if (what.empty()) return;
    throw BlowUp(std::string(stage) + ": the event-driven run failed after " +
                 std::to_string(collisions) + " collisions: " + what + ". " + cure);
}

Window window(const EventStats& a, const EventStats& b, std::size_t n) {
    Window w;
    w.collisions = b.collisions - a.collisions;
    w.collisions_per_sphere = static_cast<double>(w.collisions) / static_cast<double>(n);
    w.time = b.time - a.time;
    const double ke_time = b.ke_time - a.ke_time;
    w.reduced_pressure = ke_time > 0.0 ? 1.0 + (b.virial - a.virial) / (2.0 * ke_time) : 0.0;
    w.mean_free_time = w.collisions > 0 ? static_cast<double>(n) * w.time /
                                              (2.0 * static_cast<double>(w.collisions))
                                        : kInf;
    return w;
}

std::uint64_t collisions_for(double per_sphere, std::size_t n) {
    return static_cast<std::uint64_t>(std::llround(per_sphere * static_cast<double>(n)));
}

double kinetic_energy(const Packing& p) {
    double k = 0.0;
    for (std::size_t i = 0; i < p.v.size(); ++i)
        k += 0.5 * p.mass(i) * p.v[i].squaredNorm();
    return k;
}

// Mass-weighted rms speed, sqrt(sum m v^2 / sum m).
double v_rms(const Packing& p) {
    double m = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        m += p.mass(i);
    return m > 0.0 ? std::sqrt(2.0 * kinetic_energy(p) / m) : 0.0;
}

} // namespace

MeltResult melt(Packing& p, const MeltOptions& o) {
    MeltResult res;
    const std::size_t n = p.size();
    res.q6_initial = global_bond_order(p, 6, o.bond_cutoff);
    res.q6 = res.q6_initial;
    if (kinetic_energy(p) <= 0.0)
        throw std::invalid_argument("melt: the packing needs velocities (kinetic energy > 0)");
    EventDriven sim(p);
    const std::uint64_t chunk = std::max<std::uint64_t>(1, collisions_for(o.check_every, n));
    while (true) {
        const EventStats before = sim.stats();
        sim.advance(kInf, chunk);
        res.last = window(before, sim.stats(), n);
        sim.write_to(p);
        check_state(p, "melt", sim.stats().collisions, false);
        res.q6 = global_bond_order(p, 6, o.bond_cutoff);
        res.collisions_per_sphere =
            static_cast<double>(sim.stats().collisions) / static_cast<double>(n);
        if (res.q6 < o.q6_liquid && res.collisions_per_sphere >= o.min_collisions_per_sphere) {
            res.melted = true;
            break;
        }
        if (res.collisions_per_sphere >= o.max_collisions_per_sphere || res.last.collisions == 0)
            break;
    }
    res.time = sim.time();
    check_state(p, "melt", sim.stats().collisions, true);
    return res;
}

MixResult mix(Packing& p, double collisions_per_sphere, std::uint64_t seed) {
    MixResult res;
    if (p.v.size() != p.size() || kinetic_energy(p) <= 0.0) {
        maxwell_velocities(p, 1.0, seed);
        res.drew_velocities = true;
    }
    EventDriven sim(p);
    const EventStats before = sim.stats();
    sim.advance(kInf, collisions_for(collisions_per_sphere, p.size()));
    res.run = window(before, sim.stats(), p.size());
    sim.write_to(p);
    check_state(p, "mix", sim.stats().collisions, true);
    return res;
}

GrowResult grow(Packing& p, const GrowOptions& o) {
    GrowResult res;
    const std::size_t n = p.size();
    if (n == 0) return res;
    if (!(o.gamma > 0.0)) throw std::invalid_argument("grow: gamma must be positive");
    const double v0 = v_rms(p);
    if (!(v0 > 0.0))
        throw std::invalid_argument("grow: the packing needs velocities (kinetic energy > 0)");
    const std::vector<double> R_initial = p.R;
    res.phi_initial = p.phi();
    // Cells sized for the diameters at the target (capped at close packing); the engine
    // widens them itself should the run go further.
    const double phi_cap = std::min(o.target_phi, 0.7405);
    const double growth =
        phi_cap > res.phi_initial ? std::cbrt(phi_cap / res.phi_initial) * (1.0 + 1e-9) : 1.0;
    EventDriven sim(p, 2.0 * p.max_radius() * growth);
    sim.set_growth_rate(o.gamma * v0);

    std::vector<double> edges = o.phi_edges;
    std::sort(edges.begin(), edges.end());
    std::vector<double> coll_at_edge(edges.size(), -1.0);
    std::size_t next_edge = 0;
    while (next_edge < edges.size() && edges[next_edge] <= res.phi_initial)
        ++next_edge;

    const std::uint64_t chunk = std::max<std::uint64_t>(1, collisions_for(o.rescale_every, n));
    const auto per_sphere = [&](std::uint64_t c) {
        return static_cast<double>(c) / static_cast<double>(n);
    };
    while (true) {
        double duration = sim.time_to_solid_fraction(o.target_phi);
        if (next_edge < edges.size())
            duration = std::min(duration, sim.time_to_solid_fraction(edges[next_edge]));
        const EventStats before = sim.stats();
        sim.advance(duration, chunk);
        const EventStats& after = sim.stats();
        const Window w = window(before, after, n);
        const double phi = sim.solid_fraction();
        while (next_edge < edges.size() && phi >= edges[next_edge] * (1.0 - 1e-12))
            coll_at_edge[next_edge++] = static_cast<double>(after.collisions);
        res.reduced_pressure = w.reduced_pressure;
        res.mean_free_time = w.mean_free_time;
        res.collisions_per_sphere = per_sphere(after.collisions);
        if (o.record_history)
            res.history.push_back(
                {phi, res.collisions_per_sphere, w.reduced_pressure, w.mean_free_time});
        if (phi >= o.target_phi * (1.0 - 1e-12)) {
            res.reached_target = true;
            break;
        }
        if (w.collisions > 0 && w.reduced_pressure > o.max_reduced_pressure) {
            res.jammed = true;
            break;
        }
        if (res.collisions_per_sphere >= o.max_collisions_per_sphere) break;
        // Restore v_rms, hence gamma: growing-sphere collisions pump kinetic energy in.
        const double v_now = std::sqrt(2.0 * sim.kinetic_energy() / [&] {
            double m = 0.0;
            for (std::size_t i = 0; i < n; ++i)
                m += p.mass(i);
            return m;
        }());
        sim.scale_velocities(v0 / v_now);
    }
    const EventStats& st = sim.stats();
    res.time = sim.time();
    res.min_separation_speed = st.min_separation_speed;
    for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
        PhiInterval iv{edges[k], edges[k + 1], false, 0.0};
        if (coll_at_edge[k] >= 0.0) {
            const double end = coll_at_edge[k + 1] >= 0.0 ? coll_at_edge[k + 1]
                                                          : static_cast<double>(st.collisions);
            iv.complete = coll_at_edge[k + 1] >= 0.0;
            iv.collisions_per_sphere = (end - coll_at_edge[k]) / static_cast<double>(n);
        }
        res.intervals.push_back(iv);
    }
    sim.write_to(p);
    check_state(p, "grow", st.collisions, true);
    res.phi = p.phi();
    if (o.restore_initial_radii) {
        // Radii grew in proportion, so one factor brings all of them back.
        const double c = R_initial[0] / p.R[0];
        for (auto& r : p.r)
            r *= c;
        p.cell.L *= c;
        p.R = R_initial;
    }
    const double v_end = v_rms(p);
    if (v_end > 0.0)
        for (auto& v : p.v)
            v *= v0 / v_end;
    return res;
}

void expand(Packing& p, double lambda) {
    if (!(lambda > 0.0)) throw std::invalid_argument("expand: lambda must be positive");
    for (auto& r : p.r)
        r *= lambda;
    p.cell.L *= lambda;
    p.cell.Ldot *= lambda;
}

void to_md(Packing& p) {
    p.v.assign(p.size(), Vec3::Zero());
    p.omega.assign(p.size(), Vec3::Zero());
    p.contacts.clear();
}

void from_md(Packing& p, double lambda, double kT, std::uint64_t seed) {
    expand(p, lambda);
    p.cell.Ldot = Vec3::Zero();
    p.contacts.clear();
    p.omega.assign(p.size(), Vec3::Zero());
    const double overlap = max_relative_overlap(p);
    if (overlap > 1e-10)
        throw std::invalid_argument("from_md: expansion by " + std::to_string(lambda) +
                                    " leaves overlaps of " + std::to_string(overlap) +
                                    " of the contact distance");
    maxwell_velocities(p, kT, seed);
}

double carnahan_starling(double phi) {
    return (1.0 + phi + phi * phi - phi * phi * phi) / std::pow(1.0 - phi, 3);
}

BenchResult run_benchmark(int n, double phi, long collisions, std::uint64_t seed) {
    BenchResult res;
    Packing p = fcc_lattice(fcc_cells_for(n), phi, 1.0, seed);
    EventDriven sim(p);
    sim.advance(kInf, collisions_for(50.0, p.size()));
    const EventStats before = sim.stats();
    const auto t0 = std::chrono::steady_clock::now();
    sim.advance(kInf, static_cast<std::uint64_t>(std::max(0L, collisions)));
    const auto t1 = std::chrono::steady_clock::now();
    const EventStats& after = sim.stats();
    const Window w = window(before, after, p.size());
    res.n = n;
    res.phi = phi;
    res.collisions = w.collisions;
    res.seconds = std::chrono::duration<double>(t1 - t0).count();
    res.collisions_per_second =
        res.seconds > 0.0 ? static_cast<double>(w.collisions) / res.seconds : 0.0;
    res.Z = w.reduced_pressure;
    res.Z_carnahan_starling = carnahan_starling(phi);
    if (w.collisions > 0) {
        res.stale_fraction = static_cast<double>(after.stale_events - before.stale_events) /
                             static_cast<double>(w.collisions);
        res.updates_per_collision =
            static_cast<double>(after.neighbour_updates - before.neighbour_updates) /
            static_cast<double>(w.collisions);
    }
    res.mean_neighbours = sim.mean_neighbours();
    return res;
}

} // namespace granpack::edmd
