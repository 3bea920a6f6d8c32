#pragma once
// The contact law of hertz_mindlin.hpp evaluated on batches of touching contacts laid out as
// columns (structure of arrays), 4 (AVX2) or 8 (AVX-512) contacts per instruction, the ISA
// chosen at run time. hertz_mindlin.hpp stays the reference: every lane performs the same
// floating-point operations in the same order as contact::geometry + evaluate_touching, with
// selects where the reference branches, so the results are the same bits (tests/test_contact.cpp
// compares them contact by contact). No FMA contraction anywhere (top-level -ffp-contract=off),
// square roots and divisions only (IEEE-exact per lane).
#include "contact/hertz_mindlin.hpp"
#include "contact/lanes_isa.hpp"

#include <cstddef>
#include <vector>

namespace granpack::contact {

/// Column storage for up to capacity() contacts; columns are padded to a multiple of 8 so the
/// kernels run whole vectors (the padding lanes compute garbage that nobody reads).
class Lanes {
  public:
    void reserve(std::size_t n);
    std::size_t capacity() const { return stride_; }
    double* col(Col c) { return data_.data() + static_cast<std::size_t>(c) * stride_; }
    const double* col(Col c) const { return data_.data() + static_cast<std::size_t>(c) * stride_; }
    double* data() { return data_.data(); }
    std::size_t stride() const { return stride_; }

  private:
    std::vector<double> data_;
    std::size_t stride_ = 0;
};

enum class Isa { scalar, avx2, avx512 };
const char* isa_name(Isa isa);
/// Whether this CPU runs the kernel (scalar: always).
bool cpu_has(Isa isa);
/// The widest kernel this CPU runs, unless the environment variable GRANPACK_KERNEL
/// (scalar | avx2 | avx512) asks for another (benchmarks, tests); a value this CPU cannot run,
/// or an unknown one, throws std::invalid_argument naming the variable.
Isa kernel_isa();

/// The law (geometry + evaluate_touching) on contacts [0, count) of `lanes`, over time step dt.
/// Precondition: every contact touching, the history columns those of the pair. Outputs: F, the
/// torques and the new history (T, n, h, sqrt h); without friction (law.mu == 0) only F (the
/// vector kernels leave the other columns as they were, and read no spins or old history).
void evaluate_lanes(Isa isa, const Law& law, double dt, Lanes& lanes, int count);

} // namespace granpack::contact
