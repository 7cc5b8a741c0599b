// libFuzzer target for the readers of the files that accompany a mesh: cone files (both
// layouts, with the CLI's option bits), per-face bound files and metric files, all against
// one fixed valid mesh (the 5x5 grid disk: boundary, interior and corner vertices). The first
// byte picks the reader and its options; the rest is the file. Contract: a value or an error,
// never a crash or undefined behaviour.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "io/cones.h"
#include "io/metric_file.h"
#include "mesh/topology.h"
#include "pipeline/face_bounds_file.h"

namespace {

const bdflat::mesh::Topology& grid_disk() {
  static const bdflat::mesh::Topology topo = [] {
    bdflat::mesh::Mesh m;
    const int n = 5;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) m.positions.push_back({0.25 * i, 0.25 * j, 0.0});
    }
    for (int j = 0; j + 1 < n; ++j) {
      for (int i = 0; i + 1 < n; ++i) {
        const int a = j * n + i;
        m.faces.push_back({a, a + 1, a + n + 1});
        m.faces.push_back({a, a + n + 1, a + n});
      }
    }
    return *bdflat::mesh::build_topology(m);
  }();
  return topo;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t selector = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  const bdflat::mesh::Topology& topo = grid_disk();
  switch (selector % 3) {
    case 0: {
      bdflat::io::ConeReadOptions opt;
      opt.format = static_cast<bdflat::io::ConeFormat>((selector >> 2) % 3);
      opt.one_based = (selector & 16) != 0;
      opt.values_are_curvature = (selector & 32) != 0;
      opt.renormalize = (selector & 64) != 0;
      (void)bdflat::io::parse_cones(text, "fuzz_cones", topo, opt);
      break;
    }
    case 1:
      (void)bdflat::pipeline::parse_face_bounds(text, "fuzz_bounds", topo.num_faces);
      break;
    default:
      (void)bdflat::io::parse_metric(text, "fuzz_metric", topo);
      break;
  }
  return 0;
}
