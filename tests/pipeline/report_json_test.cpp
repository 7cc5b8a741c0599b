// pipeline::report_json: the effective SCP settings are echoed (trust region, energy guards,
// KKT fallback) with the values that ran, and every iteration record carries model_error /
// trust_radius.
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
  s.scp.trust_region = true;
  s.scp.trust_region_trigger_step = 1.0;
  s.scp.loose_pull_keep_min = 0.25;
  s.scp.max_energy_growth = 77.0;
  s.scp.cetm_max_energy_growth = 3.0;
  s.scp.kkt_fallback = false;
  s.scp.trust_max_ipm_iter = 40;
  auto r = pipeline::parametrize(m->mesh, m->topology, cones->theta_hat, s);
  REQUIRE(r);
  const nlohmann::json j = pipeline::report_json(*r);
  const nlohmann::json& c = j.at("settings");
  CHECK(c.at("trust_region").at("on") == true);
  CHECK(c.at("trust_region").at("trigger_step") == 1.0);
  CHECK(c.at("trust_region").at("max_ipm_iter") == 40);
  CHECK(c.at("trust_region").at("drop_on_failure") == true);
  CHECK(c.at("loose_pull_keep_min") == 0.25);
  CHECK(c.at("max_energy_growth") == 77.0);
  CHECK(c.at("cetm_max_energy_growth") == 3.0);
  CHECK(c.at("kkt_fallback") == false);
  const nlohmann::json& it = j.at("iterations");
  REQUIRE(it.size() == r->scp.history.size());
  REQUIRE(!it.empty());
  bool boxed = false;
  for (size_t k = 0; k < it.size(); ++k) {
    const auto& h = r->scp.history[k];
    CHECK(it[k].at("trust_radius") == h.trust_radius);
    if (h.step > 0.0 && !h.cetm) CHECK(it[k].at("model_error") == h.model_error);
    boxed = boxed || h.trust_radius > 0.0;
  }
  CHECK(boxed);  // the second SCP step ran with the box (trigger_step = 1)
}
