// libFuzzer target for the CBF reader (ipm/cbf.h): any byte string gives a problem that
// passes Problem::validate() (else the target traps) or an error, never a crash or undefined
// behaviour. A parsed problem is also written back out and re-read (the writer's round-trip
// invariant must not crash on whatever the reader accepted).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "ipm/cbf.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto p = bdflat::ipm::parse_cbf(text, "fuzz.cbf");
  if (!p) return 0;
  if (!p->validate()) __builtin_trap();  // the reader promises a valid problem
  auto text2 = bdflat::ipm::format_cbf(*p);
  if (text2) (void)bdflat::ipm::parse_cbf(*text2, "fuzz_roundtrip.cbf");
  return 0;
}
