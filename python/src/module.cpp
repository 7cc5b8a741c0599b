// The extension module bdflat._bdflat: the public C++ API (bdflat/bdflat.h, bdflat/ipm.h) on
// numpy arrays. The Python package (python/bdflat/) wraps it. The GIL is released while a
// solve runs; the progress callable and the Ctrl-C check (PyErr_CheckSignals) take it back,
// from the solving thread, and a raised exception (KeyboardInterrupt, or one raised by the
// callable) stops the run and is re-raised when the call returns.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include "bdflat/bdflat.h"
#include "bdflat/ipm.h"

namespace py = pybind11;

namespace {

// Asked by the solver with the GIL released: true once a Python error is pending (a signal
// handler raised, or the progress callable did).
bool python_stop_requested() {
  py::gil_scoped_acquire gil;
  if (PyErr_Occurred() != nullptr) return true;
  return PyErr_CheckSignals() != 0;
}

void raise_pending() {
  if (PyErr_Occurred() != nullptr) throw py::error_already_set();
}

py::dict iteration_dict(const bdflat::Iteration& it) {
  py::dict d;
  d["iteration"] = it.iteration;
  d["kind"] = it.kind;
  d["tightest_bound_run"] = it.tightest_bound_run;
  d["curvature_error"] = it.curvature_error;
  d["energy"] = it.energy;
  d["lambda"] = it.lambda;
  d["step"] = it.step;
  d["halvings"] = it.halvings;
  d["ipm_iterations"] = it.ipm_iterations;
  d["ipm_tol"] = it.ipm_tol;
  d["ipm_status"] = it.ipm_status;
  d["seconds"] = it.seconds;
  return d;
}

py::dict stat_dict(const bdflat::Stat& s) {
  py::dict d;
  d["max"] = s.max;
  d["mean"] = s.mean;
  return d;
}

py::dict result_dict(const bdflat::Result& r) {
  py::dict d;
  d["status"] = bdflat::to_string(r.status);
  d["message"] = r.message;
  d["uv"] = r.uv;
  d["fuv"] = r.fuv;
  d["edges"] = r.edges;
  d["edge_length_sq"] = r.edge_length_sq;
  d["sigma_a"] = r.sigma_a;
  d["sigma_b"] = r.sigma_b;
  d["sqrt_tau"] = r.sqrt_tau;
  d["k"] = r.k;
  py::dict dist;
  dist["sqrt_tau"] = stat_dict(r.distortion.sqrt_tau);
  dist["sigma_a"] = stat_dict(r.distortion.sigma_a);
  dist["inv_sigma_b"] = stat_dict(r.distortion.inv_sigma_b);
  dist["k"] = stat_dict(r.distortion.k);
  d["distortion"] = dist;
  d["flips"] = r.flips;
  d["worst_angle_error"] = r.worst_angle_error;
  d["num_constrained"] = r.num_constrained;
  d["num_cones"] = r.num_cones;
  d["final_targets"] = r.final_targets;
  py::list placed;
  for (const auto& c : r.placed_cones) {
    placed.append(py::make_tuple(c.vertex, c.placed_angle, c.final_angle));
  }
  d["placed_cones"] = placed;
  d["scp_iterations"] = r.scp_iterations;
  d["ipm_iterations"] = r.ipm_iterations;
  d["stop_reason"] = r.stop_reason;
  d["finisher"] = r.finisher;
  py::list hist;
  for (const auto& it : r.history) hist.append(iteration_dict(it));
  d["history"] = hist;
  py::dict t;
  t["scp_s"] = r.timings.scp_s;
  t["cetm_s"] = r.timings.cetm_s;
  t["cut_s"] = r.timings.cut_s;
  t["layout_s"] = r.timings.layout_s;
  t["stats_s"] = r.timings.stats_s;
  t["total_s"] = r.timings.total_s;
  d["timings"] = t;
  d["report_json"] = r.report_json;
  return d;
}

bdflat::Variant variant_of(const std::string& name) {
  for (auto v : {bdflat::Variant::kV1, bdflat::Variant::kV2, bdflat::Variant::kV3,
                 bdflat::Variant::kV4, bdflat::Variant::kV5}) {
    if (name == bdflat::to_string(v)) return v;
  }
  // The CLI's wording for --variant.
  throw py::value_error("variant must be v1, v2, v3, v4 or v5 (got '" + name + "')");
}

py::dict parametrize(const Eigen::MatrixXd& V,
                     const Eigen::MatrixXi& F,
                     const Eigen::VectorXd& theta,
                     const std::string& variant,
                     std::optional<double> max_sigma,
                     std::optional<double> min_sigma,
                     std::optional<double> max_k,
                     int threads,
                     std::optional<double> time_limit,
                     std::optional<int> max_iterations,
                     const std::optional<py::function>& progress,
                     bool auto_cones,
                     double cone_sigma,
                     int max_cones,
                     double cone_quantum,
                     const std::optional<std::string>& cone_angles,
                     bool cone_prune) {
  bdflat::Options o;
  o.auto_cones.prune = cone_prune;
  o.auto_cones.enabled = auto_cones;
  o.auto_cones.cone_sigma = cone_sigma;
  o.auto_cones.max_cones = max_cones;
  o.auto_cones.quantum = cone_quantum;
  if (cone_angles) {  // None: bdflat::AutoConeOptions' default (placed iff a quantum)
    if (*cone_angles != "optimized" && *cone_angles != "placed") {
      throw py::value_error("cone_angles must be 'optimized' or 'placed' (got '" + *cone_angles +
                            "')");
    }
    o.auto_cones.optimize_angles = *cone_angles == "optimized";
  }
  o.variant = variant_of(variant);
  o.max_sigma = max_sigma;
  o.min_sigma = min_sigma;
  o.max_k = max_k;
  o.threads = threads;
  if (time_limit) {
    if (!(*time_limit > 0)) throw py::value_error("time_limit must be > 0");
    o.time_limit_s = *time_limit;
  }
  if (max_iterations) {
    if (*max_iterations < 0) throw py::value_error("max_iterations must be >= 0");
    o.max_iterations = *max_iterations;
  }
  o.should_stop = python_stop_requested;
  if (progress) {
    const py::function& f = *progress;
    o.progress = [&f](const bdflat::Iteration& it) {
      py::gil_scoped_acquire gil;
      if (PyErr_Occurred() != nullptr) return false;
      try {
        py::object ret = f(iteration_dict(it));
        return !(ret.is(py::bool_(false)));
      } catch (py::error_already_set& e) {
        e.restore();  // re-raised by raise_pending() once the run has stopped
        return false;
      }
    };
  }
  bdflat::Result r;
  {
    py::gil_scoped_release release;
    r = bdflat::parametrize(V, F, theta, o);
  }
  raise_pending();
  if (r.bad_input) throw py::value_error(r.message);
  return result_dict(r);
}

py::tuple read_mesh(const std::string& path) {
  auto m = bdflat::read_mesh(path);
  if (!m) {
    if (m.error().code == bdflat::ErrorCode::kIo) {
      PyErr_SetString(PyExc_OSError, m.error().message.c_str());
      throw py::error_already_set();
    }
    throw py::value_error(m.error().message);
  }
  return py::make_tuple(m->V, m->F, m->TC, m->FTC);
}

Eigen::VectorXd read_cones(const std::string& path,
                           const Eigen::MatrixXd& V,
                           const Eigen::MatrixXi& F,
                           bool one_based,
                           bool curvature,
                           bool renormalize) {
  auto c = bdflat::read_cones(path, V, F, {one_based, curvature, renormalize});
  if (!c) {
    if (c.error().code == bdflat::ErrorCode::kIo) {
      PyErr_SetString(PyExc_OSError, c.error().message.c_str());
      throw py::error_already_set();
    }
    throw py::value_error(c.error().message);
  }
  return *c;
}

void write_uv_obj(const std::string& path,
                  const Eigen::MatrixXd& V,
                  const Eigen::MatrixXi& F,
                  const Eigen::MatrixXd& uv,
                  const Eigen::MatrixXi& fuv) {
  auto st = bdflat::write_uv_obj(path, V, F, uv, fuv);
  if (!st) {
    if (st.error().code == bdflat::ErrorCode::kIo) {
      PyErr_SetString(PyExc_OSError, st.error().message.c_str());
      throw py::error_already_set();
    }
    throw py::value_error(st.error().message);
  }
}

}  // namespace

void bind_socp(py::module_& m);  // socp.cpp

PYBIND11_MODULE(_bdflat, m) {
  m.doc() = "bdflat: bounded-distortion parametrization [CLW16] (extension; import bdflat)";
  m.attr("__version__") = bdflat::version();
  m.def("parametrize", &parametrize, py::arg("V"), py::arg("F"), py::arg("theta"),
        py::arg("variant"), py::arg("max_sigma"), py::arg("min_sigma"), py::arg("max_k"),
        py::arg("threads"), py::arg("time_limit"), py::arg("max_iterations"), py::arg("progress"),
        py::arg("auto_cones"), py::arg("cone_sigma"), py::arg("max_cones"), py::arg("cone_quantum"),
        py::arg("cone_angles"), py::arg("cone_prune"));
  m.def("read_mesh", &read_mesh, py::arg("path"));
  m.def("read_cones", &read_cones, py::arg("path"), py::arg("V"), py::arg("F"),
        py::arg("one_based"), py::arg("curvature"), py::arg("renormalize"));
  m.def("write_uv_obj", &write_uv_obj, py::arg("path"), py::arg("V"), py::arg("F"), py::arg("uv"),
        py::arg("fuv"));
  bind_socp(m);
}
