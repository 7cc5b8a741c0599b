// Cone prescriptions: per-vertex target angle sums theta-hat [CLW16 §7, Eq. 4:
// K = 2pi - sum(alpha) interior, pi - sum(alpha) boundary]. Reads (a) `Th_hat` files
// (one theta per vertex, file order) and (b) sparse `index value` lists, optionally
// 1-based and/or giving curvature K instead of theta; checks discrete Gauss-Bonnet
// sum_int (2pi - theta) + sum_bdry (pi - theta) = 2pi chi per component.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::io {

enum class ConeFormat {
  kAuto,    // one number per line and as many lines as vertices: Th_hat; two columns: sparse
  kThHat,   // one value per vertex, in vertex order
  kSparse,  // `<vertex index> <value>` per line
};
const char* to_string(ConeFormat format) noexcept;

struct ConeReadOptions {
  ConeFormat format = ConeFormat::kAuto;  // file layout
  bool one_based = false;                 // sparse indices count from 1 (OBJ numbering)
  bool values_are_curvature = false;     // values are K (2pi - theta interior, pi - theta boundary)
  bool renormalize = false;              // spread a small Gauss-Bonnet residual over the cones
  double renormalize_limit = 1e-4;       // residuals above this (radians) are errors even so
  double gauss_bonnet_tolerance = 1e-6;  // max |residual| per component (radians)
  // false: the targets are partial and need not satisfy Gauss-Bonnet (automatic cones added
  // later complete them); the residuals are still reported.
  bool check_gauss_bonnet = true;

  [[nodiscard]] Status validate() const;
};

struct ConeTargets {
  // Per vertex: target angle sum (radians). Quiet NaN where the vertex is free (a
  // boundary vertex the file does not give, a vertex it lists as "free", or an unreferenced
  // vertex).
  std::vector<double> theta_hat;
  std::vector<uint8_t> prescribed;        // 1 where theta_hat is a constraint (== !isnan)
  ConeFormat format = ConeFormat::kAuto;  // the layout actually read
  bool one_based = false;                 // sparse indices were read as 1-based
  bool values_are_curvature = false;      // the file's values were read as curvatures
  std::vector<size_t> source_line;        // per vertex: its line in the file (0 = not listed)
  mesh::Index num_prescribed = 0;
  mesh::Index num_free = 0;  // vertices the file lists as "free" (no target)
  // Cones: prescribed vertices whose target differs from the flat value (2pi interior,
  // pi boundary) by more than 1e-9.
  mesh::Index num_cones = 0;
  double min_cone_angle = 0;  // over cones; NaN if there are none
  double max_cone_angle = 0;
  // Per component sum(K_hat) - 2pi chi, after renormalization; NaN where some vertex is
  // free (Gauss-Bonnet cannot be checked exactly there).
  std::vector<double> component_residual;
  bool gauss_bonnet_checked = false;  // true iff every component could be checked
  double gauss_bonnet_residual = 0;   // max |component_residual| over checked components
  double renormalized_by = 0;         // max |residual| removed by renormalization (0 if none)
  // Warnings, including the convention hints: a sparse file whose values are all negative or
  // above 2pi (curvatures read as angles?), or whose indices are never 0 and reach the vertex
  // count (1-based read as 0-based?). The same hints are appended to an error they explain.
  std::vector<std::string> warnings;
};

// The convention a cone file was read with, in the words of the CLI options, e.g.
// "sparse '<vertex> <value>' lines, 0-based indices, values are angles (radians)" or
// "Th_hat (one angle per vertex, file order), renormalized by 3.2e-07".
[[nodiscard]] std::string describe_convention(const ConeTargets& cones);

// The first `max_count` cones (prescribed vertices whose target is not flat: 2pi interior,
// pi boundary) in vertex order.
[[nodiscard]] std::vector<mesh::Index> first_cones(const ConeTargets& cones,
                                                   const mesh::Topology& topology,
                                                   size_t max_count);

// An angle as degrees and multiple of pi: "270 deg = 1.5 pi".
[[nodiscard]] std::string angle_text(double radians);

// Errors: kIo (unreadable), kInvalidCones ("path:line: what", naming the vertex).
Expected<ConeTargets> read_cones(const std::string& path,
                                 const mesh::Topology& topology,
                                 const ConeReadOptions& options = ConeReadOptions{});
Expected<ConeTargets> parse_cones(std::string_view text,
                                  const std::string& source,
                                  const mesh::Topology& topology,
                                  const ConeReadOptions& options = ConeReadOptions{});

// In-memory targets (the library's theta_hat, NaN = free, any vertex): the checks a cone
// file gets after parsing (positive angles, Gauss-Bonnet with `options`' tolerance and
// renormalization), with `source` naming the input in messages. Errors: kInvalidCones.
Expected<ConeTargets> check_targets(std::vector<double> theta_hat,
                                    const std::string& source,
                                    const mesh::Topology& topology,
                                    const ConeReadOptions& options = ConeReadOptions{});
// The sparse cone file `bdflat cones` and `param --save-cones` write: `header` (lines, each
// written as "# line"), "# <vertex 0-based> <angle radians>", then one "v angle" line (17
// significant digits: doubles round-trip) per prescribed vertex except flat (2π) interior
// ones. read_cones reads it back exactly.
[[nodiscard]] std::string sparse_cone_text(const mesh::Topology& topology,
                                           const std::vector<double>& theta_hat,
                                           const std::vector<std::string>& header);

// Gauss-Bonnet residuals of per-vertex targets (NaN = free) on `topology`: per
// component sum_int (2pi - theta) + sum_bdry (pi - theta) - 2pi chi, NaN if a vertex of the
// component is free (its angle takes up the rest). Unreferenced vertices are ignored.
std::vector<double> gauss_bonnet_residuals(const mesh::Topology& topology,
                                           const std::vector<double>& theta_hat);

// Targets without a cone file: every referenced interior vertex flat (2pi), boundary and
// unreferenced vertices free (NaN). Error kInvalidCones when a closed component is not a
// torus (Gauss-Bonnet: a flat metric there needs cones); the message says what the cone
// curvatures must sum to, with an example, and to give a cone file (--cones FILE).
Expected<std::vector<double>> flat_targets(const mesh::Topology& topology);
// The same targets without the Gauss-Bonnet check (for callers that add cones to them, e.g.
// automatic cone placement).
std::vector<double> flat_interior_targets(const mesh::Topology& topology);

}  // namespace bdflat::io
