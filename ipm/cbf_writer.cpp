// CBF v3 writer (see cbf.h): format_cbf / write_cbf. A P != 0 is written as the epigraph of
// its quadratic, one rotated cone over z = F'x with P = F F' (psd_factor), which read_cbf
// (cbf.cpp) turns back into P.
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

#include "ipm/cbf.h"

namespace bdflat::ipm {
namespace {
void put(std::string* out, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void put(std::string* out, const char* fmt, ...) {
  char buf[128];
  va_list ap;
  va_start(ap, fmt);
  const int len = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  out->append(buf, static_cast<size_t>(std::max(len, 0)));
}

// F (n x r) with P = F F' for the PSD matrix P (upper triangle stored); see cbf.h.
Expected<SparseMatrix> psd_factor(const SparseMatrix& p_upper) {
  const auto n = static_cast<int32_t>(p_upper.cols());
  SparseMatrix full = p_upper.selfadjointView<Eigen::Upper>();
  std::vector<int32_t> index(static_cast<size_t>(n), -1), active;
  double scale = 0;
  for (int32_t j = 0; j < n; ++j) {
    const double d = full.coeff(j, j);
    if (d < 0)
      return make_error(ErrorCode::kInvalidArgument,
                        "P is not PSD: P(" + std::to_string(j) + "," + std::to_string(j) + ") < 0");
    if (d > 0)
      index[static_cast<size_t>(j)] = static_cast<int32_t>(active.size()), active.push_back(j);
    scale = std::max(scale, d);
  }
  std::vector<Eigen::Triplet<double, int32_t>> sub_t;
  for (int32_t j = 0; j < n; ++j) {
    for (SparseMatrix::InnerIterator it(full, j); it; ++it) {
      if (it.value() == 0) continue;
      const int32_t a = index[static_cast<size_t>(it.row())], b = index[static_cast<size_t>(j)];
      if (a < 0 || b < 0)
        return make_error(
            ErrorCode::kInvalidArgument,
            "P is not PSD: zero diagonal with a nonzero in column " + std::to_string(j));
      sub_t.emplace_back(a, b, it.value());
    }
  }
  const auto k = static_cast<int32_t>(active.size());
  SparseMatrix sub(k, k), f_sub;
  sub.setFromTriplets(sub_t.begin(), sub_t.end());
  Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int32_t>> llt(sub);
  if (llt.info() == Eigen::Success) {
    SparseMatrix L = llt.matrixL();
    f_sub = llt.permutationPinv() * L;
  } else if (k <= 4000) {  // singular PSD: pivoted dense LDL', zero pivots dropped
    const Eigen::MatrixXd sub_dense(sub);
    Eigen::LDLT<Eigen::MatrixXd> ldlt(sub_dense);
    const Vector D = ldlt.vectorD();
    if (ldlt.info() != Eigen::Success || D.minCoeff() < -1e-12 * scale) {
      return make_error(ErrorCode::kInvalidArgument, "P is not PSD (negative pivot in LDL')");
    }
    Eigen::MatrixXd L = ldlt.matrixL();
    L = ldlt.transpositionsP().transpose() * L;
    std::vector<Eigen::Triplet<double, int32_t>> ft;
    int32_t col = 0;
    for (int32_t c = 0; c < k; ++c) {
      if (D[c] <= 1e-14 * scale) continue;
      for (int32_t r = 0; r < k; ++r) {
        if (L(r, c) != 0) ft.emplace_back(r, col, L(r, c) * std::sqrt(D[c]));
      }
      ++col;
    }
    f_sub.resize(k, col);
    f_sub.setFromTriplets(ft.begin(), ft.end());
  } else {
    return make_error(
        ErrorCode::kInvalidArgument,
        "P is singular or not PSD (sparse Cholesky failed, too large for the dense fallback)");
  }
  const SparseMatrix residual = SparseMatrix(f_sub * SparseMatrix(f_sub.transpose())) - sub;
  double err = 0;
  for (int32_t k2 = 0; k2 < residual.nonZeros(); ++k2)
    err = std::max(err, std::abs(residual.valuePtr()[k2]));
  if (err > 1e-9 * std::max(1.0, scale)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "P is not PSD (factor residual " + std::to_string(err) + ")");
  }
  std::vector<Eigen::Triplet<double, int32_t>> ft;
  for (int32_t c = 0; c < f_sub.outerSize(); ++c) {
    for (SparseMatrix::InnerIterator it(f_sub, c); it; ++it)
      ft.emplace_back(active[static_cast<size_t>(it.row())], c, it.value());
  }
  SparseMatrix F(n, f_sub.cols());
  F.setFromTriplets(ft.begin(), ft.end());
  return F;
}

// Appends "i [j] value\n"; std::to_chars(general, 17) is specified as printf("%.17g"),
// several times faster than vsnprintf on the 3M-line files of the benchmarks.
void put_entry(std::string* out, int64_t i, int64_t j, double v) {
  char buf[96];
  char* p = std::to_chars(buf, buf + 24, i).ptr;
  *p++ = ' ';
  if (j >= 0) {
    p = std::to_chars(p, p + 24, j).ptr;
    *p++ = ' ';
  }
  p = std::to_chars(p, buf + sizeof buf - 1, v, std::chars_format::general, 17).ptr;
  *p++ = '\n';
  out->append(buf, static_cast<size_t>(p - buf));
}

void put_matrix(std::string* out, const SparseMatrix& M, int64_t row0, double sign) {
  for (int32_t j = 0; j < M.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(M, j); it; ++it) {
      put_entry(out, row0 + it.row(), j, sign * it.value());
    }
  }
}

int64_t count_nonzero(const Vector& v) { return (v.array() != 0).count(); }

}  // namespace

Expected<std::string> format_cbf(const Problem& problem) {
  if (::bdflat::Status s = problem.validate(); !s) return s.error();
  const Problem& p = problem;
  const int64_t n = p.num_variables(), m = p.G.rows(), ne = p.A.rows();
  const bool epi = p.P.nonZeros() > 0 && SparseMatrix(p.P).norm() > 0;
  SparseMatrix F;
  if (epi) {
    auto f = psd_factor(p.P);
    if (!f) return f.error();
    F.swap(*f);  // SparseMatrix has no move assignment
  }
  const int64_t nv = n + (epi ? 1 : 0), r = epi ? F.cols() + 2 : 0;
  const int64_t ncones =
      (p.cones.nonneg > 0) + static_cast<int64_t>(p.cones.soc.size()) + (ne > 0) + (epi ? 1 : 0);
  std::string out;
  out.reserve(static_cast<size_t>(40 * (p.G.nonZeros() + p.A.nonZeros() + m + 100)));
  put(&out, "# written by bdflat ipm::write_cbf\nVER\n3\n\nOBJSENSE\nMIN\n\n");
  put(&out, "VAR\n%lld 1\nF %lld\n\n", static_cast<long long>(nv), static_cast<long long>(nv));
  if (ncones > 0) {
    put(&out, "CON\n%lld %lld\n", static_cast<long long>(m) + ne + r,
        static_cast<long long>(ncones));
    if (p.cones.nonneg > 0) put(&out, "L+ %d\n", p.cones.nonneg);
    for (int32_t d : p.cones.soc) put(&out, "Q %d\n", d);
    if (ne > 0) put(&out, "L= %lld\n", static_cast<long long>(ne));
    if (epi) put(&out, "QR %lld\n", static_cast<long long>(r));
    out += '\n';
  }
  put(&out, "OBJACOORD\n%lld\n", static_cast<long long>(count_nonzero(p.q)) + (epi ? 1 : 0));
  for (int64_t j = 0; j < n; ++j) {
    if (p.q[j] != 0) put_entry(&out, j, -1, p.q[j]);
  }
  if (epi) put(&out, "%lld 1\n", static_cast<long long>(n));
  if (p.objective_offset != 0) put(&out, "\nOBJBCOORD\n%.17g\n", p.objective_offset);
  const int64_t na = p.G.nonZeros() + p.A.nonZeros() + (epi ? F.nonZeros() + 1 : 0);
  if (na > 0) {
    put(&out, "\nACOORD\n%lld\n", static_cast<long long>(na));
    put_matrix(&out, p.G, 0, -1.0);  // CBF: A_cbf x + b_cbf ∈ K  with A_cbf = -G, b_cbf = h
    put_matrix(&out, p.A, m, 1.0);   // A x - b = 0  (L=)
    if (epi) {
      put(&out, "%lld %lld 1\n", static_cast<long long>(m) + ne, static_cast<long long>(n));
      put_matrix(&out, SparseMatrix(F.transpose()), m + ne + 2, 1.0);  // z = F'x
    }
  }
  const int64_t nb = count_nonzero(p.h) + count_nonzero(p.b) + (epi ? 1 : 0);
  if (nb > 0) {
    put(&out, "\nBCOORD\n%lld\n", static_cast<long long>(nb));
    for (int64_t i = 0; i < m; ++i) {
      if (p.h[i] != 0) put_entry(&out, i, -1, p.h[i]);
    }
    for (int64_t i = 0; i < ne; ++i) {
      if (p.b[i] != 0) put_entry(&out, m + i, -1, -p.b[i]);
    }
    if (epi) put(&out, "%lld 1\n", static_cast<long long>(m) + ne + 1);  // QR second entry = 1
  }
  return out;
}

::bdflat::Status write_cbf(const Problem& problem, const std::string& path) {
  auto text = format_cbf(problem);
  if (!text) return text.error();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return make_error(ErrorCode::kIo, path + ": cannot open for writing");
  const size_t written = std::fwrite(text->data(), 1, text->size(), f);
  const bool closed = std::fclose(f) == 0;
  if (written != text->size() || !closed)
    return make_error(ErrorCode::kIo, path + ": write failed");
  return ok();
}

}  // namespace bdflat::ipm
