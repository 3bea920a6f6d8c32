// What one OpenMP parallel region with one barrier costs on this machine, with no work and with
// a little: the floor under the time of a threaded MD step (engine.cpp: one region per step).
// Then the round trip of one cache line between two threads (each waits for the other's store):
// what a line that one core wrote and another reads costs. On a virtual machine it depends on
// where the host runs the two virtual CPUs (seen here: 90-110 ns and 300-650 ns on the same VM),
// and the two-thread engine's speed with it (docs/PERFORMANCE.md).
// Usage: bench_omp_region [THREADS] [--round-trip-only]
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {
/// Nanoseconds per round trip of one cache line between threads 0 and 1 of a region.
double line_round_trip_ns() {
    alignas(64) static std::atomic<long> x{0};
    constexpr long kTrips = 200000;
    double ns = 0.0;
    x.store(0);
#pragma omp parallel num_threads(2)
    {
        const int t = omp_get_thread_num();
#pragma omp barrier
        const auto t0 = std::chrono::steady_clock::now();
        for (long i = 1; i <= kTrips; ++i) {
            const long mine = t == 0 ? 2 * i - 1 : 2 * i;
            while (x.load(std::memory_order_acquire) != mine - 1) {
            }
            x.store(mine, std::memory_order_release);
        }
        if (t == 0)
            ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0)
                     .count() /
                 kTrips;
    }
    return ns;
}
} // namespace

int main(int argc, char** argv) {
    const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
    const bool only_round_trip = argc > 2 && std::string(argv[2]) == "--round-trip-only";
    if (only_round_trip) {
        std::printf("cache-line round trip between two threads: %.0f ns\n", line_round_trip_ns());
        return 0;
    }
    std::vector<double> a(1 << 16, 1.0);
    for (int work : {0, 1000, 10000}) {
        const auto t0 = std::chrono::steady_clock::now();
        const int iters = 20000;
        double s = 0.0;
        for (int it = 0; it < iters; ++it) {
#pragma omp parallel num_threads(threads) reduction(+ : s)
            {
                const int t = omp_get_thread_num();
                for (int i = 0; i < work; ++i)
                    s += a[(i + t * 30000) & 0xffff];
#pragma omp barrier
                for (int i = 0; i < work; ++i)
                    s += a[(i * 7 + t) & 0xffff];
            }
        }
        const auto t1 = std::chrono::steady_clock::now();
        std::printf("threads %d, work %5d adds per phase: %.2f us per region (checksum %g)\n",
                    threads, work,
                    std::chrono::duration<double, std::micro>(t1 - t0).count() / iters, s);
    }
    std::printf("cache-line round trip between two threads: %.0f ns\n", line_round_trip_ns());
}
