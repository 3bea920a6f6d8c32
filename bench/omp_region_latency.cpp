// What one OpenMP parallel region with one barrier costs on this machine, with no work and with
// a little: the floor under the time of a threaded MD step (engine.cpp: one region per step).
// Usage: bench_omp_region [THREADS]   (prints microseconds per region)
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
    const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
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
}
