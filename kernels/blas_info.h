// Which BLAS the process actually loaded (CHOLMOD calls the generic libblas.so.3,
// which Debian's alternatives may point at OpenBLAS or the slow reference BLAS).
#pragma once

#include <string>

namespace bdflat::kernels {

struct BlasInfo {
  std::string library_path;  // resolved path of the loaded libblas (or "" if not found)
  std::string vendor;        // "OpenBLAS", "reference", or "unknown"
  std::string config;        // openblas_get_config() when OpenBLAS, else ""
};

BlasInfo loaded_blas();

}  // namespace bdflat::kernels
