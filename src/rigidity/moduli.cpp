// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness, stability and the static elastic moduli. It may call geometry/, contact/
// and analysis/ (backbone; the Coulomb-limit test of analysis/forces.hpp).
#include "rigidity/moduli.hpp"

#include "analysis/backbone.hpp"
#include "analysis/forces.hpp"
#include "contact/stress.hpp"
#include "rigidity/mechanisms.hpp"
#include "rigidity/stiffness.hpp"
#include "rigidity/suitesparse.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseLU>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace granpack::rigidity {

Eigen::Matrix3d voigt_basis(int J) {
    static const int pair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
    Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
    const int a = pair[J][0], b = pair[J][1];
    if (a == b) {
        B(a, a) = 1.0;
    } else {
        B(a, b) = 0.5; // engineering shear: eps_ab = eps_J / 2
        B(b, a) = 0.5;
    }
    return B;
}

TensorSummary summarise(const Voigt6& C) {
    TensorSummary t;
    t.C = C;
    const Voigt6 Cs = 0.5 * (C + C.transpose());
    const double norm = C.norm();
    t.asymmetry = norm > 0.0 ? (C - C.transpose()).norm() / norm : 0.0;
    const double diag = Cs(0, 0) + Cs(1, 1) + Cs(2, 2);
    const double off = Cs(0, 1) + Cs(0, 2) + Cs(1, 2);
    const double shear = Cs(3, 3) + Cs(4, 4) + Cs(5, 5);
    t.B = (diag + 2.0 * off) / 9.0;
    t.G = (diag - off + 3.0 * shear) / 15.0;
    t.deviatoric_xy = 0.25 * (C(0, 0) + C(1, 1) - C(0, 1) - C(1, 0));
    const Eigen::LLT<Voigt6> llt(Cs);
    if (llt.info() == Eigen::Success) {
        const Voigt6 S = llt.solve(Voigt6::Identity());
        const double sd = S(0, 0) + S(1, 1) + S(2, 2);
        const double so = S(0, 1) + S(0, 2) + S(1, 2);
        const double ss = S(3, 3) + S(4, 4) + S(5, 5);
        t.B_reuss = 1.0 / (sd + 2.0 * so);
        t.G_reuss = 15.0 / (4.0 * sd - 4.0 * so + 3.0 * ss);
        t.reuss_defined = true;
        t.anisotropy_index = 5.0 * t.G / t.G_reuss + t.B / t.B_reuss - 6.0;
    }
    // Distance to the nearest isotropic tensor (the one with the same B and G), in Mandel form
    // where the Frobenius norm is that of the fourth-order tensor.
    Voigt6 iso = Voigt6::Zero();
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b)
            iso(a, b) = t.B - 2.0 * t.G / 3.0;
        iso(a, a) = t.B + 4.0 * t.G / 3.0;
        iso(3 + a, 3 + a) = t.G;
    }
    Voigt6 Dm = Cs - iso, Cm = Cs;
    for (int I = 0; I < 6; ++I)
        for (int J = 0; J < 6; ++J) {
            const double w = (I < 3 ? 1.0 : std::sqrt(2.0)) * (J < 3 ? 1.0 : std::sqrt(2.0));
            Dm(I, J) *= w;
            Cm(I, J) *= w;
        }
    t.anisotropy_norm = Cm.norm() > 0.0 ? Dm.norm() / Cm.norm() : 0.0;
    return t;
}

namespace {
using Triplets = std::vector<Eigen::Triplet<double>>;
} // namespace

/// Rigidity matrix with the six Voigt strain columns in place of the framework's three
/// diagonal ones: du_ij = ... + eps . r_ij, eps = sum_J B_J eps_J (columns m .. m + 5).
SparseMatrix rigidity_matrix6(const Packing& p, const Framework& f) {
    const SparseMatrix G3 = rigidity_matrix(p, f);
    const int m = f.columns - 3;
    Triplets trip;
    trip.reserve(static_cast<std::size_t>(G3.nonZeros()) * 2);
    for (int j = 0; j < m; ++j)
        for (SparseMatrix::InnerIterator it(G3, j); it; ++it)
            trip.emplace_back(it.row(), j, it.value());
    Eigen::Matrix3d B[6];
    for (int J = 0; J < 6; ++J)
        B[J] = voigt_basis(J);
    for (int k = 0; k < f.n_contacts(); ++k) {
        const ContactGeometry g = contact_geometry(p, p.contacts[f.contact_ids[k]]);
        Vec3 e[3];
        e[0] = g.n;
        if (f.friction) tangent_basis(g.n, e[1], e[2]);
        for (int a = 0; a < f.rows_per_contact(); ++a)
            for (int J = 0; J < 6; ++J) {
                const double v = e[a].dot(B[J] * g.branch);
                if (v != 0.0) trip.emplace_back(f.first_row(k) + a, m + J, v);
            }
    }
    SparseMatrix G(f.rows, m + 6);
    G.setFromTriplets(trip.begin(), trip.end());
    return G;
}

/// Geometric stiffness K2 with the six strain columns (same layout as rigidity_matrix6): the
/// terms of geometric_stiffness, with dr_ij = u_j - u_i - eps . r_ij and the strain forces
/// -sum F . (B_J r_ij).
SparseMatrix geometric_stiffness6(const Packing& p, const Framework& f) {
    const int m = f.columns - 3;
    Triplets trip;
    trip.reserve(static_cast<std::size_t>(f.n_contacts()) * 324);
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    Eigen::Matrix3d Bv[6];
    for (int J = 0; J < 6; ++J)
        Bv[J] = voigt_basis(J);
    for (int k = 0; k < f.n_contacts(); ++k) {
        const ContactState& c = p.contacts[f.contact_ids[k]];
        const ContactTangent t = contact_tangent(p, c, f.friction);
        // Local columns: u_i (0), dtheta_i (3), u_j (6), dtheta_j (9), eps_J (12 + J).
        Eigen::Matrix<double, 9, 18> S = Eigen::Matrix<double, 9, 18>::Zero();
        S.block<3, 3>(0, 0) = -I;
        S.block<3, 3>(0, 6) = I;
        for (int J = 0; J < 6; ++J)
            S.block<3, 1>(0, 12 + J) = -(Bv[J] * t.branch);
        S.block<3, 3>(3, 3) = I;
        S.block<3, 3>(6, 9) = I;
        Eigen::Matrix<double, 18, 9> Y;
        Y.block<3, 9>(0, 0) = -t.dF;
        Y.block<3, 9>(3, 0) = t.dMi;
        Y.block<3, 9>(6, 0) = t.dF;
        Y.block<3, 9>(9, 0) = t.dMj;
        for (int J = 0; J < 6; ++J) {
            // Strain force -F . (B_J r): change of F, and of the lever r (= dr).
            Y.block<1, 9>(12 + J, 0) = -(Bv[J] * t.branch).transpose() * t.dF;
            Y.block<1, 3>(12 + J, 0) -= (Bv[J] * t.F).transpose();
        }
        const Eigen::Matrix<double, 18, 18> K2 = -(Y * S);
        int map[18];
        const std::array<int, 12> pc = particle_columns(f, c.i, c.j);
        std::copy(pc.begin(), pc.end(), map);
        for (int J = 0; J < 6; ++J)
            map[12 + J] = m + J;
        for (int a = 0; a < 18; ++a)
            for (int b = 0; b < 18; ++b)
                if (map[a] >= 0 && map[b] >= 0 && K2(a, b) != 0.0)
                    trip.emplace_back(map[a], map[b], K2(a, b));
    }
    SparseMatrix K2(m + 6, m + 6);
    K2.setFromTriplets(trip.begin(), trip.end());
    return K2;
}

namespace {

/// Contact stiffness matrix, one 3 x 3 (1 x 1) block per contact in the row basis (n, t1, t2):
/// diag(K_N, K_T, K_T), or with `sliding` for a contact at the Coulomb limit K_T (1 - s s^T) on
/// the tangential rows, s the direction of T: no stiffness along the sliding direction.
SparseMatrix contact_matrix(const Packing& p, const Framework& f, bool sliding, int& n_sliding) {
    const Eigen::VectorXd K = contact_stiffness(p, f);
    Triplets trip;
    n_sliding = 0;
    for (int k = 0; k < f.n_contacts(); ++k) {
        const ContactState& c = p.contacts[f.contact_ids[k]];
        const int r0 = f.first_row(k);
        const bool at_limit = f.friction && analysis::at_coulomb_limit(c, p.material.mu);
        n_sliding += at_limit;
        trip.emplace_back(r0, r0, K[r0]);
        if (!f.friction) continue;
        if (sliding && at_limit) {
            const ContactGeometry g = contact_geometry(p, c);
            Vec3 t1, t2;
            tangent_basis(g.n, t1, t2);
            const Vec3 T = c.T - c.T.dot(g.n) * g.n;
            const Eigen::Vector2d s = Eigen::Vector2d(T.dot(t1), T.dot(t2)).normalized();
            const Eigen::Matrix2d Kt =
                K[r0 + 1] * (Eigen::Matrix2d::Identity() - s * s.transpose());
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b)
                    if (Kt(a, b) != 0.0) trip.emplace_back(r0 + 1 + a, r0 + 1 + b, Kt(a, b));
        } else {
            trip.emplace_back(r0 + 1, r0 + 1, K[r0 + 1]);
            trip.emplace_back(r0 + 2, r0 + 2, K[r0 + 2]);
        }
    }
    SparseMatrix Kc(f.rows, f.rows);
    Kc.setFromTriplets(trip.begin(), trip.end());
    return Kc;
}

/// The particle block made solvable as stability() does: each divalent rolling mechanism v
/// blocked by lambda v v^T / |v|^2 (lambda = `scale`), then the three translations of `held`
/// removed. Returns the reduced matrix; `keep` maps reduced to full indices.
SparseMatrix blocked_particle_block(const SparseMatrix& K, int m, const Framework& f,
                                    const MechanismCount& mc, double scale, int held,
                                    std::vector<int>& keep) {
    Triplets trip;
    for (int j = 0; j < m; ++j)
        for (SparseMatrix::InnerIterator it(K, j); it; ++it)
            if (it.row() < m) trip.emplace_back(it.row(), j, it.value());
    for (const auto& d : mc.mechanisms) {
        if (!d.in_kernel) continue;
        const Eigen::VectorXd v = mechanism_vector(f, d);
        const double w = scale / v.squaredNorm();
        const int c0 = f.first_column[d.sphere];
        for (int a = 0; a < f.dofs_per_sphere(); ++a)
            for (int b = 0; b < f.dofs_per_sphere(); ++b)
                trip.emplace_back(c0 + a, c0 + b, w * v[c0 + a] * v[c0 + b]);
    }
    const int h0 = held >= 0 ? f.first_column[held] : -1;
    std::vector<int> index(m, -1);
    keep.clear();
    for (int j = 0; j < m; ++j)
        if (h0 < 0 || j < h0 || j >= h0 + 3) {
            index[j] = static_cast<int>(keep.size());
            keep.push_back(j);
        }
    Triplets red;
    red.reserve(trip.size());
    for (const auto& t : trip)
        if (index[t.row()] >= 0 && index[t.col()] >= 0)
            red.emplace_back(index[t.row()], index[t.col()], t.value());
    SparseMatrix Kr(static_cast<Eigen::Index>(keep.size()), static_cast<Eigen::Index>(keep.size()));
    Kr.setFromTriplets(red.begin(), red.end());
    return Kr;
}

/// K_ee - K_eu X with X solving the blocked particle system for the right-hand sides K_ue.
/// `lu`: K is not symmetric (K1 + K2), solve by sparse LU; otherwise CHOLMOD.
bool condense(const SparseMatrix& K, int m, const Framework& f, const MechanismCount& mc,
              double scale, int held, bool lu, Voigt6& schur, Voigt6& affine, int& order) {
    const Eigen::MatrixXd Kdense_e = Eigen::MatrixXd(K.rightCols(6));   // (m + 6) x 6
    const Eigen::MatrixXd Kdense_et = Eigen::MatrixXd(K.bottomRows(6)); // 6 x (m + 6)
    affine = Kdense_e.bottomRows(6);
    std::vector<int> keep;
    const SparseMatrix Kr = blocked_particle_block(K, m, f, mc, scale, held, keep);
    order = static_cast<int>(keep.size());
    Eigen::MatrixXd rhs(keep.size(), 6);
    for (std::size_t r = 0; r < keep.size(); ++r)
        rhs.row(static_cast<Eigen::Index>(r)) = Kdense_e.row(keep[r]);
    Eigen::MatrixXd X;
    if (lu) {
        SparseMatrix A = Kr;
        A.makeCompressed();
        Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> solver;
        solver.compute(A);
        if (solver.info() != Eigen::Success) return false;
        X = solver.solve(rhs);
        if (solver.info() != Eigen::Success) return false;
    } else {
        CholeskyResult info;
        X = cholesky_solve(Kr, rhs, &info);
        if (!info.factorised) return false;
    }
    schur = affine;
    for (std::size_t r = 0; r < keep.size(); ++r)
        schur -= Kdense_et.col(keep[r]) * X.row(static_cast<Eigen::Index>(r));
    return true;
}

} // namespace

Moduli elastic_moduli(const Packing& p, const ModuliOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    Moduli out;
    out.frictional = !p.material.frictionless();
    out.sliding = o.sliding;
    out.n = static_cast<int>(p.size());
    out.volume = p.cell.volume();
    out.pressure_kPa = p.pressure_kPa;
    out.stress = contact::elastic_virial_sum(p) / out.volume;
    const analysis::Backbone b = analysis::find_backbone(p, o.rattler_tolerance);
    out.n_backbone = b.n - b.n_rattlers;
    const Framework f = backbone_framework(p, b);
    out.contacts = f.n_contacts();
    if (f.n_free == 0 || f.n_contacts() == 0) {
        out.failure = "no backbone: the packing has no force-carrying contact network";
        return out;
    }
    const int m = f.columns - 3;
    const SparseMatrix G = rigidity_matrix6(p, f);
    const MechanismCount mc = count_mechanisms(p, f, rigidity_matrix(p, f), o.kernel_tolerance);
    for (const auto& d : mc.mechanisms)
        out.blocked_mechanisms += d.in_kernel;
    const SparseMatrix Kc = contact_matrix(p, f, o.sliding, out.sliding_contacts);
    const Eigen::VectorXd Kdiag = contact_stiffness(p, f);
    for (int k = 0; k < f.n_contacts(); ++k) {
        out.mean_KN += Kdiag[f.first_row(k)];
        if (f.friction) out.mean_KT += Kdiag[f.first_row(k) + 1];
    }
    out.mean_KN /= f.n_contacts();
    out.mean_KT /= f.n_contacts();
    const SparseMatrix K1 = SparseMatrix(G.transpose()) * (Kc * G);
    // The penalty scale and the held sphere as stability() chooses them: the largest diagonal
    // entry, and the free sphere whose translation is held most stiffly.
    double max_diag = 0.0;
    for (int j = 0; j < m; ++j)
        max_diag = std::max(max_diag, K1.coeff(j, j));
    for (std::size_t i = 0; i < f.first_column.size(); ++i)
        if (f.first_column[i] >= 0 &&
            (out.held_sphere < 0 ||
             K1.coeff(f.first_column[i], f.first_column[i]) >
                 K1.coeff(f.first_column[out.held_sphere], f.first_column[out.held_sphere])))
            out.held_sphere = static_cast<int>(i);
    Voigt6 schur, affine;
    if (!condense(K1, m, f, mc, max_diag, out.held_sphere, false, schur, affine, out.order)) {
        out.failure = "K1 not positive definite on the backbone once translations and divalent "
                      "mechanisms are blocked (a floppy mode remains)";
        return out;
    }
    out.solved = true;
    out.K1 = summarise(schur / out.volume);
    out.K1_affine = summarise(affine / out.volume);
    if (o.with_K2) {
        const SparseMatrix K = K1 + geometric_stiffness6(p, f);
        int order = 0;
        if (condense(K, m, f, mc, max_diag, out.held_sphere, true, schur, affine, order)) {
            // The Cauchy stress of the strained cell: sigma = W / V with V' = V (1 - tr eps),
            // so dsigma = dW / V + sigma tr(deps) (compression positive).
            Voigt6 cauchy = Voigt6::Zero();
            const double sv[6] = {out.stress(0, 0),
                                  out.stress(1, 1),
                                  out.stress(2, 2),
                                  0.5 * (out.stress(1, 2) + out.stress(2, 1)),
                                  0.5 * (out.stress(0, 2) + out.stress(2, 0)),
                                  0.5 * (out.stress(0, 1) + out.stress(1, 0))};
            for (int I = 0; I < 6; ++I)
                for (int J = 0; J < 3; ++J)
                    cauchy(I, J) = sv[I];
            out.K1K2 = summarise(schur / out.volume + cauchy);
            out.K1K2_affine = summarise(affine / out.volume + cauchy);
            out.has_K2 = true;
        }
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

nlohmann::json tensor_json(const TensorSummary& t) {
    nlohmann::json C = nlohmann::json::array();
    for (int I = 0; I < 6; ++I) {
        nlohmann::json row = nlohmann::json::array();
        for (int J = 0; J < 6; ++J)
            row.push_back(t.C(I, J));
        C.push_back(row);
    }
    nlohmann::json j = {{"C", C},
                        {"B", t.B},
                        {"G", t.G},
                        {"deviatoric_xy", t.deviatoric_xy},
                        {"reuss_defined", t.reuss_defined},
                        {"anisotropy_norm", t.anisotropy_norm},
                        {"asymmetry", t.asymmetry}};
    if (t.reuss_defined) {
        j["B_reuss"] = t.B_reuss;
        j["G_reuss"] = t.G_reuss;
        j["anisotropy_index"] = t.anisotropy_index;
    } else {
        j["B_reuss"] = nullptr;
        j["G_reuss"] = nullptr;
        j["anisotropy_index"] = nullptr;
    }
    return j;
}

nlohmann::json to_json(const Moduli& m) {
    nlohmann::json j = {{"solved", m.solved},
                        {"frictional", m.frictional},
                        {"sliding", m.sliding},
                        {"n", m.n},
                        {"n_backbone", m.n_backbone},
                        {"contacts", m.contacts},
                        {"sliding_contacts", m.sliding_contacts},
                        {"blocked_mechanisms", m.blocked_mechanisms},
                        {"held_sphere", m.held_sphere},
                        {"order", m.order},
                        {"volume", m.volume},
                        {"pressure", m.stress.trace() / 3.0},
                        {"pressure_kPa", m.pressure_kPa},
                        {"mean_KN", m.mean_KN},
                        {"mean_KT", m.mean_KT},
                        {"seconds", m.seconds}};
    if (!m.solved) {
        j["failure"] = m.failure;
        return {{"moduli", j}};
    }
    j["K1"] = tensor_json(m.K1);
    j["K1_affine"] = tensor_json(m.K1_affine);
    if (m.has_K2) {
        j["K1_K2"] = tensor_json(m.K1K2);
        j["K1_K2_affine"] = tensor_json(m.K1K2_affine);
    }
    // The headline figures: the relaxed tensor with the prestress term when it was solved.
    const TensorSummary& t = m.has_K2 ? m.K1K2 : m.K1;
    const TensorSummary& v = m.has_K2 ? m.K1K2_affine : m.K1_affine;
    j["B"] = t.B;
    j["G"] = t.G;
    j["B_voigt"] = v.B;
    j["G_voigt"] = v.G;
    j["B_over_B_voigt"] = v.B != 0.0 ? t.B / v.B : 0.0;
    j["G_over_G_voigt"] = v.G != 0.0 ? t.G / v.G : 0.0;
    j["G_over_B"] = t.B != 0.0 ? t.G / t.B : 0.0;
    j["G_a_over_KN"] = m.mean_KN > 0.0 ? t.G / m.mean_KN : 0.0; // diameter a = 1
    j["B_a_over_KN"] = m.mean_KN > 0.0 ? t.B / m.mean_KN : 0.0;
    // Reduced stresses are in units of the packing's P: P_kPa / 1000 MPa each.
    j["MPa_per_unit"] = m.pressure_kPa / 1000.0;
    j["B_MPa"] = t.B * m.pressure_kPa / 1000.0;
    j["G_MPa"] = t.G * m.pressure_kPa / 1000.0;
    return {{"moduli", j}};
}

} // namespace granpack::rigidity
