// libFuzzer target for the mesh readers: the first byte picks OBJ / OFF / PLY (and whether
// polygons are fan-triangulated), the rest is the file. Whatever parses is validated by
// build_topology, as load_mesh does. The contract under test: any byte string gives a
// mesh or an error, never a crash, a hang, an out-of-bounds access or undefined behaviour.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "io/read_mesh.h"
#include "mesh/topology.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t selector = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  bdflat::io::ReadOptions options;
  options.triangulate_polygons = (selector & 4) != 0;
  bdflat::Expected<bdflat::mesh::Mesh> m = [&] {
    switch (selector % 3) {
      case 0:
        return bdflat::io::parse_obj(text, "fuzz.obj", options);
      case 1:
        return bdflat::io::parse_off(text, "fuzz.off", options);
      default:
        return bdflat::io::parse_ply(text, "fuzz.ply", options);
    }
  }();
  if (m) {
    std::vector<std::string> warnings;
    (void)bdflat::mesh::build_topology(*m, options.topology, &warnings);
  }
  return 0;
}
