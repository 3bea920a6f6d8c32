// Benchmarks of rigidity/: SuiteSparseQR rank of G and CHOLMOD Cholesky of K1 on the backbone
// of a 4000-sphere network (diluted, jittered FCC with the coordination of a packing).
#include "rigidity/networks.hpp"
#include "rigidity/rigidity.hpp"

#include <benchmark/benchmark.h>

namespace {

using namespace granpack;

// keep 0.39: z ~ 4.6 with friction (state D-like); keep 0.52: z* ~ 6.2 frictionless (A-like).
Packing network(double mu) {
    return rigidity::fcc_network(10, 1e-2, 3e-3, mu > 0.0 ? 0.39 : 0.52, mu, 181000.0, 2024);
}

void BM_backbone_rank(benchmark::State& state) {
    const Packing p = network(state.range(0) ? 0.3 : 0.0);
    const auto b = analysis::find_backbone(p);
    const auto f = rigidity::backbone_framework(p, b);
    const auto G = rigidity::rigidity_matrix(p, f);
    long k = 0;
    for (auto _ : state) {
        const auto r = rigidity::sparse_rank(G);
        k = f.columns - r.rank;
        benchmark::DoNotOptimize(k);
    }
    state.counters["n_backbone"] = f.n_free;
    state.counters["rows"] = f.rows;
    state.counters["k"] = static_cast<double>(k);
}
BENCHMARK(BM_backbone_rank)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_backbone_cholesky(benchmark::State& state) {
    const Packing p = network(state.range(0) ? 0.3 : 0.0);
    const auto b = analysis::find_backbone(p);
    const auto f = rigidity::backbone_framework(p, b);
    const auto G = rigidity::rigidity_matrix(p, f);
    const auto m = rigidity::count_mechanisms(p, f, G);
    const auto K1 = rigidity::constitutive_stiffness(G, rigidity::contact_stiffness(p, f));
    bool pd = false;
    for (auto _ : state) {
        pd = rigidity::stability(f, K1, m).positive_definite;
        benchmark::DoNotOptimize(pd);
    }
    state.counters["positive_definite"] = pd;
    state.counters["divalent"] = m.divalent;
}
BENCHMARK(BM_backbone_cholesky)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);

// The whole analysis (backbone and whole-packing ranks, mechanisms, K1, K2, two Cholesky).
void BM_rigidity_analyze(benchmark::State& state) {
    const Packing p = network(state.range(0) ? 0.3 : 0.0);
    for (auto _ : state) {
        const auto r = rigidity::analyze(p);
        benchmark::DoNotOptimize(r.backbone.k);
        state.counters["identity_holds"] = r.backbone.identity_holds;
    }
}
BENCHMARK(BM_rigidity_analyze)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

} // namespace

BENCHMARK_MAIN();
