// QuasidefiniteLdl: MUMPS 5.x sequential (libdmumps_seq) driver for a static-pivot LDL'
// of quasidefinite matrices; see quasidefinite_ldl.h. Parameters (MUMPS users' guide):
// SYM = 2 (general symmetric), ICNTL(7) = 1 (given order PERM_IN), ICNTL(6) = 0 / ICNTL(12) = 1 (no
// matching, plain ordering), ICNTL(8) = 0 (no scaling), CNTL(1) = 0 (no threshold pivoting),
// INFOG(12) = number of negative pivots (inertia check).
#include "kernels/quasidefinite_ldl.h"

#include <dmumps_c.h>

#include <algorithm>
#include <new>
#include <vector>

#include "kernels/blas_buffers.h"
#include "kernels/fill_ordering.h"

namespace bdflat::kernels {
namespace {

constexpr MUMPS_INT kUseCommWorld = -987654;  // the sequential MPI stub's communicator
constexpr int kMaxMemoryRetries = 3;          // doublings of ICNTL(14) after INFO(1) = -9/-8
// ICNTL(7) = 1: the pivot order is ours. The Debian build of MUMPS has no METIS, SCOTCH (3) is
// randomized (results differ run to run) and PORD (4) aborts the process on tiny graphs ("no
// valid number of stages in multisector"); CHOLMOD's METIS order gives 2-3x less fill than
// MUMPS's AMF on the V1 KKT matrix (docs/design.md §5.2).
constexpr MUMPS_INT kOrderingGiven = 1;

FactorStatus map_error(MUMPS_INT info1) {
  if (info1 >= 0) return FactorStatus::kOk;
  if (info1 == -10) return FactorStatus::kNotPositiveDefinite;             // numerically singular
  if (info1 == -13 || info1 == -8 || info1 == -9) throw std::bad_alloc();  // after the retries
  if (info1 == -51 || info1 == -52) return FactorStatus::kTooLarge;
  if (info1 == -6 || info1 == -16) return FactorStatus::kInvalidInput;
  return FactorStatus::kFailed;
}

}  // namespace

struct QuasidefiniteLdl::Impl {
  DMUMPS_STRUC_C id{};
  bool initialized = false, have_analysis = false, have_factor = false;
  int32_t n = 0, analyses = 0;
  int64_t nnz = 0, negative = 0;
  std::vector<MUMPS_INT> irn, jcn;
  std::vector<double> values;
  std::vector<int32_t> outer_copy;  // the analyzed pattern (column pointers)
  std::vector<MUMPS_INT> perm_in;   // PERM_IN(i): 1-based position of variable i in the order

  Impl() {
    id.job = -1;
    id.par = 1;
    id.sym = 2;
    id.comm_fortran = kUseCommWorld;
    dmumps_c(&id);
    initialized = id.infog[0] >= 0;
    if (!initialized) return;
    id.icntl[0] = -1;  // ICNTL(1..4): no output
    id.icntl[1] = -1;
    id.icntl[2] = -1;
    id.icntl[3] = 0;
    id.icntl[5] = 0;    // ICNTL(6): no maximum transversal
    id.icntl[7] = 0;    // ICNTL(8): no scaling
    id.icntl[11] = 1;   // ICNTL(12): usual ordering (no 2x2 compression)
    id.icntl[13] = 30;  // ICNTL(14): workspace relaxation (%)
    id.icntl[27] = 1;   // ICNTL(28): sequential analysis
    id.cntl[0] = 0.0;   // CNTL(1): no threshold pivoting (static pivot order)
  }
  ~Impl() {
    if (!initialized) return;
    id.job = -2;
    dmumps_c(&id);
  }
  void bind() {
    id.n = n;
    id.nnz = nnz;
    id.irn = irn.data();
    id.jcn = jcn.data();
    id.a = values.data();
  }
};

QuasidefiniteLdl::QuasidefiniteLdl() : impl_(std::make_unique<Impl>()) {}
QuasidefiniteLdl::~QuasidefiniteLdl() = default;
QuasidefiniteLdl::QuasidefiniteLdl(QuasidefiniteLdl&&) noexcept = default;
QuasidefiniteLdl& QuasidefiniteLdl::operator=(QuasidefiniteLdl&&) noexcept = default;

FactorStatus QuasidefiniteLdl::analyze(const SparseMatrix& upper, Ordering ordering) {
  reserve_blas_buffers();  // before the factor's memory (blas_buffers.h)
  Impl& s = *impl_;
  s.have_analysis = s.have_factor = false;
  if (!s.initialized) return FactorStatus::kFailed;
  if (upper.rows() != upper.cols() || !upper.isCompressed()) return FactorStatus::kInvalidInput;
  s.n = static_cast<int32_t>(upper.cols());
  s.nnz = upper.nonZeros();
  s.irn.resize(static_cast<size_t>(s.nnz));
  s.jcn.resize(static_cast<size_t>(s.nnz));
  s.values.assign(static_cast<size_t>(s.nnz), 0.0);
  for (int32_t j = 0; j < s.n; ++j) {
    for (int32_t q = upper.outerIndexPtr()[j]; q < upper.outerIndexPtr()[j + 1]; ++q) {
      if (upper.innerIndexPtr()[q] > j) return FactorStatus::kInvalidInput;  // not upper
      s.irn[static_cast<size_t>(q)] = upper.innerIndexPtr()[q] + 1;
      s.jcn[static_cast<size_t>(q)] = j + 1;
    }
  }
  s.outer_copy.assign(upper.outerIndexPtr(), upper.outerIndexPtr() + s.n + 1);
  if (s.n == 0) {
    s.have_analysis = true;
    return FactorStatus::kOk;
  }
  auto order = fill_reducing_order(upper, ordering);
  if (!order) return FactorStatus::kFailed;
  s.perm_in.resize(static_cast<size_t>(s.n));
  for (int32_t k = 0; k < s.n; ++k)
    s.perm_in[static_cast<size_t>((*order)[static_cast<size_t>(k)])] = k + 1;
  s.bind();
  s.id.perm_in = s.perm_in.data();
  s.id.icntl[6] = kOrderingGiven;  // ICNTL(7)
  s.id.job = 1;
  dmumps_c(&s.id);
  if (s.id.infog[0] < 0) return map_error(s.id.infog[0]);
  s.have_analysis = true;
  ++s.analyses;
  return FactorStatus::kOk;
}

FactorStatus QuasidefiniteLdl::factorize(const SparseMatrix& upper, int64_t expected_negative) {
  Impl& s = *impl_;
  s.have_factor = false;
  if (!s.have_analysis) return FactorStatus::kNotAnalyzed;
  if (upper.cols() != s.n || upper.nonZeros() != s.nnz ||
      !std::equal(s.outer_copy.begin(), s.outer_copy.end(), upper.outerIndexPtr()))
    return FactorStatus::kInvalidInput;
  std::copy(upper.valuePtr(), upper.valuePtr() + s.nnz, s.values.begin());
  if (s.n == 0) {
    s.have_factor = expected_negative == 0;
    return s.have_factor ? FactorStatus::kOk : FactorStatus::kNotPositiveDefinite;
  }
  s.bind();
  const MUMPS_INT relax = s.id.icntl[13];
  for (int attempt = 0;; ++attempt) {
    s.id.job = 2;
    dmumps_c(&s.id);
    const MUMPS_INT e = s.id.infog[0];
    if ((e == -8 || e == -9) && attempt < kMaxMemoryRetries) {
      s.id.icntl[13] *= 2;
      continue;
    }
    if (e < 0) {
      s.id.icntl[13] = relax;
      return map_error(e);
    }
    break;
  }
  s.negative = s.id.infog[11];
  if (s.negative != expected_negative) return FactorStatus::kNotPositiveDefinite;
  s.have_factor = true;
  return FactorStatus::kOk;
}

FactorStatus QuasidefiniteLdl::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  Impl& s = *impl_;
  if (!s.have_factor) return FactorStatus::kNotAnalyzed;
  if (b.size() != s.n) return FactorStatus::kInvalidInput;
  x = b;
  if (s.n == 0) return FactorStatus::kOk;
  s.id.rhs = x.data();
  s.id.nrhs = 1;
  s.id.lrhs = s.n;
  s.id.job = 3;
  dmumps_c(&s.id);
  return map_error(s.id.infog[0]);
}

FactorStatus QuasidefiniteLdl::solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X) {
  Impl& s = *impl_;
  if (!s.have_factor) return FactorStatus::kNotAnalyzed;
  if (B.rows() != s.n) return FactorStatus::kInvalidInput;
  X = B;
  if (s.n == 0 || B.cols() == 0) return FactorStatus::kOk;
  s.id.rhs = X.data();
  s.id.nrhs = static_cast<MUMPS_INT>(B.cols());
  s.id.lrhs = s.n;
  s.id.job = 3;
  dmumps_c(&s.id);
  return map_error(s.id.infog[0]);
}

bool QuasidefiniteLdl::analyzed() const noexcept { return impl_->have_analysis; }
bool QuasidefiniteLdl::factorized() const noexcept { return impl_->have_factor; }
int32_t QuasidefiniteLdl::size() const noexcept { return impl_->n; }
double QuasidefiniteLdl::factor_nonzeros() const noexcept {
  // INFOG(20): estimated number of entries in the factors (negative: millions).
  const MUMPS_INT v = impl_->id.infog[19];
  return impl_->have_analysis ? (v < 0 ? -1e6 * v : static_cast<double>(v)) : 0.0;
}
double QuasidefiniteLdl::factor_flops() const noexcept {
  return impl_->have_factor ? impl_->id.rinfog[2] : 0.0;  // RINFOG(3)
}
int64_t QuasidefiniteLdl::num_negative_pivots() const noexcept { return impl_->negative; }
int32_t QuasidefiniteLdl::num_analyses() const noexcept { return impl_->analyses; }

}  // namespace bdflat::kernels
