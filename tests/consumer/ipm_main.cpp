// Consumer of bdflat::ipm alone: min x0 + x1 s.t. (1, x0 - 1, x1 - 1) ∈ Q³, i.e. the point
// of the unit disk around (1, 1) with the least coordinate sum: 2 - √2. Exit 0 iff solved there.
#include <bdflat/ipm.h>

#include <cmath>
#include <cstdio>

int main() {
  bdflat::ipm::Problem p;
  p.q = Eigen::Vector2d(1.0, 1.0);
  p.P = bdflat::ipm::SparseMatrix(2, 2);
  p.A = bdflat::ipm::SparseMatrix(0, 2);
  p.b = Eigen::VectorXd(0);
  // s = h - G x = (1, x0 - 1, x1 - 1): G = [0 0; -1 0; 0 -1], h = (1, -1, -1).
  p.G = bdflat::ipm::SparseMatrix(3, 2);
  p.G.insert(1, 0) = -1.0;
  p.G.insert(2, 1) = -1.0;
  p.G.makeCompressed();
  p.h = Eigen::Vector3d(1.0, -1.0, -1.0);
  p.cones.soc = {3};
  auto r = bdflat::ipm::solve(p);
  if (!r) {
    std::fprintf(stderr, "error: %s\n", r.error().message.c_str());
    return 1;
  }
  const double want = 2.0 - std::sqrt(2.0);
  std::printf("ipm: %s, pcost %.10f (want %.10f), %d iterations\n",
              bdflat::ipm::to_string(r->status), r->pcost, want, r->iterations);
  return r->status == bdflat::ipm::Status::kSolved && std::abs(r->pcost - want) < 1e-7 ? 0 : 1;
}
