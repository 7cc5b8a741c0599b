// write_uv_obj(): validate, write "<path>.tmpXXXXXX" (mkstemp, same directory so the
// rename is atomic on POSIX), flush + fsync + close with every error checked, rename.
#include "io/uv_obj.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "io/output_path.h"

namespace bdflat::io {
namespace {

Status validate_uv_input(const mesh::Mesh& m,
                         const std::vector<mesh::Vec2>& uvs,
                         const std::vector<mesh::Tri>& face_uvs) {
  auto bad = [](const std::string& what) {
    return make_error(ErrorCode::kInvalidArgument, "write_uv_obj: " + what);
  };
  if (face_uvs.size() != m.faces.size()) {
    return bad("face_uvs has " + std::to_string(face_uvs.size()) + " faces, the mesh " +
               std::to_string(m.faces.size()));
  }
  for (size_t i = 0; i < uvs.size(); ++i) {
    if (!std::isfinite(uvs[i][0]) || !std::isfinite(uvs[i][1]))
      return bad("uv " + std::to_string(i) + " is NaN/Inf");
  }
  const auto nt = static_cast<mesh::Index>(uvs.size());
  for (size_t f = 0; f < face_uvs.size(); ++f) {
    for (size_t c = 0; c < 3; ++c) {
      const mesh::Index t = face_uvs[f][c];
      if (t < 0 || t >= nt)
        return bad("face " + std::to_string(f) + " uv index " + std::to_string(t) +
                   " out of range");
      const mesh::Index v = m.faces[f][c];
      if (v < 0 || v >= m.num_vertices())
        return bad("face " + std::to_string(f) + " vertex index out of range");
    }
  }
  return ok();
}

bool write_body(std::FILE* out,
                const mesh::Mesh& m,
                const std::vector<mesh::Vec2>& uvs,
                const std::vector<mesh::Tri>& face_uvs) {
  bool good = std::fprintf(out, "# bdflat UV parametrization: %d vertices, %zu uvs, %d faces\n",
                           m.num_vertices(), uvs.size(), m.num_faces()) > 0;
  for (const mesh::Vec3& p : m.positions)
    good &= std::fprintf(out, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]) > 0;
  for (const mesh::Vec2& t : uvs) good &= std::fprintf(out, "vt %.17g %.17g\n", t[0], t[1]) > 0;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const mesh::Tri& v = m.faces[f];
    const mesh::Tri& t = face_uvs[f];
    good &= std::fprintf(out, "f %d/%d %d/%d %d/%d\n", v[0] + 1, t[0] + 1, v[1] + 1, t[1] + 1,
                         v[2] + 1, t[2] + 1) > 0;
  }
  return good;
}

Error io_error(const std::string& path, const std::string& what, int err) {
  return make_error(ErrorCode::kIo, path + ": " + what + ": " + std::strerror(err));
}

}  // namespace

Status write_uv_obj(const std::string& path,
                    const mesh::Mesh& mesh,
                    const std::vector<mesh::Vec2>& uvs,
                    const std::vector<mesh::Tri>& face_uvs) {
  if (auto s = validate_uv_input(mesh, uvs, face_uvs); !s) return s;
  if (auto s = check_output_path(path); !s) return s;  // the rename must not replace /dev/null
  std::string tmp = path + ".tmpXXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) return io_error(path, "cannot create a temporary file next to it", errno);
  ::fchmod(fd, 0644);  // mkstemp creates 0600; outputs are ordinary readable files
  std::FILE* out = ::fdopen(fd, "w");
  if (out == nullptr) {
    const int e = errno;
    ::close(fd);
    std::remove(tmp.c_str());
    return io_error(path, "fdopen failed", e);
  }
  bool good = write_body(out, mesh, uvs, face_uvs);
  good = good && std::fflush(out) == 0;
  int err = errno;
  good = good && ::fsync(fd) == 0;
  if (!good) err = errno;
  if (std::fclose(out) != 0 && good) {
    good = false;
    err = errno;
  }
  if (!good) {
    std::remove(tmp.c_str());
    return io_error(path, "write failed", err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    std::remove(tmp.c_str());
    return io_error(path, "cannot rename the temporary file over it", err);
  }
  return ok();
}

}  // namespace bdflat::io
