#pragma once
// protocol/ owns the assembling procedures of MODEL.md section 6 as recipes of stages, and the
// numerical experiments that drive a packing (treatment II, the divalent test of appendix D).
// It may call every layer below it: geometry/, contact/, md/, edmd/, analysis/, rigidity/.
#include "geometry/packing.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace granpack::protocol {

/// The stability test of the divalent rolling mechanisms (MODEL.md section 7, the paper's appendix
/// D). Each selected divalent backbone sphere i (touching j and k) is given its mechanism
/// velocity, v_i = w0 D t and Omega_i = 2 w0 e, which rolls it without sliding on both
/// neighbours; w0 is set by the centrifugal force of that motion, 2 m w0^2 D = c |F_ij|, with c
/// small (1e-4). Constant-stress MD then runs for `time`, once letting new contacts form and
/// once forbidding them (only contacts that touch at the start act; an opened one is gone). A
/// mechanism of the rigid network would carry the sphere away along its rolling path; a stable
/// network stops it (second-order stiffness, or a neighbour it meets when contacts may form).
/// The sphere stopped when its speed at the end is below `rest_fraction` of the speed it was
/// given; the network held when it stopped and the packing did not rearrange: |Delta Phi| <=
/// `phi_tolerance` and at most `lost_fraction` of the backbone contacts opened. A sphere that
/// gets farther than `max_displacement` has rolled away: the run ends there, not held. A
/// control run, the same MD without any drive, says what the packing does by itself.
struct DivalentTestOptions {
    int count = 3;                 ///< spheres tested, largest contact force first
    double centrifugal = 1e-4;     ///< c: centrifugal force / |F_ij|
    double time = 10.0;            ///< MD time after the kick, tau
    double max_displacement = 0.2; ///< a: farther than this, the sphere rolled away
    double phi_tolerance = 1e-6;   ///< held: |Delta Phi| at most this
    double lost_fraction = 0.01;   ///< held: at most this fraction of backbone contacts opened
    double dt_factor = 0.1;        ///< as md::Options
    double rest_fraction = 0.1;    ///< at rest: speed below this fraction of w0 D
    int check_every = 20;          ///< steps between displacement samples
    double trace_interval = 0.5;   ///< tau between points of the displacement trace
    int threads = 1;
};

/// One MD run of one driven sphere.
struct DivalentRun {
    bool new_contacts = true; ///< whether contacts could form during the run
    bool driven = true;       ///< false: the control run
    bool held = false;
    bool stopped = false;            ///< speed at the end below rest_fraction w0 D
    bool rolled_away = false;        ///< went farther than max_displacement
    bool contacts_kept = false;      ///< both contacts of the driven sphere still closed
    double max_displacement = 0.0;   ///< of the driven sphere from its start, a
    double final_displacement = 0.0; ///< a
    double final_speed = 0.0;        ///< |v| of the driven sphere at the end, a/tau
    std::vector<double> trace_t, trace_displacement; ///< displacement against time
    double delta_phi = 0.0;                          ///< Phi(end) - Phi(start)
    int backbone_contacts_lost = 0; ///< force-carrying backbone contacts that opened
    int contacts_gained = 0;        ///< contacts at the end that were not there at the start
    int sliding_start = 0;          ///< analysis::at_coulomb_limit at the start
    int sliding_end = 0;            ///< ... at the end
    int newly_sliding = 0;          ///< sliding at the end, not at the start
    double kinetic_end = 0.0;       ///< kinetic energy per particle at the end, P a^3
    long steps = 0;
};

struct DivalentCase {
    int sphere = -1;
    int neighbours[2] = {-1, -1};
    double force = 0.0;     ///< |F_ij| in units of <N> (the larger of its two contacts)
    double tan_alpha = 0.0; ///< of the contact forces to their normals (<= mu)
    double D = 0.0;         ///< a
    double w0 = 0.0;        ///< 1/tau
    double speed = 0.0;     ///< |v_i| = w0 D, a/tau
    DivalentRun with_new, without_new;
};

struct DivalentTestResult {
    int n = 0;
    int divalent = 0;    ///< divalent mechanisms of the backbone (verified in ker G)
    double mean_N = 0.0; ///< <N> over force-carrying contacts, P a^2
    std::vector<DivalentCase> cases;
    DivalentRun control; ///< no drive, new contacts allowed (sphere: the first case's)
    bool all_held() const {
        for (const auto& c : cases)
            if (!c.with_new.held || !c.without_new.held) return false;
        return !cases.empty();
    }
};

/// Run the test on an equilibrated frictional packing. Throws std::invalid_argument for a
/// frictionless packing (no rotations, hence no rolling mechanisms).
DivalentTestResult divalent_test(const Packing& p, const DivalentTestOptions& o = {});

nlohmann::json to_json(const DivalentTestResult& r, const DivalentTestOptions& o);

} // namespace granpack::protocol
