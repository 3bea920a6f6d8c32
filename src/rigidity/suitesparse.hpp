#pragma once
// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "rigidity/framework.hpp"

#include <Eigen/Core>

namespace granpack::rigidity {

/// Numerical rank of a sparse matrix by SuiteSparseQR's rank-revealing multifrontal QR
/// (Heath's method: a column whose remaining 2-norm falls below `tol` is dropped as dependent).
struct RankResult {
    long rank = 0;
    double tolerance = 0.0; ///< the absolute column-norm tolerance used
    double seconds = 0.0;   ///< the factorisation itself (not waiting for another one)
};
/// tolerance < 0 means SPQR's default: 20 (m + n) eps max_j |A_j|_2. The tolerance actually
/// used is returned.
RankResult sparse_rank(const SparseMatrix& A, double tolerance = -1.0);

/// Sparse Cholesky LL^T of a symmetric matrix by CHOLMOD (only the lower triangle is read).
struct CholeskyResult {
    bool factorised = false; ///< CHOLMOD found every pivot > 0
    long failed_column = -1; ///< first non-positive pivot (permuted order) when not
    double min_pivot = 0.0;  ///< smallest pivot L_jj^2 (same units as the matrix diagonal)
    double max_pivot = 0.0;
    double max_diagonal = 0.0; ///< largest diagonal entry of the matrix
    double seconds = 0.0;      ///< wall time of analyse + factorise
};
CholeskyResult sparse_cholesky(const SparseMatrix& K);

/// Solve K X = B for a symmetric positive definite K by CHOLMOD (lower triangle read), B dense.
/// `info` (optional) gets the factorisation's result; X is empty when K is not positive definite.
Eigen::MatrixXd cholesky_solve(const SparseMatrix& K, const Eigen::MatrixXd& B,
                               CholeskyResult* info = nullptr);

} // namespace granpack::rigidity
