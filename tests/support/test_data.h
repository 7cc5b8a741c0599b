// What many test files share: the bundled data folder and a substring check. Defined once here
// because the test files of one folder are compiled together (CMake unity build), so their
// file-scope names must not collide.
#pragma once

#include <string>

namespace bdflat::test {

inline const std::string kData = BDFLAT_TEST_DATA_DIR;  // tests/data

inline bool contains(const std::string& s, const std::string& sub) {
  return s.find(sub) != std::string::npos;
}

}  // namespace bdflat::test
