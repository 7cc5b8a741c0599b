// The public C++ API (include/bdflat/bdflat.h): a real mesh end to end, the empty-theta
// default, bad inputs giving the CLI's messages, the progress / should_stop hooks.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "bdflat/bdflat.h"
#include "io/read_mesh.h"

namespace {

const std::string kData = BDFLAT_TEST_DATA_DIR;

bdflat::MeshData load(const std::string& name) {
  auto m = bdflat::read_mesh(kData + "/" + name);
  REQUIRE_MESSAGE(m, (m ? "" : m.error().message));
  return *m;
}

// The message `bdflat param` prints for a bad mesh file, without its "path:line: " prefix.
std::string cli_message(const std::string& path) {
  auto m = bdflat::io::load_mesh(path);
  REQUIRE_FALSE(m);
  const std::string& msg = m.error().message;
  const auto at = msg.find(": ", path.size() + 1);
  return msg.substr(at + 2);
}

// V, F of a file the readers accept syntactically (no topology checks).
void raw(const std::string& path, Eigen::MatrixXd* V, Eigen::MatrixXi* F) {
  auto m = bdflat::io::read_mesh(path);
  REQUIRE(m);
  V->resize(m->num_vertices(), 3);
  F->resize(m->num_faces(), 3);
  for (int i = 0; i < m->num_vertices(); ++i) {
    for (int c = 0; c < 3; ++c) (*V)(i, c) = m->positions[size_t(i)][size_t(c)];
  }
  for (int f = 0; f < m->num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) (*F)(f, c) = m->faces[size_t(f)][size_t(c)];
  }
}

}  // namespace

TEST_CASE("api.parametrize_cube_with_cones") {
  const auto m = load("cube.obj");
  auto theta = bdflat::read_cones(kData + "/cube_Th_hat", m.V, m.F);
  REQUIRE(theta);
  int calls = 0;
  bdflat::Options o;
  o.progress = [&calls](const bdflat::Iteration& it) {
    CHECK(it.iteration >= 1);
    ++calls;
    return true;
  };
  const bdflat::Result r = bdflat::parametrize(m.V, m.F, *theta, o);
  INFO(r.message);
  REQUIRE(r.status == bdflat::Outcome::kFlat);
  CHECK_FALSE(r.bad_input);
  CHECK(r.fuv.rows() == m.F.rows());
  CHECK(r.fuv.cols() == 3);
  CHECK(r.uv.cols() == 2);
  CHECK(r.fuv.maxCoeff() == r.uv.rows() - 1);
  CHECK(r.flips == 0);
  CHECK(r.num_cones == 8);
  CHECK(r.edges.rows() == r.edge_length_sq.size());
  CHECK(r.edges.rows() == 3 * m.F.rows() / 2);  // closed surface
  REQUIRE(r.sqrt_tau.size() == m.F.rows());
  CHECK(r.sqrt_tau.maxCoeff() == doctest::Approx(r.distortion.sqrt_tau.max).epsilon(1e-12));
  CHECK(r.sigma_a.minCoeff() >= r.sigma_b.maxCoeff() * 0.0);
  CHECK((r.sigma_a.array() >= r.sigma_b.array()).all());
  CHECK(static_cast<size_t>(calls) == r.history.size());
  CHECK(r.report_json.find("\"status\": \"flat\"") != std::string::npos);
  // Every UV edge reproduces its flat length (the layout of the returned metric).
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, (k + 1) % 3), b = m.F(f, (k + 2) % 3);
      const double uv_sq =
          (r.uv.row(r.fuv(f, (k + 1) % 3)) - r.uv.row(r.fuv(f, (k + 2) % 3))).squaredNorm();
      Eigen::Index e = 0;
      while (!(r.edges(e, 0) == std::min(a, b) && r.edges(e, 1) == std::max(a, b))) ++e;
      CHECK(uv_sq == doctest::Approx(r.edge_length_sq[e]).epsilon(1e-6));
    }
  }
  SUBCASE("write_uv_obj writes the CLI's file") {
    const std::string out = "api_cube_uv.obj";
    REQUIRE(bdflat::write_uv_obj(out, m.V, m.F, r.uv, r.fuv));
    std::ifstream in(out);
    std::stringstream ss;
    ss << in.rdbuf();
    CHECK(ss.str().find("vt ") != std::string::npos);
    std::remove(out.c_str());
  }
}

// Free interior vertices (NaN) are cones whose angles the optimization chooses: the cube's
// 8 corners left free come out flat, with angles that satisfy Gauss-Bonnet (4pi in total
// curvature), a layout through them, and no more distortion than the prescribed 3pi/2.
TEST_CASE("api.free_interior_vertices_are_optimized_cones") {
  const auto m = load("cube.obj");
  auto given = bdflat::read_cones(kData + "/cube_Th_hat", m.V, m.F);
  REQUIRE(given);
  Eigen::VectorXd theta = *given;
  std::vector<Eigen::Index> corners;
  for (Eigen::Index v = 0; v < theta.size(); ++v) {
    if (std::abs(theta[v] - 2 * M_PI) > 1e-9) {
      corners.push_back(v);
      theta[v] = NAN;
    }
  }
  REQUIRE(corners.size() == 8);
  const bdflat::Result fixed = bdflat::parametrize(m.V, m.F, *given);
  const bdflat::Result r = bdflat::parametrize(m.V, m.F, theta);
  INFO(r.message);
  REQUIRE(r.status == bdflat::Outcome::kFlat);
  REQUIRE(r.final_targets.size() == theta.size());
  double curvature = 0;
  for (Eigen::Index v : corners) curvature += 2 * M_PI - r.final_targets[v];
  CHECK(curvature == doctest::Approx(4 * M_PI).epsilon(1e-9));
  for (Eigen::Index v = 0; v < theta.size(); ++v) {
    if (!std::isnan(theta[v])) CHECK(r.final_targets[v] == theta[v]);
  }
  CHECK(r.num_cones == 8);
  CHECK(r.flips == 0);
  CHECK(r.distortion.sqrt_tau.max <= fixed.distortion.sqrt_tau.max * (1 + 1e-6));
  // The report lists the final angles as the targets: the 8 corners, nothing else.
  const auto targets = nlohmann::json::parse(r.report_json).at("targets");
  REQUIRE(targets.size() == corners.size());
  for (const auto& t : targets) {
    const auto v = t.at("vertex").get<Eigen::Index>();
    CHECK(std::isnan(theta[v]));
    CHECK(t.at("angle").get<double>() == r.final_targets[v]);
  }
}

// Options::auto_cones on a closed sphere without cones: flat, the placed cones reported with
// the placement's and the map's angles (Gauss-Bonnet: 4pi in total); with fixed angles the
// two agree; a quantum with optimized angles is a bad option.
// A free interior vertex whose angle Gauss-Bonnet forces to 0 (every other vertex of the
// sphere at 2π) is refused before the run; given cones plus automatic ones are completed.
TEST_CASE("api.free_vertices_need_room_and_given_cones_are_completed") {
  const auto m = load("cube.obj");
  Eigen::VectorXd theta = Eigen::VectorXd::Constant(m.V.rows(), 2 * M_PI);
  theta[0] = NAN;
  const bdflat::Result r = bdflat::parametrize(m.V, m.F, theta);
  CHECK(r.bad_input);
  CHECK(r.message.find("free interior vertices") != std::string::npos);
  theta[0] = 1.5 * M_PI;  // one corner given, the placement adds the rest
  bdflat::Options o;
  o.auto_cones.enabled = true;
  const bdflat::Result a = bdflat::parametrize(m.V, m.F, theta, o);
  INFO(a.message);
  REQUIRE(a.status == bdflat::Outcome::kFlat);
  CHECK(a.final_targets[0] == 1.5 * M_PI);
  CHECK_FALSE(a.placed_cones.empty());
}

TEST_CASE("api.auto_cones") {
  const auto m = load("cube_grid.obj");
  bdflat::Options o;
  o.auto_cones.enabled = true;
  CHECK(bdflat::parametrize(m.V, m.F).status == bdflat::Outcome::kError);  // no cones: no map
  const bdflat::Result r = bdflat::parametrize(m.V, m.F, Eigen::VectorXd(), o);
  INFO(r.message);
  REQUIRE(r.status == bdflat::Outcome::kFlat);
  REQUIRE(r.placed_cones.size() >= 3);
  CHECK(r.cone_placement_stop == "target_reached");
  double placed = 0, final_curvature = 0;
  for (const auto& c : r.placed_cones) {
    placed += 2 * M_PI - c.placed_angle;
    final_curvature += 2 * M_PI - c.final_angle;
    CHECK(r.final_targets[c.vertex] == c.final_angle);
  }
  CHECK(placed == doctest::Approx(4 * M_PI).epsilon(1e-12));
  CHECK(final_curvature == doctest::Approx(4 * M_PI).epsilon(1e-9));
  CHECK(r.report_json.find("\"final_angles\"") != std::string::npos);
  CHECK(r.report_json.find("\"optimized\"") != std::string::npos);

  o.auto_cones.optimize_angles = false;
  const bdflat::Result f = bdflat::parametrize(m.V, m.F, Eigen::VectorXd(), o);
  REQUIRE(f.status == bdflat::Outcome::kFlat);
  REQUIRE(f.placed_cones.size() == r.placed_cones.size());
  for (size_t i = 0; i < f.placed_cones.size(); ++i) {
    CHECK(f.placed_cones[i].vertex == r.placed_cones[i].vertex);
    CHECK(f.placed_cones[i].final_angle == f.placed_cones[i].placed_angle);
  }
  CHECK(r.distortion.sqrt_tau.max <= f.distortion.sqrt_tau.max * (1 + 1e-6));

  o.auto_cones.optimize_angles = true;
  o.auto_cones.quantum = M_PI / 2;
  const bdflat::Result q = bdflat::parametrize(m.V, m.F, Eigen::VectorXd(), o);
  CHECK(q.bad_input);
  CHECK(q.message.find("optimize_angles") != std::string::npos);
  o.auto_cones.optimize_angles.reset();  // unset with a quantum: the quantized angles, fixed
  const bdflat::Result qp = bdflat::parametrize(m.V, m.F, Eigen::VectorXd(), o);
  REQUIRE(qp.status == bdflat::Outcome::kFlat);
  for (const auto& c : qp.placed_cones) {
    CHECK(c.final_angle == c.placed_angle);
    CHECK(std::remainder(c.placed_angle, M_PI / 2) == doctest::Approx(0).epsilon(1e-12));
  }
  o.auto_cones.prune = true;  // pruning keeps the optimized angles of the variant
  const bdflat::Result qprune = bdflat::parametrize(m.V, m.F, Eigen::VectorXd(), o);
  CHECK(qprune.bad_input);
  CHECK(qprune.message.find("prune") != std::string::npos);
  o.auto_cones.quantum = 0;
  const bdflat::Result pr = bdflat::parametrize(m.V, m.F, Eigen::VectorXd(), o);
  INFO(pr.message);
  REQUIRE(pr.status == bdflat::Outcome::kFlat);
  CHECK(pr.placed_cones.size() == r.placed_cones.size());  // the plain placement's count
  CHECK(pr.report_json.find("\"pruning\"") != std::string::npos);
  o.auto_cones.prune = false;
  o.auto_cones.cone_sigma = 0.5;
  o.auto_cones.enabled = false;  // not checked while off
  CHECK(o.validate());
  o.auto_cones.enabled = true;
  CHECK(bdflat::parametrize(m.V, m.F, Eigen::VectorXd(), o).message.find("cone_sigma") !=
        std::string::npos);
}

TEST_CASE("api.empty_theta_is_flat_interior_free_boundary") {
  const auto disk = load("grid_disk.obj");
  const bdflat::Result r = bdflat::parametrize(disk.V, disk.F);
  INFO(r.message);
  CHECK(r.status == bdflat::Outcome::kFlat);
  CHECK(r.num_cones == 0);
  // A closed sphere-like mesh has no flat metric without cones: the CLI's error.
  const auto cube = load("cube.obj");
  const bdflat::Result c = bdflat::parametrize(cube.V, cube.F);
  CHECK(c.status == bdflat::Outcome::kError);
  CHECK(c.bad_input);
  CHECK(c.message.find("no flat metric without cones") != std::string::npos);
}

TEST_CASE("api.bad_input_gives_the_cli_message") {
  const auto cube = load("cube.obj");
  // (NaN coordinates and bad indices are the OBJ reader's own messages; in memory they are
  // build_topology's, checked below.)
  for (const char* name :
       {"nonmanifold_edge.obj", "moebius.obj", "inconsistent_orientation.obj", "zero_area.obj"}) {
    CAPTURE(name);
    const std::string path = kData + "/bad/" + name;
    Eigen::MatrixXd V;
    Eigen::MatrixXi F;
    raw(path, &V, &F);
    const bdflat::Result r = bdflat::parametrize(V, F);
    CHECK(r.status == bdflat::Outcome::kError);
    CHECK(r.bad_input);
    CHECK(r.message == cli_message(path));
  }
  Eigen::MatrixXi F = cube.F;
  F(3, 1) = 1000;
  bdflat::Result r = bdflat::parametrize(cube.V, F);
  CHECK(r.message.find("vertex index 1000 out of range") != std::string::npos);
  Eigen::MatrixXd V = cube.V;
  V(5, 2) = std::nan("");
  r = bdflat::parametrize(V, cube.F);
  CHECK(r.message == "vertex 5 has a non-finite coordinate (NaN or Inf)");
  r = bdflat::parametrize(cube.V.leftCols(2), cube.F);
  CHECK(r.message == "V must have 3 columns (got 2)");
  Eigen::VectorXd theta = Eigen::VectorXd::Constant(cube.V.rows(), 2 * M_PI);
  r = bdflat::parametrize(cube.V, cube.F, theta);
  CHECK(r.bad_input);
  CHECK(r.message.find("theta_hat: Gauss-Bonnet violated on component 0") == 0);
  r = bdflat::parametrize(cube.V, cube.F, Eigen::VectorXd::Zero(3));
  CHECK(r.message == "theta_hat: 3 values for 26 vertices");
  bdflat::Options o;
  o.max_k = 1.0;
  CHECK(o.validate().error().message == "max_k must be > 1");
  r = bdflat::parametrize(cube.V, cube.F, Eigen::VectorXd(), o);
  CHECK(r.message == "max_k must be > 1");
  // Bounds are kept squared: a max whose square underflows, or a min whose square overflows,
  // is a bound no face can meet (the CLI's wording, pipeline::squared_bound).
  o = {};
  o.max_sigma = 1e-200;
  CHECK(o.validate().error().message ==
        "max_sigma 1e-200: no face can meet it (its square underflows to 0 in double precision)");
  o = {};
  o.min_sigma = 1e200;
  CHECK(o.validate().error().message ==
        "min_sigma 1e+200: no face can meet it (its square overflows in double precision)");
  o = {};
  o.per_face.max_sigma = Eigen::VectorXd::Constant(cube.F.rows(), 2.0);
  o.per_face.max_sigma[4] = 1e-200;
  r = bdflat::parametrize(cube.V, cube.F, Eigen::VectorXd(), o);
  CHECK(r.bad_input);
  CHECK(r.message.find("per_face.max_sigma[4] 1e-200: no face can meet it") == 0);
  auto missing = bdflat::read_mesh(kData + "/no_such_file.obj");
  REQUIRE_FALSE(missing);
  CHECK(missing.error().code == bdflat::ErrorCode::kIo);
}

TEST_CASE("api.progress_false_and_should_stop_end_not_flat") {
  const auto m = load("cube.obj");
  auto theta = bdflat::read_cones(kData + "/cube_Th_hat", m.V, m.F);
  REQUIRE(theta);
  SUBCASE("progress returns false") {
    bdflat::Options o;
    o.scp.use_cetm = false;  // so the first record is an SCP step, not a flat CETM finish
    o.progress = [](const bdflat::Iteration&) { return false; };
    const bdflat::Result r = bdflat::parametrize(m.V, m.F, *theta, o);
    INFO(r.message);
    CHECK(r.status == bdflat::Outcome::kNotFlat);
    CHECK(r.stop_reason == "stopped");
    CHECK(r.history.size() == 1);
    CHECK(r.uv.rows() > 0);  // the bounded metric reached is laid out
  }
  SUBCASE("should_stop at once") {
    bdflat::Options o;
    o.should_stop = [] { return true; };
    const bdflat::Result r = bdflat::parametrize(m.V, m.F, *theta, o);
    CHECK(r.status == bdflat::Outcome::kNotFlat);
    CHECK(r.stop_reason == "stopped");
    CHECK(r.scp_iterations == 0);
  }
}

// Bounds that stop the run: the V1 run that names the tightest bound reports its rows to the
// progress callback, marked, after the run's own rows; Result::history has the run's only.
TEST_CASE("api.tightest_bound_rows_are_marked") {
  const auto m = load("cube.obj");
  auto theta = bdflat::read_cones(kData + "/cube_Th_hat", m.V, m.F);
  REQUIRE(theta);
  bdflat::Options o;
  o.max_sigma = 1.01;
  o.min_sigma = 0.99;
  int own = 0, marked = 0;
  bool order = true;
  o.progress = [&](const bdflat::Iteration& it) {
    if (it.tightest_bound_run) {
      ++marked;
    } else {
      order = order && marked == 0;  // no row of the run after the V1 run's
      ++own;
    }
    return true;
  };
  const bdflat::Result r = bdflat::parametrize(m.V, m.F, *theta, o);
  CHECK(r.status == bdflat::Outcome::kNotFlat);
  CHECK(marked > 0);
  CHECK(order);
  CHECK(static_cast<size_t>(own) == r.history.size());
  for (const bdflat::Iteration& it : r.history) CHECK_FALSE(it.tightest_bound_run);
}
