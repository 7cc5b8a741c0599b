// `bdflat <subcommand> ...`: dispatch to the registered subcommands. The only
// catch site for exceptions (std::bad_alloc, I/O) in the project.
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "allocator.h"
#include "command.h"
#include "kernels/blas_buffers.h"
#include "kernels/memory_info.h"

namespace bdflat::cli {
std::map<std::string, Command>& command_registry() {
  static std::map<std::string, Command> registry;
  return registry;
}
}  // namespace bdflat::cli

namespace {

#ifndef BDFLAT_VERSION
#define BDFLAT_VERSION "unknown"
#endif

// The command list; stdout for --help (so `bdflat --help | less` works), stderr on errors.
void print_usage(std::FILE* to) {
  std::fprintf(to,
               "usage: bdflat <command> [options]      bdflat <command> --help: its options\n"
               "Bounded-distortion parametrization of triangle meshes with prescribed cones\n"
               "[CLW16]. Commands:\n");
  for (const auto& [name, cmd] : bdflat::cli::command_registry()) {
    std::fprintf(to, "  %-8s %s\n", name.c_str(), cmd.summary.c_str());
  }
  std::fprintf(to, "  %-8s %s\n", "help",
               "help COMMAND: the options of COMMAND (as COMMAND --help)");
  std::fprintf(to, "  --version  the bdflat version (bdflat info --version: also the BLAS)\n");
}

// `bdflat help help`: help is not a registered command, so it has its own usage here.
constexpr const char* kHelpUsage =
    "usage: bdflat help [COMMAND]\n"
    "  Without COMMAND: the list of commands (= bdflat --help). With COMMAND: its options\n"
    "  (= bdflat COMMAND --help).\n";

}  // namespace

int main(int argc, char** argv) {
  bdflat::cli::keep_freed_heap();  // before the first large allocation (allocator.h)
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  std::string name = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  if (name == "help" && argc >= 3) {  // `bdflat help param` = `bdflat param --help`
    name = argv[2];
    if (name == "help" || name == "--help" || name == "-h") {
      std::fputs(kHelpUsage, stdout);
      return 0;
    }
    args = {"--help"};
  } else if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return 0;
  }
  if (name == "--version" || name == "version") {
    std::printf("bdflat %s\n", BDFLAT_VERSION);
    return 0;
  }
  auto& registry = bdflat::cli::command_registry();
  auto it = registry.find(name);
  if (it == registry.end()) {
    std::fprintf(stderr, "bdflat: unknown command '%s' (see 'bdflat --help')\n", name.c_str());
    return 2;
  }
  try {
    bdflat::kernels::reserve_blas_buffers();  // while memory is free (kernels/blas_buffers.h)
    return it->second.run(args);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "bdflat %s: %s\n", name.c_str(),
                 bdflat::kernels::out_of_memory_message().c_str());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bdflat %s: %s\n", name.c_str(), e.what());
    return 3;
  }
}
