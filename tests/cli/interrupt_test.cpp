// SIGINT / SIGTERM during `bdflat param` (tools/cli/interrupt.h), end to end on the real
// executable: a run on helmet (its 11π cone keeps the SCP busy for many steps) is signalled
// once its first SCP row is printed. One signal: it stops at the next safe point, writes the
// metric reached as OUT.not_flat.obj (and --save-metric), a report with status not_flat and
// stop_reason interrupted, and exits 128 + signal. Two signals: it exits at once with 128 +
// signal and leaves no temporary file behind.
#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.h"

namespace bdflat::cli_test {
namespace {

namespace fs = std::filesystem;

struct Child {
  pid_t pid = -1;
  std::string err_path;
};

Child start_helmet(const std::string& out, const std::string& extra_report) {
  const std::string mesh = kShared + "/penner-closed-myles/helmet.obj";
  const std::string cones = kShared + "/penner-closed-myles/helmet_Th_hat";
  Child c;
  c.err_path = out + ".stderr";
  c.pid = ::fork();
  REQUIRE(c.pid >= 0);
  if (c.pid == 0) {
    const std::string redirect = c.err_path;
    if (std::freopen(redirect.c_str(), "w", stderr) == nullptr) _exit(99);
    std::vector<std::string> args = {kExe,
                                     "param",
                                     mesh,
                                     "--cones",
                                     cones,
                                     "-o",
                                     out,
                                     "--threads",
                                     "1",
                                     "--time-limit",
                                     "600",
                                     "--report",
                                     extra_report,
                                     "--save-metric",
                                     out + ".metric"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(kExe.c_str(), argv.data());
    _exit(98);
  }
  return c;
}

// Waits until the child printed its first SCP row (or ended); false on a 120 s timeout.
bool wait_for_first_row(const Child& c) {
  for (int i = 0; i < 1200; ++i) {
    const std::string err = slurp(c.err_path);
    if (err.find("\nscp ") != std::string::npos) return true;  // a progress row
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

int wait_exit(pid_t pid, int seconds) {
  for (int i = 0; i < seconds * 10; ++i) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  return -1;
}

TEST_CASE("cli.interrupt.one_signal_keeps_the_work") {
  if (!fs::exists(kShared + "/penner-closed-myles/helmet.obj")) return;
  for (const int sig : {SIGINT, SIGTERM}) {
    INFO("signal " << sig);
    const std::string out = scratch("helmet_" + std::to_string(sig) + ".obj").string();
    const std::string report = out + ".json";
    const Child c = start_helmet(out, report);
    REQUIRE(wait_for_first_row(c));
    ::kill(c.pid, sig);
    const int code = wait_exit(c.pid, 120);
    INFO(slurp(c.err_path));
    CHECK(code == 128 + sig);
    CHECK_FALSE(fs::exists(out));  // not flat: never under the success name
    const std::string not_flat = out.substr(0, out.size() - 4) + ".not_flat.obj";
    CHECK(fs::exists(not_flat));
    CHECK(fs::exists(out + ".metric"));
    REQUIRE(fs::exists(report));
    const auto j = nlohmann::json::parse(slurp(report));
    CHECK(j["status"] == "not_flat");
    CHECK(j["summary"]["stop_reason"] == "interrupted");
    CHECK(j["scp"]["stop_reason"] == "interrupted");
    CHECK(j["interrupted_by"] == (sig == SIGINT ? "SIGINT" : "SIGTERM"));
    CHECK(j["layout"]["method"] == "lscm");
    CHECK(slurp(c.err_path).find("interrupted") != std::string::npos);
  }
}

TEST_CASE("cli.interrupt.second_signal_exits_at_once") {
  if (!fs::exists(kShared + "/penner-closed-myles/helmet.obj")) return;
  const std::string out = scratch("helmet_twice.obj").string();
  const Child c = start_helmet(out, out + ".json");
  REQUIRE(wait_for_first_row(c));
  ::kill(c.pid, SIGTERM);
  ::kill(c.pid, SIGTERM);
  const int code = wait_exit(c.pid, 60);
  // 143 from the handler. Or killed by the second SIGTERM itself: on a loaded machine this
  // process can be descheduled between the two kill() calls while the child stops on the first
  // one, writes its outputs and restores the default handler (seen once, in a full-suite run at
  // -j2); the outputs are complete then (atomic writes), which the loop below checks either way.
  CHECK((code == 128 + SIGTERM || code == 1000 + SIGTERM));
  for (const auto& e : fs::directory_iterator(scratch_dir())) {
    const std::string name = e.path().filename().string();
    INFO(name);
    CHECK(name.find(".tmp") == std::string::npos);  // nothing half-written is left
  }
}

// SIGTERM during `bdflat socp`: the IPM stops at its next iteration (should_stop), prints the
// best iterate with the message saying so, and exits 128 + SIGTERM. The problem is the first
// SCP subproblem of a 25.6K-face torus (about 2 s and 12 IPM iterations unstopped).
TEST_CASE("cli.interrupt.socp_stops_at_the_next_ipm_iteration") {
  const fs::path mesh = scratch("socp_torus.obj");
  write_torus(mesh, 160, 80);
  const std::string prefix = scratch("socp_sub").string();
  REQUIRE(run(kExe + " param " + mesh.string() + " -o " + scratch("socp_uv.obj").string() +
              " --max-iterations 1 --quiet --dump-socp " + prefix) != -1);
  const std::string cbf = prefix + "1.cbf";
  REQUIRE(fs::exists(cbf));
  const std::string log = scratch("socp_int.log").string();
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (std::freopen(log.c_str(), "w", stdout) == nullptr) _exit(99);
    if (::dup2(::fileno(stdout), 2) < 0) _exit(99);
    // stdbuf -oL: the rows reach the file as they are printed (stdbuf execs bdflat: same pid).
    std::vector<std::string> args = {"stdbuf", "-oL",       kExe,        "socp",
                                     cbf,      "--verbose", "--threads", "1"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execvp("stdbuf", argv.data());
    _exit(98);
  }
  bool started = false;  // the first IPM iteration row ("  0  ...") is printed
  for (int i = 0; i < 3000 && !started; ++i) {  // up to 60 s (sanitizer builds are slower)
    started = slurp(log).find("\n  0 ") != std::string::npos;
    if (!started) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  REQUIRE(started);
  ::kill(pid, SIGTERM);
  CHECK(wait_exit(pid, 60) == 128 + SIGTERM);
  const std::string out = slurp(log);
  INFO(out);
  CHECK(out.find("stopped by should_stop") != std::string::npos);
  CHECK(out.find("message     solved") == std::string::npos);
}

}  // namespace
}  // namespace bdflat::cli_test
