// tools/bench_lm_ceres.cc - the NIST StRD suite with Ceres' Levenberg-
// Marquardt (DENSE_QR), for the Ceres column of bench_lm.  Same models and
// analytic Jacobians as bench_lm (mvg_nist_model, double build), tolerances
// at machine epsilon, up to 10000 iterations.  Prints one line per problem
// and start: "name start lre iterations time_us".  Built only by `make bench`.
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <vector>
#include <ceres/ceres.h>
extern "C" {
#include "mvg/nist.h"
}

namespace {

class NistCost : public ceres::CostFunction {
  public:
    explicit NistCost(const mvg_nist_problem *p) : p_(p), f_(p->n_obs) {
        set_num_residuals(p->n_obs);
        mutable_parameter_block_sizes()->push_back(p->n_params);
    }
    bool Evaluate(double const *const *params, double *residuals, double **jac) const override {
        mvg_nist_model(p_, params[0], f_.data(), jac ? jac[0] : nullptr);  // J: row-major, as Ceres
        for (int i = 0; i < p_->n_obs; i++) residuals[i] = f_[i] - p_->y[i];
        for (int i = 0; i < p_->n_obs; i++)
            if (!std::isfinite(residuals[i])) return false;
        return true;
    }
  private:
    const mvg_nist_problem *p_;
    mutable std::vector<double> f_;
};

}  // namespace

static_assert(sizeof(mvg_real) == sizeof(double), "bench_lm_ceres needs the double build");

int main(int argc, char **argv) {
    const char *dir = argc > 1 ? argv[1] : "../shared/data/nist-strd";
    for (int i = 0; i < MVG_NIST_COUNT; i++) {
        mvg_nist_problem p;
        if (mvg_nist_load(dir, mvg_nist_name(i), &p) != MVG_OK) {
            std::fprintf(stderr, "bench_lm_ceres: cannot load %s\n", mvg_nist_name(i));
            return 1;
        }
        for (int k = 0; k < 2; k++) {
            double b[MVG_NIST_MAX_PARAMS];
            ceres::Solver::Summary summary;
            int reps = 0;
            auto t0 = std::chrono::steady_clock::now();
            double us;
            do {  // repeat short runs for a stable time, as bench_lm does
                for (int j = 0; j < p.n_params; j++) b[j] = p.start[k][j];
                ceres::Problem problem;
                problem.AddResidualBlock(new NistCost(&p), nullptr, b);
                ceres::Solver::Options o;
                o.minimizer_type = ceres::TRUST_REGION;
                o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
                o.linear_solver_type = ceres::DENSE_QR;
                o.max_num_iterations = 10000;
                o.function_tolerance = std::numeric_limits<double>::epsilon();
                o.gradient_tolerance = std::numeric_limits<double>::epsilon();
                o.parameter_tolerance = std::numeric_limits<double>::epsilon();
                o.logging_type = ceres::SILENT;
                ceres::Solve(o, &problem, &summary);
                reps++;
                us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
            } while (us < 2e4 && reps < 1000);
            double lre = summary.IsSolutionUsable() ? mvg_nist_min_lre(&p, b) : 0;
            std::printf("%s %d %.2f %d %.1f\n", p.name, k + 1, lre,
                        static_cast<int>(summary.iterations.size()) - 1, us / reps);
        }
        mvg_nist_free(&p);
    }
    return 0;
}
