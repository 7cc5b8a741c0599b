// CHOLMOD (int32 API) wrapper; see spd_factorization.h for the contract.
// Zero-copy: the Eigen CSC arrays are viewed as a cholmod_sparse (stype = +1, upper).
#include "kernels/spd_factorization.h"

#include <algorithm>
#include <cstring>
#include <new>

#include "kernels/blas_buffers.h"
#include "kernels/cholmod_view.h"

namespace bdflat::kernels {

const char* to_string(FactorStatus s) noexcept {
  switch (s) {
    case FactorStatus::kOk:
      return "ok";
    case FactorStatus::kNotPositiveDefinite:
      return "not positive definite";
    case FactorStatus::kTooLarge:
      return "problem too large";
    case FactorStatus::kInvalidInput:
      return "invalid input";
    case FactorStatus::kNotAnalyzed:
      return "not analyzed / not factorized";
    case FactorStatus::kFailed:
      return "CHOLMOD failure";
  }
  return "unknown";
}

const char* to_string(Ordering o) noexcept {
  switch (o) {
    case Ordering::kAmd:
      return "amd";
    case Ordering::kMetis:
      return "metis";
    case Ordering::kNesdis:
      return "nesdis";
    case Ordering::kAuto:
      return "auto";
    case Ordering::kNatural:
      return "natural";
  }
  return "unknown";
}

struct SpdFactorization::Impl {
  FactorSettings settings;
  cholmod_common common{};
  cholmod_factor* L = nullptr;
  cholmod_dense* X = nullptr;  // solve workspace (reused)
  cholmod_dense* Y = nullptr;
  cholmod_dense* E = nullptr;
  int32_t n = 0;
  int64_t nnz = 0;
  std::vector<int32_t> pattern_p, pattern_i;  // analyzed pattern, to check factorize input
  bool factorized = false;
  int64_t minor = 0;
  int32_t analyses = 0;
  int32_t factorizations = 0;

  explicit Impl(FactorSettings s) : settings(s) {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;
    common.supernodal = settings.supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    common.final_ll = 1;  // keep LL' (not LDL') for simplicial too
    switch (settings.ordering) {
      case Ordering::kAmd:
        common.nmethods = 1;
        common.method[0].ordering = CHOLMOD_AMD;
        break;
      case Ordering::kMetis:
        common.nmethods = 1;
        common.method[0].ordering = CHOLMOD_METIS;
        break;
      case Ordering::kNesdis:
        common.nmethods = 1;
        common.method[0].ordering = CHOLMOD_NESDIS;
        break;
      case Ordering::kAuto:
        break;
      case Ordering::kNatural:
        common.nmethods = 1;
        common.method[0].ordering = CHOLMOD_NATURAL;
        break;
    }
    common.postorder = 1;
  }
  ~Impl() {
    release();
    cholmod_finish(&common);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void release() {
    if (L != nullptr) cholmod_free_factor(&L, &common);
    if (X != nullptr) cholmod_free_dense(&X, &common);
    if (Y != nullptr) cholmod_free_dense(&Y, &common);
    if (E != nullptr) cholmod_free_dense(&E, &common);
    factorized = false;
  }

  FactorStatus map_status() const {
    switch (common.status) {
      case CHOLMOD_OK:
        return FactorStatus::kOk;
      case CHOLMOD_NOT_POSDEF:
        return FactorStatus::kNotPositiveDefinite;
      case CHOLMOD_OUT_OF_MEMORY:
        throw std::bad_alloc();  // like every allocation of ours (spd_factorization.h)
      case CHOLMOD_TOO_LARGE:
        return FactorStatus::kTooLarge;
      case CHOLMOD_INVALID:
        return FactorStatus::kInvalidInput;
      default:
        return common.status > 0 ? FactorStatus::kOk : FactorStatus::kFailed;
    }
  }

  static cholmod_sparse view(const SparseMatrix& A) { return detail::cholmod_upper_view(A); }

  bool same_pattern(const SparseMatrix& A) const {
    if (A.rows() != n || A.cols() != n || A.nonZeros() != nnz) return false;
    return std::equal(pattern_p.begin(), pattern_p.end(), A.outerIndexPtr()) &&
           std::equal(pattern_i.begin(), pattern_i.end(), A.innerIndexPtr());
  }
};

SpdFactorization::SpdFactorization(FactorSettings settings)
    : impl_(std::make_unique<Impl>(settings)) {}
SpdFactorization::~SpdFactorization() = default;
SpdFactorization::SpdFactorization(SpdFactorization&&) noexcept = default;
SpdFactorization& SpdFactorization::operator=(SpdFactorization&&) noexcept = default;

FactorStatus SpdFactorization::analyze(const SparseMatrix& upper) {
  reserve_blas_buffers();  // before the factor's memory (blas_buffers.h)
  Impl& m = *impl_;
  if (upper.rows() != upper.cols() || !upper.isCompressed()) return FactorStatus::kInvalidInput;
  m.release();
  m.n = static_cast<int32_t>(upper.rows());
  m.nnz = upper.nonZeros();
  m.pattern_p.assign(upper.outerIndexPtr(), upper.outerIndexPtr() + m.n + 1);
  m.pattern_i.assign(upper.innerIndexPtr(), upper.innerIndexPtr() + m.nnz);
  cholmod_sparse A = Impl::view(upper);
  m.common.status = CHOLMOD_OK;
  m.L = cholmod_analyze(&A, &m.common);
  if (m.L == nullptr) {
    const FactorStatus s = m.map_status();
    return s == FactorStatus::kOk ? FactorStatus::kFailed : s;
  }
  ++m.analyses;
  return FactorStatus::kOk;
}

FactorStatus SpdFactorization::factorize(const SparseMatrix& upper, double beta) {
  Impl& m = *impl_;
  if (m.L == nullptr) return FactorStatus::kNotAnalyzed;
  if (!upper.isCompressed() || !m.same_pattern(upper) || !(beta >= 0.0)) {
    return FactorStatus::kInvalidInput;
  }
  cholmod_sparse A = Impl::view(upper);
  double shift[2] = {beta, 0.0};
  m.common.status = CHOLMOD_OK;
  m.factorized = false;
  const int ok = cholmod_factorize_p(&A, shift, nullptr, 0, m.L, &m.common);
  ++m.factorizations;
  m.minor = static_cast<int64_t>(m.L->minor);
  if (ok == 0) {
    const FactorStatus s = m.map_status();
    return s == FactorStatus::kOk ? FactorStatus::kFailed : s;
  }
  // CHOLMOD_NOT_POSDEF is a warning (status > 0): check minor as well.
  if (m.common.status == CHOLMOD_NOT_POSDEF || m.L->minor < static_cast<size_t>(m.n)) {
    return FactorStatus::kNotPositiveDefinite;
  }
  if (m.common.status < 0) return m.map_status();
  m.factorized = true;
  return FactorStatus::kOk;
}

namespace {

cholmod_dense dense_view(const double* data, Eigen::Index rows, Eigen::Index cols) {
  cholmod_dense d{};
  d.nrow = static_cast<size_t>(rows);
  d.ncol = static_cast<size_t>(cols);
  d.nzmax = d.nrow * d.ncol;
  d.d = d.nrow;
  d.x = const_cast<double*>(data);  // read only
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

}  // namespace

FactorStatus SpdFactorization::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  Impl& m = *impl_;
  if (!m.factorized) return FactorStatus::kNotAnalyzed;
  if (b.size() != m.n) return FactorStatus::kInvalidInput;
  cholmod_dense B = dense_view(b.data(), b.size(), 1);
  m.common.status = CHOLMOD_OK;
  const int ok = cholmod_solve2(CHOLMOD_A, m.L, &B, nullptr, &m.X, nullptr, &m.Y, &m.E, &m.common);
  if (ok == 0 || m.X == nullptr)
    return m.map_status() == FactorStatus::kOk ? FactorStatus::kFailed : m.map_status();
  x.resize(m.n);
  std::memcpy(x.data(), m.X->x, sizeof(double) * static_cast<size_t>(m.n));
  return FactorStatus::kOk;
}

FactorStatus SpdFactorization::solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) {
  Impl& m = *impl_;
  if (!m.factorized) return FactorStatus::kNotAnalyzed;
  if (b.rows() != m.n) return FactorStatus::kInvalidInput;
  x.resize(m.n, b.cols());
  if (b.cols() == 0) return FactorStatus::kOk;
  cholmod_dense B = dense_view(b.data(), b.rows(), b.cols());
  m.common.status = CHOLMOD_OK;
  cholmod_dense* Xm = cholmod_solve(CHOLMOD_A, m.L, &B, &m.common);
  if (Xm == nullptr)
    return m.map_status() == FactorStatus::kOk ? FactorStatus::kFailed : m.map_status();
  std::memcpy(x.data(), Xm->x, sizeof(double) * static_cast<size_t>(x.size()));
  cholmod_free_dense(&Xm, &m.common);
  return FactorStatus::kOk;
}

bool SpdFactorization::analyzed() const noexcept { return impl_ && impl_->L != nullptr; }
bool SpdFactorization::factorized() const noexcept { return impl_ && impl_->factorized; }
int32_t SpdFactorization::size() const noexcept { return impl_->n; }
int64_t SpdFactorization::minor() const noexcept { return impl_->minor; }
int64_t SpdFactorization::failed_column() const noexcept {
  const Impl& m = *impl_;
  if (m.L == nullptr || m.minor >= m.n || m.minor < 0 || m.L->Perm == nullptr) return m.minor;
  return static_cast<const int32_t*>(m.L->Perm)[m.minor];
}
double SpdFactorization::factor_nonzeros() const noexcept { return impl_->common.lnz; }
double SpdFactorization::factor_flops() const noexcept { return impl_->common.fl; }
int32_t SpdFactorization::num_analyses() const noexcept { return impl_->analyses; }
int32_t SpdFactorization::num_factorizations() const noexcept { return impl_->factorizations; }
const FactorSettings& SpdFactorization::settings() const noexcept { return impl_->settings; }

}  // namespace bdflat::kernels
