#include "protocol/peer_benchmark.hpp"

#include "geometry/lattice.hpp"
#include "geometry/renumber.hpp"
#include "protocol/recipe.hpp"
#include "protocol/stage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <optional>

namespace granpack::protocol {

RecipeParams peer_params(int n, int threads, double skin, int renumber_interval) {
    fcc_cells_for(n); // refuses an n that is not 4 k^3, naming it
    RecipeParams q;
    q.n = n;
    q.seed = peer_seed;
    q.mu = 0.3;
    q.nu = 0.3;
    q.zeta = 0.98;
    q.kappa = std::cbrt(7.70e6 * 7.70e6); // Et = kappa^1.5 = 7.70e6
    q.cell_mass = 0.0;
    q.cell_mass_factor = 1.0;
    q.I_max = -1.0;
    q.skin = skin;
    q.threads = threads;
    q.renumber_interval = renumber_interval;
    return q;
}

Packing peer_gas(const RecipeParams& params) {
    Packing p = fcc_lattice(fcc_cells_for(params.n), 0.45, 1.0, params.seed);
    set_material(p, params);
    return p;
}

md::Options peer_options(const RecipeParams& params) {
    md::Options o = md_options(params, true);
    o.dt = peer_dt; // the peers' time step itself, not one derived from the contact stiffness
    return o;
}

PeerTiming run_peer_benchmark(const RecipeParams& params, Packing& p, long warm, long steps) {
    const md::Options mo = peer_options(params);
    std::optional<md::Engine> engine;
    engine.emplace(p, mo);
    long done = 0, renumbered = -1;
    int builds = 0;
    auto run = [&](long left) {
        const long every = params.renumber_interval;
        while (left > 0) {
            if (every > 0 && done % every == 0 && done != renumbered) {
                engine->sync_contacts();
                builds += engine->neighbours().builds();
                renumber(p, spatial_order(p));
                engine.emplace(p, mo);
                renumbered = done;
            }
            const long chunk = every > 0 ? std::min(left, every - done % every) : left;
            engine->run(chunk);
            left -= chunk;
            done += chunk;
        }
    };
    run(warm);
    const int builds0 = builds + engine->neighbours().builds();
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    run(steps);
    PeerTiming t;
    t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    engine->sync_contacts();
    t.builds = builds + engine->neighbours().builds() - builds0;
    t.pressure = engine->last_stress().pressure();
    return t;
}

std::uint64_t positions_digest(const Packing& p) {
    std::uint64_t digest = 1469598103934665603ull;
    for (const Vec3& x : p.r)
        for (int a = 0; a < 3; ++a) {
            std::uint64_t b = 0;
            std::memcpy(&b, &x[a], sizeof b);
            digest = (digest ^ b) * 1099511628211ull;
        }
    return digest;
}

} // namespace granpack::protocol
