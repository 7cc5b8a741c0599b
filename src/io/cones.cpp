// Cone file reader (io/cones.h). Steps: tokenize non-comment lines, recognize the
// layout, collect the given value per vertex (range / duplicate / number checks with
// the line), convert curvature to angle, fill defaults (interior 2pi, boundary free),
// then Gauss-Bonnet per component (optionally renormalized over the cones).
#include "io/cones.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "io/text_scan.h"
#include "mesh/topology.h"

namespace bdflat::io {
namespace {

using detail::quote;
using mesh::Index;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFlatTolerance = 1e-9;

struct Record {
  size_t line;
  std::vector<std::string_view> tokens;
};

Error cone_error(const std::string& source, size_t line, const std::string& what) {
  return detail::error_at(ErrorCode::kInvalidCones, source, line, what);
}

// Convention hints of a sparse file, from its raw indices and values before any check, so
// that an error they explain (an index out of range, a negative angle, Gauss-Bonnet) can
// carry them. Each hint names the CLI option that would change the reading.
std::vector<std::string> convention_hints(const std::vector<Record>& recs,
                                          ConeFormat fmt,
                                          Index nv,
                                          const ConeReadOptions& opt) {
  std::vector<std::string> hints;
  if (fmt != ConeFormat::kSparse) return hints;
  int64_t lo = std::numeric_limits<int64_t>::max(), hi = std::numeric_limits<int64_t>::min();
  size_t values = 0, outside = 0;
  for (const Record& r : recs) {
    if (r.tokens.size() != 2) continue;
    int64_t raw = 0;
    if (detail::parse_int(r.tokens[0], &raw)) lo = std::min(lo, raw), hi = std::max(hi, raw);
    double x = 0;
    if (detail::parse_double(r.tokens[1], &x) && std::isfinite(x)) {
      ++values;
      outside += (x < 0 || x > 2.0 * M_PI) ? 1 : 0;
    }
  }
  if (!opt.values_are_curvature && values > 0 && outside == values) {
    hints.push_back("all " + std::to_string(values) +
                    " values are negative or above 2pi, which no cone angle is: if they are "
                    "curvatures (2pi - angle), add --cones-curvature");
  }
  if (!opt.one_based && lo >= 1 && hi == nv) {
    hints.push_back("the vertex indices are never 0 and reach " + std::to_string(nv) +
                    ", the vertex count: if they count from 1 (OBJ numbering), add "
                    "--cones-one-based");
  }
  if (opt.one_based && lo == 0) {
    hints.push_back("the file has vertex index 0, so it counts from 0: drop --cones-one-based");
  }
  return hints;
}

// An error of the file with the convention hints appended.
Error with_hints(Error e, const std::vector<std::string>& hints) {
  for (const std::string& h : hints) e.message += "; " + h;
  return e;
}

Expected<ConeFormat> detect_format(const std::vector<Record>& recs,
                                   const std::string& source,
                                   Index nv,
                                   ConeFormat requested) {
  if (requested != ConeFormat::kAuto) return requested;
  bool all_one = true, all_two = true;
  for (const Record& r : recs) {
    all_one &= r.tokens.size() == 1;
    all_two &= r.tokens.size() == 2;
    if (r.tokens.size() > 2) {
      return cone_error(
          source, r.line,
          "cannot recognize the cone file format: " + std::to_string(r.tokens.size()) +
              " columns (expected 1 for Th_hat or 2 for 'index value')");
    }
  }
  if (all_two && !recs.empty()) return ConeFormat::kSparse;
  if (all_one && recs.size() == static_cast<size_t>(nv)) return ConeFormat::kThHat;
  if (all_one) {
    return cone_error(source, recs.empty() ? 0 : recs.back().line,
                      "Th_hat file has " + std::to_string(recs.size()) +
                          " values but the mesh has " + std::to_string(nv) +
                          " vertices (one line per vertex expected)");
  }
  return cone_error(source, recs.front().line,
                    "cannot recognize the cone file format: lines have 1 and 2 columns mixed");
}

// A number, or the word "free" (NaN: the vertex gets no target; an interior one becomes a
// cone whose angle the parametrization chooses).
Status parse_value(
    const Record& r, std::string_view tok, const std::string& source, Index v, double* out) {
  if (tok == "free") {
    *out = kNaN;
    return ok();
  }
  if (!detail::parse_double(tok, out)) {
    return cone_error(source, r.line,
                      "vertex " + std::to_string(v) + ": non-numeric value " + quote(tok));
  }
  if (!std::isfinite(*out))
    return cone_error(source, r.line, "vertex " + std::to_string(v) + ": value is NaN/Inf");
  return ok();
}

// Fills given[v] (NaN = not in the file) and given_line[v].
Status collect(const std::vector<Record>& recs,
               ConeFormat fmt,
               const std::string& source,
               Index nv,
               bool one_based,
               std::vector<double>* given,
               std::vector<size_t>* given_line) {
  given->assign(static_cast<size_t>(nv), kNaN);
  given_line->assign(static_cast<size_t>(nv), 0);
  if (fmt == ConeFormat::kThHat) {
    if (recs.size() != static_cast<size_t>(nv)) {
      return cone_error(source, recs.empty() ? 0 : recs.back().line,
                        "Th_hat file has " + std::to_string(recs.size()) +
                            " values but the mesh has " + std::to_string(nv) + " vertices");
    }
    for (Index v = 0; v < nv; ++v) {
      const Record& r = recs[static_cast<size_t>(v)];
      if (r.tokens.size() != 1)
        return cone_error(source, r.line, "Th_hat line must hold exactly one value");
      if (auto s = parse_value(r, r.tokens[0], source, v, &(*given)[static_cast<size_t>(v)]); !s)
        return s;
      (*given_line)[static_cast<size_t>(v)] = r.line;
    }
    return ok();
  }
  for (const Record& r : recs) {
    if (r.tokens.size() != 2) {
      return cone_error(
          source, r.line,
          "expected '<vertex index> <value>', got " + std::to_string(r.tokens.size()) + " columns");
    }
    int64_t raw = 0;
    if (!detail::parse_int(r.tokens[0], &raw)) {
      return cone_error(source, r.line,
                        "missing or non-numeric vertex index " + quote(r.tokens[0]));
    }
    const int64_t v = one_based ? raw - 1 : raw;
    if (v < 0 || v >= nv) {
      return cone_error(source, r.line,
                        "vertex index " + std::to_string(raw) + " out of range (" +
                            (one_based ? "1-based, [1, " + std::to_string(nv) + "]"
                                       : "0-based, [0, " + std::to_string(nv) + ")") +
                            "; the mesh has " + std::to_string(nv) + " vertices)");
    }
    const auto sv = static_cast<size_t>(v);
    if ((*given_line)[sv] != 0) {
      return cone_error(source, r.line,
                        "vertex " + std::to_string(raw) + " given twice (first on line " +
                            std::to_string((*given_line)[sv]) + ")");
    }
    if (auto s = parse_value(r, r.tokens[1], source, static_cast<Index>(raw), &(*given)[sv]); !s)
      return s;
    (*given_line)[sv] = r.line;
  }
  return ok();
}

// Neumaier-compensated sum, so Gauss-Bonnet holds to ~1e-14 on 1e5 vertices.
struct Sum {
  double s = 0, c = 0;
  void add(double x) {
    const double t = s + x;
    c += std::fabs(s) >= std::fabs(x) ? (s - t) + x : (x - t) + s;
    s = t;
  }
  [[nodiscard]] double value() const { return s + c; }
};

double flat_angle(const mesh::Topology& topo, size_t v) {
  return topo.vertex_on_boundary[v] != 0 ? M_PI : 2.0 * M_PI;
}

// Per component: Σ K̂ over the prescribed vertices − 2πχ (K̂ = flat − θ̂ [CLW16 Eq. 4]), and
// the free (NaN) vertices it has, interior and on the boundary. Unreferenced vertices are
// ignored.
struct ComponentTally {
  Sum residual_without_free;
  int64_t free_interior = 0;
  bool free_boundary = false;
};

std::vector<ComponentTally> component_tally(const mesh::Topology& topo,
                                            const std::vector<double>& theta) {
  std::vector<ComponentTally> t(static_cast<size_t>(topo.num_components));
  const std::vector<Index> comp = mesh::vertex_components(topo);
  for (size_t v = 0; v < comp.size(); ++v) {
    if (comp[v] == mesh::kInvalid) continue;
    ComponentTally& c = t[static_cast<size_t>(comp[v])];
    if (!std::isnan(theta[v])) {
      c.residual_without_free.add(flat_angle(topo, v) - theta[v]);
    } else if (topo.vertex_on_boundary[v] != 0) {
      c.free_boundary = true;
    } else {
      ++c.free_interior;
    }
  }
  for (size_t c = 0; c < t.size(); ++c) {
    t[c].residual_without_free.add(-2.0 * M_PI * topo.component_euler[c]);
  }
  return t;
}

void cone_stats(const mesh::Topology& topo, ConeTargets* out) {
  out->num_prescribed = out->num_cones = 0;
  out->min_cone_angle = out->max_cone_angle = kNaN;
  for (size_t v = 0; v < out->theta_hat.size(); ++v) {
    if (out->prescribed[v] == 0) continue;
    ++out->num_prescribed;
    const double th = out->theta_hat[v];
    if (std::fabs(th - flat_angle(topo, v)) <= kFlatTolerance) continue;
    ++out->num_cones;
    out->min_cone_angle = std::isnan(out->min_cone_angle) ? th : std::min(out->min_cone_angle, th);
    out->max_cone_angle = std::isnan(out->max_cone_angle) ? th : std::max(out->max_cone_angle, th);
  }
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string fmt_angle(double th) { return fmt("%.9g", th); }

// Residuals above this (radians) are more than print rounding of the angles (17 digits of
// ~1e4 cones: ~1e-12); inside the tolerance they are spread over the cones even without
// --cones-renormalize.
constexpr double kSpreadAbove = 1e-9;

// Renormalization: theta_v += r_c / n_c on the n_c cones of component c, which removes
// the residual r_c exactly (each K_hat drops by r_c / n_c).
// `spread_only`: without --cones-renormalize, only the components whose residual is in
// (kSpreadAbove, min(tolerance, limit)]; the others are left to the tolerance check.
bool spreads(const ConeReadOptions& opt, double r) {
  return std::fabs(r) > kSpreadAbove &&
         std::fabs(r) <= std::min(opt.gauss_bonnet_tolerance, opt.renormalize_limit);
}

Status renormalize(const mesh::Topology& topo,
                   const ConeReadOptions& opt,
                   const std::string& source,
                   std::vector<double>* res,
                   ConeTargets* out,
                   bool spread_only) {
  const std::vector<Index> comp = mesh::vertex_components(topo);
  for (size_t c = 0; c < res->size(); ++c) {
    const double r = (*res)[c];
    if (std::isnan(r) || r == 0) continue;
    if (spread_only && !spreads(opt, r)) continue;
    if (std::fabs(r) > opt.renormalize_limit) {
      return make_error(ErrorCode::kInvalidCones,
                        source + ": Gauss-Bonnet residual " + fmt("%.3e", r) + " on component " +
                            std::to_string(c) + " is too large for --cones-renormalize (limit " +
                            fmt("%.1e", opt.renormalize_limit) +
                            " rad): the cone curvatures do not sum to 2pi*chi, this is not "
                            "print rounding");
    }
    std::vector<size_t> cones;
    for (size_t v = 0; v < comp.size(); ++v) {
      if (comp[v] == static_cast<Index>(c) && out->prescribed[v] != 0 &&
          std::fabs(out->theta_hat[v] - flat_angle(topo, v)) > kFlatTolerance) {
        cones.push_back(v);
      }
    }
    if (cones.empty()) continue;  // nothing to spread over; the tolerance check decides
    for (size_t v : cones) out->theta_hat[v] += r / static_cast<double>(cones.size());
    out->renormalized_by = std::max(out->renormalized_by, std::fabs(r));
  }
  *res = gauss_bonnet_residuals(topo, out->theta_hat);
  return ok();
}

// A closed component whose free vertices are all interior: their angles are fixed in total
// by Gauss-Bonnet (Σ_free K = 2πχ − Σ_prescribed K̂), and must be positive, so the total
// free angle 2π·n_free − Σ_free K must be > 0 (a sphere with one free vertex and every other
// at 2π has none: that vertex would need angle 0 [CLW16 Eq. 4]).
Status free_angles_have_room(const mesh::Topology& topo,
                             const std::string& source,
                             const std::vector<double>& theta) {
  const std::vector<ComponentTally> tally = component_tally(topo, theta);
  for (size_t c = 0; c < tally.size(); ++c) {
    const ComponentTally& t = tally[c];
    if (t.free_boundary || t.free_interior == 0) continue;
    // Σ_free K = 2πχ − Σ_prescribed K̂ = −residual.
    const double room =
        2.0 * M_PI * static_cast<double>(t.free_interior) + t.residual_without_free.value();
    if (!(room > 1e-9)) {
      return make_error(ErrorCode::kInvalidCones,
                        source + ": component " + std::to_string(c) + " has " +
                            std::to_string(t.free_interior) +
                            " free interior vertices whose angles Gauss-Bonnet fixes to sum to " +
                            fmt("%.6g", room) +
                            " (must be > 0): the prescribed angles are too "
                            "large for this surface");
    }
  }
  return ok();
}

// Each triangle's angle at v is below π, so no metric on this triangulation reaches a target
// angle of π·(faces around v) or more (e.g. an 11π cone needs at least 12 triangles around it).
// The error names the vertex and, when the file listed it, its line.
Status angles_fit_their_triangles(const mesh::Topology& topo,
                                  const std::string& source,
                                  const ConeTargets& c) {
  for (size_t v = 0; v < c.theta_hat.size(); ++v) {
    if (c.prescribed[v] == 0 || c.theta_hat[v] < M_PI) continue;  // below π: any vertex holds it
    const size_t faces = mesh::vertex_faces(topo, static_cast<Index>(v)).size();
    if (c.theta_hat[v] < M_PI * static_cast<double>(faces)) continue;
    const size_t line = v < c.source_line.size() ? c.source_line[v] : 0;
    const std::string what =
        "vertex " + std::to_string(c.one_based ? v + 1 : v) + ": target angle " +
        angle_text(c.theta_hat[v]) + " but only " + std::to_string(faces) +
        " triangles around it, each contributing less than pi: no flat metric on this "
        "triangulation has it (lower the angle or refine the mesh around the vertex)";
    if (line != 0) return cone_error(source, line, what);
    return make_error(ErrorCode::kInvalidCones, source + ": " + what);
  }
  return ok();
}

Status finish_gauss_bonnet(const mesh::Topology& topo,
                           const ConeReadOptions& opt,
                           const std::string& source,
                           ConeTargets* out) {
  if (auto s = angles_fit_their_triangles(topo, source, *out); !s) return s;
  std::vector<double> res = gauss_bonnet_residuals(topo, out->theta_hat);
  if (!opt.check_gauss_bonnet) {
    out->gauss_bonnet_checked = false;
    out->component_residual = std::move(res);
    cone_stats(topo, out);
    return ok();
  }
  if (auto s = free_angles_have_room(topo, source, out->theta_hat); !s) return s;
  // A residual inside the tolerance but above print rounding would keep the metric from
  // ever becoming flat (max |K - K0| >= residual / cones, against the SCP's 1e-10): it is
  // spread over the cones as --cones-renormalize would, with a warning.
  const bool spread = !opt.renormalize && std::any_of(res.begin(), res.end(), [&](double r) {
    return !std::isnan(r) && spreads(opt, r);
  });
  if (opt.renormalize || spread) {
    if (auto s = renormalize(topo, opt, source, &res, out, !opt.renormalize); !s) return s;
  }
  if (spread && out->renormalized_by > 0) {
    out->warnings.push_back(source + ": Gauss-Bonnet residual " +
                            fmt("%.3e", out->renormalized_by) +
                            " rad (inside --cones-tolerance) spread over the cones: the map "
                            "could not become flat with it");
  }
  out->gauss_bonnet_checked = true;
  out->gauss_bonnet_residual = 0;
  for (size_t c = 0; c < res.size(); ++c) {
    if (std::isnan(res[c])) {
      out->gauss_bonnet_checked = false;
      out->warnings.push_back(source + ": Gauss-Bonnet cannot be checked exactly on component " +
                              std::to_string(c) +
                              ": some of its vertices are free (not prescribed)");
      continue;
    }
    if (std::fabs(res[c]) > opt.gauss_bonnet_tolerance) {
      const double chi = topo.component_euler[c];
      const bool can_renormalize = !opt.renormalize && std::fabs(res[c]) <= opt.renormalize_limit;
      return make_error(
          ErrorCode::kInvalidCones,
          source + ": Gauss-Bonnet violated on component " + std::to_string(c) +
              " (chi = " + std::to_string(int(chi)) +
              "): the target curvatures (2pi - angle, pi - angle on the boundary) sum to " +
              fmt("%.17g", res[c] + 2 * M_PI * chi) + " but must sum to 2pi*chi = " +
              fmt("%.17g", 2 * M_PI * chi) + "; the residual " + fmt("%.3e", res[c]) +
              " exceeds --cones-tolerance " + fmt("%.1e", opt.gauss_bonnet_tolerance) +
              (can_renormalize ? " (a print-rounding residual like this one can be spread over "
                                 "the cones with --cones-renormalize)"
                               : ""));
    }
    out->gauss_bonnet_residual = std::max(out->gauss_bonnet_residual, std::fabs(res[c]));
  }
  out->component_residual = std::move(res);
  cone_stats(topo, out);
  return ok();
}

}  // namespace

const char* to_string(ConeFormat format) noexcept {
  switch (format) {
    case ConeFormat::kAuto:
      return "auto";
    case ConeFormat::kThHat:
      return "th_hat";
    case ConeFormat::kSparse:
      return "sparse";
  }
  return "?";
}

Status ConeReadOptions::validate() const {
  if (!(gauss_bonnet_tolerance >= 0) || !std::isfinite(gauss_bonnet_tolerance)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "gauss_bonnet_tolerance must be finite and >= 0");
  }
  if (!(renormalize_limit >= 0) || !std::isfinite(renormalize_limit)) {
    return make_error(ErrorCode::kInvalidArgument, "renormalize_limit must be finite and >= 0");
  }
  return ok();
}

std::string sparse_cone_text(const mesh::Topology& topo,
                             const std::vector<double>& theta_hat,
                             const std::vector<std::string>& header) {
  std::string s;
  for (const std::string& line : header) s += "# " + line + "\n";
  s += "# <vertex 0-based> <angle radians>\n";
  char buf[64];
  for (size_t v = 0; v < theta_hat.size(); ++v) {
    if (std::isnan(theta_hat[v])) continue;
    if (topo.vertex_on_boundary[v] == 0 && theta_hat[v] == 2.0 * M_PI) continue;
    std::snprintf(buf, sizeof buf, "%zu %.17g\n", v, theta_hat[v]);
    s += buf;
  }
  return s;
}

std::vector<double> gauss_bonnet_residuals(const mesh::Topology& topo,
                                           const std::vector<double>& theta_hat) {
  std::vector<double> res;
  for (const ComponentTally& t : component_tally(topo, theta_hat)) {
    const bool has_free = t.free_boundary || t.free_interior > 0;  // its angle takes the rest
    res.push_back(has_free ? kNaN : t.residual_without_free.value());
  }
  return res;
}

std::vector<double> flat_interior_targets(const mesh::Topology& topo) {
  std::vector<double> theta(static_cast<size_t>(topo.num_vertices), 2.0 * M_PI);
  for (size_t v = 0; v < theta.size(); ++v) {
    if (topo.vertex_on_boundary[v] != 0 || topo.vertex_referenced[v] == 0) theta[v] = kNaN;
  }
  return theta;
}

Expected<std::vector<double>> flat_targets(const mesh::Topology& topo) {
  std::vector<double> theta = flat_interior_targets(topo);
  const std::vector<double> res = gauss_bonnet_residuals(topo, theta);
  for (size_t c = 0; c < res.size(); ++c) {
    if (!std::isfinite(res[c]) || std::abs(res[c]) <= 1e-6) continue;
    // Closed, not a torus: the cone curvatures must make up -res = 2pi chi [CLW16 Eq. 4].
    const int chi = static_cast<int>(topo.component_euler[c]);
    const std::string surface =
        chi == 2 ? "a sphere" : "genus " + std::to_string(topo.component_genus[c]);
    const std::string example =
        chi == 2
            ? "e.g. 8 cones of angle 3pi/2, each of curvature pi/2, like a cube's corners"
            : "e.g. " + std::to_string(-4 * chi) + " cones of angle 5pi/2, each of curvature -pi/2";
    return make_error(ErrorCode::kInvalidCones,
                      "no --cones given, but component " + std::to_string(c) +
                          " is a closed surface (" + surface + ", chi = " + std::to_string(chi) +
                          ") with no flat metric without cones: by Gauss-Bonnet the cone "
                          "curvatures (2pi - angle) must sum to 2pi*chi = " +
                          std::to_string(2 * chi) + "pi (" + fmt("%.6g", 2 * M_PI * chi) + "), " +
                          example +
                          ". Give the cone angles with --cones FILE, or let bdflat place them with "
                          "--auto-cones ('bdflat info MESH --cones "
                          "FILE' checks a file)");
  }
  return theta;
}

std::string describe_convention(const ConeTargets& c) {
  std::string text;
  if (c.format == ConeFormat::kThHat) {
    text = "Th_hat (one value per vertex, file order)";
  } else {
    text = std::string("sparse '<vertex> <value>' lines, ") +
           (c.one_based ? "1-based indices (--cones-one-based)" : "0-based indices");
  }
  text += c.values_are_curvature ? ", values are curvatures 2pi - angle (--cones-curvature)"
                                 : ", values are angles (radians)";
  if (c.renormalized_by > 0) {
    text += ", renormalized by " + fmt("%.3e", c.renormalized_by) + " rad (--cones-renormalize)";
  }
  return text;
}

std::vector<Index> first_cones(const ConeTargets& c, const mesh::Topology& topo, size_t n) {
  std::vector<Index> out;
  for (size_t v = 0; v < c.theta_hat.size() && out.size() < n; ++v) {
    if (c.prescribed[v] != 0 && std::fabs(c.theta_hat[v] - flat_angle(topo, v)) > kFlatTolerance)
      out.push_back(static_cast<Index>(v));
  }
  return out;
}

std::string angle_text(double radians) {
  return fmt("%.6g deg", radians * 180.0 / M_PI) + fmt(" = %.6g pi", radians / M_PI);
}

Expected<ConeTargets> parse_cones(std::string_view text,
                                  const std::string& source,
                                  const mesh::Topology& topo,
                                  const ConeReadOptions& opt) {
  if (auto s = opt.validate(); !s) return s.error();
  std::vector<Record> recs;
  detail::LineCursor cursor(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  while (cursor.next(&line)) {
    detail::split_tokens(line, &tok);
    if (!tok.empty()) recs.push_back({cursor.line_number(), tok});
  }
  if (recs.empty()) return make_error(ErrorCode::kInvalidCones, source + ": empty cone file");
  const Index nv = topo.num_vertices;
  auto fmt = detect_format(recs, source, nv, opt.format);
  if (!fmt) return fmt.error();
  const std::vector<std::string> hints = convention_hints(recs, *fmt, nv, opt);
  std::vector<double> given;
  std::vector<size_t> given_line;
  if (auto s = collect(recs, *fmt, source, nv, opt.one_based, &given, &given_line); !s)
    return with_hints(s.error(), hints);

  ConeTargets out;
  out.format = *fmt;
  out.one_based = opt.one_based && *fmt == ConeFormat::kSparse;
  out.values_are_curvature = opt.values_are_curvature;
  out.theta_hat.assign(static_cast<size_t>(nv), kNaN);
  out.prescribed.assign(static_cast<size_t>(nv), 0);
  size_t unreferenced_given = 0;
  for (size_t v = 0; v < static_cast<size_t>(nv); ++v) {
    if (topo.vertex_referenced[v] == 0) {
      unreferenced_given += (given_line[v] != 0 && *fmt == ConeFormat::kSparse) ? 1 : 0;
      continue;
    }
    double th = given[v];
    if (std::isnan(th) && given_line[v] != 0) {  // listed as "free"
      out.num_free += 1;
      continue;
    }
    if (std::isnan(th)) {
      if (topo.vertex_on_boundary[v] != 0) continue;  // free boundary vertex
      th = 2.0 * M_PI;                                // unlisted interior: flat
    } else if (opt.values_are_curvature) {
      th = flat_angle(topo, v) - th;  // theta = 2pi - K (interior), pi - K (boundary)
    }
    if (!(th > 0)) {
      return with_hints(
          cone_error(source, given_line[v],
                     "vertex " + std::to_string(opt.one_based ? v + 1 : v) + ": target angle " +
                         fmt_angle(th) + " must be positive" +
                         (opt.values_are_curvature ? " (the curvature given is above the flat "
                                                     "angle)"
                                                   : "")),
          hints);
    }
    out.theta_hat[v] = th;
    out.prescribed[v] = 1;
  }
  if (unreferenced_given != 0) {
    out.warnings.push_back(source + ": " + std::to_string(unreferenced_given) +
                           " listed vertices are not referenced by any face (ignored)");
  }
  out.source_line = std::move(given_line);
  if (auto s = finish_gauss_bonnet(topo, opt, source, &out); !s)
    return with_hints(s.error(), hints);
  for (const std::string& h : hints) out.warnings.push_back(source + ": " + h);
  return out;
}

Expected<ConeTargets> check_targets(std::vector<double> theta_hat,
                                    const std::string& source,
                                    const mesh::Topology& topo,
                                    const ConeReadOptions& opt) {
  if (auto s = opt.validate(); !s) return s.error();
  const auto nv = static_cast<size_t>(topo.num_vertices);
  if (theta_hat.size() != nv) {
    return make_error(ErrorCode::kInvalidCones, source + ": " + std::to_string(theta_hat.size()) +
                                                    " values for " + std::to_string(nv) +
                                                    " vertices");
  }
  ConeTargets out;
  out.format = ConeFormat::kThHat;
  out.prescribed.assign(nv, 0);
  for (size_t v = 0; v < nv; ++v) {
    if (topo.vertex_referenced[v] == 0) theta_hat[v] = kNaN;
    if (std::isnan(theta_hat[v])) continue;
    if (!(theta_hat[v] > 0) || !std::isfinite(theta_hat[v])) {
      return make_error(ErrorCode::kInvalidCones,
                        source + ": vertex " + std::to_string(v) + ": target angle " +
                            std::to_string(theta_hat[v]) + " must be positive");
    }
    out.prescribed[v] = 1;
  }
  out.theta_hat = std::move(theta_hat);
  if (auto s = finish_gauss_bonnet(topo, opt, source, &out); !s) return s.error();
  return out;
}

Expected<ConeTargets> read_cones(const std::string& path,
                                 const mesh::Topology& topology,
                                 const ConeReadOptions& options) {
  auto text = detail::read_file(path);
  if (!text) return text.error();
  return parse_cones(*text, path, topology, options);
}

}  // namespace bdflat::io
