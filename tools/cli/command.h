// Subcommand registry of the `bdflat` executable. Each subcommand lives in its
// own cmd_<name>.cpp and registers itself with a static RegisterCommand object,
// so main.cpp never changes when a subcommand is added.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace bdflat::cli {

struct Command {
  std::string summary;  // one line for `bdflat --help`
  // Receives the arguments after the subcommand name; returns the exit code.
  std::function<int(const std::vector<std::string>& args)> run;
};

std::map<std::string, Command>& command_registry();

struct RegisterCommand {
  RegisterCommand(const std::string& name, Command command) {
    command_registry()[name] = std::move(command);
  }
};

}  // namespace bdflat::cli
