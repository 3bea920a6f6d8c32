#pragma once
// contact/ owns the contact law of MODEL.md section 2 (Hertz, normal viscosity, Mindlin tangential
// spring with Walton rescaling, Coulomb, transport with the contact), the contacts a packing's
// overlaps imply and the stress of its contact forces. It calls only geometry/.
// The force loop in md/engine.cpp is its one caller in the dynamics; tests call it directly.
#include "geometry/packing.hpp"

#include <cmath>
#include <limits>

namespace granpack::contact {

/// Constants of the law, precomputed from a Material (reduced units a = m = P = 1).
struct Law {
    double Et = 1.0;            ///< E / (1 - nu^2), units of P
    double kt_ratio = 1.0;      ///< K_T / K_N = (2 - 2 nu) / (2 - nu)
    double mu = 0.0;            ///< friction coefficient (may be +infinity)
    double zeta = 0.0;          ///< normal damping, fraction of critical
    bool walton = true;         ///< Material::walton
    bool rotate_T = true;       ///< Material::rotate_T
    bool coulomb_total = false; ///< Material::coulomb_total

    static Law from(const Material& m) {
        return Law{
            m.Et(),         (2.0 - 2.0 * m.nu) / (2.0 - m.nu), m.mu, m.zeta, m.walton, m.rotate_T,
            m.coulomb_total};
    }
    /// Effective radius R* = R_i R_j / (R_i + R_j).
    static double reduced_radius(double Ri, double Rj) { return Ri * Rj / (Ri + Rj); }
    /// Hertz normal force N(h) = (4/3) E* sqrt(R*) h^(3/2), with E* = Et/2.
    double normal_force(double h, double Rstar) const {
        return h > 0.0 ? (2.0 / 3.0) * Et * std::sqrt(Rstar) * h * std::sqrt(h) : 0.0;
    }
    /// Normal stiffness K_N = dN/dh = Et sqrt(R*) h^(1/2).
    double normal_stiffness(double h, double Rstar) const {
        return h > 0.0 ? Et * std::sqrt(Rstar * h) : 0.0;
    }
    /// Deflection h at which the normal force equals N.
    double deflection_for(double N, double Rstar) const {
        return std::cbrt(std::pow(1.5 * N / (Et * std::sqrt(Rstar)), 2.0));
    }
    /// Elastic energy of a contact: (4/15) Et sqrt(R*) h^(5/2) + T^2 / (2 K_T)
    /// (monodisperse: (2/15) Et sqrt(a) h^(5/2)).
    double energy(double h, double Rstar, double T2) const {
        if (h <= 0.0) return 0.0;
        const double kt = kt_ratio * normal_stiffness(h, Rstar);
        return (4.0 / 15.0) * Et * std::sqrt(Rstar) * h * h * std::sqrt(h) +
               (kt > 0.0 ? 0.5 * T2 / kt : 0.0);
    }
};

/// Lever arm from a centre to the contact point: R - h/2. The two arms of a pair add up to the
/// distance r, so a rigid rotation of the pair moves both contact points alike (objectivity).
/// Every code that needs the contact point (torques, moments, rigidity matrix) uses this.
inline double lever_arm(double R, double h) {
    return R - 0.5 * h;
}

/// What a contact remembers from one step to the next.
struct History {
    Vec3 T{0.0, 0.0, 0.0}; ///< elastic tangential force exerted by i on j, P a^2
    Vec3 n{0.0, 0.0, 0.0}; ///< unit normal i -> j at the previous evaluation
    double h = 0.0;        ///< deflection at the previous evaluation (0: new or open contact)
    double sqrt_h = 0.0;   ///< its square root (K_T is proportional to it: Walton's ratio)
};

/// Kinematics of the pair at the time of evaluation.
struct PairState {
    Vec3 d;       ///< branch vector r_j - r_i (nearest image), a
    Vec3 vrel;    ///< velocity of centre j minus centre i, affine part included, a/tau
    Vec3 omega_i; ///< angular velocities, 1/tau
    Vec3 omega_j;
    double Ri, Rj;     ///< radii, a
    double meff;       ///< m_i m_j / (m_i + m_j)
    double sqrt_Rstar; ///< sqrt(R_i R_j / (R_i + R_j))
};

/// Result of one evaluation: the total force exerted by i on j and the torques.
struct Force {
    Vec3 F{0.0, 0.0, 0.0};        ///< on j; -F acts on i
    Vec3 torque_i{0.0, 0.0, 0.0}; ///< on i
    Vec3 torque_j{0.0, 0.0, 0.0}; ///< on j
    double N_elastic = 0.0;       ///< Hertz part of the normal force
    bool touching = false;
};

/// Rotate a vector v by the rotation that takes unit vector a to unit vector b (the shortest
/// one, about a x b). Exact finite rotation (Rodrigues) written without trigonometry.
inline Vec3 rotate_between(const Vec3& v, const Vec3& a, const Vec3& b) {
    const Vec3 k = a.cross(b);
    const double c = a.dot(b);
    if (c <= -1.0 + 1e-12) return -v; // antiparallel: never happens within one step
    return c * v + k.cross(v) + (k.dot(v) / (1.0 + c)) * k;
}

/// Rotate v, tangent to unit n, about n by the angle 2 atan(phi/2) = phi - phi^3/12 + ...
/// (Cayley form: an exact rotation, so |v| is kept to round-off, without trigonometry; the
/// angle per step is ~1e-5, where the difference from phi is far below round-off).
inline Vec3 rotate_about(const Vec3& v, const Vec3& n, double phi) {
    const double t = 0.5 * phi;
    const double inv = 1.0 / (1.0 + t * t);
    return ((1.0 - t * t) * inv) * v + (2.0 * t * inv) * n.cross(v);
}

/// The history-free part of a touching contact: distance, normal, deflection, Hertz
/// stiffness and force, damping coefficient. Split from evaluate() so the force loop can
/// compute it for many contacts in a row (its square roots and divisions then overlap
/// across contacts instead of lengthening each contact's chain); evaluate() uses the same
/// function, so both give the same bits.
struct Geometry {
    double r;      ///< centre distance, a
    Vec3 n;        ///< unit normal i -> j
    double h;      ///< deflection R_i + R_j - r, a
    double sqrt_h; ///< its square root
    double kn;     ///< normal stiffness K_N = Et sqrt(R*) sqrt(h)
    double N_el;   ///< Hertz force (2/3) K_N h
    double alpha;  ///< normal viscosity 2 zeta sqrt(m_eff K_N)
};

/// Precondition: touching, |d| < R_i + R_j.
[[gnu::always_inline]] inline Geometry geometry(const Law& law, const Vec3& d, double sum,
                                                double meff, double sqrt_Rstar) {
    Geometry g;
    g.r = std::sqrt(d.squaredNorm());
    g.n = d / g.r;
    g.h = sum - g.r;
    g.sqrt_h = std::sqrt(g.h);
    g.kn = law.Et * sqrt_Rstar * g.sqrt_h;
    g.N_el = (2.0 / 3.0) * g.kn * g.h;
    g.alpha = 2.0 * law.zeta * std::sqrt(meff * g.kn);
    return g;
}

/// The rest of one step of the contact law for a touching pair whose geometry() is `g`.
/// Updates `hist`. Order: transport of T with the contact (rolling + pivoting, finite
/// rotations), Walton rescaling if the deflection decreased, elastic increment K_T du_T,
/// Coulomb projection.
[[gnu::always_inline]] inline Force evaluate_touching(const Law& law, const PairState& s,
                                                      const Geometry& g, double dt, History& hist) {
    Force out;
    const Vec3& n = g.n;
    const double h = g.h, sqrt_h = g.sqrt_h, kn = g.kn, N_el = g.N_el;
    const double sum = s.Ri + s.Rj;
    // Relative velocity of j's material point at the contact with respect to i's. The lever
    // arms R - h/2 add up to r, so a rigid rotation of the pair gives vc = 0 exactly
    // (objectivity); with R itself it would load the spring by h Omega dt per step.
    const double li = lever_arm(s.Ri, h), lj = lever_arm(s.Rj, h);
    const Vec3 vc = s.vrel - (li * s.omega_i + lj * s.omega_j).cross(n);
    const double hdot = -s.vrel.dot(n);
    const double N = N_el + g.alpha * hdot;

    Vec3 T = Vec3::Zero();
    if (law.mu > 0.0) {
        T = hist.T;
        if (hist.h > 0.0) {
            if (law.rotate_T) {
                T = rotate_between(T, hist.n, n);                                // rolling
                T = rotate_about(T, n, 0.5 * dt * n.dot(s.omega_i + s.omega_j)); // pivoting
            }
            // Round-off only after the rotations, which keep T tangent; without them (the
            // variant) the projection on the new tangent plane that simpler codes use.
            T -= T.dot(n) * n;
            // Walton: K_T(h)/K_T(h_old), never up. h = R_i + R_j - r carries an absolute
            // round-off of a few eps (R_i + R_j); a "decrease" below that is noise, and
            // acting on it would ratchet T down in a perfectly static contact.
            // Written as a select (T * 1 is T exactly): loading and unloading alternate
            // from step to step and a branch would mispredict.
            const bool unloading =
                law.walton && hist.h - h > 4.0 * std::numeric_limits<double>::epsilon() * sum;
            const double walton = sqrt_h / hist.sqrt_h;
            T *= unloading ? walton : 1.0;
        }
        const double kt = law.kt_ratio * kn;
        const Vec3 du = -dt * vc; // displacement of i relative to j at the contact
        T += kt * (du - du.dot(n) * n);
        if (std::isfinite(law.mu)) {
            // The variant bounds T by the total normal force, never below zero.
            const double Tmax = law.mu * (law.coulomb_total ? (N > 0.0 ? N : 0.0) : N_el);
            const double T2 = T.squaredNorm();
            // A select as well: sliding or not is data-dependent.
            const double slide = Tmax / std::sqrt(T2);
            T *= T2 > Tmax * Tmax ? slide : 1.0;
        }
    }
    hist.T = T;
    hist.n = n;
    hist.h = h;
    hist.sqrt_h = sqrt_h;

    out.F = N * n + T;
    const Vec3 nxT = n.cross(T);
    out.torque_i = -li * nxT;
    out.torque_j = -lj * nxT;
    out.N_elastic = N_el;
    out.touching = true;
    return out;
}

/// One step of the contact law over a time step dt (MODEL.md section 2). Updates `hist`.
/// Order: transport of T with the contact (rolling + pivoting, finite rotations), Walton
/// rescaling if the deflection decreased, elastic increment K_T du_T, Coulomb projection.
[[gnu::always_inline]] inline Force evaluate(const Law& law, const PairState& s, double dt,
                                             History& hist) {
    const double sum = s.Ri + s.Rj;
    if (s.d.squaredNorm() >= sum * sum) {
        hist = History{}; // an open contact forgets its tangential force
        return Force{};
    }
    return evaluate_touching(law, s, geometry(law, s.d, sum, s.meff, s.sqrt_Rstar), dt, hist);
}

} // namespace granpack::contact
