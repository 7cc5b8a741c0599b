// bdflat_param_api MESH CONES|- OUT.obj [--max-sigma X] [--threads N] [--time-limit S]
// [--max-iter N]: `bdflat param` through the public C++ API (bdflat::parametrize), timed, to
// compare a library caller with the CLI on the same input (issue 14: no environment variable
// needed for the CLI's speed). Prints the outcome and the wall time of parametrize().
#include <bdflat/bdflat.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: bdflat_param_api MESH CONES|- OUT.obj [--max-sigma X] [--threads N] "
                 "[--time-limit S] [--max-iter N]\n");
    return 2;
  }
  bdflat::Options opt;
  for (int i = 4; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const char* value = argv[i + 1];
    if (flag == "--max-sigma") {
      opt.max_sigma = std::strtod(value, nullptr);
    } else if (flag == "--threads") {
      opt.threads = std::atoi(value);
    } else if (flag == "--time-limit") {
      opt.time_limit_s = std::strtod(value, nullptr);
    } else if (flag == "--max-iter") {
      opt.max_iterations = std::atoi(value);
    } else {
      std::fprintf(stderr, "bdflat_param_api: unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  auto m = bdflat::read_mesh(argv[1]);
  if (!m) return std::fprintf(stderr, "%s\n", m.error().message.c_str()), 1;
  Eigen::VectorXd theta;  // CONES "-": none (interior flat, boundary free)
  if (std::string(argv[2]) != "-") {
    auto read = bdflat::read_cones(argv[2], m->V, m->F);
    if (!read) return std::fprintf(stderr, "%s\n", read.error().message.c_str()), 1;
    theta = *read;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const bdflat::Result r = bdflat::parametrize(m->V, m->F, theta, opt);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("param: %s (%s), max sqrt(tau) %.6g, %d flips, %d SCP / %d IPM iterations, %.3f s\n",
              bdflat::to_string(r.status), r.message.c_str(), r.distortion.sqrt_tau.max, r.flips,
              r.scp_iterations, r.ipm_iterations, s);
  if (r.uv.rows() == 0) return 1;
  auto st = bdflat::write_uv_obj(argv[3], m->V, m->F, r.uv, r.fuv);
  if (!st) return std::fprintf(stderr, "%s\n", st.error().message.c_str()), 1;
  return r.status == bdflat::Outcome::kFlat ? 0 : 1;
}
