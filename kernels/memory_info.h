// Memory readings of this process, for reports and benchmarks (Linux: /proc/self/status and
// getrlimit). Each returns -1 where the reading is not available.
#pragma once

#include <cstdint>
#include <string>

namespace bdflat::kernels {

// VmHWM: the peak resident set size of the process so far, in bytes.
[[nodiscard]] int64_t peak_resident_bytes();

// VmPeak: the peak virtual size (what an address-space limit caps), in bytes.
[[nodiscard]] int64_t peak_virtual_bytes();

// VmRSS: the resident set size now, in bytes.
[[nodiscard]] int64_t resident_bytes();

// The soft address-space limit (RLIMIT_AS, `ulimit -v`, `prlimit --as`) in bytes; -1 when
// unlimited.
[[nodiscard]] int64_t address_space_limit_bytes();

// "out of memory (peak resident 812 MiB, address-space limit 1024 MiB)": the message of every
// std::bad_alloc catch site (the API, the CLI commands).
[[nodiscard]] std::string out_of_memory_message();

}  // namespace bdflat::kernels
