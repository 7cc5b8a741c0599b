// `bdflat param` end to end: exit codes, the OBJ checked by the independent
// /work/shared/tools/verify_uv.py (skipped with a message when absent), the JSON report,
// honest non-flat output naming, and byte-identical output for --threads 1 and 2.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>

#include "cli/cli_support.h"

namespace fs = std::filesystem;

namespace {

using namespace bdflat::cli_test;  // kExe, kData, kShared, kVerify, run, scratch, slurp

bool have_verifier() { return fs::exists(kVerify) && run("python3 --version") == 0; }

// Runs param on MESH (+ Th_hat), expects exit 0 and a verify_uv.py pass.
void param_and_verify(const std::string& mesh,
                      const std::string& th_hat,
                      const std::string& tag,
                      const std::string& extra = "") {
  const std::string out = scratch(tag + ".obj").string();
  const std::string rep = scratch(tag + ".json").string();
  std::string cmd =
      kExe + " param " + mesh + " -o " + out + " --report " + rep + " --quiet" + extra;
  if (!th_hat.empty()) cmd += " --cones " + th_hat;
  REQUIRE(run(cmd) == 0);
  auto j = nlohmann::json::parse(slurp(rep));
  CHECK(j["status"] == "flat");
  CHECK(j["flips"] == 0);
  CHECK(j["worst_angle_error"].get<double>() <= 1e-10);
  CHECK(j["iterations"].is_array());
  if (!have_verifier()) {
    MESSAGE("verify_uv.py not found at " << kVerify << ": independent check skipped");
    return;
  }
  std::string vcmd = "python3 " + kVerify + " " + mesh + " " + out + " --angle-tol 1e-8";
  if (!th_hat.empty()) vcmd += " --cones " + th_hat_to_cones(th_hat);
  CHECK(run(vcmd) == 0);
}

}  // namespace

TEST_CASE("cli.param.cube_with_cones_verified") {
  param_and_verify(kData + "/cube.obj", kData + "/cube_Th_hat", "cube");
}

TEST_CASE("cli.param.polish_lowers_the_distortion") {
  // --polish: the flat result (CETM on the cube) is lowered by descent steps along flat
  // metrics; the output is still flat and verified, its max sqrt(tau) below the plain run's.
  param_and_verify(kData + "/cube.obj", kData + "/cube_Th_hat", "cube_plain");
  param_and_verify(kData + "/cube.obj", kData + "/cube_Th_hat", "cube_polish", " --polish");
  auto plain = nlohmann::json::parse(slurp(scratch("cube_plain.json").string()));
  auto polished = nlohmann::json::parse(slurp(scratch("cube_polish.json").string()));
  CHECK_FALSE(plain["settings"]["polish"].get<bool>());
  CHECK(polished["settings"]["polish"].get<bool>());
  CHECK(plain["summary"]["finisher"] != "flat_descent");
  CHECK(polished["summary"]["finisher"] == "flat_descent");
  CHECK(polished["summary"]["max_sqrt_tau"].get<double>() <
        plain["summary"]["max_sqrt_tau"].get<double>());
  CHECK(polished["summary"]["scp_iterations"].get<int>() >
        plain["summary"]["scp_iterations"].get<int>());
}

TEST_CASE("cli.param.torus2_with_cones_verified") {
  param_and_verify(kData + "/torus2.obj", kData + "/torus2_Th_hat", "torus2");
}

TEST_CASE("cli.param.torus_without_cones_verified") {
  param_and_verify(kData + "/torus.obj", "", "torus");
}

TEST_CASE("cli.param.knot1_regression") {
  const std::string mesh = kShared + "/penner-closed-myles/knot1.obj";
  if (!fs::exists(mesh)) {
    MESSAGE("shared data absent: " << mesh << " skipped");
    return;
  }
  param_and_verify(mesh, kShared + "/penner-closed-myles/knot1_Th_hat", "knot1");
  auto j = nlohmann::json::parse(slurp(scratch("knot1.json").string()));
  // Reference V1 result: max √τ 1.253 (a straightforward V1 with a general-purpose SOCP
  // solver, as in [CLW16 §7, §8.1]), within ~1%.
  CHECK(j["distortion"]["sqrt_tau"]["max"].get<double>() == doctest::Approx(1.253).epsilon(0.02));
}

TEST_CASE("cli.param.threads_give_identical_output") {
  const std::string a = scratch("t1.obj").string(), b = scratch("t2.obj").string();
  const std::string base =
      kExe + " param " + kData + "/torus2.obj --cones " + kData + "/torus2_Th_hat --quiet ";
  REQUIRE(run(base + "--threads 1 -o " + a) == 0);
  REQUIRE(run(base + "--threads 2 -o " + b) == 0);
  const std::string sa = slurp(a), sb = slurp(b);
  CHECK(!sa.empty());
  CHECK(sa == sb);
}

// A mesh large enough for the quasidefinite KKT path (our supernodal LDL' with parallel
// subtrees, >= 5000 sparse variables): still byte-identical at 1 and 2 threads.
TEST_CASE("cli.param.threads_give_identical_output_on_the_parallel_ldl_path") {
  const std::string mesh = kShared + "/penner-closed-myles/block.obj";
  if (!fs::exists(mesh)) {
    MESSAGE("shared data absent: " << mesh << " skipped");
    return;
  }
  const std::string a = scratch("b1.obj").string(), b = scratch("b2.obj").string();
  const std::string base = kExe + " param " + mesh + " --cones " + kShared +
                           "/penner-closed-myles/block_Th_hat --quiet --report " +
                           scratch("b1.json").string() + " ";
  REQUIRE(run(base + "--threads 1 -o " + a) == 0);
  REQUIRE(run(base + "--threads 2 -o " + b) == 0);
  const std::string sa = slurp(a), sb = slurp(b);
  CHECK(!sa.empty());
  CHECK(sa == sb);
  auto j = nlohmann::json::parse(slurp(scratch("b1.json").string()));
  CHECK(j["input"]["faces"].get<int>() > 3500);  // > 5000 edges: the quasidefinite path
}

TEST_CASE("cli.param.not_flat_goes_to_marked_file") {
  const std::string out = scratch("nf.obj").string();
  const std::string marked = scratch("nf.not_flat.obj").string();
  fs::remove(out);
  fs::remove(marked);
  const std::string rep = scratch("nf.json").string();
  const int rc = run(kExe + " param " + kData + "/cube.obj --cones " + kData +
                     "/cube_Th_hat --max-iterations 1 --no-cetm --quiet -o " + out + " --report " +
                     rep + " --dump-socp " + scratch("sub").string());
  CHECK(rc == 1);
  CHECK(!fs::exists(out));
  CHECK(fs::exists(marked));
  auto j = nlohmann::json::parse(slurp(rep));
  CHECK(j["status"] == "not_flat");
  CHECK(j["output"] == marked);
  CHECK(fs::file_size(scratch("sub1.cbf")) > 100);  // the subproblem, for solver replay
}

TEST_CASE("cli.param.usage_errors") {
  const std::string mesh = kData + "/cube.obj";
  CHECK(run(kExe + " param " + mesh) == 2);                                       // no -o
  CHECK(run(kExe + " param " + mesh + " -o x.obj --variant v9") == 2);            // bad variant
  CHECK(run(kExe + " param " + mesh + " -o x.obj --max-k 0.5") == 2);             // K > 1
  CHECK(run(kExe + " param " + mesh + " -o x.obj --bogus") == 2);                 // unknown flag
  CHECK(run(kExe + " param " + mesh + " -o x.obj --endgame-lambda 0") == 2);      // λ > 0
  CHECK(run(kExe + " param " + mesh + " -o x.obj --endgame-threshold -1") == 2);  // ≥ 0
  CHECK(run(kExe + " param --help") == 0);
  std::string help, param_help;
  CHECK(run(kExe + " help param", &help) == 0);  // the same as param --help
  CHECK(run(kExe + " param --help", &param_help) == 0);
  CHECK(help == param_help);
  CHECK(run(kExe + " help nosuchcommand") == 2);
  CHECK(run(kExe + " param " + mesh + " -o ''") == 2);  // an empty output path is a usage error
  CHECK(run(kExe + " param " + kData + "/missing.obj -o x.obj") == 1);  // unreadable
  // A closed sphere without cones has no flat metric: rejected before any work.
  CHECK(run(kExe + " param " + mesh + " -o " + scratch("x.obj").string()) == 1);
}

TEST_CASE("cli.param.block_slivers_verified") {
  // penner-closed-myles/block has slivers down to 0.05°: the position-based layout
  // reproduced its lengths only to 1.7e-6 and verify_uv.py failed 3 seam vertices at
  // --angle-tol 1e-8 (UV angle error 8.8e-8); with face rotations propagated instead it
  // passes (5.7e-13).
  const std::string mesh = kShared + "/penner-closed-myles/block.obj";
  if (!fs::exists(mesh)) {
    MESSAGE("shared data absent: " << mesh << " skipped");
    return;
  }
  param_and_verify(mesh, kShared + "/penner-closed-myles/block_Th_hat", "block");
  auto j = nlohmann::json::parse(slurp(scratch("block.json").string()));
  CHECK(j["layout"]["max_length_error_rel"].get<double>() < 1e-8);
}

TEST_CASE("cli.param.subproblem_accuracy_options") {
  const std::string base =
      kExe + " param " + kData + "/torus2.obj --cones " + kData + "/torus2_Th_hat --quiet ";
  const std::string rep = scratch("acc.json").string();
  REQUIRE(run(base + "--subproblem-tol 1e-8 -o " + scratch("acc.obj").string() + " --report " +
              rep) == 0);
  auto exact = nlohmann::json::parse(slurp(rep));
  CHECK(exact["settings"]["subproblem_tol_max"].get<double>() == 1e-8);
  for (const auto& it : exact["iterations"]) {
    if (it["kind"] == "scp" || it["kind"] == "endgame") CHECK(it["ipm_tol"].get<double>() == 1e-8);
  }
  REQUIRE(run(base + "-o " + scratch("acc.obj").string() + " --report " + rep) == 0);
  auto loose = nlohmann::json::parse(slurp(rep));
  CHECK(loose["status"] == "flat");
  CHECK(loose["settings"]["subproblem_tol_max"].get<double>() == 1e-4);
  CHECK(loose["iterations"][0]["ipm_tol"].get<double>() > 1e-8);
  CHECK(loose["scp"]["ipm_iterations"].get<int>() > 0);
  CHECK(run(base + "-o x.obj --subproblem-tol 0.5") == 2);      // > 0.1
  CHECK(run(base + "-o x.obj --subproblem-max-iter -1") == 2);  // < 0
  CHECK(run(base + "-o x.obj --ipm-warm-start 1") == 2);        // not below 1
  REQUIRE(run(base + "-o " + scratch("warm.obj").string() + " --ipm-warm-start 0.9 --report " +
              rep) == 0);
  auto warm = nlohmann::json::parse(slurp(rep));
  CHECK(warm["status"] == "flat");
  CHECK(warm["settings"]["ipm_warm_start"].get<double>() == 0.9);
  CHECK(run(base + "-o x.obj --subproblem-tol-factor nan") == 2);  // not finite
}

// --proximal-weight reaches the subproblem: the report echoes it, 0 is the [CLW16] subproblem
// (a different SCP path on this torus, still flat), and a negative or NaN weight is a usage
// error.
TEST_CASE("cli.param.proximal_weight_option") {
  const std::string base =
      kExe + " param " + kData + "/torus2.obj --cones " + kData + "/torus2_Th_hat --quiet ";
  const std::string rep = scratch("prox.json").string();
  REQUIRE(run(base + "-o " + scratch("prox.obj").string() + " --report " + rep) == 0);
  auto dflt = nlohmann::json::parse(slurp(rep));
  CHECK(dflt["settings"]["proximal_weight"].get<double>() == 3e-4);
  REQUIRE(run(base + "--proximal-weight 0 -o " + scratch("prox0.obj").string() + " --report " +
              rep) == 0);
  auto off = nlohmann::json::parse(slurp(rep));
  CHECK(off["status"] == "flat");
  CHECK(off["settings"]["proximal_weight"].get<double>() == 0.0);
  CHECK(slurp(scratch("prox0.obj").string()) != slurp(scratch("prox.obj").string()));
  CHECK(run(base + "-o x.obj --proximal-weight -1") == 2);  // message: newcomer_test
  CHECK(run(base + "-o x.obj --proximal-weight nan") == 2);
}

// --save-metric writes the final metric also when not flat; --initial-metric resumes from it
// (to flat, verified), and a metric of another mesh or a broken file is refused with its
// file:line.
TEST_CASE("cli.param.save_and_resume_metric") {
  const std::string mesh = kData + "/cube.obj", cones = kData + "/cube_Th_hat";
  const std::string metric = scratch("cube.metric").string();
  const std::string rep = scratch("resume.json").string();
  fs::remove(metric);
  const std::string base = kExe + " param " + mesh + " --cones " + cones + " --quiet ";
  CHECK(run(base + "--max-iterations 1 --no-cetm -o " + scratch("part.obj").string() +
            " --save-metric " + metric) == 1);
  REQUIRE(fs::exists(metric));
  const std::string text = slurp(metric);
  CHECK(text.rfind("# bdflat metric vertices ", 0) == 0);
  const std::string out = scratch("resumed.obj").string();
  CHECK(run(base + "--initial-metric " + metric + " -o " + out + " --report " + rep) == 0);
  auto j = nlohmann::json::parse(slurp(rep));
  CHECK(j["status"] == "flat");
  CHECK(j["settings"]["warm_start"] == true);
  // The resumed run starts at the saved error, below that of e0 (one SCP step was taken).
  const std::string rep0 = scratch("fresh.json").string();
  CHECK(run(base + "-o " + scratch("fresh.obj").string() + " --report " + rep0) == 0);
  auto j0 = nlohmann::json::parse(slurp(rep0));
  CHECK(j["scp"]["initial_curvature_error"].get<double>() <
        0.99 * j0["scp"]["initial_curvature_error"].get<double>());
  if (have_verifier()) {
    CHECK(run("python3 " + kVerify + " " + mesh + " " + out + " --angle-tol 1e-8 --cones " +
              th_hat_to_cones(cones)) == 0);
  }
  // Another mesh: the metric file is rejected before any work, naming the file and line 1.
  const std::string log = scratch("wrong.log").string();
  CHECK(std::system((kExe + " param " + kData + "/torus.obj -o " + scratch("w.obj").string() +
                     " --initial-metric " + metric + " > " + log + " 2>&1")
                        .c_str()) != 0);
  CHECK(slurp(log).find(metric + ":1: metric of another mesh") != std::string::npos);
  // A truncated file: the first missing edge is named.
  const std::string cut = scratch("cut.metric").string();
  {
    std::ofstream f(cut);
    f << text.substr(0, text.find('\n', text.find('\n') + 1) + 1);  // header + one edge
  }
  CHECK(std::system((base + "-o " + scratch("c.obj").string() + " --initial-metric " + cut + " > " +
                     log + " 2>&1")
                        .c_str()) != 0);
  CHECK(slurp(log).find("of the mesh is missing") != std::string::npos);
}

// --save-metric M --initial-metric M continues a run in place (M is read whole before any
// output and replaced by a rename): it was refused as "the output of --save-metric is the
// input of --initial-metric". M then holds the metric a run from the same start saves
// elsewhere; the path may be spelled differently ("DIR/./M"). Every other clash with the
// metric stays refused (cli.bad_inputs.outputs_that_would_replace_inputs_or_special_files).
TEST_CASE("cli.param.save_metric_in_place") {
  const std::string base =
      kExe + " param " + kData + "/cube.obj --cones " + kData + "/cube_Th_hat --quiet ";
  const std::string start = scratch("inplace_start.metric").string();
  const std::string m = scratch("inplace.metric").string();
  const std::string elsewhere = scratch("inplace_elsewhere.metric").string();
  CHECK(run(base + "--max-iterations 1 --no-cetm -o " + scratch("ip0.obj").string() +
            " --save-metric " + start) == 1);
  const std::string start_text = slurp(start);
  REQUIRE(start_text.rfind("# bdflat metric vertices ", 0) == 0);
  CHECK(run(base + "--initial-metric " + start + " --save-metric " + elsewhere + " -o " +
            scratch("ip1.obj").string()) == 0);
  const std::string resumed = slurp(elsewhere);
  REQUIRE(resumed != start_text);  // the continued run changed the metric
  for (const std::string& save : {m, (scratch_dir() / "." / "inplace.metric").string()}) {
    INFO(save);
    fs::copy_file(start, m, fs::copy_options::overwrite_existing);
    std::string out;
    CHECK(run(base + "--initial-metric " + m + " --save-metric " + save + " -o " +
                  scratch("ip2.obj").string(),
              &out) == 0);
    CHECK(out.find("the run would overwrite it") == std::string::npos);
    CHECK(slurp(m) == resumed);
    CHECK_FALSE(fs::exists(save + ".tmp"));
  }
}

// The CETM fallback end to end (scp::Settings::cetm_fallback): cube V4 with every CETM result
// rejected by the energy gate and 12 SCP iterations (CETM first runs at iteration 10): the
// fallback is returned, flat, verified by verify_uv.py, exit 0, the report names the
// finisher; with --no-cetm-fallback the same run is not flat (exit 1, marked file).
TEST_CASE("cli.param.cetm_fallback_finisher_in_report") {
  const std::string base = kExe + " param " + kData + "/cube.obj --cones " + kData +
                           "/cube_Th_hat --variant v4 --cetm-max-energy-growth 1e-9 "
                           "--endgame-threshold 0 --max-iterations 12 ";
  const std::string out = scratch("fb.obj").string(), rep = scratch("fb.json").string();
  const std::string log = scratch("fb.log").string();
  fs::remove(out);
  const int raw = std::system((base + "-o " + out + " --report " + rep + " 2> " + log).c_str());
  REQUIRE(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 0);
  CHECK(fs::exists(out));
  auto j = nlohmann::json::parse(slurp(rep));
  CHECK(j["status"] == "flat");
  CHECK(j["scp"]["finisher"] == "cetm_fallback");
  CHECK(j["scp"]["stop_reason"] == "max_iterations");
  CHECK(j["scp"]["cetm_fallback"]["used"] == true);
  const double fe = j["scp"]["cetm_fallback"]["energy"].get<double>();
  const double ie = j["scp"]["cetm_fallback"]["iterate_energy"].get<double>();
  CHECK(j["scp"]["cetm_fallback"]["energy_ratio"].get<double>() == doctest::Approx(fe / ie));
  CHECK(j["scp"]["final_energy"].get<double>() == doctest::Approx(fe));
  CHECK(j["worst_angle_error"].get<double>() <= 1e-10);
  CHECK(j["iterations"].back()["kind"] == "cetm_fallback");
  CHECK(j["settings"]["cetm_fallback"] == true);
  CHECK(j["message"].get<std::string>().find("finisher cetm_fallback") != std::string::npos);
  CHECK(slurp(log).find("fallback     13") != std::string::npos);  // the progress line
  if (have_verifier()) {
    CHECK(run("python3 " + kVerify + " " + kData + "/cube.obj " + out + " --cones " +
              th_hat_to_cones(kData + "/cube_Th_hat") + " --angle-tol 1e-8") == 0);
  } else {
    MESSAGE("verify_uv.py not found at " << kVerify << ": independent check skipped");
  }
  const std::string off = scratch("nofb.obj").string(), rep_off = scratch("nofb.json").string();
  fs::remove(off);
  CHECK(run(base + "--no-cetm-fallback --quiet -o " + off + " --report " + rep_off) == 1);
  CHECK_FALSE(fs::exists(off));
  CHECK(fs::exists(scratch("nofb.not_flat.obj")));
  auto k = nlohmann::json::parse(slurp(rep_off));
  CHECK(k["status"] == "not_flat");
  CHECK(k["scp"]["finisher"] == "none");
  CHECK_FALSE(k["scp"].contains("cetm_fallback"));  // none was kept: no object
  CHECK(k["settings"]["cetm_fallback"] == false);
  CHECK(run(kExe + " param " + kData + "/cube.obj -o " + off + " --endgame-stall-fraction 1") == 2);
  CHECK(run(kExe + " param " + kData + "/cube.obj -o " + off + " --endgame-stall-steps -1") == 2);
}

// A quad mesh (a 4 x 4 grid of quads, a disk): an error naming the first polygon's line by
// default; --triangulate fans each quad into 2 triangles, warns, and the flat output has them.
TEST_CASE("cli.param.triangulate_fans_polygons") {
  const fs::path mesh = scratch("quads.obj");
  {
    std::ofstream f(mesh);
    for (int j = 0; j <= 4; ++j) {
      for (int i = 0; i <= 4; ++i) f << "v " << i << ' ' << j << ' ' << 0.1 * ((i * j) % 3) << '\n';
    }
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) {
        const int a = j * 5 + i + 1;
        f << "f " << a << ' ' << a + 1 << ' ' << a + 6 << ' ' << a + 5 << '\n';
      }
    }
  }
  const std::string out = scratch("quads_uv.obj").string();
  std::string log;
  CHECK(run(kExe + " param " + mesh.string() + " -o " + out + " --quiet", &log) == 1);
  CHECK(log.find("quads.obj:26: polygon face with 4 vertices") != std::string::npos);
  CHECK(log.find("--triangulate fans polygons") != std::string::npos);  // the way out
  CHECK_FALSE(fs::exists(out));
  REQUIRE(run(kExe + " param " + mesh.string() + " -o " + out + " --quiet --triangulate", &log) ==
          0);
  CHECK(log.find("16 polygon faces (up to 4 vertices) were fan-triangulated") != std::string::npos);
  std::ifstream in(out);
  int faces = 0;
  for (std::string line; std::getline(in, line);) faces += line.rfind("f ", 0) == 0 ? 1 : 0;
  CHECK(faces == 32);
}
