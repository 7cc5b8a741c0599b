// SpdFactorization: RAII wrapper of CHOLMOD (int32 API, one cholmod_common per object)
// for sparse symmetric positive-definite matrices given by their upper triangle (CSC).
// Contract: analyze(pattern) once, then factorize(values [, shift beta]) any number of
// times with the SAME pattern, then solve(). CHOLMOD_NOT_POSDEF is a warning in CHOLMOD:
// it is mapped to kNotPositiveDefinite with minor() = the failing column (L->minor < n).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>
#include <vector>

namespace bdflat::kernels {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int32_t>;

// Running out of memory is not a status: it throws std::bad_alloc, from CHOLMOD's or MUMPS's
// allocator as from ours, so one catch site (the API, the CLI) reports it.
enum class FactorStatus {
  kOk,                   // factorization / solve succeeded
  kNotPositiveDefinite,  // a pivot <= 0 at column minor() (CHOLMOD_NOT_POSDEF warning)
  kTooLarge,             // CHOLMOD_TOO_LARGE (integer overflow in sizes)
  kInvalidInput,         // wrong shape, pattern differs from the analyzed one, not square
  kNotAnalyzed,          // factorize/solve called before analyze / factorize
  kFailed,               // any other CHOLMOD error
};
const char* to_string(FactorStatus s) noexcept;

enum class Ordering {
  kAmd,      // approximate minimum degree (fast analysis, ~15% more fill on meshes)
  kMetis,    // METIS nested dissection (best fill on 2-D meshes)
  kNesdis,   // CHOLMOD's nested dissection (METIS + CCOLAMD on separators)
  kAuto,     // CHOLMOD's default strategy (tries AMD, then METIS if fill is high)
  kNatural,  // no permutation (tests; failing columns are then the original ones)
};
const char* to_string(Ordering o) noexcept;

struct FactorSettings {
  Ordering ordering = Ordering::kMetis;  // fill-reducing ordering used by analyze()
  bool supernodal = true;                // supernodal LL' (BLAS-3) vs simplicial
};

class SpdFactorization {
 public:
  explicit SpdFactorization(FactorSettings settings = {});
  ~SpdFactorization();
  SpdFactorization(const SpdFactorization&) = delete;
  SpdFactorization& operator=(const SpdFactorization&) = delete;
  SpdFactorization(SpdFactorization&&) noexcept;
  SpdFactorization& operator=(SpdFactorization&&) noexcept;

  // Symbolic analysis (ordering + elimination tree + supernodes) of the pattern of
  // `upper` (square, compressed, upper triangle incl. diagonal). Values are ignored.
  // Replaces any previous analysis.
  [[nodiscard]] FactorStatus analyze(const SparseMatrix& upper);
  // Numeric factorization of upper + beta*I (beta >= 0) with the analyzed pattern
  // (zero-copy view of the Eigen arrays). On kNotPositiveDefinite, minor() is the column.
  [[nodiscard]] FactorStatus factorize(const SparseMatrix& upper, double beta = 0.0);
  // x = (A + beta I)^{-1} b with the current factor. x may alias nothing; sizes n.
  [[nodiscard]] FactorStatus solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  // Multiple right-hand sides (columns of B) at once.
  [[nodiscard]] FactorStatus solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X);

  [[nodiscard]] bool analyzed() const noexcept;
  [[nodiscard]] bool factorized() const noexcept;
  [[nodiscard]] int32_t size() const noexcept;  // n
  // After kNotPositiveDefinite: L->minor, the failing column in the permuted (factor)
  // order, and the original column it corresponds to (Perm[minor]); else n.
  [[nodiscard]] int64_t minor() const noexcept;
  [[nodiscard]] int64_t failed_column() const noexcept;
  [[nodiscard]] double factor_nonzeros() const noexcept;  // nnz(L) from the analysis
  [[nodiscard]] double factor_flops() const noexcept;     // flop count of the last factorization
  [[nodiscard]] int32_t num_analyses() const noexcept;    // analyze() calls that succeeded
  [[nodiscard]] int32_t num_factorizations() const noexcept;
  [[nodiscard]] const FactorSettings& settings() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bdflat::kernels
