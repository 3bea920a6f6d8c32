// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "rigidity/suitesparse.hpp"

#include <SuiteSparseQR.hpp>
#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace granpack::rigidity {

namespace {

/// SPQR and CHOLMOD hand their dense fronts to BLAS/LAPACK. A single-threaded OpenBLAS (Debian's
/// libopenblas0-serial, which setup.sh installs) keeps shared work buffers and is not safe to
/// call from two threads at once: `granpack paper --jobs 2` analysing two samples together got
/// ranks off by the 3 trivial translations and failed Cholesky factorisations. One factorisation
/// at a time, whatever BLAS is behind them.
std::mutex& factorisation_mutex() {
    static std::mutex m;
    return m;
}

/// One CHOLMOD workspace (long-index interface, which SPQR requires), freed on scope exit.
struct Common {
    cholmod_common cc;
    Common() { cholmod_l_start(&cc); }
    ~Common() { cholmod_l_finish(&cc); }
    Common(const Common&) = delete;
    Common& operator=(const Common&) = delete;
};

/// Copy an Eigen matrix into a CHOLMOD one; stype 0 unsymmetric, -1 lower triangle used.
cholmod_sparse* to_cholmod(const SparseMatrix& A, int stype, cholmod_common* cc) {
    SparseMatrix B = A;
    B.makeCompressed();
    cholmod_sparse* M =
        cholmod_l_allocate_sparse(B.rows(), B.cols(), B.nonZeros(), 1, 1, stype, CHOLMOD_REAL, cc);
    if (!M) throw std::runtime_error("rigidity: CHOLMOD allocation failed");
    auto* Mp = static_cast<SuiteSparse_long*>(M->p);
    auto* Mi = static_cast<SuiteSparse_long*>(M->i);
    auto* Mx = static_cast<double*>(M->x);
    for (Eigen::Index j = 0; j <= B.cols(); ++j)
        Mp[j] = B.outerIndexPtr()[j];
    for (Eigen::Index k = 0; k < B.nonZeros(); ++k) {
        Mi[k] = B.innerIndexPtr()[k];
        Mx[k] = B.valuePtr()[k];
    }
    return M;
}

/// The smallest and largest pivots of a factor (L_jj^2, or D_jj of a simplicial LDL^T, which
/// may be negative): CHOLMOD picks supernodal LL^T or simplicial LDL^T by itself, and a
/// simplicial view of a supernodal factor exposes the diagonal column by column.
void read_pivots(cholmod_factor* L, cholmod_common* cc, CholeskyResult& out) {
    if (L->is_super) cholmod_l_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, L, cc);
    const auto* Lp = static_cast<const SuiteSparse_long*>(L->p);
    const auto* Lx = static_cast<const double*>(L->x);
    out.min_pivot = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < L->n; ++j) {
        const double d = L->is_ll ? Lx[Lp[j]] * Lx[Lp[j]] : Lx[Lp[j]];
        out.min_pivot = std::min(out.min_pivot, d);
        out.max_pivot = std::max(out.max_pivot, d);
    }
}

} // namespace

RankResult sparse_rank(const SparseMatrix& A, double tolerance) {
    RankResult out;
    if (A.rows() == 0 || A.cols() == 0) return out;
    if (tolerance < 0.0) {
        double max_norm = 0.0;
        for (int j = 0; j < A.outerSize(); ++j)
            max_norm = std::max(max_norm, A.col(j).norm());
        tolerance = 20.0 * static_cast<double>(A.rows() + A.cols()) *
                    std::numeric_limits<double>::epsilon() * max_norm;
    }
    out.tolerance = tolerance;
    const std::lock_guard<std::mutex> lock(factorisation_mutex());
    const auto t0 = std::chrono::steady_clock::now();
    Common c;
    cholmod_sparse* M = to_cholmod(A, 0, &c.cc);
    cholmod_sparse* R = nullptr;
    SuiteSparse_long* E = nullptr;
    const SuiteSparse_long rank =
        SuiteSparseQR<double>(SPQR_ORDERING_METIS, tolerance, 0, M, &R, &E, &c.cc);
    if (rank < 0) {
        cholmod_l_free_sparse(&M, &c.cc);
        throw std::runtime_error("rigidity: SuiteSparseQR failed");
    }
    out.rank = rank;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cholmod_l_free_sparse(&R, &c.cc);
    if (E) cholmod_l_free(A.cols(), sizeof(SuiteSparse_long), E, &c.cc);
    cholmod_l_free_sparse(&M, &c.cc);
    return out;
}

CholeskyResult sparse_cholesky(const SparseMatrix& K) {
    CholeskyResult out;
    if (K.rows() != K.cols()) throw std::invalid_argument("rigidity: Cholesky of non-square");
    for (int j = 0; j < K.outerSize(); ++j)
        out.max_diagonal = std::max(out.max_diagonal, K.coeff(j, j));
    if (K.rows() == 0) {
        out.factorised = true;
        return out;
    }
    SparseMatrix lower = K.triangularView<Eigen::Lower>();
    const std::lock_guard<std::mutex> lock(factorisation_mutex());
    const auto t0 = std::chrono::steady_clock::now();
    Common c;
    c.cc.quick_return_if_not_posdef = 1; // a failed pivot is the answer; no need to go on
    c.cc.print = 0;                      // a failed factorisation is a result, not a warning
    cholmod_sparse* M = to_cholmod(lower, -1, &c.cc);
    cholmod_factor* L = cholmod_l_analyze(M, &c.cc);
    cholmod_l_factorize(M, L, &c.cc);
    out.factorised = c.cc.status == CHOLMOD_OK && L->minor == L->n;
    if (!out.factorised) out.failed_column = static_cast<long>(L->minor);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (out.factorised) {
        read_pivots(L, &c.cc, out);
        // A simplicial LDL^T goes on past negative pivots: the sign of D decides.
        out.factorised = out.min_pivot > 0.0;
    }
    cholmod_l_free_factor(&L, &c.cc);
    cholmod_l_free_sparse(&M, &c.cc);
    return out;
}

Eigen::MatrixXd cholesky_solve(const SparseMatrix& K, const Eigen::MatrixXd& B,
                               CholeskyResult* info) {
    CholeskyResult out;
    if (K.rows() != K.cols() || B.rows() != K.rows())
        throw std::invalid_argument("rigidity: Cholesky solve of mismatched sizes");
    for (int j = 0; j < K.outerSize(); ++j)
        out.max_diagonal = std::max(out.max_diagonal, K.coeff(j, j));
    Eigen::MatrixXd X;
    if (K.rows() == 0) {
        out.factorised = true;
        if (info) *info = out;
        return Eigen::MatrixXd::Zero(0, B.cols());
    }
    SparseMatrix lower = K.triangularView<Eigen::Lower>();
    const std::lock_guard<std::mutex> lock(factorisation_mutex());
    const auto t0 = std::chrono::steady_clock::now();
    Common c;
    c.cc.print = 0;
    cholmod_sparse* M = to_cholmod(lower, -1, &c.cc);
    cholmod_factor* L = cholmod_l_analyze(M, &c.cc);
    cholmod_l_factorize(M, L, &c.cc);
    out.factorised = c.cc.status == CHOLMOD_OK && L->minor == L->n;
    if (!out.factorised) out.failed_column = static_cast<long>(L->minor);
    if (out.factorised) {
        cholmod_dense* Bd =
            cholmod_l_allocate_dense(B.rows(), B.cols(), B.rows(), CHOLMOD_REAL, &c.cc);
        auto* bx = static_cast<double*>(Bd->x);
        for (Eigen::Index j = 0; j < B.cols(); ++j)
            for (Eigen::Index i = 0; i < B.rows(); ++i)
                bx[i + j * B.rows()] = B(i, j);
        cholmod_dense* Xd = cholmod_l_solve(CHOLMOD_A, L, Bd, &c.cc);
        if (Xd) {
            X.resize(B.rows(), B.cols());
            const auto* xx = static_cast<const double*>(Xd->x);
            for (Eigen::Index j = 0; j < B.cols(); ++j)
                for (Eigen::Index i = 0; i < B.rows(); ++i)
                    X(i, j) = xx[i + j * Xd->d];
            cholmod_l_free_dense(&Xd, &c.cc);
        } else {
            out.factorised = false;
        }
        cholmod_l_free_dense(&Bd, &c.cc);
        read_pivots(L, &c.cc, out); // as sparse_cholesky reports them
        if (!(out.min_pivot > 0.0)) {
            out.factorised = false;
            X.resize(0, 0);
        }
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cholmod_l_free_factor(&L, &c.cc);
    cholmod_l_free_sparse(&M, &c.cc);
    if (info) *info = out;
    return X;
}

} // namespace granpack::rigidity
