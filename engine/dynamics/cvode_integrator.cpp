#include "engine/dynamics/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "engine/common/input_error.hpp"
#include "engine/dynamics/eigen_lu_solver.hpp"

namespace tkasim {
namespace {

// RAII owners of the SUNDIALS objects.
struct ContextDeleter {
  void operator()(SUNContext context) const { SUNContext_Free(&context); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct CvodeMemoryDeleter {
  void operator()(void* memory) const { CVodeFree(&memory); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using CvodeMemoryPtr = std::unique_ptr<void, CvodeMemoryDeleter>;

std::string formatDouble(double x) {
  std::ostringstream out;
  out.precision(10);
  out << x;
  return out.str();
}

std::string getFlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by CVODE
  std::string result = name != nullptr ? name : "CV_UNKNOWN(" + std::to_string(flag) + ")";
  std::free(name);
  return result;
}

// A readable explanation of a CVode() failure flag, in terms of our options.
std::string describeFailure(int flag, const IntegratorOptions& options) {
  switch (flag) {
    case CV_TOO_MUCH_WORK:
      return "max_steps = " + std::to_string(options.max_steps) +
             " steps taken without reaching t_out";
    case CV_TOO_MUCH_ACC:
      return "the requested accuracy cannot be reached in double precision (rel_tol/abs_tol "
             "too small)";
    case CV_ERR_FAILURE:
      return "the local error test failed repeatedly or with |h| = min_step = " +
             formatDouble(options.min_step) + " s";
    case CV_CONV_FAILURE:
      return "the Newton iteration failed to converge repeatedly or with |h| = min_step = " +
             formatDouble(options.min_step) + " s";
    case CV_LINIT_FAIL:
    case CV_LSETUP_FAIL:
      return "the dense linear solver setup (difference-quotient Jacobian or LU factorisation) "
             "failed";
    case CV_LSOLVE_FAIL:
      return "the dense linear solve failed";
    case CV_RHSFUNC_FAIL:
      return "the derivative failed in an unrecoverable manner";
    case CV_FIRST_RHSFUNC_ERR:
      return "the derivative cannot be evaluated at the initial state";
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
      return "the derivative cannot be evaluated (calcDerivative returned false or a "
             "non-finite value) and reducing the step did not help";
    case CV_TOO_CLOSE:
      return "t_out is too close to the start time to take a first step";
    case CV_ILL_INPUT:
      return "CVODE rejected an input";
    case CV_MEM_FAIL:
      return "out of memory";
    default:
      return "CVODE failed";
  }
}

}  // namespace

struct CvodeBdf::Impl {
  Impl(OdeSystem& system_in, const IntegratorOptions& options_in)
      : system(system_in), options(options_in), n(system_in.size()) {
    validateIntegratorOptions(options, n);
    TKASIM_DEMAND(n > 0);
    SUNContext raw_context = nullptr;
    if (SUNContext_Create(nullptr, &raw_context) != 0 || raw_context == nullptr) {
      throw std::runtime_error("cvode_bdf: SUNContext_Create failed");
    }
    context.reset(raw_context);
    y.reset(N_VNew_Serial(n, context.get()));
    abs_tol.reset(N_VNew_Serial(n, context.get()));
    if (!y || !abs_tol) throw std::runtime_error("cvode_bdf: N_VNew_Serial failed");
    double* tol = N_VGetArrayPointer(abs_tol.get());
    for (int i = 0; i < n; ++i) {
      tol[i] =
          options.abs_tol_per_state.size() == n ? options.abs_tol_per_state[i] : options.abs_tol;
    }
  }

  // Throws for a failed setup call (options were validated, so this means a SUNDIALS problem).
  void check(int flag, const char* call) const {
    if (flag == CV_SUCCESS) return;
    throw std::runtime_error("cvode_bdf: " + std::string(call) + " returned " + getFlagName(flag) +
                             (last_error.empty() ? "" : ": " + last_error));
  }

  void setUp(double t0) {
    memory.reset();  // the solver before what it uses
    linear_solver.reset();
    jacobian.reset();
    last_error.clear();
    pending_exception = nullptr;

    memory.reset(CVodeCreate(CV_BDF, context.get()));
    if (!memory) throw std::runtime_error("cvode_bdf: CVodeCreate failed");
    void* mem = memory.get();
    check(CVodeSetErrHandlerFn(mem, &Impl::storeError, this), "CVodeSetErrHandlerFn");
    check(CVodeInit(mem, &Impl::calcRhs, t0, y.get()), "CVodeInit");
    check(CVodeSetUserData(mem, this), "CVodeSetUserData");
    check(CVodeSVtolerances(mem, options.rel_tol, abs_tol.get()), "CVodeSVtolerances");
    jacobian.reset(SUNDenseMatrix(n, n, context.get()));
    if (!jacobian) throw std::runtime_error("cvode_bdf: SUNDenseMatrix failed");
    if (options.linear_solver == CvodeLinearSolver::EigenLu) {
      linear_solver.reset(makeEigenLuSolver(n, context.get()));
    } else {
      linear_solver.reset(SUNLinSol_Dense(y.get(), jacobian.get(), context.get()));
    }
    if (!linear_solver) throw std::runtime_error("cvode_bdf: making the linear solver failed");
    check(CVodeSetLinearSolver(mem, linear_solver.get(), jacobian.get()), "CVodeSetLinearSolver");
    // Without a CVodeSetJacFn, CVODE forms J by difference quotients.
    if (options.jacobian == CvodeJacobian::System && system.providesJacobian())
      check(CVodeSetJacFn(mem, &Impl::calcJacobian), "CVodeSetJacFn");
    check(CVodeSetMaxOrd(mem, options.max_order), "CVodeSetMaxOrd");
    check(CVodeSetMaxStep(mem, options.max_step), "CVodeSetMaxStep");
    check(CVodeSetMinStep(mem, options.min_step), "CVodeSetMinStep");
    check(CVodeSetInitStep(mem, options.initial_step > 0.0 ? options.initial_step : 0.0),
          "CVodeSetInitStep");
    check(CVodeSetMaxNumSteps(mem, options.max_steps), "CVodeSetMaxNumSteps");
    check(CVodeSetMaxHnilWarns(mem, -1), "CVodeSetMaxHnilWarns");  // no "t + h = t" warnings
  }

  void updateStats() {
    void* mem = memory.get();
    long steps = 0, rhs = 0, lin_rhs = 0, err_fails = 0, solve_fails = 0, jacobians = 0;
    long setups = 0;
    CVodeGetNumSteps(mem, &steps);
    CVodeGetNumRhsEvals(mem, &rhs);
    CVodeGetNumLinRhsEvals(mem, &lin_rhs);
    CVodeGetNumErrTestFails(mem, &err_fails);
    CVodeGetNumStepSolveFails(mem, &solve_fails);
    CVodeGetNumJacEvals(mem, &jacobians);
    CVodeGetNumLinSolvSetups(mem, &setups);
    stats.steps = steps;
    stats.rejected_steps = err_fails + solve_fails;
    stats.rhs_evaluations = rhs + lin_rhs;
    stats.jacobian_evaluations = jacobians;
    stats.lu_factorisations = setups;
  }

  // CVRhsFn: 0 = success, 1 = recoverable failure (CVODE retries smaller), -1 = abort.
  static int calcRhs(sunrealtype t, N_Vector y_in, N_Vector ydot_out, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      double* ydot = N_VGetArrayPointer(ydot_out);
      if (!self->system.calcDerivative(t, N_VGetArrayPointer(y_in), ydot)) return 1;
      return Eigen::Map<const Eigen::VectorXd>(ydot, self->n).allFinite() ? 0 : 1;
    } catch (...) {
      self->pending_exception = std::current_exception();
      return -1;
    }
  }

  // CVLsJacFn: J = df/dy into the dense matrix (column-major, leading dimension n); 0 =
  // success, 1 = recoverable failure, -1 = abort (an exception, rethrown from advanceTo).
  static int calcJacobian(sunrealtype t, N_Vector y_in, N_Vector /*fy*/, SUNMatrix jac,
                          void* user_data, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      double* J = SUNDenseMatrix_Data(jac);
      if (!self->system.calcJacobian(t, N_VGetArrayPointer(y_in), J)) return 1;
      return Eigen::Map<const Eigen::MatrixXd>(J, self->n, self->n).allFinite() ? 0 : 1;
    } catch (...) {
      self->pending_exception = std::current_exception();
      return -1;
    }
  }

  // CVErrHandlerFn: keeps the last error message instead of printing it; drops warnings.
  static void storeError(int error_code, const char* /*module*/, const char* function, char* msg,
                         void* user_data) {
    if (error_code == CV_WARNING) return;
    try {
      auto* self = static_cast<Impl*>(user_data);
      self->last_error = std::string(function != nullptr ? function : "CVODE") + ": " +
                         (msg != nullptr ? msg : "");
    } catch (...) {  // must not unwind through C; losing the message is acceptable
    }
  }

  OdeSystem& system;
  const IntegratorOptions options;
  const int n;
  // Declaration order = reverse destruction order: the context outlives everything made in it,
  // the vectors and the matrix outlive the solver memory that refers to them.
  ContextPtr context;
  VectorPtr y;  // CVODE's output vector (its own state lives in its Nordsieck array)
  VectorPtr abs_tol;
  MatrixPtr jacobian;
  LinearSolverPtr linear_solver;
  CvodeMemoryPtr memory;

  double t = 0.0;
  bool started = false;
  bool failed = false;
  std::string failure_message;
  std::string last_error;
  std::exception_ptr pending_exception;
  IntegratorStats stats;
};

CvodeBdf::CvodeBdf(OdeSystem& system, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>(system, options)) {}

CvodeBdf::~CvodeBdf() = default;

double CvodeBdf::time() const {
  return impl_->t;
}

const IntegratorStats& CvodeBdf::stats() const {
  return impl_->stats;
}

void CvodeBdf::reset(double t0, const Eigen::VectorXd& y0) {
  Impl& s = *impl_;
  TKASIM_DEMAND(y0.size() == s.n);
  TKASIM_DEMAND(std::isfinite(t0));
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(s.y.get()), s.n) = y0;
  s.started = false;
  s.setUp(t0);
  s.t = t0;
  s.started = true;
  s.failed = false;
  s.failure_message.clear();
  s.stats = IntegratorStats{};
}

AdvanceResult CvodeBdf::advanceTo(double t_out, Eigen::VectorXd& y) {
  Impl& s = *impl_;
  TKASIM_DEMAND(s.started);
  TKASIM_DEMAND(t_out >= s.t);  // also false for NaN
  const auto copyState = [&] {
    y = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(s.y.get()), s.n);
  };
  if (s.failed) {
    copyState();
    return {false, s.failure_message + " (an earlier advanceTo failed; call reset())"};
  }
  if (t_out == s.t) {
    copyState();
    return {};
  }

  s.last_error.clear();
  sunrealtype t_reached = s.t;
  int flag = CVodeSetStopTime(s.memory.get(), t_out);
  if (flag == CV_SUCCESS) flag = CVode(s.memory.get(), t_out, s.y.get(), &t_reached, CV_NORMAL);
  s.updateStats();
  copyState();

  if (flag >= 0 && t_reached == t_out && !s.pending_exception) {
    s.t = t_out;
    return {};
  }

  // Failure: CVODE left the last successful step's state (time t_reached) in y.
  s.failed = true;
  if (std::isfinite(t_reached) && t_reached >= s.t && t_reached <= t_out) s.t = t_reached;
  if (s.pending_exception) {
    s.failure_message =
        "cvode_bdf: the system threw an exception near t = " + formatDouble(s.t) + " s";
    std::exception_ptr e = s.pending_exception;
    s.pending_exception = nullptr;
    std::rethrow_exception(e);
  }
  if (flag >= 0) {
    s.failure_message = "cvode_bdf: CVode returned " + getFlagName(flag) +
                        " at t = " + formatDouble(t_reached) +
                        " s instead of t_out = " + formatDouble(t_out) + " s";
  } else {
    s.failure_message = "cvode_bdf failed at t = " + formatDouble(s.t) +
                        " s before t_out = " + formatDouble(t_out) +
                        " s: " + describeFailure(flag, s.options) + " (" + getFlagName(flag) + ")" +
                        (s.last_error.empty() ? "" : "; " + s.last_error);
  }
  return {false, s.failure_message};
}

}  // namespace tkasim
