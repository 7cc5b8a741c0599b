// bdflat::read_mesh / read_cones / write_uv_obj on Eigen types: the CLI's readers and writer
// (io/) with their messages. No exception leaves (bad_alloc → an Error).
#include <exception>
#include <new>
#include <string>

#include "api/convert.h"
#include "bdflat/bdflat.h"
#include "io/cones.h"
#include "io/read_mesh.h"
#include "io/uv_obj.h"
#include "kernels/memory_info.h"
#include "mesh/topology.h"

namespace bdflat {
namespace {

template <class F>
auto guarded(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kInternal, kernels::out_of_memory_message());
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kInternal, e.what());
  }
}

}  // namespace

Expected<MeshData> read_mesh(const std::string& path) {
  return guarded([&]() -> Expected<MeshData> {
    auto m = io::load_mesh(path);
    if (!m) return m.error();
    MeshData out;
    const auto& mesh = m->mesh;
    out.V.resize(mesh.num_vertices(), 3);
    for (mesh::Index i = 0; i < mesh.num_vertices(); ++i) {
      for (Eigen::Index c = 0; c < 3; ++c) {
        out.V(i, c) = mesh.positions[static_cast<size_t>(i)][static_cast<size_t>(c)];
      }
    }
    out.F = detail::to_matrix(mesh.faces);
    if (!mesh.face_uvs.empty()) {
      out.TC = detail::to_matrix(mesh.uvs);
      out.FTC = detail::to_matrix(mesh.face_uvs);
    }
    return out;
  });
}

Expected<Eigen::VectorXd> read_cones(const std::string& path,
                                     const Eigen::MatrixXd& V,
                                     const Eigen::MatrixXi& F,
                                     const ConeOptions& options) {
  return guarded([&]() -> Expected<Eigen::VectorXd> {
    auto m = detail::to_mesh(V, F);
    if (!m) return m.error();
    auto topo = mesh::build_topology(*m);
    if (!topo) return topo.error();
    io::ConeReadOptions opt;
    opt.one_based = options.one_based;
    opt.values_are_curvature = options.curvature;
    opt.renormalize = options.renormalize;
    auto c = io::read_cones(path, *topo, opt);
    if (!c) return c.error();
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
        c->theta_hat.data(), static_cast<Eigen::Index>(c->theta_hat.size())));
  });
}

bdflat::Status write_uv_obj(const std::string& path,
                            const Eigen::MatrixXd& V,
                            const Eigen::MatrixXi& F,
                            const Eigen::MatrixXd& uv,
                            const Eigen::MatrixXi& fuv) {
  return guarded([&]() -> bdflat::Status {
    auto m = detail::to_mesh(V, F);
    if (!m) return m.error();
    auto uvs = detail::to_uvs(uv);
    if (!uvs) return uvs.error();
    auto tris = detail::to_tris(fuv, "fuv");
    if (!tris) return tris.error();
    return io::write_uv_obj(path, *m, *uvs, *tris);
  });
}

}  // namespace bdflat
