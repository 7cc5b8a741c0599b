// Micro benchmarks of the per-triangle metric kernels [CLW16 §4.3, App. A], the curvature
// Jacobian refill [CLW16 App. C] and the CETM finisher [CLW16 §8.2] on a procedurally
// generated grid (~100K triangles). Inputs are built outside the timed loops.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "cetm/cetm.h"
#include "curvature/curvature.h"
#include "mesh/topology.h"
#include "metric/angles.h"
#include "metric/triangle_metric.h"

namespace {

using namespace bdflat;

// n x n quads, 2n² triangles, on a gently curved height field.
mesh::Mesh grid(int n) {
  mesh::Mesh m;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = static_cast<double>(i) / n, y = static_cast<double>(j) / n;
      m.positions.push_back({x, y, 0.1 * std::sin(6 * x) * std::cos(5 * y)});
    }
  }
  auto id = [n](int i, int j) { return static_cast<mesh::Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

struct TrianglePairs {
  std::vector<metric::LinearMetricMap> maps;
  std::vector<metric::Sq3> l1;
};

TrianglePairs random_pairs(int count) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  TrianglePairs t;
  while (static_cast<int>(t.maps.size()) < count) {
    const metric::Sq3 l0{u(rng), u(rng), u(rng)}, l1{u(rng), u(rng), u(rng)};
    if (!metric::is_valid_triangle(l0) || !metric::is_valid_triangle(l1)) continue;
    t.maps.push_back(metric::linear_metric_map(l0));
    t.l1.push_back(l1);
  }
  return t;
}

void BM_Metric_TriangleDistortion(benchmark::State& state) {
  const TrianglePairs t = random_pairs(4096);
  for (auto _ : state) {
    double acc = 0.0;
    for (size_t i = 0; i < t.maps.size(); ++i) acc += metric::distortion(t.maps[i], t.l1[i]).tau;
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(t.maps.size()));
}
BENCHMARK(BM_Metric_TriangleDistortion);

void BM_Metric_LinearMetricMap(benchmark::State& state) {
  const TrianglePairs t = random_pairs(4096);
  for (auto _ : state) {
    double acc = 0.0;
    for (const metric::Sq3& l : t.l1) acc += metric::linear_metric_map(l).A[0];
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(t.l1.size()));
}
BENCHMARK(BM_Metric_LinearMetricMap);

void BM_Metric_AnglesAndGradients(benchmark::State& state) {
  const TrianglePairs t = random_pairs(4096);
  for (auto _ : state) {
    double acc = 0.0;
    for (const metric::Sq3& l : t.l1) {
      acc += metric::corner_angles(l)[0] + metric::angle_gradients(l)[1][2];
    }
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(t.l1.size()));
}
BENCHMARK(BM_Metric_AnglesAndGradients);

struct GridFixture {
  mesh::Topology topo;
  Eigen::VectorXd e;
  explicit GridFixture(int n) {
    const mesh::Mesh m = grid(n);
    topo = std::move(mesh::build_topology(m).value());
    e = curvature::squared_lengths_from_positions(topo, m.positions).value();
  }
};

void BM_Curvature_Jacobian(benchmark::State& state) {
  const GridFixture g(static_cast<int>(state.range(0)));
  curvature::CurvatureJacobian jac(g.topo);
  for (auto _ : state) {
    jac.update(g.e);
    benchmark::DoNotOptimize(jac.matrix().valuePtr());
  }
  state.counters["faces"] = g.topo.num_faces;
  state.counters["nnz"] = jac.num_nonzeros();
  state.SetItemsProcessed(state.iterations() * g.topo.num_faces);
}
BENCHMARK(BM_Curvature_Jacobian)->Arg(224)->Unit(benchmark::kMillisecond);  // 100352 faces

void BM_Curvature_JacobianPattern(benchmark::State& state) {
  const GridFixture g(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    curvature::CurvatureJacobian jac(g.topo);
    benchmark::DoNotOptimize(jac.matrix().valuePtr());
  }
}
BENCHMARK(BM_Curvature_JacobianPattern)->Arg(224)->Unit(benchmark::kMillisecond);

// CETM on the grid: interior vertices flattened, boundary free (the [CLW16 §8.2] finisher).
void BM_Cetm_FlattenGrid(benchmark::State& state) {
  const GridFixture g(static_cast<int>(state.range(0)));
  Eigen::VectorXd theta(g.topo.num_vertices);
  for (mesh::Index v = 0; v < g.topo.num_vertices; ++v) {
    theta[v] = g.topo.vertex_on_boundary[static_cast<size_t>(v)] ? NAN : 2 * M_PI;
  }
  int iterations = 0;
  for (auto _ : state) {
    auto s = cetm::solve(g.topo, g.e, theta);
    iterations = s.value().iterations;
    benchmark::DoNotOptimize(s.value().u.data());
  }
  state.counters["newton_iters"] = iterations;
  state.counters["faces"] = g.topo.num_faces;
}
BENCHMARK(BM_Cetm_FlattenGrid)->Arg(64)->Arg(224)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
