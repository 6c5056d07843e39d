// tools/bench_ba_ceres.cc - the Ceres side of tools/bench_ba: the same BAL
// camera model (tools/bal_model.c, analytic Jacobians) as a
// SizedCostFunction<2, 9, 3>, points eliminated first (Schur ordering),
// SPARSE_SCHUR (SuiteSparse) or DENSE_SCHUR, one thread.
#include <cstring>
#include <ctime>
#include <ceres/ceres.h>
#include "bench_ba.h"

namespace {

class BalCost final : public ceres::SizedCostFunction<2, 9, 3> {
 public:
  BalCost(double u, double v) : u_(u), v_(v) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    double pred[2], Jc[18], Jp[6];
    const bool jac = J != nullptr && (J[0] != nullptr || J[1] != nullptr);
    if (bal_project(p[0], p[1], pred, jac ? Jc : nullptr, jac ? Jp : nullptr)) return false;
    r[0] = pred[0] - u_;
    r[1] = pred[1] - v_;
    if (jac) {
      if (J[0]) std::memcpy(J[0], Jc, sizeof Jc);
      if (J[1]) std::memcpy(J[1], Jp, sizeof Jp);
    }
    return true;
  }

 private:
  double u_, v_;
};

}  // namespace

extern "C" int bench_ceres_solve(mvg_bal* b, int kind, const bench_opts* bo,
                                 bench_result* res) {
  double* x = b->x;
  double* pts = x + 9 * static_cast<size_t>(b->n_cams);
  ceres::Problem problem;
  const double t_build = bench_cpu_seconds();
  for (int k = 0; k < b->n_obs; k++) {
    problem.AddResidualBlock(new BalCost(b->obs[k].x[0], b->obs[k].x[1]), nullptr,
                             x + 9 * static_cast<size_t>(b->obs[k].cam),
                             pts + 3 * static_cast<size_t>(b->obs[k].point));
  }
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (int p = 0; p < b->n_points; p++) {
    if (problem.HasParameterBlock(pts + 3 * static_cast<size_t>(p)))
      ordering->AddElementToGroup(pts + 3 * static_cast<size_t>(p), 0);
  }
  for (int c = 0; c < b->n_cams; c++) {
    if (problem.HasParameterBlock(x + 9 * static_cast<size_t>(c)))
      ordering->AddElementToGroup(x + 9 * static_cast<size_t>(c), 1);
  }
  ceres::Solver::Options o;
  o.linear_solver_type = kind == 2 ? ceres::ITERATIVE_SCHUR
                         : kind == 1 ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
  if (kind == 2) {
    o.preconditioner_type = ceres::SCHUR_JACOBI;
    o.eta = bo->cg_tol;
  }
  o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  o.linear_solver_ordering.reset(ordering);
  o.num_threads = 1;
  o.max_num_iterations = bo->max_iter;
  o.function_tolerance = bo->ftol;
  o.parameter_tolerance = bo->xtol;
  o.gradient_tolerance = bo->gtol;
  o.minimizer_progress_to_stdout = false;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  const double t0 = bench_cpu_seconds();
  ceres::Solve(o, &problem, &s);
  const double t1 = bench_cpu_seconds();
  res->build_time = t0 - t_build;
  res->time = t1 - t0;
  res->initial_cost = s.initial_cost;
  res->final_cost = s.final_cost;
  res->iterations = s.num_successful_steps;
  res->solves = s.num_successful_steps + s.num_unsuccessful_steps;
  res->t_jac = s.jacobian_evaluation_time_in_seconds;
  res->t_linear = s.linear_solver_time_in_seconds;
  res->t_cost = s.residual_evaluation_time_in_seconds;
  std::snprintf(res->term, sizeof res->term, "%s",
                ceres::TerminationTypeToString(s.termination_type));
  return s.IsSolutionUsable() ? 0 : 1;
}
