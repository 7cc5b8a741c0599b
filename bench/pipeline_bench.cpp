// Benchmarks of the product path: ProblemBuilder::linearize (the per-SCP-iteration value
// refill on a fixed pattern) and parametrize() end to end on real meshes of 48 to 270K faces
// (BM_Pipeline/<mesh>), with machine-independent counters scp_iters and ipm_iters and the
// seconds of each stage.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "io/cones.h"
#include "io/read_mesh.h"
#include "kernels/timer.h"
#include "pipeline/auto_cones.h"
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

// Targets of `model` (a path under ../shared/data without its extension is tried as .obj):
// its shipped <model>_Th_hat cones if present, else automatic cones with their angles left to
// the optimization (param --auto-cones defaults); `placement_s` gets the placement's seconds.
Expected<std::vector<double>> targets(const io::LoadedMesh& m,
                                      const std::string& base,
                                      double* placement_s) {
  *placement_s = 0;
  if (std::filesystem::exists(base + "_Th_hat")) {
    auto cones = io::read_cones(base + "_Th_hat", m.topology);
    if (!cones) return cones.error();
    return cones->theta_hat;
  }
  kernels::Timer t;
  auto placed = pipeline::place_auto_cones(m.mesh, m.topology,
                                           io::flat_interior_targets(m.topology), {}, true);
  if (!placed) return placed.error();
  *placement_s = t.seconds();
  return placed->theta_hat;
}

// parametrize() end to end (V1, default settings, all threads) on a real mesh, with the
// machine-independent counters scp_iters and ipm_iters and the seconds of each stage
// (placement_s for automatic cones; ipm_s, cetm_s and the rest of the SCP, other_scp_s; cut_s,
// layout_s, stats_s). The 10K-270K rows are issue 17's sizes; run them with
// --benchmark_filter (the 270K row takes minutes and ~2 GB).
void BM_Pipeline(benchmark::State& state, const std::string& model) {
  const std::string base = kShared + "/" + model;
  const std::string path = std::filesystem::exists(base + ".obj") ? base + ".obj" : base;
  auto m = io::load_mesh(path);
  if (!m) {
    state.SkipWithError("shared data absent");
    return;
  }
  double placement_s = 0;
  auto theta = targets(*m, base, &placement_s);
  if (!theta) {
    state.SkipWithError(theta.error().message.c_str());
    return;
  }
  int64_t scp_iters = 0, ipm_iters = 0;
  pipeline::StageTimings st;
  double ipm_s = 0;
  for (auto _ : state) {
    auto r = pipeline::parametrize(m->mesh, m->topology, *theta, {});
    if (!r || r->status != pipeline::Status::kFlat) {
      state.SkipWithError("not flat");
      return;
    }
    scp_iters = r->scp.iterations;
    ipm_iters = 0;
    for (const auto& h : r->scp.history) ipm_iters += h.is_cetm() ? 0 : h.ipm_iterations;
    st = r->timings;
    ipm_s = r->scp.ipm_seconds;
  }
  state.counters["faces"] = m->topology.num_faces;
  state.counters["scp_iters"] = static_cast<double>(scp_iters);
  state.counters["ipm_iters"] = static_cast<double>(ipm_iters);
  state.counters["placement_s"] = placement_s;
  state.counters["ipm_s"] = ipm_s;
  state.counters["cetm_s"] = st.cetm_s;
  state.counters["other_scp_s"] = st.scp_s - ipm_s - st.cetm_s;
  state.counters["cut_s"] = st.cut_s;
  state.counters["layout_s"] = st.layout_s;
  state.counters["stats_s"] = st.stats_s;
}
BENCHMARK_CAPTURE(BM_Pipeline, cube, std::string("cid-mpz-examples/cube"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Pipeline, knot1, std::string("penner-closed-myles/knot1"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Pipeline, trim_star_10K, std::string("penner-closed-myles/trim-star"))
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Pipeline, horse_40K, std::string("penner-closed-myles/horse"))
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Pipeline,
                  nefertiti_100K_auto_cones,
                  std::string("common-3d-test-models/nefertiti"))
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Pipeline,
                  igea_270K_auto_cones,
                  std::string("common-3d-test-models/igea_triangles.ply"))
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
