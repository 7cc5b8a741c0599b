// Child processes of a batch: log capture, exit codes, signals by name, peak memory, and
// the table of param options checked against `bdflat param --help-all`.
#include "batch_process.h"

#include <doctest/doctest.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "batch_param_options.h"

namespace bdflat::cli {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("bdflat_batch_proc_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return (d / name).string();
}

TEST_CASE("batch.process.exit_log_signal_memory") {
  const std::string log = scratch("a.log");
  auto pid = spawn_child({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, log);
  REQUIRE(pid);
  auto e = reap_child(*pid, true);
  REQUIRE(e);
  CHECK(e->exited);
  CHECK(e->exit_code == 3);
  CHECK(slurp(log) == "out\nerr\n");
  CHECK(e->peak_rss_mb > 0);

  auto seg = spawn_child({"/bin/sh", "-c", "kill -SEGV $$"}, scratch("b.log"));
  REQUIRE(seg);
  auto s = reap_child(*seg, true);
  REQUIRE(s);
  CHECK_FALSE(s->exited);
  CHECK(s->term_signal == SIGSEGV);
  CHECK(signal_name(SIGSEGV).rfind("SIGSEGV", 0) == 0);

  // A running child: not reaped without blocking; SIGTERM to its group ends it.
  auto slow = spawn_child({"/bin/sleep", "30"}, scratch("c.log"));
  REQUIRE(slow);
  CHECK_FALSE(reap_child(*slow, false).has_value());
  signal_child(*slow, SIGTERM);
  auto t = reap_child(*slow, true);
  REQUIRE(t);
  CHECK(t->term_signal == SIGTERM);

  // A missing executable: the child reports it and exits 127.
  auto missing = spawn_child({"/no/such/exe"}, scratch("d.log"));
  REQUIRE(missing);
  auto m = reap_child(*missing, true);
  REQUIRE(m);
  CHECK(m->exit_code == 127);
  CHECK(slurp(scratch("d.log")).find("exec failed") != std::string::npos);

  // run_to_file: output captured; a child over its timeout is killed (nullopt).
  auto ok = run_to_file({"/bin/echo", "{}"}, scratch("e.json"), 10);
  REQUIRE(ok);
  CHECK(slurp(scratch("e.json")) == "{}\n");
  CHECK_FALSE(run_to_file({"/bin/sleep", "30"}, scratch("f.json"), 0.2).has_value());
  fs::remove_all(fs::path(scratch("x")).parent_path());
}

TEST_CASE("batch.param_options.cover_param_help") {
  // Every option `bdflat param --help-all` lists is forwarded, per-model or set by the batch.
  const std::string out = scratch("param_help.txt");
  auto e = run_to_file({BDFLAT_EXE, "param", "--help-all"}, out, 30);
  REQUIRE(e);
  const std::string help = slurp(out);
  REQUIRE(help.find("usage: bdflat param") != std::string::npos);
  std::set<std::string> known;
  for (const ParamOption& o : forwarded_param_options()) known.insert(o.name);
  for (const ParamOption& o : per_model_param_options()) known.insert(o.name);
  for (const std::string& o : batch_controlled_param_options()) known.insert(o);
  const std::regex opt(R"((^|[\s(,])(--[a-z][a-z0-9-]*|-o)\b)");
  int found = 0;
  for (auto it = std::sregex_iterator(help.begin(), help.end(), opt); it != std::sregex_iterator();
       ++it) {
    const std::string name = (*it)[2].str();
    ++found;
    CHECK_MESSAGE(known.count(name) == 1, "param option " << name << " unknown to bdflat batch");
  }
  CHECK(found > 20);
}

}  // namespace
}  // namespace bdflat::cli
