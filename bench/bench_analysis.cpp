// Speed of analysis/ on a 4000-sphere dense packing stand-in: an fcc crystal at Phi = 0.62
// with random displacements of 0.15 a (liquid-like bond order, ~6 overlapping neighbours),
// Hertz forces on the overlaps. Target: analyze() under 2 s on one core.
#include "analysis/bond_order.hpp"
#include "analysis/report.hpp"
#include "contact/hertz_mindlin.hpp"
#include "geometry/lattice.hpp"
#include "geometry/pair_search.hpp"

#include <benchmark/benchmark.h>

#include <random>

using namespace granpack;

namespace {

const Packing& disordered_4000() {
    static const Packing p = [] {
        Packing q = fcc_lattice(10, 0.62, 0.0, 1);
        std::mt19937_64 rng(42);
        std::normal_distribution<double> g(0.0, 0.15);
        for (auto& ri : q.r)
            ri = q.cell.wrap(ri + Vec3(g(rng), g(rng), g(rng)));
        q.material.mu = 0.3;
        const contact::Law law = contact::Law::from(q.material);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (const auto& pr : pairs_within(q, 1.0)) {
            ContactState c;
            c.i = pr.i;
            c.j = pr.j;
            c.h = 1.0 - pr.r;
            c.n = pr.d / pr.r;
            c.N = law.normal_force(c.h, 0.25);
            c.T = 0.2 * c.N * c.n.cross(Vec3(u(rng), u(rng), u(rng))).normalized();
            q.contacts.push_back(c);
        }
        return q;
    }();
    return p;
}

void BM_AnalyzeWhole4000(benchmark::State& state) {
    const Packing& p = disordered_4000();
    analysis::Options opt;
    for (auto _ : state)
        benchmark::DoNotOptimize(analysis::analyze(p, opt));
    state.counters["contacts"] = static_cast<double>(p.contacts.size());
}
BENCHMARK(BM_AnalyzeWhole4000)->Unit(benchmark::kMillisecond);

void BM_GlobalQ6_4000(benchmark::State& state) {
    const Packing& p = disordered_4000();
    for (auto _ : state)
        benchmark::DoNotOptimize(global_bond_order(p, 6, 1.4));
}
BENCHMARK(BM_GlobalQ6_4000)->Unit(benchmark::kMillisecond);

void BM_BondOrder_4000(benchmark::State& state) {
    const Packing& p = disordered_4000();
    for (auto _ : state)
        benchmark::DoNotOptimize(analysis::bond_order(p, 1.4));
}
BENCHMARK(BM_BondOrder_4000)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
