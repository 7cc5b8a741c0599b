// CBF v3 reader (see cbf.h for the mapping; the writer: cbf_writer.cpp). It parses the text
// into raw CBF items (cones, coordinates) with line numbers, then maps all cones onto
// ipm::Problem rows through one selection matrix S:  G = S·A_ext, h = -S·b_ext, where
// A_ext stacks the constraint rows and the identity rows of the variables.
#include "ipm/cbf.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <vector>

namespace bdflat::ipm {
namespace {

using RowMajor = Eigen::SparseMatrix<double, Eigen::RowMajor, int32_t>;

enum class ConeKind { kFree, kNonneg, kNonpos, kZero, kQuad, kRotQuad };

struct ConeSpec {
  ConeKind kind = ConeKind::kFree;
  int64_t dim = 0;
  int64_t first_row = 0;  // first extended row (constraint i, or m + j for variable j)
};

struct RawCbf {
  int32_t version = 0;
  bool have_sense = false;
  bool maximize = false;
  int64_t n = -1;  // -1: VAR not seen
  int64_t m = 0;
  bool have_con = false;
  std::vector<ConeSpec> var_cones, con_cones;
  std::vector<std::pair<int64_t, double>> obja, bcoord;
  double objb = 0;
  std::vector<Eigen::Triplet<double, int32_t>> acoord;
};

// Line cursor over the text: skips blank lines and '#' comments, splits tokens.
class Lines {
 public:
  Lines(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}

  bool next(std::vector<std::string_view>* tokens) {
    while (pos_ < text_.size()) {
      // Lines end in "\n", "\r\n" or a lone "\r" (classic Mac OS), as src/io's readers split.
      size_t end = text_.find_first_of("\r\n", pos_);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view line = text_.substr(pos_, end - pos_);
      const bool crlf = end + 1 < text_.size() && text_[end] == '\r' && text_[end + 1] == '\n';
      pos_ = end + (crlf ? 2 : 1);
      ++line_no_;
      tokens->clear();
      size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        size_t j = i;
        while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
        if (j > i) tokens->push_back(line.substr(i, j - i));
        i = j;
      }
      if (tokens->empty() || (*tokens)[0][0] == '#') continue;
      return true;
    }
    return false;
  }
  [[nodiscard]] int64_t line() const { return line_no_; }
  [[nodiscard]] Error error(const std::string& msg) const {
    return make_error(ErrorCode::kParse, name_ + ":" + std::to_string(line_no_) + ": " + msg);
  }
  [[nodiscard]] Error eof_error(const std::string& what, int64_t start) const {
    return make_error(ErrorCode::kParse, name_ + ":" + std::to_string(line_no_) +
                                             ": unexpected end of file in " + what +
                                             " (started at line " + std::to_string(start) + ")");
  }

 private:
  std::string_view text_;
  std::string name_;
  size_t pos_ = 0;
  int64_t line_no_ = 0;
};

bool parse_int(std::string_view s, int64_t* out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && p == s.data() + s.size();
}

bool parse_double(std::string_view s, double* out) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(*out);
}

bool parse_cone_name(std::string_view s, ConeKind* kind) {
  if (s == "F")
    *kind = ConeKind::kFree;
  else if (s == "L+")
    *kind = ConeKind::kNonneg;
  else if (s == "L-")
    *kind = ConeKind::kNonpos;
  else if (s == "L=")
    *kind = ConeKind::kZero;
  else if (s == "Q")
    *kind = ConeKind::kQuad;
  else if (s == "QR")
    *kind = ConeKind::kRotQuad;
  else
    return false;
  return true;
}

constexpr int64_t kMaxIndex = 2000000000;  // int32 storage of the Problem

// Reads one line of exactly `count` tokens (after the keyword line).
::bdflat::Status expect_tokens(Lines& in,
                               std::vector<std::string_view>* tok,
                               size_t count,
                               const std::string& what,
                               int64_t start) {
  if (!in.next(tok)) return in.eof_error(what, start);
  if (tok->size() != count) {
    return in.error(what + ": expected " + std::to_string(count) + " fields, found " +
                    std::to_string(tok->size()));
  }
  return ok();
}

// "VAR"/"CON": header "total k", then k lines "CONE dim" summing to total.
::bdflat::Status read_cones(Lines& in,
                            const std::string& kw,
                            int64_t* total,
                            std::vector<ConeSpec>* cones) {
  const int64_t start = in.line();
  std::vector<std::string_view> tok;
  if (::bdflat::Status s = expect_tokens(in, &tok, 2, kw + " header", start); !s) return s;
  int64_t k = 0;
  if (!parse_int(tok[0], total) || !parse_int(tok[1], &k) || *total < 0 || k < 0 ||
      *total > kMaxIndex || k > *total) {
    return in.error(kw + " header: expected two nonnegative integers 'count cones'");
  }
  int64_t sum = 0;
  for (int64_t c = 0; c < k; ++c) {
    if (::bdflat::Status s = expect_tokens(in, &tok, 2, kw + " cone", start); !s) return s;
    ConeSpec spec;
    if (!parse_cone_name(tok[0], &spec.kind)) {
      return in.error(kw + ": bad cone name '" + std::string(tok[0]) +
                      "' (supported: F L+ L- L= Q QR)");
    }
    if (!parse_int(tok[1], &spec.dim) || spec.dim < 1 || spec.dim > kMaxIndex) {
      return in.error(kw + ": bad cone dimension '" + std::string(tok[1]) + "'");
    }
    if (spec.kind == ConeKind::kRotQuad && spec.dim < 2) {
      return in.error(kw + ": QR cone needs dimension >= 2");
    }
    spec.first_row = sum;
    sum += spec.dim;
    if (sum > *total) {
      return in.error(kw + ": cone dimensions exceed the declared total " + std::to_string(*total));
    }
    cones->push_back(spec);
  }
  if (sum != *total) {
    return in.error(kw + ": cone dimensions sum to " + std::to_string(sum) + " but header says " +
                    std::to_string(*total));
  }
  return ok();
}

// "OBJACOORD"/"BCOORD": count, then lines "index value" with index < bound.
::bdflat::Status read_vector(Lines& in,
                             const std::string& kw,
                             int64_t bound,
                             std::vector<std::pair<int64_t, double>>* out) {
  const int64_t start = in.line();
  std::vector<std::string_view> tok;
  if (::bdflat::Status s = expect_tokens(in, &tok, 1, kw + " count", start); !s) return s;
  int64_t count = 0;
  if (!parse_int(tok[0], &count) || count < 0) return in.error(kw + ": bad entry count");
  out->reserve(static_cast<size_t>(std::min<int64_t>(count, 1 << 24)));
  for (int64_t c = 0; c < count; ++c) {
    if (::bdflat::Status s = expect_tokens(in, &tok, 2, kw, start); !s) return s;
    int64_t i = 0;
    double v = 0;
    if (!parse_int(tok[0], &i) || i < 0 || i >= bound) {
      return in.error(kw + ": index '" + std::string(tok[0]) + "' not in [0, " +
                      std::to_string(bound) + ")");
    }
    if (!parse_double(tok[1], &v)) {
      return in.error(kw + ": bad number '" + std::string(tok[1]) + "'");
    }
    out->emplace_back(i, v);
  }
  return ok();
}

::bdflat::Status read_acoord(Lines& in, RawCbf* raw) {
  const int64_t start = in.line();
  std::vector<std::string_view> tok;
  if (::bdflat::Status s = expect_tokens(in, &tok, 1, "ACOORD count", start); !s) return s;
  int64_t count = 0;
  if (!parse_int(tok[0], &count) || count < 0) return in.error("ACOORD: bad entry count");
  raw->acoord.reserve(static_cast<size_t>(std::min<int64_t>(count, 1 << 26)));
  for (int64_t c = 0; c < count; ++c) {
    if (::bdflat::Status s = expect_tokens(in, &tok, 3, "ACOORD", start); !s) return s;
    int64_t i = 0, j = 0;
    double v = 0;
    if (!parse_int(tok[0], &i) || i < 0 || i >= raw->m) {
      return in.error("ACOORD: row '" + std::string(tok[0]) + "' not in [0, " +
                      std::to_string(raw->m) + ")");
    }
    if (!parse_int(tok[1], &j) || j < 0 || j >= raw->n) {
      return in.error("ACOORD: column '" + std::string(tok[1]) + "' not in [0, " +
                      std::to_string(raw->n) + ")");
    }
    if (!parse_double(tok[2], &v))
      return in.error("ACOORD: bad number '" + std::string(tok[2]) + "'");
    raw->acoord.emplace_back(static_cast<int32_t>(i), static_cast<int32_t>(j), v);
  }
  return ok();
}

// One keyword item; `tok` holds the keyword line.
::bdflat::Status read_item(Lines& in, std::string_view kw, RawCbf* raw) {
  std::vector<std::string_view> tok;
  const int64_t start = in.line();
  const std::string k(kw);
  if (kw == "VER") {
    if (::bdflat::Status s = expect_tokens(in, &tok, 1, "VER", start); !s) return s;
    int64_t v = 0;
    if (!parse_int(tok[0], &v) || v < 1 || v > 3) {
      return in.error("VER: unsupported version '" + std::string(tok[0]) + "' (1-3 accepted)");
    }
    raw->version = static_cast<int32_t>(v);
  } else if (kw == "OBJSENSE") {
    if (::bdflat::Status s = expect_tokens(in, &tok, 1, "OBJSENSE", start); !s) return s;
    if (tok[0] != "MIN" && tok[0] != "MAX") {
      return in.error("OBJSENSE: expected MIN or MAX, found '" + std::string(tok[0]) + "'");
    }
    raw->have_sense = true;
    raw->maximize = tok[0] == "MAX";
  } else if (kw == "VAR") {
    return read_cones(in, k, &raw->n, &raw->var_cones);
  } else if (kw == "CON") {
    raw->have_con = true;
    return read_cones(in, k, &raw->m, &raw->con_cones);
  } else if (kw == "OBJACOORD" || kw == "ACOORD") {
    if (raw->n < 0) return in.error(k + " before VAR");
    if (kw == "ACOORD" && !raw->have_con) return in.error("ACOORD before CON");
    return kw == "ACOORD" ? read_acoord(in, raw) : read_vector(in, k, raw->n, &raw->obja);
  } else if (kw == "BCOORD") {
    if (!raw->have_con) return in.error("BCOORD before CON");
    return read_vector(in, k, raw->m, &raw->bcoord);
  } else if (kw == "OBJBCOORD") {
    if (::bdflat::Status s = expect_tokens(in, &tok, 1, "OBJBCOORD", start); !s) return s;
    if (!parse_double(tok[0], &raw->objb)) {
      return in.error("OBJBCOORD: bad number '" + std::string(tok[0]) + "'");
    }
  } else {
    static const std::set<std::string_view> kUnsupported = {
        "INT",    "PSDVAR", "PSDCON", "OBJFCOORD", "FCOORD",
        "HCOORD", "DCOORD", "CHANGE", "POWCONES",  "POW*CONES"};
    if (kUnsupported.count(kw) != 0) return in.error("unsupported CBF keyword '" + k + "'");
    return in.error("unknown keyword '" + k + "'");
  }
  return ok();
}

::bdflat::Status parse_raw(std::string_view text, const std::string& name, RawCbf* raw) {
  Lines in(text, name);
  std::set<std::string> seen;
  std::vector<std::string_view> tok;
  while (in.next(&tok)) {
    if (tok.size() != 1) {
      return in.error("expected a keyword alone on its line, found " + std::to_string(tok.size()) +
                      " fields (more entries than the declared count?)");
    }
    const std::string kw(tok[0]);
    if (seen.empty() && kw != "VER") return in.error("the file must start with VER");
    if (!seen.insert(kw).second) return in.error("duplicate keyword '" + kw + "'");
    if (::bdflat::Status s = read_item(in, tok[0], raw); !s) return s;
  }
  const std::string where = name + ":" + std::to_string(in.line()) + ": ";
  if (seen.empty()) return make_error(ErrorCode::kParse, where + "empty file (no VER)");
  if (!raw->have_sense) return make_error(ErrorCode::kParse, where + "missing OBJSENSE");
  if (raw->n < 0) return make_error(ErrorCode::kParse, where + "missing VAR");
  if (raw->m + 2 * raw->n > kMaxIndex) {
    return make_error(ErrorCode::kParse, where + "problem too large for 32-bit indices");
  }
  return ok();
}

// Selection matrices S (G rows) and E (A rows) over the extended rows, see file header.
struct Selection {
  SparseMatrix S, E;
  int32_t nonneg = 0, rotated = 0;
  std::vector<int32_t> soc;
};

Selection select_rows(const std::vector<ConeSpec>& cones, int64_t ext_rows) {
  using Trip = Eigen::Triplet<double, int32_t>;
  std::vector<Trip> sel_g, sel_a;
  int32_t row_g = 0, row_a = 0, nonneg = 0, rotated = 0;
  std::vector<int32_t> soc;
  auto g = [&](int64_t src, double coef) {
    sel_g.emplace_back(row_g, static_cast<int32_t>(src), coef);
  };
  for (const ConeSpec& c : cones) {  // pass 1: orthant rows and equalities
    for (int64_t r = 0; r < c.dim; ++r) {
      const int64_t src = c.first_row + r;
      if (c.kind == ConeKind::kNonneg || c.kind == ConeKind::kNonpos) {
        g(src, c.kind == ConeKind::kNonneg ? -1.0 : 1.0);
        ++row_g;
        ++nonneg;
      } else if (c.kind == ConeKind::kZero) {
        sel_a.emplace_back(row_a++, static_cast<int32_t>(src), 1.0);
      }
    }
  }
  const double r2 = std::sqrt(0.5);
  for (const ConeSpec& c : cones) {  // pass 2: SOC blocks in order
    if (c.kind != ConeKind::kQuad && c.kind != ConeKind::kRotQuad) continue;
    int64_t r = 0;
    if (c.kind == ConeKind::kRotQuad) {  // ((p+q)/√2, (p-q)/√2) from rows (p, q), negated
      g(c.first_row, -r2), g(c.first_row + 1, -r2), ++row_g;
      g(c.first_row, -r2), g(c.first_row + 1, r2), ++row_g;
      r = 2;
      ++rotated;
    }
    for (; r < c.dim; ++r) g(c.first_row + r, -1.0), ++row_g;
    soc.push_back(static_cast<int32_t>(c.dim));
  }
  Selection out;
  out.S.resize(row_g, ext_rows);
  out.E.resize(row_a, ext_rows);
  out.S.setFromTriplets(sel_g.begin(), sel_g.end());
  out.E.setFromTriplets(sel_a.begin(), sel_a.end());
  out.nonneg = nonneg, out.rotated = rotated, out.soc = std::move(soc);
  return out;
}

// A rotated cone (α·w, β, z) ∈ QR (rows: α·w exactly, the constant β > 0, z = A_z x + b_z)
// whose variable w is free, appears in no other row and costs c > 0 in the minimized
// objective: 2αβ·w >= ||z||² is tight at every optimum, so the cone and w are the epigraph
// of the convex quadratic c/(2αβ)·||z||² (what format_cbf writes for P != 0).
struct Epigraph {
  size_t cone = 0;   // index in raw.con_cones
  int32_t w = 0;     // the epigraph variable
  double kappa = 0;  // c/(αβ): the term is ½κ||z||²
};

std::vector<Epigraph> find_epigraphs(const RawCbf& raw,
                                     const SparseMatrix& a_ext,
                                     const Vector& bext,
                                     const Vector& q) {
  std::vector<Epigraph> found;
  if (std::none_of(raw.con_cones.begin(), raw.con_cones.end(),
                   [](const ConeSpec& c) { return c.kind == ConeKind::kRotQuad && c.dim >= 3; })) {
    return found;  // no candidate: no row-major copy of A
  }
  const RowMajor rows = a_ext;  // only the constraint rows (< m) are read
  auto free_variable = [&](int64_t j) {
    for (const ConeSpec& c : raw.var_cones) {
      if (j >= c.first_row && j < c.first_row + c.dim) return c.kind == ConeKind::kFree;
    }
    return true;  // VAR cones cover every variable (parse_raw); not reached
  };
  std::vector<char> taken(static_cast<size_t>(raw.n), 0);
  for (size_t k = 0; k < raw.con_cones.size(); ++k) {
    const ConeSpec& c = raw.con_cones[k];
    if (c.kind != ConeKind::kRotQuad || c.dim < 3) continue;
    const int64_t r0 = c.first_row, r1 = r0 + 1;
    if (rows.outerIndexPtr()[r0 + 1] - rows.outerIndexPtr()[r0] != 1 ||
        rows.outerIndexPtr()[r1 + 1] != rows.outerIndexPtr()[r1] || bext[r0] != 0 ||
        !(bext[r1] > 0)) {
      continue;
    }
    const int32_t w = rows.innerIndexPtr()[rows.outerIndexPtr()[r0]];
    const double alpha = rows.valuePtr()[rows.outerIndexPtr()[r0]];
    if (!(alpha > 0) || !(q[w] > 0) || taken[static_cast<size_t>(w)] != 0 || !free_variable(w) ||
        a_ext.outerIndexPtr()[w + 1] - a_ext.outerIndexPtr()[w] != 1) {
      continue;  // w is also in another row (its column has one entry: row r0's)
    }
    taken[static_cast<size_t>(w)] = 1;
    found.push_back({k, w, q[w] / (alpha * bext[r1])});
  }
  return found;
}

// Replaces the epigraphs by P, q and the offset and deletes their variables (cbf.h).
void recover_quadratic(const std::vector<Epigraph>& epi,
                       const RawCbf& raw,
                       const SparseMatrix& a_ext,
                       const Vector& bext,
                       Problem* p) {
  using Trip = Eigen::Triplet<double, int32_t>;
  std::vector<Trip> zt;
  int32_t zr = 0;
  std::vector<char> drop(static_cast<size_t>(raw.n), 0);
  for (const Epigraph& e : epi) {
    const ConeSpec& c = raw.con_cones[e.cone];
    for (int64_t r = 2; r < c.dim; ++r) {
      zt.emplace_back(zr++, static_cast<int32_t>(c.first_row + r), std::sqrt(e.kappa));
    }
    drop[static_cast<size_t>(e.w)] = 1;
  }
  SparseMatrix Z(zr, a_ext.rows());
  Z.setFromTriplets(zt.begin(), zt.end());
  const SparseMatrix Az = Z * a_ext;  // √κ (A_z), the constant √κ b_z
  const Vector bz = Z * bext;
  std::vector<Trip> kt;  // keep: n x n' selection of the remaining variables
  int32_t kept = 0;
  for (int32_t j = 0; j < raw.n; ++j) {
    if (drop[static_cast<size_t>(j)] == 0) kt.emplace_back(j, kept++, 1.0);
  }
  SparseMatrix keep(static_cast<int32_t>(raw.n), kept);
  keep.setFromTriplets(kt.begin(), kt.end());
  const SparseMatrix az_kept = Az * keep;
  const SparseMatrix p_full = SparseMatrix(az_kept.transpose()) * az_kept;
  p->P = p_full.triangularView<Eigen::Upper>();
  p->q = keep.transpose() * p->q + az_kept.transpose() * bz;
  p->objective_offset += 0.5 * bz.squaredNorm();
  p->G = p->G * keep;
  p->A = p->A * keep;
  p->P.makeCompressed();
  p->G.makeCompressed();
  p->A.makeCompressed();
}

// Maps the raw cones onto Problem rows (see file header).
Problem build_problem(const RawCbf& raw, const CbfReadOptions& options, CbfInfo* info) {
  const int64_t m = raw.m, n = raw.n;
  std::vector<Eigen::Triplet<double, int32_t>> ext = raw.acoord;
  Vector bext = Vector::Zero(m + n);
  for (const auto& [i, v] : raw.bcoord) bext[i] += v;
  std::vector<ConeSpec> cones;  // variable cones (rows shifted by m), then constraint cones
  for (ConeSpec c : raw.var_cones) {
    c.first_row += m;
    cones.push_back(c);
    if (c.kind == ConeKind::kFree) continue;
    for (int64_t r = 0; r < c.dim; ++r) {
      ext.emplace_back(static_cast<int32_t>(c.first_row + r),
                       static_cast<int32_t>(c.first_row + r - m), 1.0);
    }
  }
  SparseMatrix a_ext(m + n, n);
  a_ext.setFromTriplets(ext.begin(), ext.end());
  Vector q = Vector::Zero(n);
  for (const auto& [j, v] : raw.obja) q[j] += v;
  if (raw.maximize) q = -q;
  const std::vector<Epigraph> epi = options.recover_quadratic_objective
                                        ? find_epigraphs(raw, a_ext, bext, q)
                                        : std::vector<Epigraph>{};
  for (size_t k = 0, e = 0; k < raw.con_cones.size(); ++k) {
    if (e < epi.size() && epi[e].cone == k) {
      ++e;  // replaced by P (recover_quadratic)
    } else {
      cones.push_back(raw.con_cones[k]);
    }
  }

  const Selection sel = select_rows(cones, m + n);

  Problem p;
  p.P.resize(n, n);
  p.q = q;
  p.objective_offset = raw.maximize ? -raw.objb : raw.objb;
  p.G = sel.S * a_ext;
  p.h = -(sel.S * bext);
  p.A = sel.E * a_ext;
  p.b = -(sel.E * bext);
  p.G.makeCompressed();
  p.A.makeCompressed();
  p.cones.nonneg = sel.nonneg;
  p.cones.soc = sel.soc;
  if (!epi.empty()) recover_quadratic(epi, raw, a_ext, bext, &p);
  if (info != nullptr) {
    info->version = raw.version;
    info->maximize = raw.maximize;
    info->num_variables = n;
    info->num_constraints = m;
    info->num_rotated = sel.rotated;
    info->epigraph_variables.clear();
    for (const Epigraph& e : epi) info->epigraph_variables.push_back(e.w);
    std::sort(info->epigraph_variables.begin(), info->epigraph_variables.end());
  }
  return p;
}

}  // namespace

Expected<Problem> parse_cbf(std::string_view text,
                            const std::string& source_name,
                            CbfInfo* info,
                            const CbfReadOptions& options) {
  // A UTF-8 byte order mark (Windows editors) is not part of CBF; kept, it glued itself to
  // the first token ("\xEF\xBB\xBFVER", or a comment read as data). src/io strips it alike.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  RawCbf raw;
  if (::bdflat::Status s = parse_raw(text, source_name, &raw); !s) return s.error();
  for (auto* list : {&raw.var_cones, &raw.con_cones}) {
    for (ConeSpec& c : *list) {  // Q^1 = {p >= 0}: treat as L+ (same set)
      if (c.kind == ConeKind::kQuad && c.dim == 1) c.kind = ConeKind::kNonneg;
    }
  }
  Problem p = build_problem(raw, options, info);
  if (::bdflat::Status s = p.validate(); !s) {
    return make_error(ErrorCode::kParse, source_name + ": " + s.error().message);
  }
  return p;
}

Expected<Problem> read_cbf(const std::string& path, CbfInfo* info, const CbfReadOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return make_error(ErrorCode::kIo, path + ": is a directory, not a file");
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return make_error(ErrorCode::kIo, path + ": cannot open for reading");
  std::string text;
  char buf[1 << 16];
  size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, got);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return make_error(ErrorCode::kIo, path + ": read error");
  return parse_cbf(text, path, info, options);
}

}  // namespace bdflat::ipm
