// pipeline::report_json: the effective SCP settings are echoed (energy guards, KKT fallback,
// least-change gate) with the values that ran, and every iteration record carries its kind
// and model_error.
#include "pipeline/report_json.h"

#include <doctest/doctest.h>

#include <string>

#include "io/cones.h"
#include "io/read_mesh.h"
#include "pipeline/pipeline.h"

using namespace bdflat;

TEST_CASE("pipeline.report_json_echoes_scp_settings_and_iteration_model") {
  auto m = io::load_mesh(std::string(BDFLAT_TEST_DATA_DIR) + "/cube.obj");
  REQUIRE(m);
  auto cones = io::read_cones(std::string(BDFLAT_TEST_DATA_DIR) + "/cube_Th_hat", m->topology);
  REQUIRE(cones);
  pipeline::Settings s;
  s.scp.max_iterations = 2;
  s.scp.use_cetm = false;
  s.scp.cetm_max_energy_growth = 3.0;
  s.scp.kkt_fallback = false;
  s.scp.least_change_max_energy_growth = 1.02;
  auto r = pipeline::parametrize(m->mesh, m->topology, cones->theta_hat, s);
  REQUIRE(r);
  const nlohmann::json j = pipeline::report_json(*r);
  const nlohmann::json& c = j.at("settings");
  CHECK_FALSE(c.contains("trust_region"));
  CHECK(c.at("least_change_max_energy_growth") == 1.02);
  CHECK_FALSE(c.contains("loose_pull_keep_min"));
  CHECK_FALSE(c.contains("max_energy_growth"));
  CHECK(c.at("cetm_max_energy_growth") == 3.0);
  CHECK(c.at("kkt_fallback") == false);
  const nlohmann::json& it = j.at("iterations");
  REQUIRE(it.size() == r->scp.history.size());
  REQUIRE(!it.empty());
  for (size_t k = 0; k < it.size(); ++k) {
    const auto& h = r->scp.history[k];
    CHECK(it[k].at("kind") == scp::to_string(h.kind));
    if (h.step > 0.0 && !h.is_cetm()) CHECK(it[k].at("model_error") == h.model_error);
  }
}

// One summary block with the answer; cone targets as labelled objects; no object for a CETM
// fallback that was never kept; an input error still gives a report with status "error".
TEST_CASE("pipeline.report_json_summary_targets_and_error_report") {
  auto m = io::load_mesh(std::string(BDFLAT_TEST_DATA_DIR) + "/cube.obj");
  REQUIRE(m);
  auto cones = io::read_cones(std::string(BDFLAT_TEST_DATA_DIR) + "/cube_Th_hat", m->topology);
  REQUIRE(cones);
  pipeline::Settings s;
  auto r = pipeline::parametrize(m->mesh, m->topology, cones->theta_hat, s);
  REQUIRE(r);
  REQUIRE(r->status == pipeline::Status::kFlat);
  pipeline::RunInputs in{"cube.obj", "cube_Th_hat", "out.obj"};
  in.cones_convention = io::describe_convention(*cones);
  const nlohmann::json j = pipeline::report_json(*r, m->topology, in);
  const nlohmann::json& sum = j.at("summary");
  CHECK(sum.at("status") == "flat");
  CHECK(sum.at("stop_reason") == j.at("scp").at("stop_reason"));
  CHECK(sum.at("finisher") == j.at("scp").at("finisher"));
  CHECK(sum.at("curvature_error_deg").get<double>() ==
        doctest::Approx(r->scp.final_curvature_error * 180 / M_PI));
  CHECK(sum.at("max_sqrt_tau") == j.at("distortion").at("sqrt_tau").at("max"));
  CHECK(sum.at("mean_k") == j.at("distortion").at("k").at("mean"));
  CHECK(sum.at("flips") == 0);
  CHECK(sum.at("scp_iterations") == r->scp.iterations);
  CHECK(sum.at("ipm_iterations") == j.at("scp").at("ipm_iterations"));
  CHECK(sum.at("seconds") == j.at("timings").at("total_s"));
  CHECK(sum.at("message") == j.at("message"));
  // A flat least-change metric rejected for its energy may have been kept; it was not used.
  CHECK((!j.at("scp").contains("cetm_fallback") ||
         j.at("scp").at("cetm_fallback").at("used") == false));
  const nlohmann::json& t = j.at("targets");
  REQUIRE(t.size() == 8);
  CHECK(t[0].at("vertex") == 0);
  CHECK(t[0].at("angle").get<double>() == doctest::Approx(1.5 * M_PI));
  CHECK(j.at("input").at("cones_convention") == in.cones_convention);
  CHECK(j.at("input").at("faces") == m->topology.num_faces);

  const nlohmann::json e = pipeline::error_report_json("bad cones", s, in);
  CHECK(e.at("status") == "error");
  CHECK(e.at("summary").at("status") == "error");
  CHECK(e.at("summary").at("message") == "bad cones");
  CHECK(e.at("input").at("mesh") == "cube.obj");
  CHECK(e.at("settings").at("variant") == "v1");
  CHECK_FALSE(e.contains("distortion"));
}
