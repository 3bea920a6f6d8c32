// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "rigidity/stiffness.hpp"

#include "contact/hertz_mindlin.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>

namespace granpack::rigidity {

Eigen::VectorXd contact_stiffness(const Packing& p, const Framework& f) {
    const auto law = contact::Law::from(p.material);
    Eigen::VectorXd K(f.rows);
    for (int k = 0; k < f.n_contacts(); ++k) {
        const ContactState& c = p.contacts[f.contact_ids[k]];
        const double Rs = contact::Law::reduced_radius(p.R[c.i], p.R[c.j]);
        const double kn = law.normal_stiffness(law.deflection_for(c.N, Rs), Rs);
        K[f.first_row(k)] = kn;
        for (int a = 1; a < f.rows_per_contact(); ++a)
            K[f.first_row(k) + a] = law.kt_ratio * kn;
    }
    return K;
}

SparseMatrix constitutive_stiffness(const SparseMatrix& G, const Eigen::VectorXd& K) {
    SparseMatrix KG = K.asDiagonal() * G;
    SparseMatrix K1 = SparseMatrix(G.transpose()) * KG;
    return K1;
}

namespace {

Eigen::Matrix3d cross_matrix(const Vec3& v) {
    Eigen::Matrix3d m;
    m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
    return m;
}

} // namespace

ContactTangent contact_tangent(const Packing& p, const ContactState& c, bool friction) {
    ContactTangent t;
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    const ContactGeometry g = contact_geometry(p, c);
    const Vec3& n = g.n;
    t.branch = g.branch;
    const Vec3 T = friction ? Vec3(c.T - c.T.dot(n) * n) : Vec3::Zero();
    t.F = c.N * n + T;
    const Eigen::Matrix3d P = I - n * n.transpose();
    // dF = A dr + B (dtheta_i + dtheta_j).
    const Eigen::Matrix3d A = (c.N / g.r) * P - (n * T.transpose()) / g.r;
    const Eigen::Matrix3d B = 0.5 * n.cross(T) * n.transpose();
    t.dF << A, B, B;
    // Moments: -R (dn x T + n x dT2) = R [ (1/r) [T]x P dr + 1/2 T n^T (dtheta_i + dtheta_j) ].
    Eigen::Matrix<double, 3, 9> dM;
    dM << cross_matrix(T) * P / g.r, 0.5 * T * n.transpose(), 0.5 * T * n.transpose();
    // The lever arms l = R - h/2 shorten as the contact closes: dl = (1/2) n . dr_ij,
    // so the moment -l n x T gains -(1/2) (n x T) n^T dr_ij on both spheres.
    Eigen::Matrix<double, 3, 9> dL = Eigen::Matrix<double, 3, 9>::Zero();
    dL.block<3, 3>(0, 0) = -0.5 * n.cross(T) * n.transpose();
    const double li = contact::lever_arm(p.R[c.i], g.h), lj = contact::lever_arm(p.R[c.j], g.h);
    t.dMi = li * dM + dL;
    t.dMj = lj * dM + dL;
    return t;
}

std::array<int, 12> particle_columns(const Framework& f, int i, int j) {
    std::array<int, 12> map;
    map.fill(-1);
    const int ci = f.first_column[i], cj = f.first_column[j];
    for (int a = 0; a < 3; ++a) {
        if (ci >= 0) {
            map[a] = ci + a;
            if (f.friction) map[3 + a] = ci + 3 + a;
        }
        if (cj >= 0) {
            map[6 + a] = cj + a;
            if (f.friction) map[9 + a] = cj + 3 + a;
        }
    }
    return map;
}

SparseMatrix geometric_stiffness(const Packing& p, const Framework& f) {
    using Mat = Eigen::Matrix<double, 15, 15>;
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(static_cast<std::size_t>(f.n_contacts()) * 225);
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    for (int k = 0; k < f.n_contacts(); ++k) {
        const ContactState& c = p.contacts[f.contact_ids[k]];
        const ContactTangent t = contact_tangent(p, c, f.friction);
        const Vec3& d = t.branch;
        const Vec3& F = t.F;
        const Eigen::Matrix<double, 3, 9>& dF = t.dF;
        // Local columns: u_i (0), dtheta_i (3), u_j (6), dtheta_j (9), eps (12).
        // S maps them to s = (dr_ij, dtheta_i, dtheta_j).
        Eigen::Matrix<double, 9, 15> S = Eigen::Matrix<double, 9, 15>::Zero();
        S.block<3, 3>(0, 0) = -I;
        S.block<3, 3>(0, 6) = I;
        S.block<3, 3>(0, 12) = -Eigen::Matrix3d(d.asDiagonal());
        S.block<3, 3>(3, 3) = I;
        S.block<3, 3>(6, 9) = I;
        const Eigen::Matrix3d Dd = d.asDiagonal();
        Eigen::Matrix<double, 3, 9> dE = -Dd * dF; // strain force -F_a r_a: change of F ...
        dE.block<3, 3>(0, 0) -= Eigen::Matrix3d(F.asDiagonal()); // ... and of the lever r_ij
        Eigen::Matrix<double, 15, 9> Y;
        Y << -dF, t.dMi, dF, t.dMj, dE;
        const Mat K2 = -(Y * S);
        // Scatter the columns that exist in this framework.
        int map[15];
        const std::array<int, 12> pc = particle_columns(f, c.i, c.j);
        std::copy(pc.begin(), pc.end(), map);
        for (int a = 0; a < 3; ++a)
            map[12 + a] = f.strains ? f.strain_column(a) : -1;
        for (int a = 0; a < 15; ++a)
            for (int b = 0; b < 15; ++b)
                if (map[a] >= 0 && map[b] >= 0 && K2(a, b) != 0.0)
                    trip.emplace_back(map[a], map[b], K2(a, b));
    }
    SparseMatrix K2(f.columns, f.columns);
    K2.setFromTriplets(trip.begin(), trip.end());
    return K2;
}

StabilityResult stability(const Framework& f, const SparseMatrix& K, const MechanismCount& m,
                          double pivot_tolerance) {
    StabilityResult out;
    out.pivot_tolerance = pivot_tolerance;
    double max_diag = 0.0;
    for (int j = 0; j < K.outerSize(); ++j)
        max_diag = std::max(max_diag, K.coeff(j, j));
    // Block each divalent rolling mechanism: lambda v v^T adds stiffness along v only.
    std::vector<Eigen::Triplet<double>> trip;
    for (const auto& d : m.mechanisms) {
        if (!d.in_kernel) continue;
        const Eigen::VectorXd v = mechanism_vector(f, d);
        const double scale = max_diag / v.squaredNorm();
        const int c0 = f.first_column[d.sphere];
        for (int a = 0; a < f.dofs_per_sphere(); ++a)
            for (int b = 0; b < f.dofs_per_sphere(); ++b)
                trip.emplace_back(c0 + a, c0 + b, scale * v[c0 + a] * v[c0 + b]);
        ++out.blocked_mechanisms;
    }
    SparseMatrix pen(K.rows(), K.cols());
    pen.setFromTriplets(trip.begin(), trip.end());
    SparseMatrix Kb = K + pen;
    // Hold the translation of the stiffest-held free sphere (removes the trivial translations).
    std::vector<int> keep;
    if (f.n_fixed == 0 && f.n_free > 0) {
        int best = -1;
        for (std::size_t i = 0; i < f.first_column.size(); ++i)
            if (f.first_column[i] >= 0) {
                const int c0 = f.first_column[i];
                const double w = Kb.coeff(c0, c0);
                if (best < 0 || w > Kb.coeff(f.first_column[best], f.first_column[best]))
                    best = static_cast<int>(i);
            }
        out.held_sphere = best;
    }
    const int held0 = out.held_sphere >= 0 ? f.first_column[out.held_sphere] : -1;
    std::vector<int> new_index(K.cols(), -1);
    int size = 0;
    for (int j = 0; j < K.cols(); ++j)
        if (held0 < 0 || j < held0 || j >= held0 + 3) new_index[j] = size++;
    std::vector<Eigen::Triplet<double>> red;
    red.reserve(Kb.nonZeros());
    for (int j = 0; j < Kb.outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(Kb, j); it; ++it)
            if (new_index[it.row()] >= 0 && new_index[j] >= 0)
                red.emplace_back(new_index[it.row()], new_index[j], it.value());
    SparseMatrix Kr(size, size);
    Kr.setFromTriplets(red.begin(), red.end());
    out.size = size;
    const CholeskyResult ch = sparse_cholesky(Kr);
    out.seconds = ch.seconds;
    out.min_pivot = ch.min_pivot;
    out.max_pivot = ch.max_pivot;
    out.relative_min_pivot = ch.max_diagonal > 0.0 ? ch.min_pivot / ch.max_diagonal : 0.0;
    out.positive_definite = ch.factorised && out.relative_min_pivot > pivot_tolerance;
    return out;
}

} // namespace granpack::rigidity
