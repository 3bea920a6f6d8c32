// The body of the lane kernels, included by lanes_avx2.cpp and lanes_avx512.cpp inside an
// anonymous namespace after defining V (GCC vector of W doubles), W and vsqrt(V).
// Each line mirrors one line of contact::geometry / evaluate_touching / rotate_between /
// rotate_about (hertz_mindlin.hpp), with the same operations in the same order: Eigen's
// dot and squaredNorm of 3-vectors sum (x + y) + z, scalar * vector is per component, the
// branches of the reference are selects (a lane whose condition is false keeps exactly the
// value the reference keeps). Any change there must be made here too; test_contact checks.

[[gnu::always_inline]] inline V ld(const double* p) {
    V v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
[[gnu::always_inline]] inline void st(double* p, V v) {
    __builtin_memcpy(p, &v, sizeof v);
}
struct V3 {
    V x, y, z;
};
[[gnu::always_inline]] inline V dot(const V3& a, const V3& b) {
    return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
[[gnu::always_inline]] inline V3 cross(const V3& a, const V3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[gnu::always_inline]] inline V3 scale(V s, const V3& a) {
    return {s * a.x, s * a.y, s * a.z};
}
[[gnu::always_inline]] inline V3 select(decltype(V{} < V{}) m, const V3& a, const V3& b) {
    return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}

// Friction false (mu = 0): T is zero and the torques are not outputs; only F is computed and
// stored (the spins, the old T, n, h are not read), with the same operations for F.
template <bool Friction>
void run_kernel(const LawConstants& c, double* base, unsigned long stride, int count) {
    auto col = [&](Col f) { return base + static_cast<unsigned long>(f) * stride; };
    double *dx = col(Col::dx), *vx = col(Col::vx), *wix = col(Col::wix), *wjx = col(Col::wjx);
    double *Ri_ = col(Col::Ri), *Rj_ = col(Col::Rj), *meff_ = col(Col::meff);
    double* sqrt_Rstar_ = col(Col::sqrt_Rstar);
    double *Tx = col(Col::Tx), *nx = col(Col::nx), *h_ = col(Col::h), *sqrt_h_ = col(Col::sqrt_h);
    double *Fx = col(Col::Fx), *Qix = col(Col::Qix), *Qjx = col(Col::Qjx);
    const unsigned long s1 = stride, s2 = 2 * stride;
    const V one = V{} + 1.0;
    for (int m = 0; m < count; m += W) {
        const V3 d{ld(dx + m), ld(dx + s1 + m), ld(dx + s2 + m)};
        const V3 vrel{ld(vx + m), ld(vx + s1 + m), ld(vx + s2 + m)};
        const V Ri = ld(Ri_ + m), Rj = ld(Rj_ + m);
        const V sum = Ri + Rj;
        // contact::geometry
        const V r = vsqrt(dot(d, d));
        const V3 n{d.x / r, d.y / r, d.z / r};
        const V h = sum - r;
        const V sqrt_h = vsqrt(h);
        const V kn = c.Et * ld(sqrt_Rstar_ + m) * sqrt_h;
        const V N_el = (2.0 / 3.0) * kn * h;
        const V alpha = 2.0 * c.zeta * vsqrt(ld(meff_ + m) * kn);
        // evaluate_touching
        const V li = Ri - 0.5 * h, lj = Rj - 0.5 * h;
        const V hdot = -dot(vrel, n);
        const V N = N_el + alpha * hdot;

        V3 T{V{}, V{}, V{}};
        if constexpr (Friction) {
            const V3 wi{ld(wix + m), ld(wix + s1 + m), ld(wix + s2 + m)};
            const V3 wj{ld(wjx + m), ld(wjx + s1 + m), ld(wjx + s2 + m)};
            const V3 warm{li * wi.x + lj * wj.x, li * wi.y + lj * wj.y, li * wi.z + lj * wj.z};
            const V3 wxn = cross(warm, n);
            const V3 vc{vrel.x - wxn.x, vrel.y - wxn.y, vrel.z - wxn.z};
            const V3 T0{ld(Tx + m), ld(Tx + s1 + m), ld(Tx + s2 + m)};
            const V3 n0{ld(nx + m), ld(nx + s1 + m), ld(nx + s2 + m)};
            const V h0 = ld(h_ + m), sqrt_h0 = ld(sqrt_h_ + m);
            // rotate_between(T0, n0, n)
            const V3 k = cross(n0, n);
            const V cs = dot(n0, n);
            const V3 kxv = cross(k, T0);
            const V q = dot(k, T0) / (1.0 + cs);
            V3 Tr{(cs * T0.x + kxv.x) + q * k.x, (cs * T0.y + kxv.y) + q * k.y,
                  (cs * T0.z + kxv.z) + q * k.z};
            Tr = select(cs <= -1.0 + 1e-12, V3{-T0.x, -T0.y, -T0.z}, Tr);
            // rotate_about(Tr, n, 0.5 dt n.(wi + wj))
            const V3 ws{wi.x + wj.x, wi.y + wj.y, wi.z + wj.z};
            const V phi = 0.5 * c.dt * dot(n, ws);
            const V t = 0.5 * phi;
            const V inv = 1.0 / (1.0 + t * t);
            const V a = (1.0 - t * t) * inv, b = 2.0 * t * inv;
            const V3 nxv = cross(n, Tr);
            V3 T1{a * Tr.x + b * nxv.x, a * Tr.y + b * nxv.y, a * Tr.z + b * nxv.z};
            if (!c.rotate_T) T1 = T0; // the variant: projected, not turned
            const V tn = dot(T1, n);
            T1 = V3{T1.x - tn * n.x, T1.y - tn * n.y, T1.z - tn * n.z};
            // Walton
            if (c.walton) {
                const auto unloading = h0 - h > 4.0 * __DBL_EPSILON__ * sum;
                const V walton = sqrt_h / sqrt_h0;
                T1 = scale(unloading ? walton : one, T1);
            }
            T = select(h0 > 0.0, T1, T0);
            const V kt = c.kt_ratio * kn;
            const V3 du = scale(V{} - c.dt, vc);
            const V dn = dot(du, n);
            T.x += kt * (du.x - dn * n.x);
            T.y += kt * (du.y - dn * n.y);
            T.z += kt * (du.z - dn * n.z);
            if (c.coulomb) {
                const V Tmax = c.mu * (c.coulomb_total ? (N > 0.0 ? N : V{}) : N_el);
                const V T2 = dot(T, T);
                const V slide = Tmax / vsqrt(T2);
                T = scale(T2 > Tmax * Tmax ? slide : one, T);
            }
        }
        st(Fx + m, N * n.x + T.x), st(Fx + s1 + m, N * n.y + T.y), st(Fx + s2 + m, N * n.z + T.z);
        if constexpr (Friction) {
            st(Tx + m, T.x), st(Tx + s1 + m, T.y), st(Tx + s2 + m, T.z);
            st(nx + m, n.x), st(nx + s1 + m, n.y), st(nx + s2 + m, n.z);
            st(h_ + m, h), st(sqrt_h_ + m, sqrt_h);
            const V3 nxT = cross(n, T);
            const V mli = -li, mlj = -lj;
            st(Qix + m, mli * nxT.x), st(Qix + s1 + m, mli * nxT.y), st(Qix + s2 + m, mli * nxT.z);
            st(Qjx + m, mlj * nxT.x), st(Qjx + s1 + m, mlj * nxT.y), st(Qjx + s2 + m, mlj * nxT.z);
        }
    }
}

void run_kernel(const LawConstants& c, double* base, unsigned long stride, int count) {
    if (c.friction)
        run_kernel<true>(c, base, stride, count);
    else
        run_kernel<false>(c, base, stride, count);
}
