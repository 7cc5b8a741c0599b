// Minimal argument parser shared by the subcommands: positionals, `--key value`,
// `--key=value`, boolean `--flag`, `-o value`. Unknown options are an error
// that names the option (parse_args reports, the subcommand exits 2 through usage_error).
// Renamed options stay accepted under their old names (ArgSpec::aliases).
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace bdflat::cli {

struct ArgSpec {
  std::set<std::string> flags;    // options without a value, e.g. "--json"
  std::set<std::string> options;  // options with a value, e.g. "--cones", "-o"
  // Old name -> current name of a renamed flag or option: scripts that use the old name
  // keep working, Args only ever holds the current name.
  std::map<std::string, std::string> aliases = {};
};

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;  // option -> value (last one wins)
  std::set<std::string> flags;                // flags present

  [[nodiscard]] bool has(const std::string& name) const {
    return flags.count(name) != 0 || values.count(name) != 0;
  }
  [[nodiscard]] std::optional<std::string> get(const std::string& name) const;
  // Parses a number option; on a malformed value returns nullopt and sets *error.
  [[nodiscard]] std::optional<double> get_double(const std::string& name, std::string* error) const;
  [[nodiscard]] std::optional<long> get_int(const std::string& name, std::string* error) const;
};

// Returns false and fills *error on an unknown option or a missing value.
bool parse_args(const std::vector<std::string>& argv,
                const ArgSpec& spec,
                Args* out,
                std::string* error);

}  // namespace bdflat::cli
