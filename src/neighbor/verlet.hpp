#pragma once
// neighbor/ owns the Verlet neighbour list (with the per-pair contact history it carries
// across rebuilds). It may call geometry/ (the pair search) and contact/ (for History).
#include "contact/hertz_mindlin.hpp"
#include "geometry/packing.hpp"

#include <vector>

namespace granpack {

/// Half Verlet list in compressed rows: the neighbours j > i of sphere i are
/// nbr[start[i] .. start[i+1]), sorted by j, each with its contact history. A pair is listed
/// when its gap is below `skin` at build time. Rows sorted by j make the force summation order
/// independent of when the list was built, so a resumed run repeats an uninterrupted one bit
/// for bit.
class VerletList {
  public:
    /// Build from scratch by the periodic pair search (geometry/pair_search.hpp), keeping the
    /// history of the pairs that were already listed, and, if `carried` is given, its per-pair
    /// byte the same way (0 for a pair new to the list). A packing's stored contact histories
    /// are loaded once, after the first build, by seed_history.
    void build(const Cell& cell, const std::vector<Vec3>& r, const std::vector<double>& R,
               double skin, std::vector<unsigned char>* carried = nullptr);
    /// Load contact histories (T, n, h, N) from a packing's contact list.
    void seed_history(const std::vector<ContactState>& contacts);
    /// True when some pair not listed could now be in contact: the largest scaled
    /// displacement since the build, measured in the current cell, and the cell's own
    /// shrinkage, could have eaten the skin. MODEL.md: rebuilds include the cell's deformation.
    bool needs_rebuild(const Cell& cell, const std::vector<Vec3>& r) const {
        return needs_rebuild(cell, r, 0, r.size());
    }
    /// The same test on spheres [i0, i1) only (threads test their own spheres; the list needs
    /// a rebuild when any range does). `max_disp2`, if given and the cell allows any
    /// displacement, receives the largest squared displacement of the range (as measured here).
    bool needs_rebuild(const Cell& cell, const std::vector<Vec3>& r, std::size_t i0, std::size_t i1,
                       double* max_disp2 = nullptr) const;
    /// The displacement (a) a sphere may make since the build, measured in `cell`, before a
    /// pair not listed could touch; 0 when the list must be rebuilt whatever the spheres did
    /// (the cell shrank by the skin, or `n` is not the size it was built for).
    double allowed_displacement(const Cell& cell, std::size_t n) const;

    std::size_t pairs() const { return nbr.size(); }
    int builds() const { return builds_; }

    std::vector<int> start;             ///< n + 1 row offsets
    std::vector<int> nbr;               ///< j of each listed pair
    std::vector<contact::History> hist; ///< history of each listed pair

  private:
    std::vector<Vec3> s0_; ///< scaled positions at build
    Vec3 L0_{1, 1, 1};     ///< cell at build
    double skin_ = 0.0;
    double max_contact_ = 0.0; ///< largest R_i + R_j
    int builds_ = 0;
};

} // namespace granpack
