// Engine's steps with threads (engine.hpp: determinism with threads): the partition of the rows,
// the imported pairs, the spin barrier and run_threads(), which runs the parts of engine.cpp's
// one-thread step on each thread's spheres and rows in one parallel region.
#include "md/engine.hpp"

#include <omp.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

namespace granpack::md {

void Engine::after_build_threads() {
    partition();
    assign_imports();
    for (std::size_t t = 0; t < touching_.size(); ++t) {
        const int* start = list_.start.data();
        touching_[t].reserve(start[split_[t]] - start[bounds_[t]]);
        touching_b_[t].reserve(start[bounds_[t + 1]] - start[split_[t]]);
        touching_imp_[t].reserve(static_cast<int>(imports_[t].nbr.size()));
    }
}

void Engine::partition() {
    // Equal work per thread, with the boundaries on whole virial blocks so that the virial's
    // summation order does not depend on them. The work of a listed pair is its touching test,
    // and the contact law if it touched at the last evaluation (active_): in relative units of
    // the dense benchmark's phase timers (docs/PERFORMANCE.md, "Two threads"), 1 and 9 for a row's
    // own pair, 1.5 and 9.5 for an imported one (its i is farther in memory; 1 and 8-9 when the
    // two cores are close, 1.8 and 11 when far). Which pairs a thread imports depends on the
    // boundaries: they are set once without imports, then again with each pair that crosses one
    // of those boundaries counted at its j as well.
    const int nt = opt_.threads;
    const int n = static_cast<int>(p_.size());
    std::vector<double> own(n, 0.0), cost(n + 1, 0.0); // cost[i]: the work of spheres [0, i)
    for (int i = 0; i < n; ++i)
        for (int k = list_.start[i]; k < list_.start[i + 1]; ++k)
            own[i] += active_[k] != 0 ? 10.0 : 1.0;
    auto place = [&](const std::vector<double>& extra) {
        for (int i = 0; i < n; ++i)
            cost[i + 1] = cost[i] + own[i] + extra[i];
        bounds_.assign(nt + 1, n);
        bounds_[0] = 0;
        int t = 1;
        for (int i = 0; i < n && t < nt; i += kVirialBlock)
            if (cost[i] >= cost[n] * t / nt) bounds_[t++] = i;
    };
    std::vector<double> extra(n, 0.0);
    place(extra);
    const std::vector<int> owner = owners();
    for (std::size_t k = 0; k < list_.pairs(); ++k)
        if (owner[pair_row_[k]] != owner[list_.nbr[k]])
            extra[list_.nbr[k]] += active_[k] != 0 ? 11.0 : 1.5;
    place(extra);
}

std::vector<int> Engine::owners() const {
    std::vector<int> owner(p_.size());
    for (std::size_t t = 0; t + 1 < bounds_.size(); ++t)
        std::fill(owner.begin() + bounds_[t], owner.begin() + bounds_[t + 1], static_cast<int>(t));
    return owner;
}

void Engine::assign_imports() {
    const int n = static_cast<int>(p_.size());
    const int nt = std::max(1, opt_.threads);
    const std::vector<int> owner = owners();
    imports_.assign(nt, {});
    shared_runs_.assign(nt, {});
    split_.assign(nt, 0);
    std::vector<char> read_by_other(n, 0); // some other thread reads the sphere
    for (int t = 0; t < nt; ++t) {
        // Its imported pairs: rows of lower threads, j its own, in list order.
        Imports& im = imports_[t];
        for (int k = 0; k < list_.start[bounds_[t]]; ++k)
            if (owner[list_.nbr[k]] == t) {
                im.nbr.push_back(list_.nbr[k]);
                im.row.push_back(pair_row_[k]);
                im.active.push_back(active_[k]);
                im.hist.push_back(list_.hist[k]);
            }
        // The spheres it reads of other threads: its rows' j of higher threads, its imported
        // pairs' i.
        for (int k = list_.start[bounds_[t]]; k < list_.start[bounds_[t + 1]]; ++k)
            if (owner[list_.nbr[k]] != t) read_by_other[list_.nbr[k]] = 1;
        for (const int i : im.row)
            read_by_other[i] = 1;
        // The split of its rows: the middle block boundary (touching_b_ is found first).
        const int a = bounds_[t], b = bounds_[t + 1];
        split_[t] = std::min(b, a + (b - a) / 2 / kVirialBlock * kVirialBlock);
    }
    for (int t = 0; t < nt; ++t)
        for (int s = bounds_[t]; s < bounds_[t + 1]; ++s) {
            if (read_by_other[s] == 0) continue;
            int e = s + 1;
            while (e < bounds_[t + 1] && read_by_other[e] != 0)
                ++e;
            shared_runs_[t].push_back({s, e});
            s = e;
        }
}

namespace {
/// Asks for the cache line of p for writing (PREFETCHW; a no-op on x86-64 CPUs without it).
inline void prefetch_write(const void* p) {
#if defined(__x86_64__)
    asm volatile("prefetchw %0" : : "m"(*static_cast<const char*>(p)));
#else
    (void)p;
#endif
}

} // namespace

void Engine::prefetch_shared_for_write(int t, bool positions) const {
    // Thread t's spheres that other threads read in their pair passes: their lines of r, v
    // (drift) and of v, omega (kick) are in the readers' caches too. Asked for writing all at
    // once, the lines' ownership moves in parallel instead of one store at a time.
    const Vec3* r = p_.r.data();
    const Vec3* v = p_.v.data();
    const Vec3* w = p_.omega.data();
    for (const auto& [i0, i1] : shared_runs_[t])
        for (int i = i0; i < i1 + 2; i += 2) {
            const int j = std::min(i, i1 - 1);
            if (positions) prefetch_write(r + j);
            prefetch_write(v + j);
            if (!positions) prefetch_write(w + j);
        }
}

namespace {
/// How long a thread of run_threads() spins before it yields the core: a step's waits are tens
/// of microseconds, but with more threads than cores the thread waited for may not be running.
inline long spin_limit(int threads) {
    return threads <= omp_get_num_procs() ? (1L << 14) : 16L;
}

/// One poll of a wait: a pause while under the limit, then a yield of the core.
inline void poll(long& polls, long limit) {
    if (polls++ < limit) {
#if defined(__x86_64__)
        _mm_pause();
#endif
    } else {
        std::this_thread::yield();
    }
}

/// A barrier of the threads of one parallel region that spins (with a pause) instead of
/// sleeping: libgomp's barrier makes a futex system call at every release, which costs more
/// than a step's wait here (docs/PERFORMANCE.md).
class SpinBarrier {
  public:
    explicit SpinBarrier(int threads) : threads_(threads), limit_(spin_limit(threads)) {}
    void wait() {
        const long gen = generation_.load(std::memory_order_acquire);
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
            arrived_.store(0, std::memory_order_relaxed);
            generation_.store(gen + 1, std::memory_order_release);
            return;
        }
        for (long polls = 0; generation_.load(std::memory_order_acquire) == gen;)
            poll(polls, limit_);
    }
    long limit() const { return limit_; }

  private:
    const int threads_;
    const long limit_;
    alignas(64) std::atomic<int> arrived_{0};
    alignas(64) std::atomic<long> generation_{0};
};

/// One link of the chain of partial sums in run_threads(): thread t's m v v^T over the spheres
/// of threads 0..t and its virial over their blocks, and the step they belong to. Cache lines
/// of its own.
struct alignas(64) KineticLink {
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d virial = Eigen::Matrix3d::Zero();
    std::atomic<long> step{-1};
};

/// Waits until the link holds step s: another thread of the same parallel region stores it
/// within the same step.
inline void wait_for(const KineticLink& link, long s, long limit) {
    for (long polls = 0; link.step.load(std::memory_order_acquire) != s;)
        poll(polls, limit);
}
} // namespace

void Engine::run_threads(long steps) {
    // One parallel region for all the steps. Each thread drifts, tests and kicks the spheres of
    // its own rows (bounds_) and runs the pair passes of those rows and of its imported pairs,
    // summing its spheres' forces whole (engine.hpp). m v v^T is a chain: thread 0 kicks its
    // spheres summing from zero; thread t > 0 kicks its spheres, waits for thread t - 1's sum and
    // adds its spheres' terms to it; the virial blocks are summed along the same chain; the last
    // thread updates the cell.
    // Every floating-point operation is the one of step_one(), in the same order: the same bits
    // for any thread count. Three barriers per step: after the drift (the rebuild decision; the
    // positions complete), after the pair passes (no thread reads the velocities any more), after
    // the cell; one more after a list rebuild.
    if (steps <= 0) return;
    const int nt = opt_.threads;
    vmid_.resize(p_.size());
    const Spheres sph = spheres(); // after vmid_'s resize
    per_thread_.assign(nt, PerThread{std::numeric_limits<double>::infinity()});
    const auto chain = std::make_unique<KineticLink[]>(nt);
    SpinBarrier barrier(nt);
    const Cell cell_before = p_.cell; // restored if the team is short (below)
    Vec3 ratio = drift_cell();
    std::exception_ptr error;
    bool stop = false;
    bool short_team = false;
#pragma omp parallel num_threads(nt)
    {
        const int t = omp_get_thread_num();
        // Every range of rows needs its thread, and the barriers wait for nt arrivals: with
        // fewer (a region nested in another, OMP_THREAD_LIMIT, OMP_DYNAMIC) no step is run.
        const bool team_complete = omp_get_num_threads() == nt;
        if (!team_complete && t == 0) {
            short_team = true;
            error = std::make_exception_ptr(std::runtime_error(
                "md::Engine: asked for " + std::to_string(nt) + " threads, OpenMP gave " +
                std::to_string(omp_get_num_threads()) +
                " (a run inside another parallel region, OMP_THREAD_LIMIT or OMP_DYNAMIC); "
                "run with --threads " +
                std::to_string(omp_get_num_threads()) + " or without the limit"));
        }
        for (long s = 0; team_complete && s < steps; ++s) {
            {
                const int a = bounds_[t], b = bounds_[t + 1];
                prefetch_shared_for_write(t, true);
                const double vmax2 = kernels_.drift(sph, a, b, ratio, p_.cell.L, dt_);
                per_thread_[t].rebuild = rebuild_due(t, a, b, ratio, vmax2);
            }
            barrier.wait();
            if (std::any_of(per_thread_.begin(), per_thread_.end(),
                            [](const PerThread& pt) { return pt.rebuild; })) {
                if (t == 0) {
                    try {
                        rebuild_list();
                    } catch (...) {
                        error = std::current_exception();
                        stop = true;
                    }
                }
                barrier.wait(); // bounds_ may have changed
            }
            if (stop) break; // every thread reads it after the same barrier
            // Each thread zeroes its spheres' sums and its virial blocks (those that begin in its
            // rows: a thread left without rows at n, a small packing, has none), after the
            // rebuild that may move them.
            const int a = bounds_[t], b = bounds_[t + 1], c = split_[t];
            std::fill(force_.begin() + a, force_.begin() + b, Vec3::Zero());
            std::fill(torque_.begin() + a, torque_.begin() + b, Vec3::Zero());
            const int blk0 = (a + kVirialBlock - 1) / kVirialBlock;
            const int blk1 = (b + kVirialBlock - 1) / kVirialBlock;
            for (int blk = blk0; blk < blk1; ++blk)
                virial_blocks_[blk].setZero();
            // The rows' second part first: 1.5 % faster on two threads than in order (bench
            // iso-compress, docs/PERFORMANCE.md); the rows that read the other threads' spheres
            // lie at both ends of a renumbered range.
            const PairSet all = list_pairs();
            Imports& im = imports_[t];
            const PairSet imp = im.pairs();
            find_touching(all, list_.start[c], list_.start[b], touching_b_[t]);
            find_touching(all, list_.start[a], list_.start[c], touching_[t]);
            find_touching(imp, 0, static_cast<int>(im.nbr.size()), touching_imp_[t]);
            auto passes = [&](auto friction) { // imported pairs first, then the rows in order
                constexpr bool F = decltype(friction)::value;
                contact_pass<true, F>(imp, touching_imp_[t], b);
                contact_pass<false, F>(all, touching_[t], b);
                contact_pass<false, F>(all, touching_b_[t], b);
            };
            if (law_.mu > 0.0)
                passes(std::true_type{});
            else
                passes(std::false_type{});
            barrier.wait();
            prefetch_shared_for_write(t, false);
            KineticLink& mine = chain[t];
            // The virial goes down the chain too, each thread adding its own blocks.
            if (t == 0) {
                mine.sum.setZero();
                kernels_.kick(sph, a, b, mine.sum);
                mine.virial.setZero();
                add_virial_blocks(blk0, blk1, mine.virial);
            } else {
                kernels_.kick_store(sph, a, b);
                const KineticLink& lower = chain[t - 1];
                wait_for(lower, s, barrier.limit());
                mine.sum = lower.sum;
                kernels_.kinetic_sum(sph, a, b, mine.sum);
                mine.virial = lower.virial;
                add_virial_blocks(blk0, blk1, mine.virial);
            }
            mine.step.store(s, std::memory_order_release);
            if (t == nt - 1) {
                virial_ = mine.virial;
                update_cell(mine.sum);
                if (s + 1 < steps) ratio = drift_cell();
            }
            barrier.wait();
        }
    }
    if (short_team) p_.cell = cell_before; // no step was run
    if (error) std::rethrow_exception(error);
}

} // namespace granpack::md
