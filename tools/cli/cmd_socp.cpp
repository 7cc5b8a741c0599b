// `bdflat socp FILE.cbf`: solve a Conic Benchmark Format file with ipm::Solver (the
// solver used by every SCP step, docs/design.md §5) and report status, objective, iterations and
// time, as text or JSON. Exit codes: 0 solved / almost solved, 1 any other solver status
// or a solver setup failure, 2 usage errors and unreadable or malformed files (the
// message names file and line).
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "interrupt.h"
#include "ipm/cbf.h"
#include "ipm/solver.h"
#include "usage.h"

namespace bdflat::cli {
namespace {

constexpr const char* kUsage =
    "usage: bdflat socp FILE.cbf [--json] [--tol X] [--max-iter N] [--threads N] [--kkt M]\n"
    "       [--equilibrate N] [--verbose]\n"
    "  Solves the conic program in FILE.cbf (CBF v1-3: F, L+, L-, L=, Q, QR cones) with the\n"
    "  bdflat interior-point solver. A QR cone that is the epigraph of a convex quadratic\n"
    "  objective (as param --dump-socp writes the proximal term) is solved as that quadratic.\n"
    "  --json        print one JSON object (status, pcost, dcost, objective, iterations,\n"
    "                seconds, residuals, timings, per-iteration log) instead of text\n"
    "  --tol X       feasibility and gap tolerances (abs and rel), default 1e-8\n"
    "  --max-iter N  IPM iteration cap, default 100\n"
    "  --threads N   threads (0 = all CPUs)\n"
    "  --kkt M       KKT factorization: auto (default), cholmod, mumps, ldl\n"
    "  --equilibrate N  Ruiz equilibration passes on the data (default 0 = off; try 10 for\n"
    "                badly scaled problems)\n"
    "  --verbose     one line per IPM iteration (text mode only)\n"
    "  Exit code: 0 solved or almost solved, 1 other solver status, 2 usage or input error,\n"
    "  130/143 stopped by SIGINT/SIGTERM (the best iterate so far is reported).\n";

int usage_error(const std::string& msg) { return cli::usage_error("socp", msg); }

// Settings from the options; returns false (and *error) on a bad value.
bool make_settings(const Args& args, ipm::Settings* s, std::string* error) {
  if (auto tol = args.get_double("--tol", error)) {
    if (*tol <= 0) return *error = "option --tol: must be > 0", false;
    s->tol_gap_abs = s->tol_gap_rel = s->tol_feas = *tol;
    // A certificate of infeasibility is never looser than the default: at --tol 0.1 a feasible
    // problem's early iterate passed as "dual infeasible" (normalized residual 1.9e-2).
    s->tol_infeas_abs = std::min(s->tol_infeas_abs, *tol);
    s->tol_infeas_rel = std::min(s->tol_infeas_rel, *tol);
  } else if (!error->empty()) {
    return false;
  }
  if (auto it = args.get_int("--max-iter", error)) {
    s->max_iter = static_cast<int32_t>(*it);
  } else if (!error->empty()) {
    return false;
  }
  if (auto th = args.get_int("--threads", error)) {
    s->num_threads = static_cast<int32_t>(*th);
  } else if (!error->empty()) {
    return false;
  }
  if (auto m = args.get("--kkt")) {
    auto km = ipm::parse_kkt_method(*m);
    if (!km) return *error = "option --kkt: " + km.error().message, false;
    s->kkt_method = *km;
  }
  if (auto eq = args.get_int("--equilibrate", error)) {
    if (*eq < 0) return *error = "option --equilibrate: must be >= 0", false;
    s->equilibrate_passes = static_cast<int32_t>(*eq);
  } else if (!error->empty()) {
    return false;
  }
  if (args.has("--verbose") && !args.has("--json")) s->verbosity = 1;
  if (auto v = s->validate(); !v) {
    *error = option_words(v.error().message, {{"ipm::Settings.max_iter", "--max-iter"},
                                              {"ipm::Settings.num_threads", "--threads"},
                                              {"ipm::Settings.equilibrate_passes", "--equilibrate"},
                                              {"ipm::Settings.tol_gap_abs", "--tol"},
                                              {"ipm::Settings.tol_gap_rel", "--tol"},
                                              {"ipm::Settings.tol_feas", "--tol"},
                                              {"ipm::Settings.tol_infeas_abs", "--tol"},
                                              {"ipm::Settings.tol_infeas_rel", "--tol"}});
    return false;
  }
  return true;
}

nlohmann::json to_json(const std::string& path,
                       const ipm::Problem& p,
                       const ipm::CbfInfo& info,
                       const ipm::Result& r,
                       const ipm::Settings& s) {
  const double off = p.objective_offset;
  nlohmann::json j;
  j["file"] = path;
  j["status"] = ipm::to_string(r.status);
  j["objsense"] = info.maximize ? "MAX" : "MIN";
  // pcost/dcost: the minimization form incl. the constant; objective: the file's sense.
  j["pcost"] = r.pcost + off;
  j["dcost"] = r.dcost + off;
  j["objective"] = info.maximize ? -(r.pcost + off) : r.pcost + off;
  j["objective_offset"] = off;
  j["iterations"] = r.iterations;
  j["seconds"] = r.timings.total_s;
  j["residuals"] = {{"pres", r.pres}, {"dres", r.dres}, {"gap", r.gap}};
  j["size"] = {{"n", p.num_variables()},
               {"m", p.G.rows()},
               {"p", p.A.rows()},
               {"nonneg", p.cones.nonneg},
               {"soc", p.cones.soc.size()},
               {"nnz_G", p.G.nonZeros()},
               {"nnz_A", p.A.nonZeros()},
               {"rotated_cones_mapped", info.num_rotated},
               {"nnz_P", p.P.nonZeros()},
               {"quadratic_epigraphs_read_as_P", info.epigraph_variables.size()}};
  const ipm::Timings& t = r.timings;
  j["timings"] = {{"setup_s", t.setup_s},
                  {"analyze_s", t.analyze_s},
                  {"assembly_s", t.assembly_s},
                  {"factor_s", t.factor_s},
                  {"solve_s", t.solve_s},
                  {"cones_s", t.cones_s},
                  {"total_s", t.total_s},
                  {"factorizations", t.factorizations},
                  {"sparse_solves", t.sparse_solves}};
  j["kkt_method"] = ipm::to_string(r.kkt_method);
  j["factor_nonzeros"] = r.factor_nonzeros;
  j["dense_columns"] = r.num_dense_columns;
  j["message"] = r.message;
  j["settings"] = {{"tol_gap_abs", s.tol_gap_abs}, {"tol_gap_rel", s.tol_gap_rel},
                   {"tol_feas", s.tol_feas},       {"max_iter", s.max_iter},
                   {"num_threads", s.num_threads}, {"equilibrate_passes", s.equilibrate_passes}};
  nlohmann::json log = nlohmann::json::array();
  for (const ipm::IterationInfo& it : r.history) {
    log.push_back({{"iter", it.iter},
                   {"pcost", it.pcost + off},
                   {"dcost", it.dcost + off},
                   {"gap", it.gap},
                   {"pres", it.pres},
                   {"dres", it.dres},
                   {"mu", it.mu},
                   {"sigma", it.sigma},
                   {"alpha", it.alpha},
                   {"refine_steps", it.refine_steps},
                   {"factor_retries", it.factor_retries}});
  }
  j["log"] = std::move(log);
  return j;
}

void print_text(const std::string& path,
                const ipm::Problem& p,
                const ipm::CbfInfo& info,
                const ipm::Result& r) {
  const double off = p.objective_offset;
  std::printf("file        %s\n", path.c_str());
  std::printf("size        n = %d, m = %lld (%d orthant rows, %zu SOCs), p = %lld\n",
              p.num_variables(), static_cast<long long>(p.G.rows()), p.cones.nonneg,
              p.cones.soc.size(), static_cast<long long>(p.A.rows()));
  if (!info.epigraph_variables.empty()) {
    std::printf("quadratic   %zu epigraph cone(s) read as P (%lld nonzeros)\n",
                info.epigraph_variables.size(), static_cast<long long>(p.P.nonZeros()));
  }
  std::printf("status      %s\n", ipm::to_string(r.status));
  std::printf("objective   %.10g (%s)\n", info.maximize ? -(r.pcost + off) : r.pcost + off,
              info.maximize ? "MAX" : "MIN");
  std::printf("pcost/dcost %.10g / %.10g\n", r.pcost + off, r.dcost + off);
  std::printf("residuals   pres %.2e, dres %.2e, gap %.2e\n", r.pres, r.dres, r.gap);
  std::printf("iterations  %d\n", r.iterations);
  std::printf("time        %.3f s (analyze %.3f, factor %.3f, solve %.3f)\n", r.timings.total_s,
              r.timings.analyze_s, r.timings.factor_s, r.timings.solve_s);
  if (!r.message.empty()) std::printf("message     %s\n", r.message.c_str());
}

int run_socp(const std::vector<std::string>& argv) {
  const ArgSpec spec{{"--json", "--verbose", "--help", "-h"},
                     {"--tol", "--max-iter", "--threads", "--kkt", "--equilibrate"},
                     {}};
  Args args;
  std::string error;
  if (!parse_args(argv, spec, &args, &error)) return usage_error(error);
  if (args.has("--help") || args.has("-h")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (args.positional.size() != 1) return usage_error("expected exactly one FILE.cbf");
  ipm::Settings settings;
  if (!make_settings(args, &settings, &error)) return usage_error(error);
  if (args.has("--verbose") && args.has("--json")) {
    std::fprintf(stderr, "bdflat socp: --verbose ignored with --json (the JSON has the log)\n");
  }
  const std::string& path = args.positional[0];
  ipm::CbfInfo info;
  auto problem = ipm::read_cbf(path, &info);
  if (!problem) {
    std::fprintf(stderr, "bdflat socp: %s\n", problem.error().message.c_str());
    return 2;
  }
  const InterruptScope signals;  // Ctrl-C / SIGTERM: the best iterate so far, exit 128 + signal
  settings.should_stop = [] { return interrupted(); };
  ipm::Solver solver(settings);
  auto result = solver.solve(*problem);
  if (!result) {
    std::fprintf(stderr, "bdflat socp: %s: solver setup failed: %s\n", path.c_str(),
                 result.error().message.c_str());
    return 1;
  }
  if (args.has("--json")) {
    std::printf("%s\n", to_json(path, *problem, info, *result, settings).dump(2).c_str());
  } else {
    print_text(path, *problem, info, *result);
  }
  const bool solved =
      result->status == ipm::Status::kSolved || result->status == ipm::Status::kAlmostSolved;
  if (!solved && interrupted()) return interrupt_exit_code();
  return solved ? 0 : 1;
}

const RegisterCommand kRegister("socp", {"solve a conic program in CBF format", run_socp});

}  // namespace
}  // namespace bdflat::cli
