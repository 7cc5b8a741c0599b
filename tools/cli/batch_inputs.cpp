// Collecting the models of a batch run (see batch_inputs.h).
#include "batch_inputs.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include "batch_param_options.h"

namespace bdflat::cli {
namespace fs = std::filesystem;
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string absolute_path(const fs::path& p, const fs::path& base) {
  const fs::path full = p.is_absolute() ? p : base / p;
  return full.lexically_normal().string();
}

ModelSpec make_spec(const std::string& mesh) {
  ModelSpec m;
  m.mesh = mesh;
  std::error_code ec;
  m.file_size = fs::file_size(mesh, ec);
  if (ec) m.file_size = 0;
  return m;
}

void add_folder(const fs::path& dir, std::vector<ModelSpec>* out) {
  std::vector<std::string> found;
  for (const auto& entry :
       fs::recursive_directory_iterator(dir, fs::directory_options::follow_directory_symlink |
                                                 fs::directory_options::skip_permission_denied)) {
    if (entry.is_regular_file() && is_mesh_path(entry.path().string())) {
      found.push_back(absolute_path(entry.path(), fs::current_path()));
    }
  }
  std::sort(found.begin(), found.end());
  for (const std::string& f : found) {
    ModelSpec m = make_spec(f);
    FoundCones c = find_cones(f);
    m.cones = c.path;
    m.cone_flags = c.flags;
    out->push_back(std::move(m));
  }
}

Status add_list(const std::string& list, std::vector<ModelSpec>* out) {
  std::ifstream in(list);
  if (!in) return make_error(ErrorCode::kIo, list + ": cannot read the list file");
  const fs::path base = fs::path(absolute_path(list, fs::current_path())).parent_path();
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream ss(line);
    std::vector<std::string> tok;
    for (std::string t; ss >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    const std::string where = list + ":" + std::to_string(line_no) + ": ";
    const std::string mesh = absolute_path(tok[0], base);
    if (!is_mesh_path(mesh)) {
      return make_error(ErrorCode::kParse, where + "'" + tok[0] + "' is not a .obj/.off/.ply mesh");
    }
    if (!fs::exists(mesh) || fs::is_directory(mesh)) {
      return make_error(ErrorCode::kIo, where + mesh + ": no such mesh file");
    }
    ModelSpec m = make_spec(mesh);
    size_t next = 1;
    if (tok.size() > 1 && tok[1].rfind("--", 0) != 0) {  // a cone file, or "-" for none
      if (tok[1] != "-") {
        m.cones = absolute_path(tok[1], base);
        if (!fs::is_regular_file(m.cones)) {
          return make_error(ErrorCode::kIo, where + m.cones + ": no such cone file");
        }
      }
      next = 2;
    } else {
      FoundCones c = find_cones(mesh);
      m.cones = c.path;
      m.cone_flags = c.flags;
    }
    for (size_t i = next; i < tok.size(); ++i) {
      const ParamOption* opt = find_param_option(tok[i], /*per_model=*/true);
      if (opt == nullptr) {
        return make_error(ErrorCode::kParse,
                          where + "'" + tok[i] + "' is not a param option a batch line can set");
      }
      m.extra_args.push_back(tok[i]);
      if (!opt->takes_value) continue;
      if (++i == tok.size())
        return make_error(ErrorCode::kParse, where + tok[i - 1] + " needs a value");
      const bool is_path = find_param_option(opt->name, /*per_model=*/false) == nullptr;
      m.extra_args.push_back(is_path ? absolute_path(tok[i], base) : tok[i]);
    }
    out->push_back(std::move(m));
  }
  return ok();
}

// "<parent>/<stem>", with more leading folders where two models would share a name (and
// the extension kept where two meshes differ only in it: a.obj, a.off).
void assign_names(std::vector<ModelSpec>* models) {
  std::map<std::string, int> same_stem;
  for (const ModelSpec& m : *models) ++same_stem[fs::path(m.mesh).replace_extension().string()];
  auto name_of = [&](const std::string& mesh, int depth) {
    fs::path p(mesh);
    std::string name = same_stem[fs::path(mesh).replace_extension().string()] > 1
                           ? p.filename().string()
                           : p.stem().string();
    fs::path dir = p.parent_path();
    for (int d = 0; d < depth && dir.has_filename(); ++d) {
      name = dir.filename().string() + "/" + name;
      dir = dir.parent_path();
    }
    return name;
  };
  // Distinct absolute paths give distinct names at full depth, so this ends.
  std::vector<int> depth(models->size(), 1);
  for (bool clash = true; clash;) {
    clash = false;
    std::map<std::string, std::vector<size_t>> by_name;
    for (size_t i = 0; i < models->size(); ++i) {
      by_name[name_of((*models)[i].mesh, depth[i])].push_back(i);
    }
    for (const auto& [name, idx] : by_name) {
      if (idx.size() < 2) continue;
      clash = true;
      for (size_t i : idx) ++depth[i];
    }
  }
  for (size_t i = 0; i < models->size(); ++i) {
    (*models)[i].name = name_of((*models)[i].mesh, depth[i]);
  }
}

}  // namespace

bool is_mesh_path(const std::string& path) {
  const std::string ext = lower(fs::path(path).extension().string());
  return ext == ".obj" || ext == ".off" || ext == ".ply";
}

FoundCones find_cones(const std::string& mesh) {
  const fs::path p(mesh);
  const fs::path stem = p.parent_path() / p.stem();
  if (fs::is_regular_file(stem.string() + "_Th_hat")) return {stem.string() + "_Th_hat", {}};
  if (fs::is_regular_file(stem.string() + "-cones.txt")) {
    return {stem.string() + "-cones.txt",
            {"--cones-one-based", "--cones-curvature", "--cones-renormalize"}};
  }
  return {};
}

Expected<std::vector<ModelSpec>> collect_models(const std::vector<std::string>& inputs) {
  std::vector<ModelSpec> all;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      add_folder(input, &all);
    } else if (!fs::exists(input, ec)) {
      return make_error(ErrorCode::kIo, input + ": no such file or folder");
    } else if (is_mesh_path(input)) {
      ModelSpec m = make_spec(absolute_path(input, fs::current_path()));
      FoundCones c = find_cones(m.mesh);
      m.cones = c.path;
      m.cone_flags = c.flags;
      all.push_back(std::move(m));
    } else if (auto st = add_list(input, &all); !st) {
      return st.error();
    }
  }
  std::vector<ModelSpec> unique;
  std::set<std::string> seen;
  for (ModelSpec& m : all) {
    if (seen.insert(m.mesh).second) unique.push_back(std::move(m));
  }
  assign_names(&unique);
  std::stable_sort(unique.begin(), unique.end(), [](const ModelSpec& a, const ModelSpec& b) {
    return a.file_size != b.file_size ? a.file_size < b.file_size : a.name < b.name;
  });
  return unique;
}

std::vector<ModelSpec> select_shard(const std::vector<ModelSpec>& models, int index, int count) {
  std::vector<ModelSpec> out;
  for (size_t i = static_cast<size_t>(index - 1); i < models.size();
       i += static_cast<size_t>(count)) {
    out.push_back(models[i]);
  }
  return out;
}

}  // namespace bdflat::cli
