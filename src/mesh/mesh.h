// Mesh: the raw triangle soup as read from a file (positions, faces, optional
// per-corner UVs of an OBJ), and Topology: its compact halfedge connectivity.
// Connectivity is kept apart from geometry (lengths live in metric/).
//
// Halfedge convention (used by every module, do not change):
//   halfedge h = 3*f + k is the halfedge of face f OPPOSITE corner k; it runs from
//   corner (k+1)%3 to corner (k+2)%3, so next(h) = 3*f + (k+1)%3.
//   face_edges[f][k] = edge opposite corner k (the edge of halfedge 3f+k).
//   For squared lengths l[f][k] = e[face_edges[f][k]], corner angle k is opposite l[k].
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace bdflat::mesh {

using Index = int32_t;
using Vec3 = std::array<double, 3>;
using Vec2 = std::array<double, 2>;
using Tri = std::array<Index, 3>;

struct Mesh {
  std::vector<Vec3> positions;        // one per vertex, file order
  std::vector<Tri> faces;             // 0-based vertex indices, file order, counter-clockwise
  std::vector<Vec2> uvs;              // OBJ `vt`, empty if none
  std::vector<Tri> face_uvs;          // per face the `vt` index of each corner; empty if none
  std::string source;                 // file path it was read from ("" if built in memory)
  std::vector<std::string> warnings;  // e.g. unreferenced vertices (ignored)

  [[nodiscard]] Index num_vertices() const { return static_cast<Index>(positions.size()); }
  [[nodiscard]] Index num_faces() const { return static_cast<Index>(faces.size()); }
};

inline constexpr Index kInvalid = -1;

inline constexpr Index halfedge_face(Index h) { return h / 3; }
inline constexpr Index halfedge_corner(Index h) { return h % 3; }  // the opposite corner
inline constexpr Index next_halfedge(Index h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
inline constexpr Index prev_halfedge(Index h) { return 3 * (h / 3) + (h % 3 + 2) % 3; }

// Built by build_topology() (mesh/topology.h) from a validated Mesh.
struct Topology {
  Index num_vertices = 0;
  Index num_faces = 0;
  Index num_edges = 0;

  std::vector<Tri> faces;                           // copy of Mesh::faces
  std::vector<Index> twin;                          // per halfedge; kInvalid on the boundary
  std::vector<Index> halfedge_edge;                 // per halfedge: its undirected edge
  std::vector<Tri> face_edges;                      // per face: edge opposite corner k
  std::vector<std::array<Index, 2>> edge_vertices;  // per edge: (v0, v1), v0 < v1
  std::vector<std::array<Index, 2>>
      edge_halfedges;                       // per edge: (h0, h1), h1 = kInvalid on boundary
  std::vector<Index> vertex_halfedge;       // per vertex: one halfedge whose tail is v
                                            // (for boundary vertices: the one with no
                                            // twin on its clockwise side); kInvalid if
                                            // the vertex is unreferenced
  std::vector<uint8_t> vertex_on_boundary;  // 1 if on a boundary loop
  std::vector<uint8_t> vertex_referenced;   // 0 for unreferenced (ignored) vertices

  std::vector<std::vector<Index>> boundary_loops;  // per loop: boundary halfedges in order
  std::vector<Index> face_component;               // per face: component id
  Index num_components = 0;
  std::vector<Index> component_euler;           // per component: V - E + F
  std::vector<Index> component_genus;           // per component: (2 - chi - #loops) / 2
  std::vector<Index> component_boundary_loops;  // per component: number of boundary loops

  [[nodiscard]] Index num_halfedges() const { return 3 * num_faces; }
  [[nodiscard]] Index tail(Index h) const { return faces[h / 3][(h % 3 + 1) % 3]; }
  [[nodiscard]] Index head(Index h) const { return faces[h / 3][(h % 3 + 2) % 3]; }
  [[nodiscard]] bool is_boundary_halfedge(Index h) const { return twin[h] == kInvalid; }
  [[nodiscard]] Index euler_characteristic() const;  // summed over components
  [[nodiscard]] Index genus() const;                 // summed over components
};

}  // namespace bdflat::mesh
