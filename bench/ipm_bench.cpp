// Benchmarks of the SOCP solver on the synthetic V1-shaped problem (bench/synthetic_socp.h,
// docs/design.md §3): BM_Ipm_SolveSynthetic/<triangles> (full solves, counters
// ipm_iters, s_per_iter, factorizations, refine_steps), BM_Ipm_SolveSyntheticLarge/270000
// (separately filterable), BM_Ipm_KktFactor/<triangles>/<path> (one numeric
// factorization of the normal-equation KKT per CHOLMOD ordering / dense-column choice).
// Extra mode: `bdflat_bench_ipm --write-cbf FILE [--triangles N] [--seed S]` exports the
// synthetic problem as CBF (for bench/run_ecos_compare.sh). Data is built outside the timed loop.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>

#include "bench/synthetic_socp.h"
#include "ipm/cbf.h"
#include "ipm/cones.h"
#include "ipm/kkt_system.h"
#include "ipm/solver.h"

namespace {

namespace ipm = bdflat::ipm;

const ipm::Problem& synthetic(int32_t triangles) {
  static std::map<int32_t, ipm::Problem> cache;
  auto it = cache.find(triangles);
  if (it == cache.end()) {
    it = cache.emplace(triangles, bdflat::bench::make_synthetic_socp({.triangles = triangles}))
             .first;
  }
  return it->second;
}

void solve_synthetic(benchmark::State& state) {
  const ipm::Problem& p = synthetic(static_cast<int32_t>(state.range(0)));
  ipm::Result last;
  for (auto _ : state) {
    ipm::Solver solver;  // includes setup and the one symbolic analysis
    auto r = solver.solve(p);
    if (!r) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    last = std::move(*r);
  }
  int64_t refine = 0;
  for (const auto& it : last.history) refine += it.refine_steps;
  const double iters = std::max(1, last.iterations);
  state.counters["ipm_iters"] = last.iterations;
  state.counters["factorizations"] = last.timings.factorizations;
  state.counters["refine_steps"] = static_cast<double>(refine);
  state.counters["s_per_iter"] =
      (last.timings.total_s - last.timings.setup_s - last.timings.analyze_s) / iters;
  state.counters["total_s"] = last.timings.total_s;
  state.counters["analyze_s"] = last.timings.analyze_s;
  state.counters["factor_s"] = last.timings.factor_s;
  state.counters["solve_s"] = last.timings.solve_s;
  state.counters["assembly_s"] = last.timings.assembly_s;
  state.counters["pcost"] = last.pcost;
  state.counters["nnz_L"] = last.factor_nonzeros;
  state.counters["solved"] =
      last.status == ipm::Status::kSolved || last.status == ipm::Status::kAlmostSolved;
  state.SetLabel(ipm::to_string(last.status));
}

void BM_Ipm_SolveSynthetic(benchmark::State& state) { solve_synthetic(state); }
void BM_Ipm_SolveSyntheticLarge(benchmark::State& state) { solve_synthetic(state); }
BENCHMARK(BM_Ipm_SolveSynthetic)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_Ipm_SolveSyntheticLarge)
    ->Arg(270000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// A random point strictly inside K (orthant rows in [0.01, 10], SOCs with margin), so the
// NT scaling has a spread comparable to a mid-solve iterate.
Eigen::VectorXd interior_point(const ipm::ConeSet& K, std::mt19937& rng) {
  std::uniform_real_distribution<double> lg(-2, 1);
  std::normal_distribution<double> nd;
  Eigen::VectorXd u(K.rows());
  for (int32_t i = 0; i < K.nonneg(); ++i) u[i] = std::pow(10.0, lg(rng));
  for (int32_t k = 0; k < K.num_soc(); ++k) {
    const int32_t o = K.soc_offset(k), d = K.soc_dim(k);
    for (int32_t i = 1; i < d; ++i) u[o + i] = nd(rng);
    u[o] = u.segment(o + 1, d - 1).norm() * (1 + std::pow(10.0, lg(rng)));
  }
  return u;
}

struct FactorPath {
  const char* name;
  bdflat::kernels::Ordering ordering;
  bool dense_columns;
  ipm::KktMethod method;
};
constexpr FactorPath kPaths[] = {
    {"normal_metis", bdflat::kernels::Ordering::kMetis, true, ipm::KktMethod::kNormalCholmod},
    {"normal_nesdis", bdflat::kernels::Ordering::kNesdis, true, ipm::KktMethod::kNormalCholmod},
    {"normal_amd", bdflat::kernels::Ordering::kAmd, true, ipm::KktMethod::kNormalCholmod},
    {"normal_metis_no_dense_cols", bdflat::kernels::Ordering::kMetis, false,
     ipm::KktMethod::kNormalCholmod},
    {"quasidefinite_mumps", bdflat::kernels::Ordering::kMetis, true,
     ipm::KktMethod::kQuasidefiniteMumps},
    {"quasidefinite_ldl", bdflat::kernels::Ordering::kMetis, true,
     ipm::KktMethod::kQuasidefiniteSupernodal},
};

void kkt_factor(benchmark::State& state, int32_t triangles, FactorPath path) {
  const ipm::Problem& p = synthetic(triangles);
  ipm::Settings settings;
  settings.ordering = path.ordering;
  settings.dense_columns = path.dense_columns;
  settings.kkt_method = path.method;
  const ipm::ConeSet K(p.cones);
  ipm::KktSystem kkt;
  ipm::Timings t;
  if (auto s = kkt.setup(p, K, settings, t); !s) {
    state.SkipWithError(s.error().message.c_str());
    return;
  }
  if (!kkt.load_values(p)) {
    state.SkipWithError("KKT values do not match the setup's row grouping");
    return;
  }
  std::mt19937 rng(5);
  const Eigen::VectorXd s = interior_point(K, rng), z = interior_point(K, rng);
  ipm::NtScaling W;
  if (!W.compute(K, s, z)) {
    state.SkipWithError("NT scaling failed");
    return;
  }
  const double analyze_s = t.analyze_s;
  t = ipm::Timings{};
  int32_t retries = 0, total_retries = 0;
  for (auto _ : state) {
    const auto st = kkt.factor(W, t, retries);
    total_retries += retries;
    if (st != bdflat::kernels::FactorStatus::kOk) {
      state.SkipWithError(bdflat::kernels::to_string(st));
      return;
    }
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["analyze_s"] = analyze_s;
  state.counters["assembly_s"] = t.assembly_s / n;
  state.counters["factor_s"] = t.factor_s / n;
  state.counters["nnz_L"] = kkt.factor_nonzeros();
  state.counters["dense_cols"] = kkt.num_dense_columns();
  state.counters["factor_retries"] = total_retries;
}

// One refinement-free KKT solve of `cols` right-hand sides (one multi-column pass through the
// factor plus the G products and NT applications around it), after one factorization.
void kkt_solve(benchmark::State& state, int32_t triangles, int32_t cols, ipm::KktMethod method) {
  const ipm::Problem& p = synthetic(triangles);
  ipm::Settings settings;
  settings.kkt_method = method;
  const ipm::ConeSet K(p.cones);
  ipm::KktSystem kkt;
  ipm::Timings t;
  if (auto s = kkt.setup(p, K, settings, t); !s || !kkt.load_values(p)) {
    state.SkipWithError("KKT setup failed");
    return;
  }
  std::mt19937 rng(5);
  const Eigen::VectorXd s = interior_point(K, rng), z = interior_point(K, rng);
  ipm::NtScaling W;
  int32_t retries = 0;
  if (!W.compute(K, s, z) || kkt.factor(W, t, retries) != bdflat::kernels::FactorStatus::kOk) {
    state.SkipWithError("NT scaling or factorization failed");
    return;
  }
  std::vector<ipm::KktVectors> rhs(static_cast<size_t>(cols)), sol;
  for (auto& r : rhs) {
    r = {interior_point(K, rng).head(p.num_variables()), Eigen::VectorXd::Zero(p.A.rows()),
         interior_point(K, rng)};
  }
  const std::vector<int32_t> no_refine(static_cast<size_t>(cols), 0);
  t = ipm::Timings{};
  for (auto _ : state) kkt.solve_many(rhs, sol, no_refine, t);
  const double n = static_cast<double>(state.iterations());
  state.counters["solve_s"] = t.solve_s / n;
  state.counters["solve_s_per_rhs"] = t.solve_s / n / cols;
}

void register_kkt_benchmarks() {
  for (int32_t tri : {10000, 100000}) {
    for (const FactorPath& path : kPaths) {
      const std::string name = "BM_Ipm_KktFactor/" + std::to_string(tri) + "/" + path.name;
      benchmark::RegisterBenchmark(name.c_str(), kkt_factor, tri, path)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(tri > 20000 ? 3 : 10)
          ->MeasureProcessCPUTime()
          ->UseRealTime();
    }
    for (const auto m :
         {ipm::KktMethod::kQuasidefiniteMumps, ipm::KktMethod::kQuasidefiniteSupernodal})
      for (int32_t cols : {1, 2, 4}) {
        const std::string name = "BM_Ipm_KktSolve/" + std::to_string(tri) + "/" +
                                 ipm::to_string(m) + "/rhs:" + std::to_string(cols);
        benchmark::RegisterBenchmark(name.c_str(), kkt_solve, tri, cols, m)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(tri > 20000 ? 30 : 100)
            ->MeasureProcessCPUTime()
            ->UseRealTime();
      }
  }
}

int write_synthetic_cbf(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s --write-cbf FILE [--triangles N] [--seed S]\n", argv[0]);
    return 2;
  }
  bdflat::bench::SyntheticSettings s;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--triangles") {
      s.triangles = std::atoi(argv[i + 1]);
    } else if (key == "--seed") {
      s.seed = static_cast<uint32_t>(std::strtoul(argv[i + 1], nullptr, 10));
    } else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  if (s.triangles < 2) {
    std::fprintf(stderr, "--triangles must be >= 2\n");
    return 2;
  }
  const ipm::Problem p = bdflat::bench::make_synthetic_socp(s);
  if (auto st = ipm::write_cbf(p, argv[2]); !st) {
    std::fprintf(stderr, "%s\n", st.error().message.c_str());
    return 1;
  }
  std::printf("wrote %s: %zu triangles, n = %d, m = %d, nnz(G) = %lld\n", argv[2],
              p.cones.soc.size() / 2, p.num_variables(), static_cast<int>(p.G.rows()),
              static_cast<long long>(p.G.nonZeros()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "--write-cbf") return write_synthetic_cbf(argc, argv);
  register_kkt_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
