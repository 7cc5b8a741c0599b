// Tests of the CBF reader/writer (ipm/cbf.h): exact round trip of random problems,
// the notes' minimal example, a hand-written file with L-, L=, QR, MAX, variable
// cones and a constant, malformed files (errors name the line), the epigraph export
// of a quadratic objective; solved with ipm::Solver against known optima.
#include "ipm/cbf.h"

#include <doctest/doctest.h>

#include <Eigen/SVD>
#include <cmath>
#include <random>
#include <string>

#include "bench/synthetic_socp.h"
#include "ipm/solver.h"
namespace ipm = bdflat::ipm;

namespace {

const char* kMinimal = R"(VER
3

OBJSENSE
MIN

VAR
3 1
F 3

CON
3 1
Q 3

OBJACOORD
1
0 1.0

ACOORD
3
0 0 1.0
1 1 1.0
2 2 1.0

BCOORD
1
1 -2.0
)";

// max x0 + x1 + 3  s.t.  (y, 1, x0, x1) ∈ QR (2y >= x0² + x1²), y - 1 = 0 (L=),
// x0 + z - 0.5 <= 0 (L-), z >= 0 (variable cone L+), a free row that is ignored.
// Optimum: x0 = 0.5, x1 = sqrt(1.75), value 3.5 + sqrt(1.75).
const char* kHandWritten = R"(# hand-written test problem
VER
3
OBJSENSE
MAX
VAR
4 2
F 3
L+ 1
CON
7 4
QR 4
L= 1
L- 1
F 1
OBJACOORD
2
0 1
1 1
OBJBCOORD
3
ACOORD
8
0 2 1
2 0 1
3 1 1
4 2 1
5 0 1
5 3 1
6 0 7.5
6 1 -2
BCOORD
3
1 1
4 -1
5 -0.5
)";

// A random feasible and bounded problem: h = G x0 + s0 with s0 interior to K, b = A x0,
// q = -P x1 - G'z0 - A'y0 with z0 interior (strict dual feasibility), so the optimum is
// attained. Entries span six orders of magnitude to exercise %.17g.
ipm::Problem random_problem(uint32_t seed, bool with_quadratic) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> ud(-3, 3);
  auto pick = [&](int lo, int hi) {
    return lo + static_cast<int>(rng() % static_cast<uint32_t>(hi - lo + 1));
  };
  ipm::Problem p;
  const int n = pick(3, 8);
  p.cones.nonneg = pick(0, 3);
  for (int k = pick(1, 3); k > 0; --k) p.cones.soc.push_back(pick(2, 4));
  const int m = p.cones.total_rows(), ne = pick(0, 2);
  auto random_sparse = [&](int rows, int cols, double density) {
    std::vector<Eigen::Triplet<double, int32_t>> t;
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        if (std::uniform_real_distribution<double>(0, 1)(rng) < density) {
          t.emplace_back(i, j, nd(rng) * std::pow(10.0, ud(rng)));
        }
      }
    }
    ipm::SparseMatrix M(rows, cols);
    M.setFromTriplets(t.begin(), t.end());
    return M;
  };
  p.G = random_sparse(m, n, 0.5);
  p.G.coeffRef(0, 0) = 0.0;  // an explicit zero: the pattern must survive the round trip
  p.G.makeCompressed();
  p.A = random_sparse(ne, n, 0.7);
  p.A.makeCompressed();
  auto interior = [&](int shift) {  // a point strictly inside K
    Eigen::VectorXd s(m);
    for (int i = 0; i < m; ++i) s[i] = nd(rng);
    int r = 0;
    for (; r < p.cones.nonneg; ++r) s[r] = std::abs(s[r]) + 0.1 * shift;
    for (int d : p.cones.soc) {
      s[r] = s.segment(r + 1, d - 1).norm() + 0.5;
      r += d;
    }
    return s;
  };
  Eigen::VectorXd x0(n), y0(ne), x1(n);
  for (int j = 0; j < n; ++j) x0[j] = nd(rng), x1[j] = nd(rng);
  for (int i = 0; i < ne; ++i) y0[i] = nd(rng);
  p.h = p.G * x0 + interior(1);
  p.b = p.A * x0;
  p.P.resize(n, n);
  if (with_quadratic) {
    const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return nd(rng); });
    const Eigen::MatrixXd Pd = B * B.transpose() / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
    p.P = Pd.triangularView<Eigen::Upper>().toDenseMatrix().sparseView();
  }
  const Eigen::MatrixXd Pfull = Eigen::MatrixXd(p.P).selfadjointView<Eigen::Upper>();
  p.q = -Pfull * x1 - p.G.transpose() * interior(1) - p.A.transpose() * y0;
  p.objective_offset = nd(rng);
  return p;
}

bool same_dense(const ipm::SparseMatrix& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && Eigen::MatrixXd(a) == b;
}

}  // namespace

TEST_CASE("ipm.cbf.minimal_example") {
  ipm::CbfInfo info;
  auto p = ipm::parse_cbf(kMinimal, "minimal.cbf", &info);
  REQUIRE_MESSAGE(p.has_value(), p.error().message);
  CHECK(info.version == 3);
  CHECK_FALSE(info.maximize);
  CHECK(p->num_variables() == 3);
  CHECK(p->cones.nonneg == 0);
  CHECK(p->cones.soc == std::vector<int32_t>{3});
  CHECK(same_dense(p->G, -Eigen::MatrixXd::Identity(3, 3)));
  CHECK(p->h == Eigen::Vector3d(0, -2, 0));
  CHECK(p->q == Eigen::Vector3d(1, 0, 0));
  CHECK(p->A.rows() == 0);
}

// A UTF-8 byte order mark at the start is skipped: before "VER" it made "unknown keyword",
// before a '#' comment the comment became data. Line numbers still count from the BOM's line.
TEST_CASE("ipm.cbf.utf8_byte_order_mark_is_skipped") {
  const std::string bom = "\xEF\xBB\xBF";
  for (const std::string& text : {bom + kMinimal, bom + "# comment\n" + kMinimal}) {
    CAPTURE(text);
    auto p = ipm::parse_cbf(text, "bom.cbf");
    REQUIRE_MESSAGE(p.has_value(), p.error().message);
    auto plain = ipm::parse_cbf(kMinimal, "minimal.cbf");
    REQUIRE(plain.has_value());
    CHECK(p->q == plain->q);
    CHECK(p->h == plain->h);
    CHECK(same_dense(p->G, Eigen::MatrixXd(plain->G)));
  }
  auto bad = ipm::parse_cbf(bom + "VER\n3\nFOO\n", "bom.cbf");
  REQUIRE_FALSE(bad.has_value());
  CHECK(bad.error().message.find("bom.cbf:3: unknown keyword 'FOO'") != std::string::npos);
}

TEST_CASE("ipm.cbf.line_ends_crlf_and_lone_cr") {
  // "\r\n" and a lone "\r" end lines as "\n" does: the same problem, and an error's line
  // number counts them (a lone-CR file was one line: "expected a keyword alone on its line").
  auto with = [](const std::string& eol) {
    std::string t;
    for (char c : std::string(kMinimal)) t += c == '\n' ? eol : std::string(1, c);
    return t;
  };
  auto plain = ipm::parse_cbf(kMinimal, "minimal.cbf");
  REQUIRE(plain.has_value());
  for (const std::string eol : {"\r\n", "\r"}) {
    CAPTURE(eol.size());
    auto p = ipm::parse_cbf(with(eol), "eol.cbf");
    REQUIRE_MESSAGE(p.has_value(), p.error().message);
    CHECK(p->q == plain->q);
    CHECK(p->h == plain->h);
    CHECK(same_dense(p->G, Eigen::MatrixXd(plain->G)));
    auto bad = ipm::parse_cbf("VER" + eol + "3" + eol + "FOO" + eol, "eol.cbf");
    REQUIRE_FALSE(bad.has_value());
    CHECK(bad.error().message.find("eol.cbf:3: unknown keyword 'FOO'") != std::string::npos);
  }
}

TEST_CASE("ipm.cbf.hand_written_mapping") {
  ipm::CbfInfo info;
  auto p = ipm::parse_cbf(kHandWritten, "hand.cbf", &info);
  REQUIRE_MESSAGE(p.has_value(), p.error().message);
  CHECK(info.maximize);
  CHECK(info.num_rotated == 1);
  CHECK(info.epigraph_variables.empty());        // y is also in the L= row: no epigraph
  CHECK(p->q == Eigen::Vector4d(-1, -1, 0, 0));  // MAX negates
  CHECK(p->objective_offset == -3.0);
  // Nonnegative rows: z >= 0 (variable cone first), then the L- row negated.
  CHECK(p->cones.nonneg == 2);
  CHECK(p->cones.soc == std::vector<int32_t>{4});
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(6, 4);
  Eigen::VectorXd h = Eigen::VectorXd::Zero(6);
  G(0, 3) = -1;              // -z + s = 0
  G(1, 0) = 1, G(1, 3) = 1;  // x0 + z + s = 0.5
  h(1) = 0.5;
  const double r = std::sqrt(0.5);  // QR (p, q) = (y, 1) -> ((p+q)/√2, (p-q)/√2)
  G(2, 2) = -r, h(2) = r;
  G(3, 2) = -r, h(3) = -r;
  G(4, 0) = -1, G(5, 1) = -1;
  CHECK(same_dense(p->G, G));
  CHECK((p->h - h).norm() == doctest::Approx(0).epsilon(1e-15));
  CHECK(same_dense(p->A, Eigen::RowVector4d(0, 0, 1, 0)));
  CHECK(p->b == Eigen::VectorXd::Constant(1, 1.0));
}

TEST_CASE("ipm.cbf.random_round_trip_is_exact") {
  for (uint32_t seed = 1; seed <= 30; ++seed) {
    CAPTURE(seed);
    const ipm::Problem p = random_problem(seed, /*with_quadratic=*/false);
    auto text = ipm::format_cbf(p);
    REQUIRE_MESSAGE(text.has_value(), text.error().message);
    auto back = ipm::parse_cbf(*text, "round_trip.cbf");
    REQUIRE_MESSAGE(back.has_value(), back.error().message);
    CHECK(back->same_pattern(p));
    CHECK(back->P.nonZeros() == 0);
    CHECK(back->q == p.q);
    CHECK(back->h == p.h);
    CHECK(back->b == p.b);
    CHECK(back->objective_offset == p.objective_offset);
    CHECK(Eigen::MatrixXd(back->G) == Eigen::MatrixXd(p.G));
    CHECK(Eigen::MatrixXd(back->A) == Eigen::MatrixXd(p.A));
    // Writing the read-back problem gives the same text (a fixed point).
    auto again = ipm::format_cbf(*back);
    REQUIRE(again.has_value());
    CHECK(*again == *text);
  }
}

TEST_CASE("ipm.cbf.file_round_trip") {
  const ipm::Problem p = random_problem(7, false);
  const std::string path = "cbf_test_file_round_trip.cbf";
  REQUIRE(ipm::write_cbf(p, path).has_value());
  auto back = ipm::read_cbf(path);
  REQUIRE_MESSAGE(back.has_value(), back.error().message);
  CHECK(back->same_pattern(p));
  CHECK(back->h == p.h);
  std::remove(path.c_str());
  auto missing = ipm::read_cbf("/nonexistent/dir/x.cbf");
  REQUIRE_FALSE(missing.has_value());
  CHECK(missing.error().code == bdflat::ErrorCode::kIo);
  CHECK(missing.error().message.find("/nonexistent/dir/x.cbf") != std::string::npos);
}

TEST_CASE("ipm.cbf.epigraph_of_quadratic_objective") {
  for (uint32_t seed = 40; seed < 46; ++seed) {
    CAPTURE(seed);
    const ipm::Problem p = random_problem(seed, /*with_quadratic=*/true);
    auto text = ipm::format_cbf(p);
    REQUIRE_MESSAGE(text.has_value(), text.error().message);
    ipm::CbfInfo info;
    auto back = ipm::parse_cbf(*text, "epi.cbf", &info, {.recover_quadratic_objective = false});
    REQUIRE_MESSAGE(back.has_value(), back.error().message);
    CHECK(info.epigraph_variables.empty());
    const int32_t n = p.num_variables();
    REQUIRE(back->num_variables() == n + 1);
    CHECK(back->q.head(n) == p.q);
    CHECK(back->q[n] == 1.0);
    REQUIRE(back->cones.soc.size() == p.cones.soc.size() + 1);
    // At w = ½x'Px the last (epigraph) cone point h - Gx lies on the cone boundary:
    // s0² - ||s_1:||² = 0 (independent of how P was factored).
    std::mt19937 rng(seed);
    std::normal_distribution<double> nd;
    Eigen::VectorXd x(n + 1);
    for (int32_t j = 0; j < n; ++j) x[j] = nd(rng);
    const Eigen::MatrixXd P = Eigen::MatrixXd(p.P).selfadjointView<Eigen::Upper>();
    x[n] = 0.5 * x.head(n).dot(P * x.head(n));
    const Eigen::VectorXd s = back->h - back->G * x;
    const int32_t d = back->cones.soc.back();
    const Eigen::VectorXd c = s.tail(d);
    CHECK(c[0] * c[0] - c.tail(d - 1).squaredNorm() ==
          doctest::Approx(0).epsilon(1e-12).scale(1 + c[0] * c[0]));
    CHECK(c[0] >= 0);
  }
}

TEST_CASE("ipm.cbf.quadratic_objective_read_back_as_p") {
  // write -> read with the default options: P comes back (to the rounding of its factor F,
  // P = F F'), everything else bit for bit, and the epigraph variable w = n is reported.
  for (uint32_t seed = 40; seed < 46; ++seed) {
    CAPTURE(seed);
    const ipm::Problem p = random_problem(seed, /*with_quadratic=*/true);
    ipm::CbfInfo info;
    auto back = ipm::parse_cbf(*ipm::format_cbf(p), "epi.cbf", &info);
    REQUIRE_MESSAGE(back.has_value(), back.error().message);
    const int32_t n = p.num_variables();
    REQUIRE(back->num_variables() == n);
    CHECK(info.epigraph_variables == std::vector<int64_t>{n});
    CHECK(info.num_rotated == 0);  // the QR cone became P, not an SOC
    const Eigen::MatrixXd P0(p.P), P1(back->P);
    CHECK(P1.triangularView<Eigen::StrictlyLower>().toDenseMatrix().isZero(0));
    CHECK((P1 - P0).cwiseAbs().maxCoeff() <= 1e-13 * P0.cwiseAbs().maxCoeff());
    CHECK(back->q == p.q);
    CHECK(back->h == p.h);
    CHECK(back->b == p.b);
    CHECK(back->cones.nonneg == p.cones.nonneg);
    CHECK(back->cones.soc == p.cones.soc);
    CHECK(back->objective_offset == p.objective_offset);
    CHECK(Eigen::MatrixXd(back->G) == Eigen::MatrixXd(p.G));
    CHECK(Eigen::MatrixXd(back->A) == Eigen::MatrixXd(p.A));
  }
}

TEST_CASE("ipm.cbf.quadratic_singular_and_indefinite") {
  ipm::Problem p = random_problem(3, false);
  const int32_t n = p.num_variables();
  REQUIRE(n >= 3);
  // Singular PSD: P = v v' on the first 3 variables (dense LDL' fallback).
  std::vector<Eigen::Triplet<double, int32_t>> t;
  const double v[3] = {1.0, -2.0, 0.5};
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) t.emplace_back(i, j, v[i] * v[j]);
  }
  p.P.resize(n, n);
  p.P.setFromTriplets(t.begin(), t.end());
  auto text = ipm::format_cbf(p);
  REQUIRE_MESSAGE(text.has_value(), text.error().message);
  auto back = ipm::parse_cbf(*text, "rank1.cbf");
  REQUIRE(back.has_value());
  CHECK(back->cones.soc.back() == 3);  // rank 1: (w, 1, v'x)
  // Indefinite P is rejected with a message.
  p.P.coeffRef(0, 1) = 10.0;
  auto bad = ipm::format_cbf(p);
  REQUIRE_FALSE(bad.has_value());
  CHECK(bad.error().message.find("PSD") != std::string::npos);
}

TEST_CASE("ipm.cbf.malformed_files_name_the_line") {
  struct Case {
    const char* text;
    const char* needle;
  };
  const std::string head = "VER\n3\nOBJSENSE\nMIN\n";  // lines 1-4
  const Case cases[] = {
      {"OBJSENSE\nMIN\n", "bad.cbf:1: the file must start with VER"},
      {"VER\n7\n", "bad.cbf:2: VER: unsupported version"},
      {"VER\n3\nFOO\n", "bad.cbf:3: unknown keyword 'FOO'"},
      {"VER\n3\nPSDVAR\n1\n2\n", "bad.cbf:3: unsupported CBF keyword 'PSDVAR'"},
      {"VER\n3\nOBJSENSE\nMIN\nOBJSENSE\nMAX\n", "bad.cbf:5: duplicate keyword 'OBJSENSE'"},
      {"VER\n3\nOBJSENSE\nLOW\n", "bad.cbf:4: OBJSENSE: expected MIN or MAX"},
      {"VAR\n3 1\nX 3\n", "bad.cbf:7: VAR: bad cone name 'X'"},
      {"VAR\n3 2\nF 1\nF 1\n", "bad.cbf:8: VAR: cone dimensions sum to 2 but header says 3"},
      {"VAR\n2 1\nF 3\n", "bad.cbf:7: VAR: cone dimensions exceed"},
      {"VAR\n3 1\nF 3\nCON\n1 1\nQR 1\n", "bad.cbf:10: CON: QR cone needs dimension >= 2"},
      {"VAR\n3 1\nF 3\nCON\n2 1\nL+ 2\nACOORD\n3\n0 0 1\n1 1 1\n",
       "bad.cbf:14: unexpected end of file in ACOORD (started at line 11)"},
      {"VAR\n3 1\nF 3\nCON\n2 1\nL+ 2\nACOORD\n1\n0 0\n", "bad.cbf:13: ACOORD: expected 3 fields"},
      {"VAR\n3 1\nF 3\nCON\n2 1\nL+ 2\nACOORD\n1\n2 0 1\n", "bad.cbf:13: ACOORD: row '2' not in"},
      {"VAR\n3 1\nF 3\nCON\n2 1\nL+ 2\nBCOORD\n1\n0 1.5x\n", "bad.cbf:13: BCOORD: bad number"},
      {"VAR\n3 1\nF 3\nOBJACOORD\n1\n3 1\n", "bad.cbf:10: OBJACOORD: index '3' not in [0, 3)"},
      {"ACOORD\n0\n", "bad.cbf:5: ACOORD before VAR"},
      {"VAR\n3 1\nF 3\nOBJACOORD\n1\n0 1\n1 1\n",
       "bad.cbf:11: expected a keyword alone on its line, found 2 fields"},
      {"", "bad.cbf:4: missing VAR"},
  };
  for (const Case& c : cases) {
    const std::string text =
        std::string(c.text).rfind("VER", 0) == 0 || std::string(c.text).rfind("OBJSENSE", 0) == 0
            ? std::string(c.text)
            : head + c.text;
    CAPTURE(text);
    auto p = ipm::parse_cbf(text, "bad.cbf");
    REQUIRE_FALSE(p.has_value());
    CHECK(p.error().code == bdflat::ErrorCode::kParse);
    CHECK_MESSAGE(p.error().message.find(c.needle) != std::string::npos, p.error().message);
  }
}

// --- the synthetic benchmark problem (bench/synthetic_socp.h) ---

TEST_CASE("ipm.cbf.synthetic_triangle_maps_match_svd") {
  std::mt19937 rng(11);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 50; ++trial) {
    std::array<Eigen::Vector2d, 3> p;
    for (auto& v : p) v = Eigen::Vector2d(nd(rng), nd(rng));
    if (std::abs((p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x()) <
        0.1)
      continue;
    const Eigen::Matrix2d F = Eigen::Matrix2d::NullaryExpr([&] { return nd(rng); });
    std::array<double, 3> l{}, l0{};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d d = p[(k + 2) % 3] - p[(k + 1) % 3];
      l[k] = (F * d).squaredNorm();
      l0[k] = d.squaredNorm();
    }
    const auto tm = bdflat::bench::triangle_maps(p);
    auto apply = [](const std::array<double, 3>& c, const std::array<double, 3>& x) {
      return c[0] * x[0] + c[1] * x[1] + c[2] * x[2];
    };
    CHECK(apply(tm.A, l0) == doctest::Approx(1.0).epsilon(1e-10));
    CHECK(std::abs(apply(tm.eta1, l0)) < 1e-10);
    CHECK(std::abs(apply(tm.eta2, l0)) < 1e-10);
    const double A = apply(tm.A, l), eta = std::hypot(apply(tm.eta1, l), apply(tm.eta2, l));
    const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(F).singularValues();
    CHECK(A + eta == doctest::Approx(sv[0] * sv[0]).epsilon(1e-9));
    CHECK(A - eta == doctest::Approx(sv[1] * sv[1]).epsilon(1e-9));
  }
}

TEST_CASE("ipm.cbf.synthetic_angle_gradients_match_finite_differences") {
  auto angles = [](const std::array<double, 3>& l) {
    std::array<double, 3> a{};
    for (int k = 0; k < 3; ++k) {
      const double x = l[k], y = l[(k + 1) % 3], z = l[(k + 2) % 3];
      a[k] = std::acos((y + z - x) / (2 * std::sqrt(y * z)));
    }
    return a;
  };
  const std::array<double, 3> l = {1.3, 0.9, 1.1};
  const auto g = bdflat::bench::angle_gradients(l);
  const auto a0 = angles(l);
  CHECK(a0[0] + a0[1] + a0[2] == doctest::Approx(M_PI).epsilon(1e-14));
  for (int j = 0; j < 3; ++j) {
    const double h = 1e-6;
    auto lp = l, lm = l;
    lp[j] += h, lm[j] -= h;
    const auto ap = angles(lp), am = angles(lm);
    for (int k = 0; k < 3; ++k) {
      CHECK(g[k][j] == doctest::Approx((ap[k] - am[k]) / (2 * h)).epsilon(1e-7));
    }
  }
}

TEST_CASE("ipm.cbf.synthetic_problem_shape_and_invariants") {
  bdflat::bench::SyntheticMesh mesh;
  const ipm::Problem p = bdflat::bench::make_synthetic_socp({.triangles = 200, .seed = 3}, &mesh);
  REQUIRE(p.validate().has_value());
  const int32_t k = bdflat::bench::synthetic_grid_size(200);  // 10 x 10 quads
  CHECK(k == 10);
  CHECK(mesh.triangles.size() == 200);
  CHECK(mesh.edges.size() == static_cast<size_t>(3 * k * k + 2 * k));  // Euler: E = V + F - 1
  CHECK(mesh.num_interior == (k - 1) * (k - 1));
  CHECK(p.num_variables() == static_cast<int32_t>(mesh.edges.size()) + 2);
  CHECK(p.cones.nonneg == 2 * mesh.num_interior);
  CHECK(p.cones.soc.size() == 400);
  // Scale invariance of angle sums [CLW16 §7.1]: J e0 = 0 at the original lengths.
  const ipm::SparseMatrix J = bdflat::bench::curvature_jacobian(mesh);
  Eigen::VectorXd e0(static_cast<Eigen::Index>(mesh.edges.size()));
  for (size_t i = 0; i < mesh.edges.size(); ++i) {
    e0[static_cast<Eigen::Index>(i)] =
        (mesh.vertices[mesh.edges[i][0]] - mesh.vertices[mesh.edges[i][1]]).squaredNorm();
  }
  CHECK((J * e0).lpNorm<Eigen::Infinity>() < 1e-12);
  // At x = (e0, t = 1, u = max|r|) every cone row is feasible: s = h - Gx in K.
  Eigen::VectorXd x(p.num_variables());
  x.head(e0.size()) = e0;
  x[e0.size()] = 1.0;
  x[e0.size() + 1] = p.h.head(p.cones.nonneg).cwiseAbs().maxCoeff();
  const Eigen::VectorXd s = p.h - p.G * x;
  CHECK(s.head(p.cones.nonneg).minCoeff() >= -1e-12);
  for (size_t c = 0; c < p.cones.soc.size(); ++c) {
    const Eigen::Index r = p.cones.nonneg + 3 * static_cast<Eigen::Index>(c);
    CHECK(std::abs(s[r]) < 1e-12);  // t - A = 0 and A - 1 = 0 at e0
    CHECK(s.segment(r + 1, 2).norm() < 1e-12);
  }
  // The CBF export of the generator round-trips exactly.
  auto text = ipm::format_cbf(p);
  REQUIRE(text.has_value());
  auto back = ipm::parse_cbf(*text, "synthetic.cbf");
  REQUIRE(back.has_value());
  CHECK(back->same_pattern(p));
  CHECK(Eigen::MatrixXd(back->G) == Eigen::MatrixXd(p.G));
  CHECK(back->h == p.h);
}

// --- solved with ipm::Solver ---

namespace {

// Solves p; requires a converged status (full or reduced accuracy) when `converged`.
ipm::Result solve(const ipm::Problem& p, bool converged = true) {
  ipm::Solver solver;
  auto r = solver.solve(p);
  REQUIRE_MESSAGE(r.has_value(), r.error().message);
  if (converged) {
    REQUIRE_MESSAGE((r->status == ipm::Status::kSolved || r->status == ipm::Status::kAlmostSolved),
                    ipm::to_string(r->status), " ", r->message);
  }
  return std::move(*r);
}

}  // namespace

TEST_CASE("ipm.cbf.solve_minimal_and_hand_written") {
  auto p = ipm::parse_cbf(kMinimal, "minimal.cbf");
  REQUIRE(p.has_value());
  const ipm::Result r = solve(*p);
  CHECK(std::abs(r.pcost) < 1e-6);
  CHECK(r.x[1] == doctest::Approx(2.0).epsilon(1e-6));

  ipm::CbfInfo info;
  auto h = ipm::parse_cbf(kHandWritten, "hand.cbf", &info);
  REQUIRE(h.has_value());
  const ipm::Result rh = solve(*h);
  const double value = -(rh.pcost + h->objective_offset);  // MAX: back to the file's sense
  CHECK(value == doctest::Approx(3.5 + std::sqrt(1.75)).epsilon(1e-6));
  CHECK(rh.x[0] == doctest::Approx(0.5).epsilon(1e-6));
  CHECK(rh.x[1] == doctest::Approx(std::sqrt(1.75)).epsilon(1e-6));
  CHECK(rh.x[2] == doctest::Approx(1.0).epsilon(1e-6));
}

TEST_CASE("ipm.cbf.read_back_problem_has_the_same_solution") {
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    CAPTURE(seed);
    const ipm::Problem p = random_problem(seed, false);
    auto back = ipm::parse_cbf(*ipm::format_cbf(p), "rt.cbf");
    REQUIRE(back.has_value());
    // Identical data: the solver must take the same path, converged or not.
    const ipm::Result a = solve(p, false), b = solve(*back, false);
    CHECK(a.status == b.status);
    CHECK(a.iterations == b.iterations);
    CHECK((a.x - b.x).norm() == 0.0);
    CHECK(a.pcost == b.pcost);
  }
  // The synthetic benchmark problem (small) through CBF.
  const ipm::Problem s = bdflat::bench::make_synthetic_socp({.triangles = 200, .seed = 2});
  auto sb = ipm::parse_cbf(*ipm::format_cbf(s), "synthetic.cbf");
  REQUIRE(sb.has_value());
  const ipm::Result a = solve(s), b = solve(*sb);
  CHECK(a.pcost == b.pcost);
  CHECK(a.iterations == b.iterations);
  CHECK(a.pcost >= 1.0);  // t >= σ1² >= σ2² >= 1
}

TEST_CASE("ipm.cbf.epigraph_problem_has_the_same_optimum") {
  for (uint32_t seed = 50; seed < 55; ++seed) {
    CAPTURE(seed);
    const ipm::Problem p = random_problem(seed, true);
    auto back = ipm::parse_cbf(*ipm::format_cbf(p), "epi.cbf");
    REQUIRE(back.has_value());
    const ipm::Result a = solve(p);
    const ipm::Result b = solve(*back);
    const int32_t n = p.num_variables();
    CHECK(b.pcost == doctest::Approx(a.pcost).epsilon(1e-6).scale(1 + std::abs(a.pcost)));
    // x is unique (P >= 0.1 I); the tolerance allows reduced-accuracy (almost solved) exits.
    CHECK((b.x.head(n) - a.x).norm() <= 2e-3 * (1 + a.x.norm()));
  }
}

// min x0 + c·w  s.t.  (2w, 0.5, x0 - 1, x1 + 2) ∈ QR (2·2w·0.5 >= (x0-1)² + (x1+2)²),
// x1 >= 0; the variables x0, w, x1 (w in the middle). With c = 3 the epigraph is the term
// 3/(2·2·0.5)·||z||² = 1.5·((x0-1)² + (x1+2)²): P = 3 I, q = (1 - 3, 6), offset 7.5 on
// (x0, x1), optimum x = (2/3, 0), value 2/3 + 1.5·(1/9 + 4) = 41/6.
std::string general_epigraph(double c) {
  return "VER\n3\nOBJSENSE\nMIN\nVAR\n3 2\nF 2\nL+ 1\nCON\n4 1\nQR 4\n"
         "OBJACOORD\n2\n0 1\n1 " +
         std::to_string(c) + "\nACOORD\n3\n0 1 2\n2 0 1\n3 2 1\nBCOORD\n3\n1 0.5\n2 -1\n3 2\n";
}

TEST_CASE("ipm.cbf.general_epigraph_is_recovered") {
  ipm::CbfInfo info;
  auto p = ipm::parse_cbf(general_epigraph(3), "general.cbf", &info);
  REQUIRE_MESSAGE(p.has_value(), p.error().message);
  CHECK(info.epigraph_variables == std::vector<int64_t>{1});
  REQUIRE(p->num_variables() == 2);
  CHECK(Eigen::MatrixXd(p->P).isApprox(3.0 * Eigen::Matrix2d::Identity(), 1e-15));
  CHECK((p->q - Eigen::Vector2d(-2, 6)).norm() <= 1e-14);
  CHECK(p->objective_offset == doctest::Approx(7.5).epsilon(1e-15));
  CHECK(p->cones.nonneg == 1);  // x1 >= 0 is all that is left
  CHECK(p->cones.soc.empty());
  const ipm::Result a = solve(*p);
  CHECK(a.pcost + p->objective_offset == doctest::Approx(41.0 / 6).epsilon(1e-7));
  CHECK(a.x[0] == doctest::Approx(2.0 / 3).epsilon(1e-6));
  // The epigraph form as written has the same optimum (an independent path: a QR cone).
  auto e = ipm::parse_cbf(general_epigraph(3), "general.cbf", nullptr,
                          {.recover_quadratic_objective = false});
  REQUIRE(e.has_value());
  REQUIRE(e->num_variables() == 3);
  const ipm::Result b = solve(*e);
  CHECK(b.pcost + e->objective_offset == doctest::Approx(41.0 / 6).epsilon(1e-7));
  // A cost <= 0 on w is no epigraph (w would not sit on the cone boundary): left as written.
  ipm::CbfInfo info2;
  auto neg = ipm::parse_cbf(general_epigraph(-3), "neg.cbf", &info2);
  REQUIRE(neg.has_value());
  CHECK(info2.epigraph_variables.empty());
  CHECK(neg->num_variables() == 3);
  CHECK(neg->cones.soc == std::vector<int32_t>{4});
}
