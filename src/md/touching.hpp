#pragma once
// Internal to md/: pass 1 of the force loop (which listed pairs touch) on 8 pairs per
// instruction. The AVX-512 translation unit includes nothing but this header and <immintrin.h>
// (as contact/lanes_isa.hpp explains: no shared inline function may get an AVX-512 body).
// Subtractions, compares and products only, in the order of Engine::Kernels::touching_scalar's
// loop, so the touching set and the branch vectors are the same bits.

namespace granpack::md::touching_detail {

struct Input {
    const double* r;             ///< positions, 3 doubles per sphere
    int n;                       ///< spheres
    const double* R;             ///< radii
    double contact_mono;         ///< R_i + R_j when all radii are equal, else 0
    const int* nbr;              ///< j of each listed pair
    const int* row;              ///< i of each listed pair
    const unsigned char* active; ///< 1 where the pair carries a history
    double L[3], half[3];        ///< cell lengths and their halves
    bool allow_new;              ///< false: only pairs with a history may touch
};

/// Touching pairs of list indices [k0, k1), in ascending k: their k, i and branch vector
/// r_j - r_i (nearest image) in columns. Every output array needs k1 - k0 + 8 entries (whole
/// vectors are stored). Pairs that carried a history and no longer touch are appended to
/// `opened` (k1 - k0 + 8 entries); their count is returned in *n_opened.
int run_avx512(const Input& in, int k0, int k1, int* out_k, int* out_i, double* dx, double* dy,
               double* dz, int* opened, int* n_opened);

} // namespace granpack::md::touching_detail
