// Benchmarks of the product path: ProblemBuilder::linearize (the per-SCP-iteration value
// refill on a fixed pattern) and parametrize() end to end on small real meshes
// (BM_Pipeline/<mesh>), with machine-independent counters scp_iters and ipm_iters.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "io/cones.h"
#include "io/read_mesh.h"
#include "pipeline/pipeline.h"
#include "variants/problem_builder.h"

namespace {

using namespace bdflat;

const std::string kShared = BDFLAT_SHARED_DATA_DIR;

void BM_Variants_Linearize(benchmark::State& state) {
  auto m = io::load_mesh(kShared + "/penner-closed-myles/knot1.obj");
  if (!m) {
    state.SkipWithError("shared data absent");
    return;
  }
  const mesh::Topology& topo = m->topology;
  variants::BuilderInput in;
  in.topology = &topo;
  in.e0 = *curvature::squared_lengths_from_positions(topo, m->mesh.positions);
  in.target_curvature = Eigen::VectorXd::Zero(topo.num_vertices);
  in.constrained.assign(static_cast<size_t>(topo.num_vertices), 1);
  in.bounds = *variants::effective_bounds(variants::Variant::kV1, {}, topo.num_faces);
  auto b = variants::ProblemBuilder::create(in, {});
  for (auto _ : state) {
    auto lin = b->linearize(in.e0);
    benchmark::DoNotOptimize(lin);
  }
  state.counters["faces"] = topo.num_faces;
}
BENCHMARK(BM_Variants_Linearize)->Unit(benchmark::kMicrosecond);

void BM_Pipeline(benchmark::State& state, const std::string& model) {
  const std::string base = kShared + "/" + model;
  auto m = io::load_mesh(base + ".obj");
  if (!m) {
    state.SkipWithError("shared data absent");
    return;
  }
  auto cones = io::read_cones(base + "_Th_hat", m->topology);
  if (!cones) {
    state.SkipWithError("cone file unreadable");
    return;
  }
  int64_t scp_iters = 0, ipm_iters = 0;
  for (auto _ : state) {
    auto r = pipeline::parametrize(m->mesh, m->topology, cones->theta_hat, {});
    if (!r || r->status != pipeline::Status::kFlat) {
      state.SkipWithError("not flat");
      return;
    }
    scp_iters = r->scp.iterations;
    ipm_iters = 0;
    for (const auto& h : r->scp.history) ipm_iters += h.is_cetm() ? 0 : h.ipm_iterations;
  }
  state.counters["scp_iters"] = static_cast<double>(scp_iters);
  state.counters["ipm_iters"] = static_cast<double>(ipm_iters);
}
BENCHMARK_CAPTURE(BM_Pipeline, cube, std::string("cid-mpz-examples/cube"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Pipeline, knot1, std::string("penner-closed-myles/knot1"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
