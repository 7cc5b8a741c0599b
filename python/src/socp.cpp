// bdflat._bdflat._socp_solve: ipm::solve on CSC arrays (python/bdflat/socp.py builds them
// from scipy.sparse and maps the result onto ECOS's keys). GIL released while solving;
// Ctrl-C stops at the next IPM iteration (KeyboardInterrupt).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bdflat/ipm.h"

namespace py = pybind11;

namespace {

using IndexArray = py::array_t<int32_t, py::array::c_style | py::array::forcecast>;
using ValueArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A CSC matrix from (rows, cols, indptr, indices, data) with sorted, unique row indices.
bdflat::ipm::SparseMatrix csc(const py::tuple& t, const char* name) {
  const auto rows = t[0].cast<Eigen::Index>();
  const auto cols = t[1].cast<Eigen::Index>();
  const auto indptr = t[2].cast<IndexArray>();
  const auto indices = t[3].cast<IndexArray>();
  const auto data = t[4].cast<ValueArray>();
  if (indptr.size() != cols + 1 || indices.size() != data.size() ||
      (cols >= 0 && indptr.at(cols) != indices.size())) {
    throw py::value_error(std::string(name) + ": inconsistent CSC arrays");
  }
  for (py::ssize_t i = 0; i < indices.size(); ++i) {
    if (indices.at(i) < 0 || indices.at(i) >= rows) {
      throw py::value_error(std::string(name) + ": row index out of range");
    }
  }
  const Eigen::Map<const bdflat::ipm::SparseMatrix> m(rows, cols,
                                                      static_cast<Eigen::Index>(data.size()),
                                                      indptr.data(), indices.data(), data.data());
  return bdflat::ipm::SparseMatrix(m);
}

py::dict solve(const py::tuple& P,
               const Eigen::VectorXd& q,
               const py::tuple& G,
               const Eigen::VectorXd& h,
               int32_t l,
               const std::vector<int32_t>& soc,
               const py::tuple& A,
               const Eigen::VectorXd& b,
               const py::dict& settings) {
  bdflat::ipm::Problem p;
  p.P = csc(P, "P");
  p.q = q;
  p.G = csc(G, "G");
  p.h = h;
  p.A = csc(A, "A");
  p.b = b;
  p.cones.nonneg = l;
  p.cones.soc = soc;
  bdflat::ipm::Settings s;
  for (auto item : settings) {
    const auto key = item.first.cast<std::string>();
    if (key == "tol_feas")
      s.tol_feas = item.second.cast<double>();
    else if (key == "tol_gap_abs")
      s.tol_gap_abs = item.second.cast<double>();
    else if (key == "tol_gap_rel")
      s.tol_gap_rel = item.second.cast<double>();
    else if (key == "reduced_tol_feas")
      s.reduced_tol_feas = item.second.cast<double>();
    else if (key == "reduced_tol_gap_abs")
      s.reduced_tol_gap_abs = item.second.cast<double>();
    else if (key == "reduced_tol_gap_rel")
      s.reduced_tol_gap_rel = item.second.cast<double>();
    else if (key == "max_iter")
      s.max_iter = item.second.cast<int32_t>();
    else if (key == "verbosity")
      s.verbosity = item.second.cast<int32_t>();
    else if (key == "num_threads")
      s.num_threads = item.second.cast<int32_t>();
    else if (key == "time_limit_s")
      s.time_limit_s = item.second.cast<double>();
    else
      throw py::value_error("unknown solver setting '" + key + "'");
  }
  s.should_stop = [] {
    py::gil_scoped_acquire gil;
    return PyErr_Occurred() != nullptr || PyErr_CheckSignals() != 0;
  };
  bdflat::Expected<bdflat::ipm::Result> r = bdflat::Error{};
  {
    py::gil_scoped_release release;
    r = bdflat::ipm::solve(p, s);
  }
  if (PyErr_Occurred() != nullptr) throw py::error_already_set();
  if (!r) throw py::value_error(r.error().message);
  py::dict d;
  d["status"] = bdflat::ipm::to_string(r->status);
  d["x"] = r->x;
  d["s"] = r->s;
  d["z"] = r->z;
  d["y"] = r->y;
  d["pcost"] = r->pcost;
  d["dcost"] = r->dcost;
  d["gap"] = r->gap;
  d["pres"] = r->pres;
  d["dres"] = r->dres;
  d["iter"] = r->iterations;
  d["message"] = r->message;
  d["setup_s"] = r->timings.setup_s + r->timings.analyze_s;
  d["total_s"] = r->timings.total_s;
  return d;
}

}  // namespace

void bind_socp(py::module_& m) {
  m.def("_socp_solve", &solve, py::arg("P"), py::arg("q"), py::arg("G"), py::arg("h"), py::arg("l"),
        py::arg("soc"), py::arg("A"), py::arg("b"), py::arg("settings"));
}
