#include "tests/nmpc/ipopt_reference.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <limits>

#include "tests/nmpc/reference.h"

namespace trellis::nmpc::testing {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class Adaptor : public Ipopt::TNLP {
 public:
  Adaptor(const DenseNlp& nlp, IpoptResult& out) : nlp_(nlp), out_(out) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = nlp_.n;
    m = nlp_.m;
    nnz_jac_g = nlp_.n * nlp_.m;
    nnz_h_lag = nlp_.n * (nlp_.n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) {
      xl[i] = nlp_.x_lower[static_cast<std::size_t>(i)];
      xu[i] = nlp_.x_upper[static_cast<std::size_t>(i)];
    }
    for (Index i = 0; i < m; ++i) {
      gl[i] = nlp_.g_lower[static_cast<std::size_t>(i)];
      gu[i] = nlp_.g_upper[static_cast<std::size_t>(i)];
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = nlp_.x_start[static_cast<std::size_t>(i)];
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = nlp_.f(x);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    nlp_.grad(x, g);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    if (m > 0) nlp_.g(x, g);
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* row, Index* col, Number* v) override {
    if (v == nullptr) {
      for (Index r = 0; r < m; ++r) {
        for (Index c = 0; c < n; ++c) {
          row[r * n + c] = r;
          col[r * n + c] = c;
        }
      }
    } else if (m > 0) {
      nlp_.jac(x, v);
    }
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index,
              Index* row, Index* col, Number* v) override {
    if (!nlp_.hess) return false;
    if (v == nullptr) {
      Index k = 0;
      for (Index r = 0; r < n; ++r) {
        for (Index c = 0; c <= r; ++c) {
          row[k] = r;
          col[k] = c;
          ++k;
        }
      }
    } else {
      std::vector<double> full(static_cast<std::size_t>(n * n));
      nlp_.hess(x, obj_factor, lambda, full.data());
      Index k = 0;
      for (Index r = 0; r < n; ++r) {
        for (Index c = 0; c <= r; ++c) v[k++] = full[static_cast<std::size_t>(r * n + c)];
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* zl, const Number* zu,
                         Index m, const Number*, const Number* lambda, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.status = static_cast<int>(status);
    out_.ok = status == Ipopt::SUCCESS;
    out_.objective = obj;
    out_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    out_.z_lower = Eigen::Map<const Eigen::VectorXd>(zl, n);
    out_.z_upper = Eigen::Map<const Eigen::VectorXd>(zu, n);
    out_.lambda = m > 0 ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(lambda, m)) : Eigen::VectorXd();
  }

 private:
  const DenseNlp& nlp_;
  IpoptResult& out_;
};

}  // namespace

IpoptResult solve_ipopt(const DenseNlp& nlp, double tolerance) {
  IpoptResult out;
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = new Adaptor(nlp, out);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", tolerance);
  app->Options()->SetNumericValue("dual_inf_tol", tolerance);
  app->Options()->SetNumericValue("compl_inf_tol", tolerance);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetIntegerValue("max_iter", 3000);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (!nlp.hess) app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  if (nlp.quadratic_objective) app->Options()->SetStringValue("hessian_constant", "yes");
  if (nlp.linear_constraints) {
    app->Options()->SetStringValue("jac_c_constant", "yes");
    app->Options()->SetStringValue("jac_d_constant", "yes");
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) return out;
  app->OptimizeTNLP(tnlp);
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  out.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  return out;
}

IpoptResult solve_qp_ipopt(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                           double penalty, double tolerance) {
  const int n = static_cast<int>(g.size()), m = static_cast<int>(b.size());
  const double inf = std::numeric_limits<double>::infinity();
  DenseNlp nlp;
  nlp.n = n + m;
  nlp.m = m;
  for (int i = 0; i < n; ++i) {
    nlp.x_lower.push_back(lower(i));
    nlp.x_upper.push_back(upper(i));
    nlp.x_start.push_back(0.5 * (lower(i) + upper(i)));
  }
  for (int i = 0; i < m; ++i) {
    nlp.x_lower.push_back(0.0);
    nlp.x_upper.push_back(inf);
    nlp.x_start.push_back(1.0);
    nlp.g_lower.push_back(b(i));
    nlp.g_upper.push_back(inf);
  }
  nlp.f = [&](const double* x) {
    Eigen::Map<const Eigen::VectorXd> d(x, n), s(x + n, m);
    return 0.5 * d.dot(H * d) + g.dot(d) + penalty * s.sum();
  };
  nlp.grad = [&](const double* x, double* out) {
    Eigen::Map<const Eigen::VectorXd> d(x, n);
    Eigen::Map<Eigen::VectorXd>(out, n) = H * d + g;
    for (int i = 0; i < m; ++i) out[n + i] = penalty;
  };
  nlp.g = [&](const double* x, double* out) {
    Eigen::Map<const Eigen::VectorXd> d(x, n), s(x + n, m);
    Eigen::Map<Eigen::VectorXd>(out, m) = A * d + s;
  };
  nlp.jac = [&](const double*, double* out) {
    const int nn = n + m;
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c < nn; ++c) out[r * nn + c] = (c < n) ? A(r, c) : (c - n == r ? 1.0 : 0.0);
    }
  };
  nlp.hess = [&](const double*, double obj_factor, const double*, double* out) {
    const int nn = n + m;
    for (int r = 0; r < nn; ++r) {
      for (int c = 0; c < nn; ++c) out[r * nn + c] = (r < n && c < n) ? obj_factor * H(r, c) : 0.0;
    }
  };
  nlp.linear_constraints = true;
  nlp.quadratic_objective = true;
  return solve_ipopt(nlp, tolerance);
}

IpoptResult solve_ocp_ipopt(const Params& p, const Problem& pb, const Eigen::VectorXd& U0, bool soft,
                            double tolerance) {
  const int nu = 2 * p.horizon;
  const int mc = p.horizon * pb.num_obstacles;
  const int ns = soft ? mc : 0;
  const double inf = std::numeric_limits<double>::infinity();
  DenseNlp nlp;
  nlp.n = nu + ns;
  nlp.m = mc;
  for (int k = 0; k < p.horizon; ++k) {
    nlp.x_lower.insert(nlp.x_lower.end(), {-p.u_max, -p.r_max});
    nlp.x_upper.insert(nlp.x_upper.end(), {p.u_max, p.r_max});
  }
  for (int i = 0; i < nu; ++i) nlp.x_start.push_back(U0(i));
  const Eigen::VectorXd c0 = constraint_values(p, pb, U0);
  for (int i = 0; i < ns; ++i) {
    nlp.x_lower.push_back(0.0);
    nlp.x_upper.push_back(inf);
    nlp.x_start.push_back(std::max(0.0, -c0(i)) + 1e-3);
  }
  for (int i = 0; i < mc; ++i) {
    nlp.g_lower.push_back(0.0);
    nlp.g_upper.push_back(inf);
  }
  auto U_of = [nu](const double* x) { return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(x, nu)); };
  nlp.f = [&, U_of](const double* x) {
    double f = cost_value(p, pb, U_of(x));
    for (int i = 0; i < ns; ++i) f += p.obstacle_penalty * x[nu + i];
    return f;
  };
  nlp.grad = [&, U_of](const double* x, double* out) {
    const Eigen::VectorXd g = cost_gradient(p, pb, U_of(x));
    for (int i = 0; i < nu; ++i) out[i] = g(i);
    for (int i = 0; i < ns; ++i) out[nu + i] = p.obstacle_penalty;
  };
  nlp.g = [&, U_of](const double* x, double* out) {
    const Eigen::VectorXd c = constraint_values(p, pb, U_of(x));
    for (int i = 0; i < mc; ++i) out[i] = c(i) + (soft ? x[nu + i] : 0.0);
  };
  nlp.jac = [&, U_of](const double* x, double* out) {
    const Eigen::MatrixXd A = constraint_jacobian(p, pb, U_of(x));
    const int nn = nu + ns;
    for (int r = 0; r < mc; ++r) {
      for (int c = 0; c < nn; ++c) out[r * nn + c] = (c < nu) ? A(r, c) : (soft && c - nu == r ? 1.0 : 0.0);
    }
  };
  // Hessian of the Lagrangian: central differences of its exact (dual-number) gradient. Only Newton's convergence
  // rate depends on it; the optimum is fixed by the exact first derivatives.
  nlp.hess = [&, U_of](const double* x, double obj_factor, const double* lambda, double* out) {
    const int nn = nu + ns;
    auto lag_grad = [&](const Eigen::VectorXd& U) {
      Eigen::VectorXd g = obj_factor * cost_gradient(p, pb, U);
      if (mc > 0) {
        const Eigen::MatrixXd A = constraint_jacobian(p, pb, U);
        g += A.transpose() * Eigen::Map<const Eigen::VectorXd>(lambda, mc);
      }
      return g;
    };
    const Eigen::VectorXd U = U_of(x);
    Eigen::MatrixXd Hm = Eigen::MatrixXd::Zero(nn, nn);
    const double h = 1e-5;
    for (int i = 0; i < nu; ++i) {
      Eigen::VectorXd up = U, dn = U;
      up(i) += h;
      dn(i) -= h;
      Hm.col(i).head(nu) = (lag_grad(up) - lag_grad(dn)) / (2 * h);
    }
    Hm.topLeftCorner(nu, nu) = 0.5 * (Hm.topLeftCorner(nu, nu) + Hm.topLeftCorner(nu, nu).transpose()).eval();
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(out, nn, nn) = Hm;
  };
  return solve_ipopt(nlp, tolerance);
}

}  // namespace trellis::nmpc::testing
