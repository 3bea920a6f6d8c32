#pragma once
// edmd/ owns event-driven hard-sphere dynamics (MODEL.md section 5) and its stages.
// It may call geometry/ only.
#include "geometry/packing.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace granpack::edmd {

/// Time tau >= 0 after which two spheres, at separation dr = r_j - r_i (a) with relative
/// velocity dv = v_j - v_i (a/tau), come into contact when their contact distance is s (a) and
/// grows at speed u >= 0 (a/tau); +infinity if they never do. Solves
///   |dr + dv tau|^2 = (s + u tau)^2,  i.e.  A tau^2 + 2 B tau + C = 0,
/// A = dv^2 - u^2, B = dr.dv - s u, C = dr^2 - s^2, with the root written so that no two
/// nearly equal numbers are subtracted (C / (-B + sqrt(D)) for the approaching branch).
/// A pair already overlapping by round-off (C <= 0) and approaching (B < 0) collides at once.
/// tau_max: the caller only wants times below it; larger ones may come back as +infinity.
inline double collision_time(const double dr[3], const double dv[3], double s, double u,
                             double tau_max = std::numeric_limits<double>::infinity()) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const double b = dr[0] * dv[0] + dr[1] * dv[1] + dr[2] * dv[2] - s * u;
    const double a = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2] - u * u;
    if (b >= 0.0 && a >= 0.0) return inf;
    const double c = dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2] - s * s;
    if (b < 0.0) {
        if (c <= 0.0) return 0.0;
        // With A >= 0, sqrt(D) <= |B| and tau >= C / (2|B|): pairs that cannot beat tau_max
        // are rejected before the square root and the division.
        if (a >= 0.0 && c >= -2.0 * b * tau_max) return inf;
        const double d = b * b - a * c;
        if (d < 0.0) return inf;
        return c / (std::sqrt(d) - b);
    }
    // Receding now (B >= 0) but the contact distance grows faster than the pair separates in the
    // long run (A < 0): the later root, where the growing spheres catch up. If a round-off
    // overlap never opens (D < 0), the closest approach to opening is at tau = B / (-A).
    const double d = b * b - a * c;
    if (d < 0.0) return b / (-a);
    return (b + std::sqrt(d)) / (-a);
}

/// Impulse J (m a/tau) exerted by i on j along the unit normal n (from i to j) in a collision of
/// masses mi, mj whose relative normal velocity is vn = (v_j - v_i).n (a/tau, < u_c when
/// approaching) while the contact distance grows at u_c (a/tau). The rule reflects the normal
/// velocity in the frame of the moving surfaces, vn' - u_c = -(vn - u_c), so growing spheres
/// always leave with vn' >= u_c (Lubachevsky-Stillinger) and u_c = 0 is the elastic collision.
/// Velocities change by dv_j = +J/mj n, dv_i = -J/mi n.
inline double collision_impulse(double vn, double u_c, double mi, double mj) {
    const double reduced_mass = mi * mj / (mi + mj);
    return 2.0 * reduced_mass * (u_c - vn);
}

/// Counters of an event-driven run, cumulative since construction.
struct EventStats {
    std::uint64_t collisions = 0;
    std::uint64_t neighbour_updates = 0; ///< a sphere reached the edge of its bounding sphere
    std::uint64_t stale_events = 0;      ///< popped events whose partner had moved on since
    std::uint64_t clock_resets = 0;
    std::uint64_t full_rebuilds = 0; ///< all neighbour lists and events recomputed
    double virial = 0.0;             ///< sum over collisions of J |r_ij| (m a^2 / tau)
    double ke_time = 0.0;            ///< integral of the kinetic energy over time (m a^2 / tau)
    double time = 0.0;               ///< simulated time (tau)
    /// Smallest (vn' - u_c) over all collisions (a/tau): >= 0 means every pair separated.
    double min_separation_speed = std::numeric_limits<double>::infinity();
};

/// Exact event-driven dynamics of hard spheres in a fixed periodic rectangular cell, optionally
/// with all radii growing in proportion (Lubachevsky-Stillinger).
///
/// Event calendar: a complete binary tournament tree holding exactly one event per sphere (its
/// earliest predicted collision or neighbour-list update), with a per-sphere collision counter
/// to recognise events whose partner has collided since the prediction. Chosen over a calendar
/// queue because it needs no tuning to the time scale of the run: LS compression shortens the
/// mean free time by orders of magnitude, which would force a calendar queue to be re-binned,
/// while log2(4096) = 12 levels of 16-byte nodes stay in cache.
///
/// Neighbours (Donev, Torquato & Stillinger, J. Comput. Phys. 202, 737 (2005)): each sphere
/// owns a bounding sphere of radius (1 + skin) R_i(t_update) about its centre at its last
/// update; two spheres are neighbours when their bounding spheres overlap, and only
/// neighbours can collide. Leaving the bounding sphere (|x_i - A_i| + R_i(t) = R^B_i, growth
/// included) is an event: the sphere's list is rebuilt from a cell grid of the bounding-sphere
/// centres, whose cells are at least as wide as the largest bounding diameter (the grid is
/// rebuilt wider should growth outrun it), and only the lists of neighbours gained or lost are
/// touched. At Phi = 0.45 and skin 0.5 a sphere has ~12 neighbours instead of the ~26
/// candidates of a 27-cell search.
///
/// Time: each sphere carries the time of its last update (lazy advance); every 64 n events all
/// spheres are brought to the present and the clock origin is reset, so that the differences
/// t - t_i stay small and round-off does not grow with the simulated time. The lists are then
/// rebuilt with the spheres renumbered in grid order (memory locality).
///
/// Masses are Packing::mass(i) at construction and stay fixed while radii grow.
class EventDriven {
  public:
    /// Copies positions, velocities and radii. `max_contact_diameter` (a): the largest
    /// R_i + R_j the run is expected to reach, which sizes the grid (0: the present one).
    /// `skin`: bounding-sphere radius over the sphere's radius, minus 1 (reduced, down to 0.02,
    /// if the cell is too small for two grid cells of that width).
    /// Throws std::invalid_argument if two spheres overlap beyond 1e-10 of their contact
    /// distance or the cell is narrower than two grid cells even so (L < 2.04 max diameter).
    explicit EventDriven(const Packing& p, double max_contact_diameter = 0.0,
                         double skin = kDefaultSkin);
    static constexpr double kDefaultSkin = 0.5; ///< fastest at Phi = 0.45 (docs/EDMD.md)

    /// Process events until `duration` (tau) has elapsed or `max_collisions` more collisions
    /// happened, whichever comes first. Returns the number of collisions processed. Throws
    /// std::invalid_argument if growth makes the bounding spheres too large for the cell.
    std::uint64_t advance(double duration, std::uint64_t max_collisions);

    /// Mean diameter growth speed d sigma/dt (a/tau); radii grow in proportion to their size.
    /// Recomputes every event.
    void set_growth_rate(double dsigma_dt);
    double growth_rate() const { return growth_rate_; }

    /// Multiply all velocities by f (recomputes every event).
    void scale_velocities(double f);

    /// Bring every sphere to the present time and reset the clock origin.
    void synchronise();

    /// Copy the state (positions wrapped in the cell, velocities, present radii) into p; p
    /// keeps everything else (omega, contacts, material...). p.time is advanced by the time
    /// simulated since the previous write.
    void write_to(Packing& p);

    std::size_t size() const { return sphere_.size(); }
    double time() const { return origin_ + now_; } ///< simulated time since construction (tau)
    const EventStats& stats() const;
    double kinetic_energy() const;  ///< exact sum 1/2 m v^2 (m a^2/tau^2)
    Vec3 momentum() const;          ///< total momentum (m a/tau)
    double mean_diameter() const;   ///< at the present time (a)
    double solid_fraction() const;  ///< at the present time
    double mean_neighbours() const; ///< mean neighbour-list length
    /// Time (tau from now) at which the solid fraction reaches phi under the present growth
    /// rate; +infinity without growth or if phi is already passed.
    double time_to_solid_fraction(double phi) const;

  private:
    // One sphere: position at its own time t, velocity, radius at the clock origin. 64 bytes,
    // so that a pair test touches one cache line per partner.
    struct alignas(64) Sphere {
        double x[3];
        double t;
        double v[3];
        double R0;
    };
    struct Bound { // bounding sphere: centre A (in the cell) and radius RB (a)
        double A[3];
        double RB;
    };
    struct Neighbour {
        int j;
        int image; // index into image_: r_j + image_[image] is the image near sphere i
    };
    struct Event {
        int partner;         // >= 0: collision with that sphere; kUpdate / kNone
        std::uint32_t count; // partner's collision counter at prediction time
    };
    struct Node { // node of the event tree: the earliest event time below it and its sphere
        double t;
        int i;
    };
    static constexpr int kUpdate = -1; // the sphere reaches the edge of its bounding sphere
    static constexpr int kNone = -2;

    void full_rebuild(double min_grid_width); // needs synchronised spheres
    void build_list(int i);                   // i's own list from the grid
    void relink(int i, int n_old);            // make the other lists agree with i's new list
    void grow_lists();                        // double the list capacity, keeping the lists
    void predict(int i, double& t_best, Event& best) const;
    void predict_all();
    void schedule(int i); // predict and update the event tree
    void tree_set(int i, double t);
    void tree_build();
    void process_collision(int i, int j, double t);
    void process_update(int i, double t);
    void cell_insert(int i, int c);
    void cell_remove(int i);
    void grow_cells();
    int cell_of_point(const double A[3]) const;
    double contact_scale(double t) const { return 1.0 + beta_ * t; }
    Neighbour* list_of(int i) { return &list_[static_cast<std::size_t>(i) * stride()]; }
    const Neighbour* list_of(int i) const { return &list_[static_cast<std::size_t>(i) * stride()]; }

    double L_[3];
    double skin_;
    // The 27 lattice translations, index (dx+1) + 3 (dy+1) + 9 (dz+1), padded to 4 doubles
    // for the vector pair test.
    alignas(32) double image_[27][4];
    std::vector<Sphere> sphere_;
    std::vector<Bound> bound_;
    std::vector<double> mass_;
    std::vector<int> id_; // the packing's index of each (grid-ordered) sphere
    std::vector<std::uint32_t> count_;
    std::vector<Event> event_;
    // Event calendar: a complete binary tournament tree over `leaves_` (a power of two >= n)
    // leaves, node 1 the root, leaf leaves_ + i sphere i's earliest event; each inner node holds
    // the earlier of its children. An update walks one path to the root with a branch-free
    // choice per level and no position bookkeeping (the binary heap's sift-down and its
    // heap_pos_ scatter were 18 % of the time).
    int leaves_ = 1;
    std::vector<Node> tree_;
    // Neighbour lists: fixed capacity per sphere in one array (doubled on overflow), plus one
    // spare slot per sphere that build_list writes candidates into before counting them.
    int capacity_ = 32;
    std::size_t stride() const { return static_cast<std::size_t>(capacity_) + 1; }
    std::vector<Neighbour> list_;
    std::vector<int> list_size_;
    std::vector<Neighbour> old_list_; // i's list before its update (relink's scratch)
    std::vector<int> mark_;           // relink's scratch: 1 + image of an old entry, else 0
    bool rebuild_pending_ = false;
    // Grid of bounding spheres: each cell holds up to cell_cap_ copies of its bounding spheres
    // side by side, so that a list build streams through memory instead of chasing links.
    int nc_[3] = {0, 0, 0};
    double w_[3] = {0, 0, 0};
    double grid_width_ = 0.0;
    int cell_cap_ = 0;
    std::vector<int> cell_count_;
    std::vector<Bound> cell_bound_; // [c * cell_cap_ + k]
    std::vector<int> cell_id_;      // [c * cell_cap_ + k]
    std::vector<int> cell_of_, slot_of_;
    double now_ = 0.0;    // clock, relative to the origin (tau)
    double origin_ = 0.0; // simulated time at the clock origin (tau)
    double beta_ = 0.0;   // relative growth rate of every radius at the clock origin (1/tau)
    double growth_rate_ = 0.0;
    double ke_ = 0.0;   // tracked kinetic energy
    double t_ke_ = 0.0; // clock time up to which ke_time is accumulated
    double written_time_ = 0.0;
    std::uint64_t events_since_reset_ = 0;
    mutable EventStats stats_;
};

/// Largest relative overlap (R_i + R_j - r_ij)/(R_i + R_j) over the pairs closer than
/// 2 max R (nearest images in the periodic cell); -1 if there is no such pair. > 0 means an
/// overlap; among touching or overlapping pairs it is the worst one.
double max_relative_overlap(const Packing& p);
/// True if some pair is closer than its contact distance by more than `tolerance` relative.
bool has_overlap(const Packing& p, double tolerance = 1e-10);

} // namespace granpack::edmd
