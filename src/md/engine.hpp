#pragma once
// md/ owns soft-sphere molecular dynamics: the force loop, the integrator, the stress-controlled
// cell and the equilibrium criteria. It may call geometry/, contact/, neighbor/.
#include "contact/hertz_mindlin.hpp"
#include "contact/lanes.hpp"
#include "contact/stress.hpp"
#include "geometry/packing.hpp"
#include "md/dynamics.hpp"
#include "neighbor/verlet.hpp"

#include <array>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace granpack::md {

/// dt = factor sqrt(m_min / K_N) where K_N is the Hertz stiffness of a contact carrying the
/// typical force P a^2 (N = 1 in reduced units). The period of that contact's oscillation is
/// 2 pi sqrt(m_eff/K_N) ~ 4.4 sqrt(m/K_N); factor 0.1 puts ~45 steps in it, and a sphere with
/// z ~ 6 contacts at 2-3 times the mean force still has omega_max dt < 0.6, inside the
/// stability range of the damped leapfrog (about 0.8 at zeta ~ 1).
double time_step(const Packing& p, double factor);

/// Soft-sphere dynamics of a Packing in a stress-controlled periodic cell (MODEL.md sections 2-3).
///
/// Scheme: leapfrog (kick-drift) in scaled coordinates, m s'' = L^-1 F, with the cell
/// equation M L_a'' = (Omega/L_a)(sigma_aa - Sigma) integrated the same way. Leapfrog is
/// second order and time-reversible for the conservative part; the velocities it keeps are
/// those of the half step, which are exactly the rates over the step just taken, so the
/// tangential spring increment K_T du_T and the viscous force use the displacement the
/// spheres actually made. The state (r, v, omega at half steps, L, L', contact history) is
/// all a Packing holds, so a run resumed from a file repeats the uninterrupted one bit for bit.
class Engine final : public Dynamics {
  public:
    /// `modes` (frozen spheres, external forces, no new contacts) hold for the Engine's life;
    /// their per-sphere vectors must be empty or of size p.size().
    Engine(Packing& p, const Options& o, Modes modes = {});
    ~Engine() override; // out of line: the vtable and every destructor in engine.cpp

    /// `steps` time steps, each: drift positions and cell, evaluate contact forces, kick
    /// velocities and the cell. With threads > 1 they run in one parallel region.
    void run(long steps) override;

    double dt() const override { return dt_; }
    const Stress& last_stress() const override { return stress_; }
    double kinetic_energy() const override;
    double max_strain_rate() const override { return max_rate_; }
    /// Copy the list's histories of touching pairs into Packing::contacts.
    void sync_contacts() override;
    const VerletList& neighbours() const { return list_; }
    std::span<const Vec3> force() const override { return {force_.data(), p_.size()}; }
    std::span<const Vec3> torque() const override { return {torque_.data(), p_.size()}; }
    void set_axis(int a, const AxisControl& c) override;
    const AxisControl& axis(int a) const override { return axes_[static_cast<std::size_t>(a)]; }

    const Modes& modes() const override { return modes_; }
    /// From the next step on, sphere i does not move (its velocities are zeroed at the kick).
    void freeze(std::size_t i) override;

  private:
    // The step (engine.cpp) and its parts.
    void step_one();
    /// L += dt L'; returns the ratio new L / old L by which the spheres' positions and velocities
    /// scale (the drift kernel).
    Vec3 drift_cell();
    /// Whether the list needs a rebuild for spheres [i0, i1) after a drift by `ratio` with
    /// speeds up to sqrt(vmax2): thread t's bound on their displacement (PerThread) decides
    /// when it can, the list's own test (VerletList::needs_rebuild) when it cannot.
    bool rebuild_due(int t, int i0, int i1, const Vec3& ratio, double vmax2);
    void rebuild_list();
    /// After every build of the list: the pairs' rows, the buffers, the threads' partition.
    void after_build();
    void compute_forces();
    /// The stress of the step from its m v v^T sum and the virial, then the cell's kick
    /// (stress control), the time and the step count.
    void update_cell(const Eigen::Matrix3d& mvv);
    /// Writes the histories of the kLazy pairs (active_) from the positions.
    void make_lazy_histories();

    /// A set of pairs the two passes run on: the list's (pair index k, its row and neighbour,
    /// history and active_ byte), or a thread's imported pairs, with their own copies; both in
    /// list order, the order in which each sphere's sums are defined.
    struct PairSet {
        const int* nbr;
        const int* row;
        unsigned char* active;
        contact::History* hist;
    };
    PairSet list_pairs();
    /// Pass 1's output: the touching pairs of a range of a PairSet, compacted. Pass 1 (the
    /// touching kernel) computes only the nearest image and the distance, and forgets the history
    /// of pairs that opened; it is separate from the contact pass because touching-or-not is a
    /// coin toss in a dense packing: a branch there mispredicts about every other pair.
    struct Touching {
        std::vector<int> k, i;          ///< pair index (into the PairSet) and its row
        std::vector<double> dx, dy, dz; ///< branch vector r_j - r_i (nearest image)
        std::vector<int> opened;        ///< pairs whose contact opened (vector pass)
        /// Columns for the lane kernel, one chunk of contacts at a time (kChunk, engine.cpp).
        contact::Lanes lanes;
        int count = 0;
        /// Room for `pairs` pairs (+ 8: the vector pass stores whole vectors).
        void reserve(int pairs);
    };
    /// Pass 1 on pairs [k0, k1) of `ps` into `buf` (the touching kernel).
    void find_touching(const PairSet& ps, int k0, int k1, Touching& buf);
    /// Pass 2: the contact law on the touching pairs, in three loops: gather the pair data into
    /// columns, the lane kernel (contact/lanes.hpp: 4 or 8 contacts per instruction, the same
    /// bits as contact::evaluate), then write back histories and forces in pair order: each
    /// row's own sums held in registers, the j half added to force_[j] / torque_[j] when j <
    /// j_end (a higher thread's sphere is that thread's to sum). Imported: pairs of a lower
    /// thread's rows, only their j halves added, no virial. Friction: mu > 0 (without, spins and
    /// torques are left out). Virial in blocks.
    template <bool Imported, bool Friction>
    void contact_pass(const PairSet& ps, Touching& buf, int j_end);
    /// W += blocks [b0, b1) in order: compute_forces() sums them all from zero, run_threads()
    /// each thread's along its chain, the same additions.
    void add_virial_blocks(int b0, int b1, Eigen::Matrix3d& W) const;

    /// The arrays of the per-sphere loops, passed as locals (stores into r and v could otherwise
    /// alias members, and the compiler would read them again for every sphere). external and
    /// frozen are null when the mode is off; vmid: per sphere, the mid-step velocity
    /// (threads > 1).
    struct Spheres {
        Vec3* r;
        Vec3* v;
        Vec3* w;
        const Vec3* force;
        const Vec3* torque;
        const Vec3* external;
        const char* frozen;
        const double* dt_over_m;
        const double* dt_over_I;
        const double* mass;
        Vec3* vmid;
    };
    Spheres spheres();
    /// Pass 1's inputs besides the pairs.
    struct TouchingInput {
        const Vec3* r;
        int n;
        const double* R;
        double contact_mono; ///< R_i + R_j when all radii are equal, else 0
        Vec3 L, half;        ///< the cell and its halves
        const char* frozen;  ///< null: none
        bool allow_new;      ///< false: only pairs with a history may touch
    };
    TouchingInput touching_input() const;
    /// The loops of a step that have vector implementations, chosen once (choose, at
    /// construction and by freeze): the scalar loops (engine.cpp, the reference) or the AVX-512
    /// ones (engine_kernels.cpp), which give the same bits; and the ISA of the lane kernel.
    struct Kernels {
        /// Spheres [i0, i1): r = ratio (r + dt v) wrapped into [0, L), v = ratio v (a frozen
        /// sphere: r = ratio r). Returns the largest |v|^2 of the moving spheres (the v they
        /// moved by).
        double (*drift)(const Spheres& s, int i0, int i1, const Vec3& ratio, const Vec3& L,
                        double dt);
        /// Pass 1 on pairs [k0, k1) of ps: the touching pairs into buf (a pair of two frozen
        /// spheres left out), the histories of the pairs that opened forgotten.
        void (*touching)(const TouchingInput& in, const PairSet& ps, int k0, int k1, Touching& buf);
        /// Spheres [i0, i1): v += dt F / m (F with its external push), omega += dt Q / I (a
        /// frozen sphere's velocities zeroed); m vmid vmid^T added to mvv in sphere order, vmid
        /// the mean of the old and new v.
        void (*kick)(const Spheres& s, int i0, int i1, Eigen::Matrix3d& mvv);
        /// kick's velocity updates, each vmid stored into s.vmid instead of summed.
        void (*kick_store)(const Spheres& s, int i0, int i1);
        /// kick's sum from the stored vmid (frozen spheres skipped): the same additions.
        void (*kinetic_sum)(const Spheres& s, int i0, int i1, Eigen::Matrix3d& mvv);
        /// The lane kernel of the contact pass (contact::evaluate_lanes).
        contact::Isa lanes;

        /// The table for `isa` (contact::kernel_isa()) with the modes as they are: a vector loop
        /// only where it is defined, none frozen (frozen == nullptr) for all of them, and no
        /// external force as well for kick and kick_store.
        static Kernels choose(contact::Isa isa, bool frozen, bool external);
        static double drift_scalar(const Spheres& s, int i0, int i1, const Vec3& ratio,
                                   const Vec3& L, double dt);
        static void touching_scalar(const TouchingInput& in, const PairSet& ps, int k0, int k1,
                                    Touching& buf);
        static void kick_scalar(const Spheres& s, int i0, int i1, Eigen::Matrix3d& mvv);
        static void kick_store_scalar(const Spheres& s, int i0, int i1);
        static void kinetic_sum_scalar(const Spheres& s, int i0, int i1, Eigen::Matrix3d& mvv);
        /// The scalar kick of sphere i, its mid-step velocity into vmid; a frozen sphere's
        /// velocities are zeroed instead (returns false).
        static bool kick_sphere(const Spheres& s, int i, Vec3& vmid);
    };
    /// kernels_ for the modes as they are now (the constructor; freeze, which may add the first
    /// frozen sphere).
    void choose_kernels();

    // Threads (engine_threads.cpp).
    /// threads > 1: `steps` steps in one parallel region, three barriers per step (four when
    /// the list is rebuilt).
    void run_threads(long steps);
    /// after_build()'s part with threads: partition, imports, the threads' buffers.
    void after_build_threads();
    /// Per-thread ranges of rows (bounds_): equal work, the imported pairs counted.
    void partition();
    /// The thread of each sphere under bounds_.
    std::vector<int> owners() const;
    /// Each thread's imported pairs and its spheres that other threads read (shared_runs_).
    void assign_imports();
    /// Asks for writing the lines of thread t's spheres that other threads read (shared_runs_):
    /// r and v before the drift (positions), v and omega before the kick.
    void prefetch_shared_for_write(int t, bool positions) const;

    Packing& p_;
    Options opt_;
    Modes modes_;
    /// How each cell length moves (from Options::stress_control, then set_axis).
    std::array<AxisControl, 3> axes_;
    bool cell_moves_ = false; ///< any axis not fixed
    contact::Law law_;
    contact::Isa isa_ = contact::Isa::scalar; ///< contact::kernel_isa() at construction
    Kernels kernels_{};                       ///< choose_kernels()
    double dt_ = 0.0;
    double cell_mass_ = 1.0;
    VerletList list_;
    std::vector<Vec3> force_, torque_;
    // Determinism with threads. A single thread adds each pair's force to its two spheres in
    // list order, so sphere s sums the pairs where it is j by ascending i, then its own row.
    // With threads, each owns a range of rows and of spheres (bounds_) and sums its spheres'
    // forces whole, in that order: first its imported pairs, those of lower threads' rows whose
    // j is its own (ascending in the list), whose j halves only it adds, then its own rows (the
    // j halves of spheres of higher threads left to them). An imported pair is evaluated twice,
    // by the owner of its row (which keeps its history in the list) and by the owner of its j,
    // which keeps a copy of the history (Imports::hist) that the same operations on the same
    // inputs keep equal to the list's, bit for bit; the copy is taken from the list when the list
    // is built (between runs only make_lazy_histories writes histories, of frictionless pairs,
    // whose copies are not read). Every sum is the one-thread sum, operation for operation:
    // the same bits for any thread count and any partition, so a resumed run repeats an
    // uninterrupted one. No thread writes another's force sums, and nothing waits for one.
    struct Imports {
        std::vector<int> nbr, row;          ///< j and i of each imported pair, in list order
        std::vector<unsigned char> active;  ///< the copy of active_
        std::vector<contact::History> hist; ///< the copy of list_.hist
        PairSet pairs() { return {nbr.data(), row.data(), active.data(), hist.data()}; }
    };
    std::vector<Imports> imports_; ///< per thread (threads > 1)
    /// Per thread: the runs of its spheres that other threads read.
    std::vector<std::vector<std::pair<int, int>>> shared_runs_;
    std::vector<Vec3> vmid_; ///< per sphere: mid-step velocity (threads > 1)
    /// Per listed pair: 0, not touching at the last evaluation; kLive, touching, its history in
    /// list_.hist; kLazy, touching, evaluated by the frictionless pass, which writes no history
    /// (T is zero, n and h follow from the positions): make_lazy_histories() writes it before
    /// anything reads it (sync_contacts, freeze). Carried across rebuilds with the histories.
    std::vector<unsigned char> active_;
    static constexpr unsigned char kLive = 1, kLazy = 2;
    std::vector<int> pair_row_; ///< per listed pair: its i
    /// What each thread writes every step about its spheres, a cache line per thread.
    /// disp_bound: an upper bound on their displacements since the list was built, as
    /// VerletList::needs_rebuild measures them (0 after a build, infinite at the start of run():
    /// positions may have been changed between runs). Each step it grows by the largest speed
    /// times dt and by the cell's stretch, plus margins far above round-off; while it is below
    /// the allowed displacement no sphere can be over it and the exact test is skipped. The
    /// rebuilds therefore happen at exactly the steps they did with the exact test every step.
    /// rebuild: this step's verdict (rebuild_due), which every thread reads after the drift.
    struct alignas(64) PerThread {
        double disp_bound = 0.0;
        bool rebuild = false;
    };
    std::vector<PerThread> per_thread_;
    /// Per thread: the touching pairs of its rows in two parts, [bounds_[t], split_[t]) and
    /// [split_[t], bounds_[t + 1]) (the second found first: run_threads()), and of its imported
    /// pairs.
    std::vector<Touching> touching_, touching_b_, touching_imp_;
    std::vector<int> split_;
    std::vector<int> bounds_; ///< per-thread ranges of i, block aligned (threads > 1)
    /// The virial is summed per block of kVirialBlock rows (in pair order), then the blocks
    /// in order: the same bits for any thread partition aligned to blocks.
    static constexpr int kVirialBlock = 64;
    std::vector<Eigen::Matrix3d> virial_blocks_;
    Eigen::Matrix3d virial_ = Eigen::Matrix3d::Zero();
    /// Per sphere (radii are fixed for the Engine's life): dt/m, dt/I and m (Packing::mass).
    std::vector<double> dt_over_m_, dt_over_I_, mass_;
    Stress stress_;
    double max_rate_ = 0.0;
    bool mono_ = false; ///< all radii equal
    double mono_meff_ = 0.0, mono_sqrt_Rstar_ = 0.0;
};

} // namespace granpack::md
