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

// OpenBLAS's own thread count, or 0 when the loaded BLAS is not OpenBLAS.
int blas_threads();

// Sets OpenBLAS's own thread count for the lifetime of the object and restores it after
// (no effect with another BLAS). Our parallel kernels call BLAS from several threads:
// OpenBLAS's threads would then compete with ours (measured: spinning in sched_yield).
class ScopedBlasThreads {
 public:
  explicit ScopedBlasThreads(int threads);
  ~ScopedBlasThreads();
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

 private:
  int previous_ = 0;  // 0: nothing to restore
};

}  // namespace bdflat::kernels
