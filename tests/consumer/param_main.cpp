// Consumer of bdflat::bdflat: parametrize MESH with CONES, write OUT.obj (checked by
// verify_uv.py in run.sh). Exit 0 iff the result is flat without flips.
#include <bdflat/bdflat.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: consumer_param MESH CONES OUT.obj\n");
    return 2;
  }
  auto m = bdflat::read_mesh(argv[1]);
  if (!m) return std::fprintf(stderr, "%s\n", m.error().message.c_str()), 1;
  auto theta = bdflat::read_cones(argv[2], m->V, m->F);
  if (!theta) return std::fprintf(stderr, "%s\n", theta.error().message.c_str()), 1;
  const bdflat::Result r = bdflat::parametrize(m->V, m->F, *theta);
  std::printf("param: %s (%s), max sqrt(tau) %.6g, %d flips\n", bdflat::to_string(r.status),
              r.message.c_str(), r.distortion.sqrt_tau.max, r.flips);
  if (r.status != bdflat::Outcome::kFlat || r.flips != 0) return 1;
  auto st = bdflat::write_uv_obj(argv[3], m->V, m->F, r.uv, r.fuv);
  if (!st) return std::fprintf(stderr, "%s\n", st.error().message.c_str()), 1;
  return 0;
}
