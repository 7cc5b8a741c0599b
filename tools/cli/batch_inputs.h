// The models of a batch run: INPUTS are mesh files (.obj/.off/.ply), folders (searched
// recursively for meshes) or list files (`mesh [cones|- [param options...]]` per line, `#`
// comments, paths relative to the list file). A mesh without an explicit cone file gets
// the one next to it by the conventions of ../shared/data: `<stem>_Th_hat` (Th_hat, one
// target angle per vertex) or `<stem>-cones.txt` (MovingCones: 1-based `index K` lines,
// curvature, print-rounded so renormalized); none: every interior vertex flat.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kernels/expected.h"

namespace bdflat::cli {

struct ModelSpec {
  std::string name;                     // unique in the batch: "<folder>/<stem>" (longer if needed)
  std::string mesh;                     // absolute, lexically normal path
  std::string cones;                    // absolute path, "" for none (all interior vertices flat)
  std::vector<std::string> cone_flags;  // e.g. --cones-one-based for a MovingCones file
  std::vector<std::string> extra_args;  // param options from the model's list line
  uintmax_t file_size = 0;              // of the mesh: the run order (small first)
};

// True for .obj / .off / .ply (case-insensitive).
bool is_mesh_path(const std::string& path);

// The cone file next to `mesh` and its flags, by the conventions above ("" if none).
struct FoundCones {
  std::string path;
  std::vector<std::string> flags;
};
FoundCones find_cones(const std::string& mesh);

// All models of the inputs, duplicates (same mesh path) dropped keeping the first, named,
// in run order: by mesh file size, then name. Errors: kIo (missing input), kParse (list
// file line, "list:line: what").
Expected<std::vector<ModelSpec>> collect_models(const std::vector<std::string>& inputs);

// Shard `index` (1-based) of `count`: every count-th model of the run order starting at
// index - 1, so each shard gets small and large models alike.
std::vector<ModelSpec> select_shard(const std::vector<ModelSpec>& models, int index, int count);

}  // namespace bdflat::cli
