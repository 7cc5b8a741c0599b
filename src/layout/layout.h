// Layout of a flat cone metric [CLW16 §4.1, §7.2]: the cut mesh is developed into the
// plane triangle by triangle across uncut edges (a BFS spanning tree of its dual graph),
// each new vertex placed from its two placed neighbours and the squared lengths. For a
// flat metric whose cut passes through all cones the result is unique up to rigid motion
// and locally injective [CLW16 §3.3]; check_layout() measures how far that holds.
#pragma once

#include <string>
#include <vector>

#include "kernels/expected.h"
#include "layout/cut_mesh.h"
#include "mesh/mesh.h"

namespace bdflat::layout {

struct Settings {
  double component_gap_rel = 0.05;  // gap between component boxes / largest box extent
  double tol_length_rel = 1e-8;  // kValid needs max | |Δuv|² − ℓ² | / ℓ² <= this. A metric
                                 // flat only to δ rad per vertex closes with errors ~ the
                                 // defects enclosed × size / edge length (measured: 1e-6 on
                                 // horse.obj's seamless metric, flat to 8e-11 rad)
  double tol_angle_abs = 1e-8;  // kValid needs max |Σα − 2π| <= this (radians) at uncut
                                // interior vertices

  [[nodiscard]] Status validate() const;
};

enum class LayoutStatus {
  kValid,           // no flips, lengths reproduced, flat at every uncut interior vertex
  kInvalidMetric,   // some face's ℓ² violate the triangle inequality (placed degenerate)
  kFlipped,         // some face has signed UV area <= 0
  kLengthMismatch,  // some edge length (either side of a seam) is off by > tol_length_rel
  kNotFlat,         // some uncut interior vertex has |Σα − 2π| > tol_angle_abs: its UV
                    // one-ring winds ≠ 1 times (Σα of UV angles is 2πk; curvature of the
                    // metric itself shows up as kLengthMismatch at the closing face)
};
const char* to_string(LayoutStatus s) noexcept;

struct LayoutReport {
  LayoutStatus status = LayoutStatus::kValid;  // the first failing check, in enum order
  mesh::Index num_components = 0;
  mesh::Index num_invalid_metric_faces = 0;  // faces whose ℓ² fail metric::check_triangle
  mesh::Index num_flipped = 0;               // signed UV area < 0
  mesh::Index num_degenerate = 0;            // signed UV area == 0
  double max_length_error_rel = 0.0;  // max over faces f, sides k of | |Δuv|² − ℓ²_e | / ℓ²_e
  mesh::Index worst_length_edge = mesh::kInvalid;
  double max_seam_mismatch_rel = 0.0;  // max over cut edges | |Δuv_0|² − |Δuv_1|² | / ℓ²_e
  double max_angle_sum_error = 0.0;  // max |Σα − 2π| over uncut interior vertices (UV angles)
  mesh::Index worst_angle_vertex = mesh::kInvalid;
  std::string message;  // one line with the numbers above
};

struct Layout {
  std::vector<mesh::Vec2> uvs;  // per cut vertex (index = CutMesh cut-vertex id = OBJ vt)
  LayoutReport report;
};

// Lays out every component from ell_sq (one squared length per edge, > 0 and finite),
// placing its smallest face with corner 0 at the origin and corner 1 on the +u axis, all
// faces counter-clockwise, then developing it in BFS order across uncut edges. Components are
// translated into a row, left to right in component order, bounding boxes separated by
// component_gap_rel. Then check_layout(). Errors: kInvalidArgument for bad settings / sizes /
// lengths (naming the edge) or a cut that disconnects a component; kInvalidMesh if cut_mesh
// does not match topo.
Expected<Layout> layout_from_lengths(const mesh::Topology& topo,
                                     const CutMesh& cut_mesh,
                                     const std::vector<double>& ell_sq,
                                     const Settings& settings = {});

// The checks of LayoutReport for arbitrary UVs on the cut mesh (sizes as above).
Expected<LayoutReport> check_layout(const mesh::Topology& topo,
                                    const CutMesh& cut_mesh,
                                    const std::vector<double>& ell_sq,
                                    const std::vector<mesh::Vec2>& uvs,
                                    const Settings& settings = {});

namespace detail {
// Input checks shared by layout_from_lengths and check_layout.
[[nodiscard]] Status check_layout_inputs(const mesh::Topology& topo,
                                         const CutMesh& cut_mesh,
                                         const std::vector<double>& ell_sq);
// The last steps of every layout method: components arranged in a row (component c's box
// starts at (x_c, 0), x_c = Σ_{c' < c} (width_c' + gap · largest box extent)), then
// check_layout().
Expected<Layout> finish_layout(const mesh::Topology& topo,
                               const CutMesh& cm,
                               const std::vector<double>& ell_sq,
                               const Settings& settings,
                               std::vector<mesh::Vec2> uvs);
}  // namespace detail

}  // namespace bdflat::layout
