// Eigen ↔ internal mesh arrays for the public API (convert.h).
#include "api/convert.h"

#include <string>

namespace bdflat::detail {
namespace {

Error bad(const std::string& what) { return make_error(ErrorCode::kInvalidArgument, what); }

}  // namespace

Expected<std::vector<mesh::Tri>> to_tris(const Eigen::MatrixXi& F, const char* name) {
  if (F.cols() != 3 && F.size() != 0) {
    return bad(std::string(name) + " must have 3 columns (got " + std::to_string(F.cols()) + ")");
  }
  std::vector<mesh::Tri> out(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    out[static_cast<size_t>(f)] = {F(f, 0), F(f, 1), F(f, 2)};
  }
  return out;
}

Expected<std::vector<mesh::Vec2>> to_uvs(const Eigen::MatrixXd& uv) {
  if (uv.cols() != 2 && uv.size() != 0) {
    return bad("uv must have 2 columns (got " + std::to_string(uv.cols()) + ")");
  }
  std::vector<mesh::Vec2> out(static_cast<size_t>(uv.rows()));
  for (Eigen::Index i = 0; i < uv.rows(); ++i) out[static_cast<size_t>(i)] = {uv(i, 0), uv(i, 1)};
  return out;
}

Expected<mesh::Mesh> to_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  if (V.cols() != 3 && V.size() != 0) {
    return bad("V must have 3 columns (got " + std::to_string(V.cols()) + ")");
  }
  auto tris = to_tris(F, "F");
  if (!tris) return tris.error();
  mesh::Mesh m;
  m.positions.resize(static_cast<size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    m.positions[static_cast<size_t>(i)] = {V(i, 0), V(i, 1), V(i, 2)};
  }
  m.faces = std::move(*tris);
  return m;
}

Eigen::MatrixXd to_matrix(const std::vector<mesh::Vec2>& uv) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(uv.size()), 2);
  for (size_t i = 0; i < uv.size(); ++i) {
    out(static_cast<Eigen::Index>(i), 0) = uv[i][0];
    out(static_cast<Eigen::Index>(i), 1) = uv[i][1];
  }
  return out;
}

Eigen::MatrixXi to_matrix(const std::vector<mesh::Tri>& tris) {
  Eigen::MatrixXi out(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t f = 0; f < tris.size(); ++f) {
    for (Eigen::Index k = 0; k < 3; ++k) {
      out(static_cast<Eigen::Index>(f), k) = tris[f][static_cast<size_t>(k)];
    }
  }
  return out;
}

}  // namespace bdflat::detail
