#include "kernels/blas_info.h"

#include <dlfcn.h>
#include <link.h>

#include <climits>
#include <cstdlib>
#include <string_view>

extern "C" {
// Declared weak so that the symbol resolves only if some loaded library has it.
void dgemm_(const char*, const char*, const int*, const int*, const int*, const double*,
            const double*, const int*, const double*, const int*, const double*, double*,
            const int*);
}

namespace bdflat::kernels {
namespace {

int find_blas(dl_phdr_info* info, size_t /*size*/, void* data) {
  auto* out = static_cast<std::string*>(data);
  const std::string_view name = info->dlpi_name ? info->dlpi_name : "";
  if (name.find("libblas") != std::string_view::npos ||
      name.find("libopenblas") != std::string_view::npos) {
    char resolved[PATH_MAX];
    if (realpath(info->dlpi_name, resolved) != nullptr) {
      *out = resolved;
    } else {
      *out = std::string(name);
    }
    return 1;
  }
  return 0;
}

}  // namespace

BlasInfo loaded_blas() {
  BlasInfo info;
  // Touch dgemm so the BLAS dependency of CHOLMOD is certainly loaded.
  (void)&dgemm_;
  dl_iterate_phdr(find_blas, &info.library_path);
  using ConfigFn = char* (*)();
  auto config = reinterpret_cast<ConfigFn>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
  if (config != nullptr) {
    info.vendor = "OpenBLAS";
    info.config = config();
  } else if (info.library_path.find("/blas/") != std::string::npos) {
    info.vendor = "reference";
  } else {
    info.vendor = info.library_path.empty() ? "unknown" : "unknown";
  }
  return info;
}

}  // namespace bdflat::kernels
