#include "args.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

namespace bdflat::cli {

std::optional<std::string> Args::get(const std::string& name) const {
  auto it = values.find(name);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

std::optional<double> Args::get_double(const std::string& name, std::string* error) const {
  auto v = get(name);
  if (!v) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v->c_str(), &end);
  const bool range = errno == ERANGE;
  if (v->empty() || *end != '\0' || (!range && !std::isfinite(x))) {
    *error = "option " + name + ": '" + *v + "' is not a finite number";
    return std::nullopt;
  }
  // ERANGE with a nonzero finite x is a subnormal: the nearest double, kept (as "0x1p-1074",
  // which strtod reads without ERANGE). Beyond the doubles there is no value to keep.
  if (range && std::isinf(x)) {
    *error = "option " + name + ": '" + *v + "' is out of range (beyond the largest double, " +
             "1.8e308)";
    return std::nullopt;
  }
  if (range && x == 0) {
    *error = "option " + name + ": '" + *v + "' is out of range (not 0, but nearer to 0 than " +
             "the smallest positive double, 4.9e-324)";
    return std::nullopt;
  }
  return x;
}

std::optional<long> Args::get_int(const std::string& name, std::string* error) const {
  auto v = get(name);
  if (!v) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || (errno != 0 && errno != ERANGE)) {
    *error = "option " + name + ": '" + *v + "' is not an integer";
    return std::nullopt;
  }
  // Every integer option is an int32 setting: a larger value must not wrap around.
  if (errno == ERANGE || x > std::numeric_limits<int32_t>::max() ||
      x < std::numeric_limits<int32_t>::min()) {
    *error = "option " + name + ": '" + *v + "' is out of range [" +
             std::to_string(std::numeric_limits<int32_t>::min()) + ", " +
             std::to_string(std::numeric_limits<int32_t>::max()) + "]";
    return std::nullopt;
  }
  return x;
}

bool parse_args(const std::vector<std::string>& argv,
                const ArgSpec& spec,
                Args* out,
                std::string* error) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() < 2 || a[0] != '-' || a == "--") {
      out->positional.push_back(a);
      continue;
    }
    std::string key = a;
    std::optional<std::string> inline_value;
    if (auto eq = a.find('='); eq != std::string::npos && a.rfind("--", 0) == 0) {
      key = a.substr(0, eq);
      inline_value = a.substr(eq + 1);
    }
    if (auto alias = spec.aliases.find(key); alias != spec.aliases.end()) key = alias->second;
    if (spec.flags.count(key) != 0) {
      if (inline_value) {
        *error = "option " + key + " takes no value";
        return false;
      }
      out->flags.insert(key);
    } else if (spec.options.count(key) != 0) {
      if (inline_value) {
        out->values[key] = *inline_value;
      } else if (i + 1 < argv.size()) {
        out->values[key] = argv[++i];
      } else {
        *error = "option " + key + " needs a value";
        return false;
      }
    } else {
      *error = "unknown option " + key;
      return false;
    }
  }
  return true;
}

}  // namespace bdflat::cli
