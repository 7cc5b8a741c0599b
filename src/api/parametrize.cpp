// bdflat::parametrize(): the public call over pipeline::parametrize, with the input checks
// and defaults of `bdflat param` (build_topology's validation, io::flat_targets for an empty
// theta_hat) and the report of pipeline::report_json, so both give the same result and the
// same messages. Invariant: no exception leaves (bad_alloc included): status kError instead.
#include <cmath>
#include <exception>
#include <new>
#include <string>

#include "api/convert.h"
#include "bdflat/bdflat.h"
#include "curvature/curvature.h"
#include "io/cones.h"
#include "kernels/blas_buffers.h"
#include "kernels/memory_info.h"
#include "mesh/topology.h"
#include "metric/triangle_metric.h"
#include "pipeline/auto_cones.h"
#include "pipeline/cone_pruning.h"
#include "pipeline/pipeline.h"
#include "pipeline/report_json.h"

namespace bdflat {
namespace {

Iteration to_public(const scp::IterationRecord& r) {
  Iteration it;
  it.iteration = r.iteration;
  it.kind = scp::to_string(r.kind);
  it.tightest_bound_run = r.tightest_bound_run;
  it.curvature_error = r.curvature_error;
  it.energy = r.energy;
  it.lambda = r.lambda;
  it.step = r.step;
  it.halvings = r.halvings;
  it.ipm_iterations = r.ipm_iterations;
  it.ipm_tol = r.ipm_tol;
  it.ipm_status = r.status_text();
  it.seconds = r.seconds;
  return it;
}

Outcome to_public(pipeline::Status s) {
  switch (s) {
    case pipeline::Status::kFlat:
      return Outcome::kFlat;
    case pipeline::Status::kNotFlat:
      return Outcome::kNotFlat;
    case pipeline::Status::kError:
      return Outcome::kError;
  }
  return Outcome::kError;
}

Stat to_public(const pipeline::Stat& s) { return Stat{s.max, s.mean}; }

// Per face σa, σb, √τ, k of the final metric against the input's [CLW16 Eq. 1-3] (the
// values pipeline::distortion_stats aggregates).
void per_face_distortion(const mesh::Topology& topo,
                         const Eigen::VectorXd& e0,
                         const Eigen::VectorXd& e,
                         Result* out) {
  const Eigen::Index nf = topo.num_faces;
  out->sigma_a.resize(nf);
  out->sigma_b.resize(nf);
  out->sqrt_tau.resize(nf);
  out->k.resize(nf);
  for (mesh::Index f = 0; f < topo.num_faces; ++f) {
    const metric::Distortion d = metric::distortion(curvature::face_squared_lengths(topo, e0, f),
                                                    curvature::face_squared_lengths(topo, e, f));
    out->sigma_a[f] = d.sigma_a;
    out->sigma_b[f] = d.sigma_b;
    out->sqrt_tau[f] = d.valid ? std::sqrt(d.tau) : HUGE_VAL;
    out->k[f] = d.k;
  }
}

void fill(const pipeline::Report& rep,
          const mesh::Mesh& m,
          const mesh::Topology& topo,
          const pipeline::AutoConeOutcome* placed,
          Result* out) {
  out->status = to_public(rep.status);
  out->message = rep.message;
  out->uv = detail::to_matrix(rep.layout.uvs);
  out->fuv = detail::to_matrix(rep.cut.cut_mesh.face_cut_vertices);
  out->edges.resize(topo.num_edges, 2);
  for (mesh::Index i = 0; i < topo.num_edges; ++i) {
    out->edges(i, 0) = topo.edge_vertices[static_cast<size_t>(i)][0];
    out->edges(i, 1) = topo.edge_vertices[static_cast<size_t>(i)][1];
  }
  out->edge_length_sq = rep.scp.e;
  auto e0 = curvature::squared_lengths_from_positions(topo, m.positions);
  if (e0 && rep.scp.e.size() == topo.num_edges) per_face_distortion(topo, *e0, rep.scp.e, out);
  out->distortion = {to_public(rep.distortion.sqrt_tau), to_public(rep.distortion.sigma_a),
                     to_public(rep.distortion.inv_sigma_b), to_public(rep.distortion.k)};
  out->flips = rep.flips;
  out->worst_angle_error = rep.worst_angle_error;
  out->num_constrained = rep.num_constrained;
  out->num_cones = rep.num_cones;
  out->final_targets = Eigen::Map<const Eigen::VectorXd>(
      rep.final_targets.data(), static_cast<Eigen::Index>(rep.final_targets.size()));
  out->scp_iterations = rep.scp.iterations;
  out->ipm_iterations = rep.scp.ipm_iterations;
  out->stop_reason = scp::to_string(rep.scp.reason);
  out->finisher = scp::to_string(rep.scp.finisher);
  for (const auto& r : rep.scp.history) out->history.push_back(to_public(r));
  const auto& t = rep.timings;
  out->timings = {t.scp_s, t.cetm_s, t.cut_s, t.layout_s, t.stats_s, t.total_s};
  nlohmann::json j = pipeline::report_json(rep, topo, pipeline::RunInputs{});
  if (placed != nullptr) {
    j["cone_placement"] = pipeline::cone_report_with_final_angles(*placed, rep.final_targets);
    out->cone_placement_stop = placed->report.value("stop_reason", std::string());
    for (const cone_placement::Cone& c : placed->cones) {
      out->placed_cones.push_back(
          {c.vertex, c.angle, rep.final_targets[static_cast<size_t>(c.vertex)]});
    }
  }
  out->report_json = j.dump(2);
}

Result error_result(std::string message, bool bad_input = true) {
  Result r;
  r.status = Outcome::kError;
  r.message = std::move(message);
  r.bad_input = bad_input;
  return r;
}

Result run(const Eigen::MatrixXd& V,
           const Eigen::MatrixXi& F,
           const Eigen::VectorXd& theta_hat,
           const Options& options) {
  auto m = detail::to_mesh(V, F);
  if (!m) return error_result(m.error().message);
  std::vector<std::string> warnings;
  auto topo = mesh::build_topology(*m, &warnings);
  if (!topo) return error_result(topo.error().message);
  pipeline::Settings s;
  if (auto st = options.validate(); !st) return error_result(st.error().message);
  if (auto st = detail::to_settings(options, topo->num_faces, &s); !st) {
    return error_result(st.error().message);
  }
  std::vector<double> theta;
  const bool place = options.auto_cones.enabled;
  if (theta_hat.size() == 0) {
    auto flat = place ? Expected<std::vector<double>>(io::flat_interior_targets(*topo))
                      : io::flat_targets(*topo);
    if (!flat) return error_result(flat.error().message);
    theta = std::move(*flat);
  } else {
    // The placed cones complete Gauss-Bonnet; the given ones alone need not satisfy it.
    io::ConeReadOptions check;
    check.check_gauss_bonnet = !place;
    auto checked = io::check_targets(
        std::vector<double>(theta_hat.data(), theta_hat.data() + theta_hat.size()), "theta_hat",
        *topo, check);
    if (!checked) return error_result(checked.error().message);
    theta = std::move(checked->theta_hat);
  }
  pipeline::AutoConeOutcome placed;
  const std::vector<double> given = theta;
  const cone_placement::Settings placement = detail::to_placement_settings(options.auto_cones);
  if (place) {
    auto p = pipeline::place_auto_cones(*m, *topo, theta, placement,
                                        options.auto_cones.optimizes_angles());
    if (!p) return error_result(p.error().message);
    placed = std::move(*p);
    theta = placed.theta_hat;
  }
  bool stop = false;
  s.scp.should_stop = [&stop, &options] {
    if (!stop && options.should_stop && options.should_stop()) stop = true;
    return stop;
  };
  auto progress = [&stop, &options](const scp::IterationRecord& r) {
    if (options.progress && !options.progress(to_public(r))) stop = true;
  };
  if (place && options.auto_cones.prune) {
    auto pruned = pipeline::prune_auto_cones(*m, *topo, given, placement, placed, s, progress);
    if (!pruned) return error_result(pruned.error().message);
    placed = std::move(pruned->placed);
    theta = placed.theta_hat;
    pipeline::use_pruned_start(*pruned, &s);
  }
  auto rep = pipeline::parametrize(*m, *topo, theta, s, progress);
  if (!rep) {
    // Setup errors of the stages (bounds, reference map, ...) are about the input too, except
    // a numerical failure (e.g. out of memory in the factorization).
    return error_result(rep.error().message, rep.error().code != ErrorCode::kNumerical &&
                                                 rep.error().code != ErrorCode::kInternal);
  }
  Result out;
  fill(*rep, *m, *topo, place ? &placed : nullptr, &out);
  return out;
}

}  // namespace

Result parametrize(const Eigen::MatrixXd& V,
                   const Eigen::MatrixXi& F,
                   const Eigen::VectorXd& theta_hat,
                   const Options& options) {
  try {
    kernels::reserve_blas_buffers();  // while memory is free (kernels/blas_buffers.h)
    return run(V, F, theta_hat, options);
  } catch (const std::bad_alloc&) {
    return error_result(kernels::out_of_memory_message(), false);
  } catch (const std::exception& e) {
    return error_result(e.what(), false);
  } catch (...) {
    return error_result("unknown exception", false);
  }
}

}  // namespace bdflat
