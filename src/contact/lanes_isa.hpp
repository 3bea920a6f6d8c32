#pragma once
// Internal to contact/lanes*.cpp: the entry points of the per-ISA kernels. The kernel
// translation units are compiled with -mavx2 / -mavx512f and include nothing but this header
// and <immintrin.h>, so no inline function of a shared header gets an AVX-512 body that the
// linker could pick for the rest of the program.

namespace granpack::contact {

/// The columns of a batch. Inputs: branch vector d = r_j - r_i, relative velocity (affine part
/// included), angular velocities, radii, m_eff, sqrt(R*), the history (T, n, h, sqrt h: read,
/// then overwritten with the new history). Outputs: F (on j), torques on i and j.
enum class Col : int {
    dx,
    dy,
    dz,
    vx,
    vy,
    vz,
    wix,
    wiy,
    wiz,
    wjx,
    wjy,
    wjz,
    Ri,
    Rj,
    meff,
    sqrt_Rstar,
    Tx,
    Ty,
    Tz,
    nx,
    ny,
    nz,
    h,
    sqrt_h,
    Fx,
    Fy,
    Fz,
    Qix,
    Qiy,
    Qiz,
    Qjx,
    Qjy,
    Qjz,
    count
};

namespace lanes_detail {

/// The law's constants as the kernels need them.
struct LawConstants {
    double Et, kt_ratio, mu, zeta, dt;
    bool friction;                        ///< mu > 0
    bool coulomb;                         ///< mu finite
    bool walton, rotate_T, coulomb_total; ///< Law's variants of the tangential law
};

/// `base` holds Col::count columns of `stride` doubles (stride a multiple of 8).
void run_avx2(const LawConstants& c, double* base, unsigned long stride, int count);
void run_avx512(const LawConstants& c, double* base, unsigned long stride, int count);

} // namespace lanes_detail
} // namespace granpack::contact
