#pragma once
// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
//
// Synthetic contact networks with known structure, for the tests and the benchmark of this
// layer (real packings come from the MD engine and HDF5 files).
#include "geometry/packing.hpp"

#include <cstdint>

namespace granpack::rigidity {

/// FCC crystal of n = 4 k^3 spheres of diameter 1 in a cubic periodic cell whose nearest
/// neighbours overlap by `overlap` (a), each centre displaced uniformly in [-jitter, jitter]^3
/// (jitter < overlap / 2 keeps all 12 neighbour contacts), then each contact kept with
/// probability keep_fraction (dilution towards a packing's coordination; 1 keeps all). Forces
/// are Hertz from the deflections (contact::contacts_from_overlaps: a periodic cell list, O(n)
/// at fixed density); with friction (mu > 0) every contact gets a random tangential
/// force of modulus below min(mu, 1) N / 2. Material: kappa, nu = 0.3, mu as given.
Packing fcc_network(int k, double overlap, double jitter, double keep_fraction, double mu,
                    double kappa, std::uint64_t seed);

} // namespace granpack::rigidity
