// A procedural test mesh (test_meshes.h) with its topology and its squared 3D edge lengths e0,
// shared by the cetm/ and flatten/ tests.
#pragma once

#include <doctest/doctest.h>

#include <utility>

#include "curvature/curvature.h"
#include "mesh/topology.h"

namespace bdflat::testmesh {

struct MetricFixture {
  mesh::Topology topo;
  Eigen::VectorXd e0;
};

inline MetricFixture with_metric(const mesh::Mesh& m) {
  auto t = mesh::build_topology(m);
  REQUIRE(t.has_value());
  MetricFixture f{std::move(t.value()), {}};
  auto e = curvature::squared_lengths_from_positions(f.topo, m.positions);
  REQUIRE(e.has_value());
  f.e0 = e.value();
  return f;
}

}  // namespace bdflat::testmesh
