#include "kernels/blas_info.h"

#include <dlfcn.h>
#include <link.h>

#include <climits>
#include <cstdlib>
#include <string_view>

namespace bdflat::kernels {
namespace {

int find_blas(dl_phdr_info* info, size_t /*size*/, void* data) {
  auto* out = static_cast<std::string*>(data);
  const std::string_view name = info->dlpi_name != nullptr ? info->dlpi_name : "";
  if (name.find("libblas") != std::string_view::npos ||
      name.find("libopenblas") != std::string_view::npos) {
    char resolved[PATH_MAX];
    *out =
        realpath(info->dlpi_name, resolved) != nullptr ? std::string(resolved) : std::string(name);
    return 1;
  }
  return 0;
}

using SetThreadsFn = void (*)(int);
using GetThreadsFn = int (*)();

// OpenBLAS's thread-count functions if the loaded BLAS has them (resolved once).
struct OpenBlasThreads {
  SetThreadsFn set = nullptr;
  GetThreadsFn get = nullptr;
  OpenBlasThreads() {
    set = reinterpret_cast<SetThreadsFn>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    get = reinterpret_cast<GetThreadsFn>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    if (set == nullptr || get == nullptr) {  // both or neither
      set = nullptr;
      get = nullptr;
    }
  }
};

const OpenBlasThreads& openblas_threads() {
  static const OpenBlasThreads kSymbols;
  return kSymbols;
}

}  // namespace

int blas_threads() {
  const OpenBlasThreads& f = openblas_threads();
  return f.get != nullptr ? f.get() : 0;
}

ScopedBlasThreads::ScopedBlasThreads(int threads) {
  const OpenBlasThreads& f = openblas_threads();
  if (f.set == nullptr || threads <= 0) return;
  previous_ = f.get();
  if (previous_ != threads) f.set(threads);
}

ScopedBlasThreads::~ScopedBlasThreads() {
  const OpenBlasThreads& f = openblas_threads();
  if (f.set != nullptr && previous_ > 0 && f.get() != previous_) f.set(previous_);
}

BlasInfo loaded_blas() {
  BlasInfo info;
  // CHOLMOD resolves BLAS through the generic soname libblas.so.3 (Debian's
  // alternatives pick the implementation). Use the copy already mapped into the
  // process if there is one, else map that same soname so we report exactly the
  // library CHOLMOD will get.
  void* handle = dlopen("libblas.so.3", RTLD_LAZY | RTLD_NOLOAD);
  if (handle == nullptr) handle = dlopen("libblas.so.3", RTLD_LAZY | RTLD_LOCAL);
  dl_iterate_phdr(find_blas, &info.library_path);
  using ConfigFn = char* (*)();
  ConfigFn config = nullptr;
  if (handle != nullptr) {
    config = reinterpret_cast<ConfigFn>(dlsym(handle, "openblas_get_config"));
  }
  if (config == nullptr) {
    config = reinterpret_cast<ConfigFn>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
  }
  if (config != nullptr) {
    info.vendor = "OpenBLAS";
    info.config = config();
  } else if (info.library_path.find("/blas/") != std::string::npos) {
    info.vendor = "reference";
  } else {
    info.vendor = "unknown";
  }
  return info;
}

}  // namespace bdflat::kernels
