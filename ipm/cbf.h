// Conic Benchmark Format (CBF, version 3) reader and writer for ipm::Problem
// [Fri14: Friberg 2014, "The Conic Benchmark Format"; docs/design.md §5.3].
// CBF states constraints as  A_cbf x + b_cbf ∈ K  (ECOS form: G = -A_cbf, h = b_cbf).
// Invariant: write_cbf -> read_cbf reproduces q, G, h, A, b, cones, objective_offset
// bit for bit when P = 0 (numbers are written with %.17g).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "ipm/problem.h"
#include "kernels/expected.h"

namespace bdflat::ipm {

// What a CBF file said beyond the Problem itself.
struct CbfInfo {
  int32_t version = 0;          // VER of the file (1..3 accepted)
  bool maximize = false;        // OBJSENSE MAX: the Problem minimizes -g_obj (q, offset negated)
  int64_t num_variables = 0;    // scalar CBF variables (== Problem::num_variables())
  int64_t num_constraints = 0;  // scalar CBF constraint rows (before mapping)
  int32_t num_rotated = 0;      // QR cones mapped onto Q (see read_cbf)
};

// Writes `problem` as CBF v3: VAR "F n"; CON lists the nonnegative rows of G as one L+
// block, then one "Q dim" line per SOC, then the rows of A as one L= block.
// ACOORD = -G (rows 0..m-1) and A (rows m..m+p-1); BCOORD = h and -b.
// A quadratic objective P != 0 is written in epigraph form: one extra variable w
// (index n), objective w + q'x, and  ½x'Px <= w  as the rotated cone
// (w, 1, F'x) ∈ QR^{r+2} (2·w·1 >= ||F'x||²) with P = F F' (sparse Cholesky on the
// variables with P_jj != 0, dense pivoted LDL' fallback for singular PSD P up to 4000
// such variables). Reading that file back gives the epigraph problem: n+1 variables,
// P = 0, same optimal value. Fails (kInvalidArgument) if P is not PSD or the problem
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
// Errors (kParse) name "<source>:<line>": unknown or unsupported keyword, duplicate
// keyword, bad cone name or dimension, counts or dims that do not sum, indices out of
// range, malformed numbers, truncated file; (kIo) when the file cannot be read.
[[nodiscard]] Expected<Problem> read_cbf(const std::string& path, CbfInfo* info = nullptr);
[[nodiscard]] Expected<Problem> parse_cbf(std::string_view text,
                                          const std::string& source_name,
                                          CbfInfo* info = nullptr);

}  // namespace bdflat::ipm
