// /proc/self/status and getrlimit readings; see memory_info.h.
#include "kernels/memory_info.h"

#include <sys/resource.h>

#include <cstdio>
#include <cstring>

namespace bdflat::kernels {
namespace {

// The value of a "Key:   123 kB" line of /proc/self/status, in bytes.
int64_t status_kib_field(const char* key) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return -1;
  char line[256];
  int64_t bytes = -1;
  const size_t len = std::strlen(key);
  while (std::fgets(line, sizeof line, f) != nullptr) {
    long long kib = 0;
    if (std::strncmp(line, key, len) == 0 && line[len] == ':' &&
        std::sscanf(line + len + 1, "%lld", &kib) == 1) {
      bytes = static_cast<int64_t>(kib) * 1024;
      break;
    }
  }
  std::fclose(f);
  return bytes;
}

}  // namespace

int64_t peak_resident_bytes() { return status_kib_field("VmHWM"); }

int64_t peak_virtual_bytes() { return status_kib_field("VmPeak"); }

int64_t resident_bytes() { return status_kib_field("VmRSS"); }

std::string out_of_memory_message() {
  const int64_t peak = peak_resident_bytes(), limit = address_space_limit_bytes();
  std::string m = "out of memory";
  if (peak >= 0) m += " (peak resident " + std::to_string(peak >> 20) + " MiB";
  if (limit >= 0)
    m += std::string(peak >= 0 ? ", " : " (") + "address-space limit " +
         std::to_string(limit >> 20) + " MiB";
  if (peak >= 0 || limit >= 0) m += ")";
  return m;
}

int64_t address_space_limit_bytes() {
  rlimit r{};
  if (getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return -1;
  return static_cast<int64_t>(r.rlim_cur);
}

}  // namespace bdflat::kernels
