// Metric files: squared edge lengths e of a mesh (the unknowns of [CLW16 §3]), one line
// `v0 v1 l2` per edge (0-based mesh vertex indices, l2 printed with 17 significant digits,
// so a write/read round trip is exact), after a `# bdflat metric vertices N faces F edges E`
// header. Used by `bdflat param --save-metric / --initial-metric` to resume a long run.
// Invariant: a parsed metric has one finite positive value per edge of the given topology
// and satisfies the strict triangle inequality on every face.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::io {

// The file text for e (one value per edge of topo, in edge order).
[[nodiscard]] std::string format_metric(const mesh::Topology& topo, const Eigen::VectorXd& e);

// Writes format_metric(topo, e) to path (through path.tmp and a rename).
[[nodiscard]] Status write_metric(const std::string& path,
                                  const mesh::Topology& topo,
                                  const Eigen::VectorXd& e);

// Parses a metric file of topo; `source` names it in errors ("source:line: what"). Errors:
// a header whose counts differ from topo, a pair that is not an edge of topo (another
// mesh?), a duplicate or missing edge, a malformed line, a non-finite or non-positive value,
// a face whose lengths break the triangle inequality (naming the face and its lines).
[[nodiscard]] Expected<Eigen::VectorXd> parse_metric(std::string_view text,
                                                     const std::string& source,
                                                     const mesh::Topology& topo);

// Reads and parses the file at path.
[[nodiscard]] Expected<Eigen::VectorXd> read_metric(const std::string& path,
                                                    const mesh::Topology& topo);

}  // namespace bdflat::io
