// Least-squares conformal layout of a non-flat metric (see lscm_layout.h). Unknowns: u of
// every cut vertex, then v; per face two rows (real and imaginary part of Σ_j W_j U_j), scaled
// by 1/sqrt(2 A_f) [LSCM Eq. 5 with the face's own metric frame instead of its 3D frame].
// The pinned unknowns move to the right-hand side; the normal matrix of the free ones is SPD
// (each component has two pins and a connected cut mesh).
#include "layout/lscm_layout.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "kernels/spd_factorization.h"

namespace bdflat::layout {
namespace {

using mesh::Index;

struct FaceFrame {
  std::array<double, 3> x{}, y{};  // corner k in the face's local frame, ccw
  double area = 0;
};

// Corner 0 at the origin, corner 1 on +x, corner 2 above: l[k] is the squared length of the
// side opposite corner k, so |p1 − p0|² = l[2], |p2 − p0|² = l[1], |p2 − p1|² = l[0].
FaceFrame face_frame(const std::array<double, 3>& l) {
  FaceFrame fr;
  const double c = std::sqrt(l[2]);
  fr.x[1] = c;
  fr.x[2] = (l[1] + l[2] - l[0]) / (2.0 * c);
  fr.y[2] = std::sqrt(std::max(l[1] - fr.x[2] * fr.x[2], 0.0));
  fr.area = 0.5 * c * fr.y[2];
  return fr;
}

}  // namespace

Expected<Layout> lscm_layout_from_lengths(const mesh::Topology& topo,
                                          const CutMesh& cut_mesh,
                                          const std::vector<double>& ell_sq,
                                          const Settings& settings) {
  if (Status s = settings.validate(); !s) return s.error();
  if (Status s = detail::check_layout_inputs(topo, cut_mesh, ell_sq); !s) return s.error();
  const auto nf = static_cast<size_t>(topo.num_faces);
  const auto n = static_cast<size_t>(cut_mesh.num_cut_vertices);
  std::vector<FaceFrame> frames(nf);
  double max_area = 0;
  for (size_t f = 0; f < nf; ++f) {
    std::array<double, 3> l{};
    for (size_t k = 0; k < 3; ++k) l[k] = ell_sq[static_cast<size_t>(topo.face_edges[f][k])];
    frames[f] = face_frame(l);
    max_area = std::max(max_area, frames[f].area);
  }
  // Pins: corners 0 and 1 of the first face of each component, at their local frame.
  std::vector<double> pinned_value(2 * n, 0.0);
  std::vector<uint8_t> pinned(2 * n, 0);
  std::vector<uint8_t> comp_done(static_cast<size_t>(topo.num_components), 0);
  for (size_t f = 0; f < nf; ++f) {
    auto& done = comp_done[static_cast<size_t>(topo.face_component[f])];
    if (done != 0) continue;
    done = 1;
    for (size_t k = 0; k < 2; ++k) {
      const auto c = static_cast<size_t>(cut_mesh.face_cut_vertices[f][k]);
      pinned[c] = pinned[n + c] = 1;
      pinned_value[c] = frames[f].x[k];
      pinned_value[n + c] = frames[f].y[k];
    }
  }
  std::vector<int32_t> free_index(2 * n, -1);
  int32_t num_free = 0;
  for (size_t i = 0; i < 2 * n; ++i) {
    if (pinned[i] == 0) free_index[i] = num_free++;
  }
  // Rows of A (2 per face) as triplets over all 2n unknowns; a degenerate face (area 0: a
  // metric on the triangle-inequality boundary) gets the weight of a face 1e-12 the largest.
  std::vector<Eigen::Triplet<double, int32_t>> trip;
  trip.reserve(nf * 12);
  for (size_t f = 0; f < nf; ++f) {
    const FaceFrame& fr = frames[f];
    const double w = 1.0 / std::sqrt(2.0 * std::max(fr.area, 1e-12 * max_area));
    for (size_t j = 0; j < 3; ++j) {
      const size_t j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double wr = (fr.x[j2] - fr.x[j1]) * w, wi = (fr.y[j2] - fr.y[j1]) * w;
      const auto c = static_cast<int32_t>(cut_mesh.face_cut_vertices[f][j]);
      const auto row = static_cast<int32_t>(2 * f);
      const auto ni = static_cast<int32_t>(n);
      trip.emplace_back(row, c, wr);  // Re: wr u − wi v
      trip.emplace_back(row, ni + c, -wi);
      trip.emplace_back(row + 1, c, wi);  // Im: wi u + wr v
      trip.emplace_back(row + 1, ni + c, wr);
    }
  }
  kernels::SparseMatrix A(static_cast<int32_t>(2 * nf), static_cast<int32_t>(2 * n));
  A.setFromTriplets(trip.begin(), trip.end());
  // Split A = [A_free A_pinned]: minimize |A_free x + A_pinned p|².
  Eigen::VectorXd p =
      Eigen::Map<const Eigen::VectorXd>(pinned_value.data(), static_cast<Eigen::Index>(2 * n));
  for (size_t i = 0; i < 2 * n; ++i) {
    if (pinned[i] == 0) p[static_cast<Eigen::Index>(i)] = 0.0;
  }
  const Eigen::VectorXd r0 = A * p;  // the pinned part of every row
  std::vector<Eigen::Triplet<double, int32_t>> ftrip;
  ftrip.reserve(trip.size());
  for (int32_t col = 0; col < A.outerSize(); ++col) {
    const int32_t fc = free_index[static_cast<size_t>(col)];
    if (fc < 0) continue;
    for (kernels::SparseMatrix::InnerIterator it(A, col); it; ++it) {
      ftrip.emplace_back(static_cast<int32_t>(it.row()), fc, it.value());
    }
  }
  kernels::SparseMatrix Af(A.rows(), num_free);
  Af.setFromTriplets(ftrip.begin(), ftrip.end());
  const kernels::SparseMatrix N = (Af.transpose() * Af).triangularView<Eigen::Upper>();
  const Eigen::VectorXd rhs = -(Af.transpose() * r0);
  kernels::SpdFactorization chol;
  kernels::FactorStatus st = chol.analyze(N);
  if (st == kernels::FactorStatus::kOk) st = chol.factorize(N);
  Eigen::VectorXd x;
  if (st == kernels::FactorStatus::kOk) st = chol.solve(rhs, x);
  if (st != kernels::FactorStatus::kOk) {
    return make_error(ErrorCode::kNumerical,
                      std::string("least-squares conformal layout: factorization failed: ") +
                          kernels::to_string(st));
  }
  std::vector<mesh::Vec2> uvs(n);
  for (size_t c = 0; c < n; ++c) {
    for (size_t d = 0; d < 2; ++d) {
      const size_t i = d * n + c;
      uvs[c][d] = pinned[i] != 0 ? pinned_value[i] : x[free_index[i]];
    }
  }
  return detail::finish_layout(topo, cut_mesh, ell_sq, settings, std::move(uvs));
}

}  // namespace bdflat::layout
