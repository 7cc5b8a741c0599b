// The bumpy disk of the SCP tests (tests/variants/test_meshes.h, bump 0.35) with its builder
// input for a variant: uniform bounds as given, the V2-V5 weights of §5 at their defaults.
#pragma once

#include "variants/test_meshes.h"

namespace bdflat::testing {

struct ScpDisk : BumpyDisk {
  ScpDisk() : BumpyDisk(0.35) {}
  variants::BuilderInput input(variants::Variant v, variants::FaceBounds user = {}) const {
    return builder_input(topo, e0, v, user, {1.0, 0.0, 0.0});
  }
};

}  // namespace bdflat::testing
