// Which `bdflat param` options a batch passes on, and how: options that define every
// model's result (given on the batch command line, part of the settings hash), options
// naming a per-model file (only on a list file's line, relative to the list file), and the
// ones the batch sets itself (outputs, cones, threads, time limit, variant, --quiet).
#pragma once

#include <string>
#include <vector>

namespace bdflat::cli {

struct ParamOption {
  std::string name;
  bool takes_value;
};

// Allowed on the batch command line and on list lines; forwarded verbatim.
const std::vector<ParamOption>& forwarded_param_options();
// Allowed only on list lines (the value is a path, made absolute against the list file).
const std::vector<ParamOption>& per_model_param_options();
// Set by the batch; rejected on list lines and not forwarded.
const std::vector<std::string>& batch_controlled_param_options();

// The option named `name` among forwarded (and, with per_model, per-model) options.
const ParamOption* find_param_option(const std::string& name, bool per_model);

}  // namespace bdflat::cli
