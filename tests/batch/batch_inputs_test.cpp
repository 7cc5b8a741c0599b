// Model discovery of batch runs: folders, list files, the ../shared/data cone conventions,
// unique names, run order, shards, and the settings hash / child command line.
#include "batch_inputs.h"

#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "batch_job.h"

namespace bdflat::cli {
namespace {

namespace fs = std::filesystem;

struct TempTree {
  fs::path root = fs::temp_directory_path() / ("bdflat_batch_inputs_" + std::to_string(::getpid()));
  TempTree() { fs::create_directories(root); }
  ~TempTree() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  std::string file(const std::string& rel, const std::string& text) const {
    const fs::path p = root / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
};

const ModelSpec* by_name(const std::vector<ModelSpec>& v, const std::string& name) {
  for (const ModelSpec& m : v) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

TEST_CASE("batch.inputs.folder_cone_conventions_and_names") {
  TempTree t;
  t.file("a/knot.obj", "v 0 0 0\n");
  t.file("a/knot_Th_hat", "6.28\n");
  t.file("b/kitten.obj", "v 0 0 0\nv 1 1 1\n");
  t.file("b/kitten-cones.txt", "1 0.5\n");
  t.file("b/disk.off", "OFF\n");
  t.file("c/knot.obj", "v 0 0 0\nv 0 0 0\nv 0 0 0\n");  // same stem as a/knot
  t.file("c/notes.txt", "not a mesh\n");
  auto models = collect_models({(t.root / "a").string(), (t.root).string()});
  REQUIRE(models);
  CHECK(models->size() == 4);  // a/knot.obj only once
  const ModelSpec* knot = by_name(*models, "a/knot");
  REQUIRE(knot);
  CHECK(knot->cones == (t.root / "a/knot_Th_hat").string());
  CHECK(knot->cone_flags.empty());
  const ModelSpec* kitten = by_name(*models, "b/kitten");
  REQUIRE(kitten);
  CHECK(kitten->cones == (t.root / "b/kitten-cones.txt").string());
  CHECK(kitten->cone_flags ==
        std::vector<std::string>{"--cones-one-based", "--cones-curvature", "--cones-renormalize"});
  const ModelSpec* disk = by_name(*models, "b/disk");
  REQUIRE(disk);
  CHECK(disk->cones.empty());
  CHECK(by_name(*models, "c/knot"));
  // Run order: by file size, smallest first.
  CHECK(std::is_sorted(models->begin(), models->end(), [](const ModelSpec& x, const ModelSpec& y) {
    return x.file_size < y.file_size;
  }));
}

TEST_CASE("batch.inputs.name_clashes") {
  TempTree t;
  t.file("x/data/m.obj", "v 0 0 0\n");
  t.file("y/data/m.obj", "v 0 0 0\n");
  t.file("z/n.obj", "v 0 0 0\n");
  t.file("z/n.ply", "ply\n");
  auto models = collect_models({t.root.string()});
  REQUIRE(models);
  std::set<std::string> names;
  for (const ModelSpec& m : *models) names.insert(m.name);
  // Folders are added until the names differ; the extension only where it alone differs.
  CHECK(names == std::set<std::string>{"x/data/m", "y/data/m", "z/n.obj", "z/n.ply"});
}

TEST_CASE("batch.inputs.list_file") {
  TempTree t;
  t.file("meshes/a.obj", "v 0 0 0\n");
  t.file("meshes/a_Th_hat", "6.28\n");
  t.file("meshes/b.obj", "v 0 0 0\n");
  t.file("meshes/c.obj", "v 0 0 0\n");
  t.file("cones/c.txt", "0 3.14\n");
  t.file("meshes/ref.obj", "v 0 0 0\n");
  const std::string list = t.file("lists/run.txt",
                                  "# comment line\n"
                                  "../meshes/a.obj\n"
                                  "\n"
                                  "../meshes/b.obj - --max-iterations 20   # no cones\n"
                                  "../meshes/c.obj ../cones/c.txt --cones-one-based --reference "
                                  "../meshes/ref.obj\n");
  auto models = collect_models({list});
  REQUIRE(models);
  REQUIRE(models->size() == 3);
  const ModelSpec* a = by_name(*models, "meshes/a");
  const ModelSpec* b = by_name(*models, "meshes/b");
  const ModelSpec* c = by_name(*models, "meshes/c");
  REQUIRE((a && b && c));
  CHECK(a->cones == (t.root / "meshes/a_Th_hat").string());
  CHECK(b->cones.empty());
  CHECK(b->extra_args == std::vector<std::string>{"--max-iterations", "20"});
  CHECK(c->cones == (t.root / "cones/c.txt").string());
  CHECK(c->extra_args == std::vector<std::string>{"--cones-one-based", "--reference",
                                                  (t.root / "meshes/ref.obj").string()});

  SUBCASE("errors name the line") {
    const std::string bad1 = t.file("lists/bad1.txt", "../meshes/a.obj\n../meshes/zzz.obj\n");
    auto r1 = collect_models({bad1});
    REQUIRE_FALSE(r1);
    CHECK(r1.error().message.find("bad1.txt:2:") != std::string::npos);
    const std::string bad2 = t.file("lists/bad2.txt", "../meshes/a.obj - --output x\n");
    auto r2 = collect_models({bad2});
    REQUIRE_FALSE(r2);
    CHECK(r2.error().message.find("bad2.txt:1: '--output'") != std::string::npos);
    const std::string bad3 = t.file("lists/bad3.txt", "../meshes/a.obj - --max-k\n");
    auto r3 = collect_models({bad3});
    REQUIRE_FALSE(r3);
    CHECK(r3.error().message.find("needs a value") != std::string::npos);
    auto r4 = collect_models({(t.root / "missing").string()});
    REQUIRE_FALSE(r4);
    CHECK(r4.error().code == ErrorCode::kIo);
  }
}

TEST_CASE("batch.inputs.shards_partition_the_run") {
  std::vector<ModelSpec> models(11);
  for (size_t i = 0; i < models.size(); ++i)
    models[i].name = std::string("m").append(std::to_string(i));
  for (int n : {1, 2, 3, 5, 11, 13}) {
    std::multiset<std::string> seen;
    for (int i = 1; i <= n; ++i) {
      for (const ModelSpec& m : select_shard(models, i, n)) seen.insert(m.name);
    }
    CHECK(seen.size() == models.size());
    CHECK(std::set<std::string>(seen.begin(), seen.end()).size() == models.size());
  }
  CHECK(select_shard(models, 2, 3).front().name == "m1");
}

TEST_CASE("batch.job.settings_hash_and_command") {
  ModelSpec m;
  m.name = "data/cube";
  m.mesh = "/d/cube.obj";
  m.cones = "/d/cube_Th_hat";
  BatchOptions o;
  const std::string h = settings_hash(m, o);
  CHECK(h.size() == 16);
  BatchOptions threads = o;
  threads.threads = 8;
  CHECK(settings_hash(m, threads) == h);  // results do not depend on the thread count
  BatchOptions v2 = o;
  v2.variant = "v2";
  CHECK(settings_hash(m, v2) != h);
  BatchOptions tl = o;
  tl.time_limit_s = 300;
  CHECK(settings_hash(m, tl) != h);
  BatchOptions extra = o;
  extra.param_args = {"--max-k", "3"};
  CHECK(settings_hash(m, extra) != h);
  ModelSpec no_cones = m;
  no_cones.cones.clear();
  CHECK(settings_hash(no_cones, o) != h);

  const JobPaths p = job_paths("/out", m);
  CHECK(p.output == "/out/models/data/cube.obj");
  CHECK(p.thumbnail == "/out/thumbs/data/cube.png");
  const auto cmd = param_command("/bin/bdflat", m, tl, p);
  CHECK(join_args(cmd) ==
        "/bin/bdflat param /d/cube.obj --cones /d/cube_Th_hat --variant v1 --time-limit 300 -o "
        "/out/models/data/cube.obj --report /out/models/data/cube.json --quiet --threads 1");
}

}  // namespace
}  // namespace bdflat::cli
