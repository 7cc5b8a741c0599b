// Conic Benchmark Format (CBF, version 3) reader and writer for ipm::Problem
// [Fri14: Friberg 2014, "The Conic Benchmark Format"; docs/design.md §5.3].
// CBF states constraints as  A_cbf x + b_cbf ∈ K  (ECOS form: G = -A_cbf, h = b_cbf).
// Invariant: write_cbf -> read_cbf reproduces q, G, h, A, b, cones, objective_offset
// bit for bit when P = 0 (numbers are written with %.17g).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ipm/problem.h"
#include "kernels/expected.h"

namespace bdflat::ipm {

// What a CBF file said beyond the Problem itself.
struct CbfInfo {
  int32_t version = 0;          // VER of the file (1..3 accepted)
  bool maximize = false;        // OBJSENSE MAX: the Problem minimizes -g_obj (q, offset negated)
  int64_t num_variables = 0;    // scalar CBF variables (== Problem::num_variables())
  int64_t num_constraints = 0;  // scalar CBF constraint rows (before mapping)
  int32_t num_rotated = 0;      // QR cones mapped onto Q (see read_cbf; not those read as P)
  // Variables of the file (0-based, ascending) that were epigraphs of a quadratic objective
  // and are not in the Problem (CbfReadOptions::recover_quadratic_objective); the Problem's
  // variables are the file's others, in order. Empty: the Problem has the file's variables.
  std::vector<int64_t> epigraph_variables;
};

struct CbfReadOptions {
  // Recognize the epigraph of a convex quadratic — a QR cone (α·w, β, z), α, β > 0, over a
  // free variable w that appears in no other row and has a positive cost c — and read it as
  // the objective term c/(2αβ)·||z||² (into P, q and the offset) without w and the cone.
  // Exact at every optimum (the cone is tight there); the form write_cbf gives P != 0, so
  // write -> read returns P (to rounding of its factor) and the IPM solves the problem the
  // writer had: our normal-equation blocks are dense per cone, and the epigraph cone of a
  // quadratic over all n variables would need n² of them (an SCP subproblem at 100K faces:
  // 145K edges). false: the epigraph problem as written (n + 1 variables, P = 0).
  bool recover_quadratic_objective = true;
};

// Writes `problem` as CBF v3: VAR "F n"; CON lists the nonnegative rows of G as one L+
// block, then one "Q dim" line per SOC, then the rows of A as one L= block.
// ACOORD = -G (rows 0..m-1) and A (rows m..m+p-1); BCOORD = h and -b.
// A quadratic objective P != 0 is written in epigraph form: one extra variable w
// (index n), objective w + q'x, and  ½x'Px <= w  as the rotated cone
// (w, 1, F'x) ∈ QR^{r+2} (2·w·1 >= ||F'x||²) with P = F F' (sparse Cholesky on the
// variables with P_jj != 0, dense pivoted LDL' fallback for singular PSD P up to 4000
// such variables). Reading that file back gives P again (CbfReadOptions), or with
// recover_quadratic_objective off the epigraph problem: n+1 variables, P = 0, same optimal
// value. Fails (kInvalidArgument) if P is not PSD or the problem
// is invalid, (kIo) if the file cannot be written.
::bdflat::Status write_cbf(const Problem& problem, const std::string& path);
[[nodiscard]] Expected<std::string> format_cbf(const Problem& problem);

// Reads a CBF file (VER 1-3): OBJSENSE, VAR, CON, OBJACOORD, OBJBCOORD, ACOORD, BCOORD,
// '#' comment lines, blank lines. Cones F, L+, L-, L=, Q, QR for variables and
// constraints. Mapping onto  G x + s = h, s ∈ R+^l × Q..., A x = b:
//  * every cone refers to affine rows g = a x + b (a constraint row, or x_j for a
//    variable cone); L+ rows give G = -a, h = b; L- rows G = a, h = -b; L= rows
//    A = a, b = -b; F rows are dropped; Q cones give G = -a, h = b.
//  * QR (p, q, z): 2pq >= ||z||², p,q >= 0  <=>  ((p+q)/√2, (p-q)/√2, z) ∈ Q
//    (an orthogonal map: ((p+q)² - (p-q)²)/2 = 2pq), applied to the rows of a and b.
//  * row order in the Problem: all nonnegative rows first, then the SOC blocks; each
//    group in file order, variable cones before constraint cones.
//  * duplicate coordinates are summed. MAX negates q and the offset.
//  * epigraphs of convex quadratics become P (CbfReadOptions), their variables removed.
// Errors (kParse) name "<source>:<line>": unknown or unsupported keyword, duplicate
// keyword, bad cone name or dimension, counts or dims that do not sum, indices out of
// range, malformed numbers, truncated file; (kIo) when the file cannot be read.
[[nodiscard]] Expected<Problem> read_cbf(const std::string& path,
                                         CbfInfo* info = nullptr,
                                         const CbfReadOptions& options = {});
[[nodiscard]] Expected<Problem> parse_cbf(std::string_view text,
                                          const std::string& source_name,
                                          CbfInfo* info = nullptr,
                                          const CbfReadOptions& options = {});

}  // namespace bdflat::ipm
