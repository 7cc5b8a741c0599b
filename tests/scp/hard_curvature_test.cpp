// SCP with the hard linearized curvature constraint (Eq. 12) on a closed mesh with every
// vertex constrained [CLW16 §7.1]: the builder leaves the Gauss–Bonnet-implied row out of A,
// so every subproblem has a full-rank equality block.
#include <doctest/doctest.h>

#include <string>

#include "scp/scp.h"
#include "variants/test_meshes.h"

using namespace bdflat;

namespace {

// The curved ring torus (6 x 5), every vertex constrained flat, V1 without bounds.
variants::BuilderInput flat_torus_input(const mesh::Mesh& m, const mesh::Topology& topo) {
  variants::BuilderInput in;
  in.topology = &topo;
  in.e0 = testing::squared_lengths(topo, m);
  in.target_curvature = Eigen::VectorXd::Zero(topo.num_vertices);
  in.constrained.assign(static_cast<size_t>(topo.num_vertices), 1);
  in.bounds = *variants::effective_bounds(variants::Variant::kV1, {}, topo.num_faces);
  return in;
}

}  // namespace

TEST_CASE("scp.hard_curvature_flattens_closed_torus") {
  // SCP with the equality (Eq. 12) on the closed torus, every vertex constrained: flat, and
  // every subproblem solved. A regression guard: the builder leaves the Gauss–Bonnet-implied
  // row out of A (variants/hard_rows_test.cpp); this small problem is solved either way.
  const mesh::Mesh m = testing::torus_grid(6, 5);
  const mesh::Topology topo = *mesh::build_topology(m);
  const variants::BuilderInput in = flat_torus_input(m, topo);
  scp::Settings s;
  s.builder.hard_curvature = true;
  auto sum = scp::minimize(in, s);
  REQUIRE(sum);
  INFO(sum->message);
  CHECK(sum->status == scp::Status::kFlat);
  CHECK(sum->iterations >= 1);
  for (const auto& rec : sum->history) {
    if (rec.is_cetm()) continue;
    CAPTURE(rec.iteration);
    CHECK((rec.ipm_status == ipm::Status::kSolved || rec.ipm_status == ipm::Status::kAlmostSolved));
  }
}

TEST_CASE("scp.hard_curvature_too_many_rows_is_a_clear_error") {
  // The IPM keeps equality rows in a dense border (ipm::Settings::max_dense_border_mib; at
  // 106K faces the hard subproblem would need 250 GiB): past the limit minimize() fails with
  // the IPM's counts and says that the hard term is what brings the rows.
  const mesh::Mesh m = testing::torus_grid(6, 5);
  const mesh::Topology topo = *mesh::build_topology(m);
  const variants::BuilderInput in = flat_torus_input(m, topo);
  scp::Settings s;
  s.builder.hard_curvature = true;
  s.ipm.max_dense_border_mib = 1e-6;
  auto sum = scp::minimize(in, s);
  REQUIRE_FALSE(sum.has_value());
  const std::string& msg = sum.error().message;
  CHECK(msg.find(std::to_string(topo.num_vertices - 1) + " equality rows") != std::string::npos);
  CHECK(msg.find("hard curvature") != std::string::npos);
}
