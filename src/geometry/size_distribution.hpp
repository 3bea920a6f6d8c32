#pragma once
// geometry/ owns the periodic cell, the packing state record and lattices.
// It may call nothing else in granpack.
//
// Size distributions of the spheres (MODEL.md section 1): diameters drawn reproducibly from a
// seed, in reduced units whose length a is the number-mean diameter (the mean of the drawn
// diameters is 1 exactly), and the random placement of such spheres as a dilute gas.
#include "geometry/packing.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace granpack {

/// A distribution of diameters. `kind`: mono | bidisperse | uniform | gaussian | lognormal |
/// file. `ratio` (bidisperse): large over small diameter; `fraction` (bidisperse): number
/// fraction of the small spheres; `width` (uniform, gaussian, lognormal): standard deviation
/// of the diameter over its mean; `diameters` (file): the list read from the file.
struct SizeDistribution {
    std::string kind = "mono";
    double ratio = 1.4;
    double fraction = 0.5;
    double width = 0.0;
    std::vector<double> diameters;
};

/// The kinds, as the parameter table lists them.
inline constexpr const char* kSizeKinds =
    "mono | bidisperse | uniform | gaussian | lognormal | file";

/// "" if the distribution can be drawn, else "FIELD: reason" with FIELD one of kind, ratio,
/// fraction, width, diameters (the caller names its own field for it).
std::string size_distribution_problem(const SizeDistribution& d);

/// n diameters with number mean exactly 1 (the drawn values divided by their mean), drawn
/// from `seed`: mono gives n ones; bidisperse round(fraction n) small spheres (the first ones)
/// and the rest large, no randomness; uniform a flat distribution of half width sqrt(3) width;
/// gaussian a normal one truncated at 3 standard deviations (redrawn beyond); lognormal one
/// with sigma_ln^2 = ln(1 + width^2); file the file's list itself when it holds n values, else
/// n values drawn from it with replacement. Throws std::invalid_argument on a bad distribution.
std::vector<double> draw_diameters(const SizeDistribution& d, std::size_t n, std::uint64_t seed);

/// Spheres of the given diameters placed at random without overlap (largest first, up to
/// 10^5 tries per sphere) in a cubic cell of solid fraction phi, Maxwell velocities at kT
/// from seed (a stream other than the one of the positions), zero angular velocities.
/// Throws std::invalid_argument when a sphere finds no place (phi too high for random
/// sequential addition).
Packing random_gas(const std::vector<double>& diameters, double phi, double kT, std::uint64_t seed);

} // namespace granpack
