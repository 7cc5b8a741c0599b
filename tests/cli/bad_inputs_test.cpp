// Every malformed input of tests/data/bad/ through the real executable (BDFLAT_EXE): each
// reader (OBJ, OFF, PLY, cone, per-face bound, reference UV, metric, CBF) must end with a
// message naming the file (and the line, vertex, face or edge where there is one), exit
// non-zero, create no output and leave an existing output untouched. The table below is the
// corpus's documentation too (tests/data/bad/README.md points here).
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.h"

namespace {

using bdflat::cli_test::kData;
using bdflat::cli_test::kExe;
using bdflat::cli_test::run;
using bdflat::cli_test::scratch_file;
using bdflat::cli_test::slurp;
const std::string kBad = kData + "/bad/";

struct Case {
  std::string args;                 // after the executable; OUT is appended for param
  std::vector<std::string> expect;  // substrings of stderr
  int exit_code = 1;                // param: 1 (input error); socp: 2
};

// {T}: tetrahedron.obj, {C}: its valid cone file, {G}: the grid disk, {B}: tests/data/bad/.
std::string expand(std::string s) {
  const std::pair<const char*, std::string> subst[] = {{"{T}", kData + "/tetrahedron.obj"},
                                                       {"{C}", kData + "/tetrahedron_cones.txt"},
                                                       {"{G}", kData + "/grid_disk.obj"},
                                                       {"{B}", kBad}};
  for (const auto& [key, value] : subst) {
    for (size_t p = s.find(key); p != std::string::npos; p = s.find(key, p + value.size())) {
      s.replace(p, std::string(key).size(), value);
    }
  }
  return s;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      // meshes: OBJ
      {"param {B}binary_garbage.obj", {"binary_garbage.obj:", "binary data (NUL byte)"}},
      {"param {B}zero_bytes.obj", {"zero_bytes.obj", "empty mesh"}},
      {"param {B}huge_index.obj", {"huge_index.obj:5:", "2000000000 out of range"}},
      {"param {B}negative_index_out_of_range.obj",
       {"negative_index_out_of_range.obj:5:", "-4 out of range"}},
      {"param {B}zero_index.obj", {"zero_index.obj:5:", "invalid vertex index '0'"}},
      {"param {B}two_vertex_face.obj", {"two_vertex_face.obj:5:", "2 vertices (need 3)"}},
      {"param {B}inf_coordinate.obj", {"inf_coordinate.obj:3:", "NaN/Inf"}},
      {"param {B}polygon_face.obj", {"polygon_face.obj:6:", "polygon face with 4 vertices"}},
      {"param {B}nonmanifold_edge.obj", {"nonmanifold_edge.obj", "non-manifold edge (0, 1)"}},
      {"param {B}nonmanifold_vertex.obj", {"nonmanifold_vertex.obj", "non-manifold vertex 0"}},
      {"param {B}inconsistent_orientation.obj", {"inconsistent_orientation.obj", "orient"}},
      {"param {B}moebius.obj", {"moebius.obj", "Moebius"}},
      {"param {B}zero_area.obj", {"zero_area.obj", "has zero area"}},
      {"param {B}sliver.obj",
       {"sliver.obj: nearly degenerate triangle: face 1 (vertices 0 3 1)", "double precision"}},
      {"param {B}sliver.obj --auto-cones",
       {"sliver.obj: nearly degenerate triangle: face 1", "double precision"}},
      {"param {B}repeated_triangle.obj", {"repeated_triangle.obj", "duplicate triangle"}},
      {"param {B}nan_coordinate.obj", {"nan_coordinate.obj:2:", "NaN/Inf coordinate"}},
      {"param {B}index_out_of_range.obj", {"index_out_of_range.obj:8:", "out of range"}},
      {"param {B}empty.obj", {"empty.obj", "empty mesh"}},
      {"param {B}truncated.obj", {"truncated.obj:165:", "truncated"}},
      {"param {B}directory.obj", {"directory.obj", "is a directory, not a file"}},
      {"param {B}does_not_exist.obj", {"does_not_exist.obj", "cannot open"}},
      // meshes: OFF
      {"param {B}zero_bytes.off", {"zero_bytes.off", "truncated", "OFF header"}},
      {"param {B}huge_count.off", {"huge_count.off:", "truncated"}},
      {"param {B}negative_count.off", {"negative_count.off:2:", "invalid vertex count '-3'"}},
      {"param {B}truncated.off", {"truncated.off:", "truncated"}},
      {"param {B}non_numeric.off", {"non_numeric.off:4:", "non-numeric"}},
      // meshes: PLY
      {"param {B}zero_bytes.ply", {"zero_bytes.ply", "not a PLY file"}},
      {"param {B}huge_count.ply", {"huge_count.ply: byte offset", "truncated"}},
      {"param {B}no_end_header.ply", {"no_end_header.ply:9:", "unknown PLY header line"}},
      {"param {B}negative_index.ply", {"negative_index.ply:13:", "invalid vertex index -1"}},
      {"param {B}unknown_format.ply", {"unknown_format.ply:2:", "unsupported PLY version '9.0'"}},
      {"param {B}truncated.ply", {"truncated.ply: byte offset", "truncated"}},
      {"param {B}polygon_face.ply", {"polygon_face.ply", "polygon face"}},
      // cone files (tetrahedron: 4 vertices, the defects must sum to 4 pi)
      {"param {T} --cones {B}cones_gauss_bonnet.txt", {"cones_gauss_bonnet.txt", "Gauss"}},
      {"param {T} --cones {B}cones_missing_vertex.txt", {"cones_missing_vertex.txt:", "7"}},
      {"param {T} --cones {B}cones_non_numeric.txt", {"cones_non_numeric.txt:2:"}},
      {"param {T} --cones {B}cones_negative_index.txt", {"cones_negative_index.txt:1:", "-1"}},
      {"param {T} --cones {B}cones_huge_index.txt",
       {"cones_huge_index.txt:1:", "2000000000", "4 vertices"}},
      {"param {T} --cones {B}cones_nan_angle.txt", {"cones_nan_angle.txt:1:", "vertex 0", "NaN"}},
      {"param {T} --cones {B}cones_duplicate_vertex.txt",
       {"cones_duplicate_vertex.txt:3:", "vertex 0", "twice"}},
      {"param {T} --cones {B}cones_nonpositive_angle.txt",
       {"cones_nonpositive_angle.txt:1:", "vertex 0", "positive"}},
      {"param {T} --cones {B}cones_th_hat_short", {"cones_th_hat_short", "3 values", "4 vertices"}},
      {"param {T} --cones {B}cones_binary_garbage.txt", {"cones_binary_garbage.txt:"}},
      // per-face bound files (tetrahedron: 4 faces)
      {"param {T} --cones {C} --bounds-per-face {B}bounds_face_out_of_range.txt",
       {"bounds_face_out_of_range.txt:3:", "'4'", "[0, 4)"}},
      {"param {T} --cones {C} --bounds-per-face {B}bounds_nonpositive.txt",
       {"bounds_nonpositive.txt:1:", "'-2'"}},
      {"param {T} --cones {C} --bounds-per-face {B}bounds_non_numeric.txt",
       {"bounds_non_numeric.txt:1:", "'two'"}},
      {"param {T} --cones {C} --bounds-per-face {B}bounds_missing_column.txt",
       {"bounds_missing_column.txt:1:", "max_sigma min_sigma max_k"}},
      {"param {T} --cones {C} --bounds-per-face {B}directory.obj",
       {"directory.obj", "is a directory"}},
      // metric files (tetrahedron: 4 vertices, 4 faces, 6 edges)
      {"param {T} --cones {C} --initial-metric {B}metric_wrong_counts.txt",
       {"metric_wrong_counts.txt:1:", "another mesh", "5 vertices"}},
      {"param {T} --cones {C} --initial-metric {B}metric_not_an_edge.txt",
       {"metric_not_an_edge.txt:7:", "(0, 0) is not an edge"}},
      {"param {T} --cones {C} --initial-metric {B}metric_triangle_inequality.txt",
       {"metric_triangle_inequality.txt:", "triangle inequality"}},
      {"param {T} --cones {C} --initial-metric {B}metric_negative.txt",
       {"metric_negative.txt:7:", "edge (2, 3)", "-1"}},
      {"param {T} --cones {C} --initial-metric {B}metric_missing_edge.txt",
       {"metric_missing_edge.txt:", "edge (2, 3)", "missing"}},
      // reference UV maps (V5, grid disk)
      {"param {G} --variant v5 --reference {B}reference_other_faces.obj",
       {"reference_other_faces.obj", "the input's faces"}},
      {"param {G} --variant v5 --reference {B}reference_no_vt.obj",
       {"reference_no_vt.obj", "vt indices"}},
      {"param {G} --variant v5 --reference {B}reference_zero_area_uv.obj",
       {"face 0", "degenerate"}},
      // CBF problems (bdflat socp: exit 2 on an unreadable problem)
      {"socp {B}cbf_unknown_section.cbf", {"cbf_unknown_section.cbf:11:", "'BOGUS'"}, 2},
      {"socp {B}cbf_cone_sizes.cbf", {"cbf_cone_sizes.cbf:13:", "sum to 2", "3"}, 2},
      {"socp {B}cbf_index_out_of_range.cbf", {"cbf_index_out_of_range.cbf:17:", "'7'"}, 2},
      {"socp {B}cbf_truncated.cbf", {"cbf_truncated.cbf:17:", "end of file"}, 2},
      {"socp {B}cbf_binary_garbage.cbf", {"cbf_binary_garbage.cbf:1:", "VER"}, 2},
      {"socp {B}directory.obj", {"directory.obj", "is a directory"}, 2},
  };
  return c;
}

TEST_CASE("cli.bad_inputs.every_case_named_nonzero_no_output") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("bdflat_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string sentinel = "# a good output from an earlier run\n";
  int n = 0;
  for (const Case& c : cases()) {
    const std::string out = (dir / ("out" + std::to_string(n) + ".obj")).string();
    const std::string not_flat = (dir / ("out" + std::to_string(n) + ".not_flat.obj")).string();
    const std::string err = (dir / ("err" + std::to_string(n))).string();
    ++n;
    {
      std::ofstream f(out);
      f << sentinel;
    }
    const bool param = c.args.rfind("param ", 0) == 0;
    const std::string cmd = std::string("'") + BDFLAT_EXE + "' " + expand(c.args) +
                            (param ? " --quiet -o '" + out + "'" : "") + " >/dev/null 2>'" + err +
                            "'";
    const int status = std::system(cmd.c_str());
    const std::string msg = slurp(err);
    INFO(c.args);
    INFO(msg);
    REQUIRE(WIFEXITED(status));  // an error, never a crash or a signal
    CHECK(WEXITSTATUS(status) == c.exit_code);
    for (const std::string& e : c.expect) CHECK(msg.find(e) != std::string::npos);
    CHECK(slurp(out) == sentinel);      // an existing output is untouched
    CHECK_FALSE(fs::exists(not_flat));  // and no partial result was written
    CHECK_FALSE(fs::exists(out + ".tmp"));
  }
  CHECK(n >= 60);
  fs::remove_all(dir);
}

// A sliver (a face that is degenerate in double precision, which the mesh reader's area test
// passes) is named with the mesh path by every command that reads the mesh, in the same words:
// param and cones refuse the mesh (cones said it without the path), info warns (it was silent).
TEST_CASE("cli.bad_inputs.sliver_named_with_the_mesh_path") {
  const std::string mesh = kBad + "sliver.obj";
  const std::string what = mesh + ": nearly degenerate triangle: face 1 (vertices 0 3 1)";
  std::string param, cones, info;
  CHECK(run(kExe + " param " + mesh + " --quiet -o " + scratch_file("sliver.obj"), &param) == 1);
  CHECK(run(kExe + " cones " + mesh + " -o " + scratch_file("sliver_cones.txt"), &cones) == 1);
  CHECK(run(kExe + " info " + mesh, &info) == 0);
  CHECK(info.find("warning: " + what) != std::string::npos);
  const size_t at_param = param.find("bdflat param: " + what);
  const size_t at_cones = cones.find("bdflat cones: " + what);
  REQUIRE(at_param != std::string::npos);
  REQUIRE(at_cones != std::string::npos);
  CHECK(cones.substr(at_cones + 14) == param.substr(at_param + 14));  // after "bdflat NAME: "
  CHECK_FALSE(std::filesystem::exists(scratch_file("sliver_cones.txt")));
}

// Outputs that cannot be written are found before the run (io::check_output_path): the
// message names the path and the reason, nothing is solved (no progress lines), and the
// outputs that could be written are left as they were.
TEST_CASE("cli.bad_inputs.unwritable_outputs_fail_before_the_run") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("bdflat_unw_" + std::to_string(::getpid()));
  fs::create_directories(dir / "a_dir");
  const std::string good = (dir / "good.obj").string();
  const std::string a_file = (dir / "a_file").string();
  const std::string sentinel = "# a good output from an earlier run\n";
  for (const std::string& p : {good, a_file}) std::ofstream(p) << sentinel;
  const std::string mesh = kData + "/tetrahedron.obj --cones " + kData + "/tetrahedron_cones.txt";
  struct Out {
    std::string args;
    std::vector<std::string> expect;
  };
  const std::string missing = (dir / "missing" / "uv.obj").string();
  const std::vector<Out> outs = {
      {"param " + mesh + " -o " + missing, {missing, "does not exist"}},
      {"param " + mesh + " -o " + (dir / "a_dir").string(), {"a_dir", "is a directory"}},
      {"param " + mesh + " -o " + good + " --report " + a_file + "/r.json",
       {"a_file/r.json", "is not a directory"}},
      {"param " + mesh + " -o " + good + " --save-metric " + missing, {missing, "does not exist"}},
      {"cones " + kData + "/tetrahedron.obj -o " + missing, {missing, "does not exist"}},
  };
  const std::string err = (dir / "err").string();
  for (const Out& o : outs) {
    const std::string cmd =
        std::string("'") + BDFLAT_EXE + "' " + o.args + " >/dev/null 2>'" + err + "'";
    const int status = std::system(cmd.c_str());
    const std::string msg = slurp(err);
    INFO(o.args);
    INFO(msg);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    for (const std::string& e : o.expect) CHECK(msg.find(e) != std::string::npos);
    CHECK(msg.find("progress") == std::string::npos);  // it stopped before the first iteration
    CHECK(slurp(good) == sentinel);
    CHECK(slurp(a_file) == sentinel);
    CHECK_FALSE(fs::exists(dir / "missing"));
  }
  fs::remove_all(dir);
}

// An output that names an input, another output, a symbolic link or a non-regular file
// (a FIFO here; /dev/null alike) is refused before the run: the atomic writers would replace
// it (a rename turned /dev/null into a regular file, and -o MESH overwrote the mesh).
TEST_CASE("cli.bad_inputs.outputs_that_would_replace_inputs_or_special_files") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("bdflat_clash_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string mesh = (dir / "m.obj").string(), cones = (dir / "c.txt").string();
  fs::copy_file(kData + "/tetrahedron.obj", mesh);
  fs::copy_file(kData + "/tetrahedron_cones.txt", cones);
  const std::string mesh_text = slurp(mesh), cones_text = slurp(cones);
  const std::string fifo = (dir / "fifo.obj").string(), link = (dir / "link.obj").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  fs::create_symlink(dir / "target.obj", link);
  const std::string in = mesh + " --cones " + cones;
  const std::string out = (dir / "uv.obj").string();
  // --save-metric may replace --initial-metric (cli.param.save_metric_in_place), nothing else.
  const std::string metric = (dir / "m.metric").string(), ref = (dir / "ref.obj").string();
  const std::string metric_link = (dir / "m_link.metric").string();
  std::ofstream(metric) << "# not read: the run is refused before\n";
  fs::copy_file(kData + "/tetrahedron.obj", ref);
  fs::create_symlink(metric, metric_link);
  const std::string metric_text = slurp(metric), ref_text = slurp(ref);
  const std::string resume = in + " --initial-metric " + metric;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"param " + resume + " -o " + metric, "the output of -o is the input of --initial-metric"},
      {"param " + resume + " -o " + out + " --report " + metric,
       "the output of --report is the input of --initial-metric"},
      {"param " + resume + " -o " + out + " --save-cones " + metric,
       "the output of --save-cones is the input of --initial-metric"},
      {"param " + resume + " -o " + out + " --save-metric " + mesh,
       "the output of --save-metric is the input " + mesh},
      {"param " + resume + " -o " + out + " --save-metric " + cones,
       "the output of --save-metric is the input of --cones"},
      {"param " + resume + " -o " + out + " --reference " + ref + " --save-metric " + ref,
       "the output of --save-metric is the input of --reference"},
      {"param " + resume + " -o " + out + " --save-metric " + metric + " --save-cones " + metric,
       "the output of --save-cones is the input of --initial-metric"},
      {"param " + resume + " -o " + out + " --save-metric " + metric_link, "is a symbolic link"},
      {"param " + in + " --initial-metric " + fifo + " -o " + out + " --save-metric " + fifo,
       "is not a regular file"},
      {"param " + in + " -o " + mesh, "the output of -o is the input"},
      {"param " + in + " -o " + (dir / "." / "m.obj").string(), "the output of -o is the input"},
      {"param " + in + " -o " + out + " --report " + cones,
       "the output of --report is the input of --cones"},
      {"param " + in + " -o " + out + " --save-metric " + out,
       "--save-metric and -o name the same file"},
      {"param " + in + " -o " + fifo, "is not a regular file"},
      {"param " + in + " -o " + link, "is a symbolic link"},
      {"cones " + mesh + " -o " + mesh, "the output of -o is the input"},
  };
  const std::string err = (dir / "err").string();
  for (const auto& c : cases) {
    const std::string& args = c.first;  // not a structured binding: INFO captures it
    const std::string& expect = c.second;
    const std::string cmd =
        std::string("'") + BDFLAT_EXE + "' " + args + " >/dev/null 2>'" + err + "'";
    const int status = std::system(cmd.c_str());
    const std::string msg = slurp(err);
    INFO(args);
    INFO(msg);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    CHECK(msg.find(expect) != std::string::npos);
    CHECK(slurp(mesh) == mesh_text);
    CHECK(slurp(cones) == cones_text);
    CHECK(slurp(metric) == metric_text);
    CHECK(slurp(ref) == ref_text);
    CHECK(fs::is_symlink(fs::symlink_status(metric_link)));
    CHECK(fs::is_fifo(fs::symlink_status(fifo)));
    CHECK(fs::is_symlink(fs::symlink_status(link)));
    CHECK_FALSE(fs::exists(out));
  }
  fs::remove_all(dir);
}

// Integer options are int32 settings: a value beyond that is refused, not wrapped around
// (--max-iterations 4294967296 ran 0 iterations, --threads 99999999999 reported 1215752191).
TEST_CASE("cli.bad_inputs.integer_options_out_of_range") {
  const std::string mesh = kData + "/tetrahedron.obj --cones " + kData + "/tetrahedron_cones.txt";
  for (const std::string opt : {"--max-iterations 4294967296", "--threads 99999999999",
                                "--threads 2147483648", "--max-iterations -99999999999"}) {
    std::string msg;
    INFO(opt);
    CHECK(run("'" + kExe + "' param " + mesh + " -o " + scratch_file("range.obj") + " " + opt,
              &msg) == 2);
    INFO(msg);
    CHECK(msg.find("out of range") != std::string::npos);
  }
}

// Unreferenced vertices are a warning, not an error: they are kept in index space (so
// cone and metric files keep their numbering) and ignored by the method.
TEST_CASE("cli.bad_inputs.isolated_vertex_is_a_named_warning") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("bdflat_iso_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "iso.obj").string();
  const std::string err = (dir / "err").string();
  const std::string cmd =
      std::string("'") + BDFLAT_EXE + "' info " + kBad + "isolated_vertex.obj >'" + err + "' 2>&1";
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  const std::string msg = slurp(err);
  CHECK_MESSAGE(msg.find("1 unreferenced vertices") != std::string::npos, msg);
  CHECK_MESSAGE(msg.find(": 4") != std::string::npos, msg);  // names vertex 4
  const std::string run = std::string("'") + BDFLAT_EXE + "' param " + kBad +
                          "isolated_vertex.obj --cones " + kData +
                          "/tetrahedron_cones.txt --quiet -o '" + out + "' 2>'" + err + "'";
  const int st2 = std::system(run.c_str());
  REQUIRE(WIFEXITED(st2));
  CHECK_MESSAGE(WEXITSTATUS(st2) == 0, slurp(err));
  CHECK(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace
