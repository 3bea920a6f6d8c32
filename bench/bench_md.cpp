// Benchmarks of md/ and neighbor/: the force loop on a dense packing and the Verlet build.
// It calls geometry/, md/, neighbor/ and io/ (to cache the dense packing between runs).
//
//   bench_md                      Google Benchmark cases (dense packing cached in $TMPDIR)
//   bench_md iso-compress N WARM STEPS THREADS SKIN [ORDER]
//                                 the system of bench/lammps_iso_compress.in
//                                 (protocol/peer_benchmark.hpp), timed like `granpack bench
//                                 iso-compress` without its renumbering; ORDER 1, 2 or 3
//                                 renumbers the spheres before the timed phase (1 shuffled, as
//                                 after a melt; 2 along a Morton curve; 3 as the runs renumber
//                                 them; see renumbered())
#include "geometry/renumber.hpp"
#include "io/packing_file.hpp"
#include "md/engine.hpp"
#include "neighbor/verlet.hpp"
#include "protocol/peer_benchmark.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

using namespace granpack;

namespace {

/// The benchmark's parameters (no renumbering) and options with `threads` threads, skin `skin`.
protocol::RecipeParams peer_params(int n, int threads, double skin) {
    return protocol::peer_params(n, threads, skin, 0);
}

md::Options peer_options(int threads, double skin) {
    return protocol::peer_options(peer_params(4000, threads, skin));
}

/// The dense packing at the start of the peer input's timed phase (40000 steps of
/// compression), cached as a packing file so only the first run pays for it.
const Packing& dense_packing() {
    static const Packing p = [] {
        const char* tmp = std::getenv("TMPDIR");
        const auto path = std::filesystem::path(tmp ? tmp : "/tmp") / "granpack_bench_md_4000.h5";
        if (std::filesystem::exists(path)) return io::read_packing(path.string());
        Packing q = protocol::peer_gas(peer_params(4000, 1, 0.1));
        md::Engine e(q, peer_options(1, 0.1));
        e.run(40000);
        e.sync_contacts();
        io::write_packing(path.string(), q);
        return q;
    }();
    return p;
}

/// Whole steps (drift, list check, forces, kick, cell) on the dense packing. Ten steps per
/// iteration: a run of steps is one parallel region when threads > 1.
void BM_DenseStep(benchmark::State& state) {
    Packing p = dense_packing();
    md::Engine e(p, peer_options(static_cast<int>(state.range(0)), 0.1));
    for (auto _ : state)
        e.run(10);
    state.counters["atom-steps/s"] = benchmark::Counter(
        10.0 * static_cast<double>(p.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DenseStep)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

/// The dense packing with its spheres renumbered: `order` 0 keeps the lattice-derived numbers,
/// 1 shuffles them (as after a melt: neighbours in space are far apart in memory), 2 sorts them
/// along a Morton curve of cells of one diameter, 3 as the runs renumber them
/// (geometry/renumber.hpp: bins of a diameter, z slowest).
Packing renumbered(const Packing& q, int order) {
    const int n = static_cast<int>(q.size());
    std::vector<int> perm(n);
    for (int i = 0; i < n; ++i)
        perm[i] = i;
    if (order == 1) {
        std::uint64_t s = 12345;
        for (int i = n - 1; i > 0; --i) {
            s = s * 6364136223846793005ull + 1442695040888963407ull;
            std::swap(perm[i],
                      perm[static_cast<int>((s >> 33) % static_cast<std::uint64_t>(i + 1))]);
        }
    } else if (order == 2) {
        auto key = [&](int i) {
            std::uint64_t k = 0;
            std::uint32_t c[3];
            for (int a = 0; a < 3; ++a)
                c[a] = static_cast<std::uint32_t>(q.r[i][a] / q.cell.L[a] * 1024.0) & 1023u;
            for (int b = 9; b >= 0; --b)
                for (int a = 0; a < 3; ++a)
                    k = (k << 1) | ((c[a] >> b) & 1u);
            return k;
        };
        std::vector<std::uint64_t> keys(n);
        for (int i = 0; i < n; ++i)
            keys[i] = key(i);
        std::sort(perm.begin(), perm.end(), [&](int x, int y) { return keys[x] < keys[y]; });
    } else if (order == 3) {
        perm = spatial_order(q);
    }
    Packing p = q;
    renumber(p, perm);
    return p;
}

void BM_DenseStepOrder(benchmark::State& state) {
    Packing p = renumbered(dense_packing(), static_cast<int>(state.range(0)));
    md::Engine e(p, peer_options(1, 0.1));
    for (auto _ : state)
        e.step();
    state.counters["atom-steps/s"] = benchmark::Counter(
        static_cast<double>(p.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DenseStepOrder)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

/// The Verlet list built from scratch on the dense packing (cell lists, sort, history merge).
void BM_VerletBuild(benchmark::State& state) {
    const Packing& p = dense_packing();
    const double skin = static_cast<double>(state.range(0)) / 100.0;
    for (auto _ : state) {
        VerletList list;
        list.build(p.cell, p.r, p.R, skin);
        benchmark::DoNotOptimize(list.nbr.data());
        state.counters["pairs"] = static_cast<double>(list.pairs());
    }
}
BENCHMARK(BM_VerletBuild)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);

/// The rebuild check alone (every step pays it).
void BM_NeedsRebuild(benchmark::State& state) {
    const Packing& p = dense_packing();
    VerletList list;
    list.build(p.cell, p.r, p.R, 0.1);
    for (auto _ : state)
        benchmark::DoNotOptimize(list.needs_rebuild(p.cell, p.r));
}
BENCHMARK(BM_NeedsRebuild)->Unit(benchmark::kMicrosecond);

int iso_compress(int argc, char** argv) {
    const int n = argc > 2 ? std::atoi(argv[2]) : 4000;
    long warm = argc > 3 ? std::atol(argv[3]) : 40000;
    const long steps = argc > 4 ? std::atol(argv[4]) : 20000;
    const int threads = argc > 5 ? std::atoi(argv[5]) : 1;
    const double skin = argc > 6 ? std::atof(argv[6]) : 0.1;
    const int order = argc > 7 ? std::atoi(argv[7]) : 0;
    const protocol::RecipeParams q = peer_params(n, threads, skin);
    Packing p = protocol::peer_gas(q);
    if (order != 0) { // renumber the packing at the start of the timed phase
        md::Engine warmup(p, protocol::peer_options(q));
        warmup.run(warm);
        warmup.sync_contacts();
        p = renumbered(p, order);
        warm = 0;
    }
    const protocol::PeerTiming t = protocol::run_peer_benchmark(q, p, warm, steps);
    std::printf("phi: %.6f\npressure: %.6f\ncontacts: %zu\nbuilds: %d\nwall: %.3f s\n", p.phi(),
                t.pressure, p.contacts.size(), t.builds, t.wall_s);
    // A digest of the final positions' bits: equal across thread counts (the force sums are
    // gathered in a fixed order), so `iso-compress ... 1` and `... 2` must print the same.
    std::printf("digest: %016llx\n",
                static_cast<unsigned long long>(protocol::positions_digest(p)));
    const double work = static_cast<double>(n) * static_cast<double>(steps);
    // On a shared machine the CPU-time rate (per thread) is the steadier figure.
    std::printf("cpu: %.3f s\natom-steps/s per cpu-second: %.4g\n", t.cpu_s,
                work * threads / t.cpu_s);
    std::printf("atom-steps/s: %.4g\n", work / t.wall_s);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::string(argv[1]) == "iso-compress") return iso_compress(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
