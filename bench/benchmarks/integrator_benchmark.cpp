// Why the closed loop is integrated as it is: CPU time per simulated 6 s cycle of the servo-positioner
// (poly7 reference, rig P1 plant, Ts = 1 ms) against the accuracy of the metrics, for several integrators,
// on three instances:
//   BM_PaperBox_46, BM_PaperBox_200    paper box: the paper's gains (46.01, 3891.38, 335.96) and the
//                                      empirical ones (200, 5000, 150);
//   BM_WideBox_45, _26, _500           wide box: (45.56, 5858.2, 635.24) (Firefly's exploit, lightly
//                                      damped), (25.9, 2591.5, 1083.6), (500, 4100, 350);
//   BM_Sensor                          (44.70, 5670.5, 617.1) with an encoder of 1 um, 1 um position
//                                      noise and 2e4 Pa pressure noise (noise seed 1).
// Integrators (the second part of each name):
//   default              the project's error control, SimOptions with rtol = 1e-4 (paper box) or 1e-3
//                        (wide box, sensors): what stage 2 runs;
//   ros4_fixed/m         the project's ROS4 with m equal substeps per period, no error control;
//   ros3_fixed/m         the same with ROS3;
//   rk4_fixed/m          classical RK4 with m substeps per period;
//   cvode/rtol           SUNDIALS CVODE, BDF (orders 1-5), dense Newton with the exact Jacobian;
//   arkode_dirk/rtol     SUNDIALS ARKODE ARKStep as a DIRK (its default implicit order-4 table,
//                        SDIRK-5-3-4), dense Newton with the exact Jacobian, the Newton matrix rebuilt at
//                        every step (ARKStepSetLSetupFrequency(1), see ArkodeDirkPeriod).
// (The SUNDIALS ones only when CMake found SUNDIALS 6: TUNEBENCH_HAVE_SUNDIALS.) Their absolute
// tolerances are rtol times the state scales of the project's error norm (1e-4 m, 1e-2 m/s, 1e6 Pa, 1 V).
// The controller holds u over each period, so they are re-initialised at every sample (CVodeReInit /
// ARKStepReInit) and stop exactly at the next one (stop time). They run the same closed loop as
// simulate(): the plant's right-hand side and Jacobian of problems/servo/plant_kernel.hpp, the project's
// CascadeController, the same sampled reference and sensor errors, the metrics over the samples k = 0..N
// of docs/servo-model.md, section 3. Only the integration of each period differs; at start-up the
// program checks that this loop with the project's own ROS4 step reproduces simulate() (printed on stderr).
//
// Counters:
//   deviation            the largest relative deviation of max_error_m, rms_error_m, rms_u_V,
//                        max_abs_u_V, max_flow_chamber1_m3s, max_flow_chamber2_m3s from the reference
//                        (the project's RK4 at a fixed 1e-6 s step, computed once per gain set). It is
//                        MEASURED, not a tolerance: a SUNDIALS rtol or the default's rtol is a request,
//                        the deviation is what came out. The label names the metric that is worst.
//   substeps_per_period  fixed schemes: m; default: the run kept (total_substeps_per_period and runs: its
//                        cost over all runs); SUNDIALS: internal steps per period (rhs_per_period and
//                        jac_per_period: right-hand-side and Jacobian evaluations per period).
// The CPU column is the time of one cycle (one simulation per iteration); on a shared machine read it, not
// the wall time. A run that diverges is reported as an error.
//
// Resolution of the deviation (measured when this program was written): in the paper box the reference is
// good to about 1e-9 (ROS4 with 32 substeps comes within 4e-10 of it); in the wide box to about 3e-6
// (RK4 at 5e-7 s differs from it by 2e-6 to 3.3e-6, roundoff over 6e6 steps in a lightly damped loop,
// while ROS4 with 64 substeps agrees with RK4 at 5e-7 s to 4e-7 to 1e-6). On the sensor instance the
// 1 um quantiser makes every metric a discontinuous function of the state: once an integration error moves
// one sample across a quantisation level the controller sees a 1 um step, and the metrics move by about
// 1e-4. The reference itself is reproducible (RK4 at 5e-7 s: 2e-10), but every cheaper integrator levels
// off at 1e-4 to 3e-4 there (with the quantiser off, the same runs converge normally).
//
// Run (SUNDIALS: Debian's libsundials-dev, found when CMake configures):
//   ninja -C build integrator_benchmark
//   build/bench/benchmarks/integrator_benchmark --benchmark_min_time=1
// (--benchmark_filter='WideBox_26' for one gain set; --benchmark_format=json for the numbers.)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "problems/servo/controller.hpp"
#include "problems/servo/plant.hpp"
#include "problems/servo/plant_kernel.hpp"
#include "problems/servo/plant_params.hpp"
#include "problems/servo/scalar.hpp"
#include "problems/servo/sensors.hpp"
#include "problems/servo/simulate.hpp"
#include "problems/trajectory/poly7.hpp"

#ifdef TUNEBENCH_HAVE_SUNDIALS
#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#endif

namespace {

using tb::servo::ControllerParams;
using tb::servo::Gains;
using tb::servo::PlantParams;
using tb::servo::SampledReference;
using tb::servo::SensorParams;
using tb::servo::SimOptions;
using tb::servo::SimResult;
namespace detail = tb::servo::detail;
using XD = detail::X<double>;

// ----------------------------------------------------------------------------------------------------
// Instances

struct Case {
  std::string name;  // benchmark family, e.g. "BM_WideBox_45"
  Gains gains;
  double rtol;  // the default's accuracy target (what stage 2 uses for this box)
  bool sensors;
};

SensorParams sensor_params() {
  SensorParams s;
  s.quantum_m = 1e-6;
  s.noise_y_m = 1e-6;
  s.noise_p_Pa = 2e4;
  s.noise_seed = 1;
  return s;
}

std::vector<Case> cases() {
  return {
      {"BM_PaperBox_46", {46.01, 3891.38, 335.96}, 1e-4, false},
      {"BM_PaperBox_200", {200.0, 5000.0, 150.0}, 1e-4, false},
      {"BM_WideBox_45", {45.56, 5858.2, 635.24}, 1e-3, false},
      {"BM_WideBox_26", {25.9, 2591.5, 1083.6}, 1e-3, false},
      {"BM_WideBox_500", {500.0, 4100.0, 350.0}, 1e-3, false},
      {"BM_Sensor", {44.70, 5670.5, 617.1}, 1e-3, true},
  };
}

/// The sampled poly7 reference, with or without the sensor errors (built once each).
const SampledReference& reference_samples(bool sensors) {
  static const SampledReference plain = SampledReference::of(tb::traj::Poly7Trajectory{}, ControllerParams{}.Ts);
  static const SampledReference noisy = [] {
    SampledReference r = SampledReference::of(tb::traj::Poly7Trajectory{}, ControllerParams{}.Ts);
    r.set_sensors(sensor_params());
    return r;
  }();
  return sensors ? noisy : plain;
}

// ----------------------------------------------------------------------------------------------------
// Metrics and their deviation

struct Metrics {
  double v[6] = {0, 0, 0, 0, 0, 0};
  bool failed = false;
  std::string reason;
};
constexpr const char* kMetricNames[6] = {"max_error_m", "rms_error_m",           "rms_u_V",
                                         "max_abs_u_V", "max_flow_chamber1_m3s", "max_flow_chamber2_m3s"};

Metrics metrics_of(const SimResult& r) {
  Metrics m;
  m.v[0] = r.max_error_m;
  m.v[1] = r.rms_error_m;
  m.v[2] = r.rms_u_V;
  m.v[3] = r.max_abs_u_V;
  m.v[4] = r.max_flow_chamber1_m3s;
  m.v[5] = r.max_flow_chamber2_m3s;
  m.failed = r.failed;
  m.reason = r.failure_reason;
  return m;
}

/// Largest relative deviation of a from the reference b, and which metric it is.
double deviation(const Metrics& a, const Metrics& b, int* worst = nullptr) {
  double d = 0.0;
  for (int i = 0; i < 6; ++i) {
    const double di = std::fabs(a.v[i] - b.v[i]) / std::fabs(b.v[i]);
    if (!(di <= d)) {  // also takes NaN
      d = di;
      if (worst) *worst = i;
    }
  }
  return d;
}

/// The reference of a case: the project's RK4 at a fixed 1e-6 s step (computed once per case).
const Metrics& reference_metrics(const Case& c) {
  static std::mutex mu;
  static std::map<std::string, Metrics> cache;
  const std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(c.name);
  if (it == cache.end()) {
    SimOptions o;
    o.scheme = "rk4";
    o.tol = 0.0;
    o.max_step_s = 1e-6;
    const SimResult r = tb::servo::simulate({}, {}, c.gains, reference_samples(c.sensors), o);
    it = cache.emplace(c.name, metrics_of(r)).first;
    std::fprintf(stderr,
                 "reference of %s (RK4, 1e-6 s, %.2f s): max_error %.6e m, rms_error %.6e m, rms_u %.6e V, max_u "
                 "%.6e V, max_Q1 %.6e m3/s, max_Q2 %.6e m3/s%s%s\n",
                 c.name.c_str(), r.sim_seconds, r.max_error_m, r.rms_error_m, r.rms_u_V, r.max_abs_u_V,
                 r.max_flow_chamber1_m3s, r.max_flow_chamber2_m3s, r.failed ? ", FAILED: " : "",
                 r.failure_reason.c_str());
  }
  return it->second;
}

/// Sets the counters common to every benchmark; false (and the benchmark skipped) when a run failed.
bool report(benchmark::State& state, const Case& c, const Metrics& m) {
  const Metrics& ref = reference_metrics(c);
  if (ref.failed) {
    state.SkipWithError(("reference diverged: " + ref.reason).c_str());
    return false;
  }
  if (m.failed) {
    state.SkipWithError(("diverged: " + m.reason).c_str());
    return false;
  }
  int worst = 0;
  state.counters["deviation"] = deviation(m, ref, &worst);
  state.SetLabel(kMetricNames[worst]);
  return true;
}

// ----------------------------------------------------------------------------------------------------
// The project's integrators, through simulate()

void run_simulate(benchmark::State& state, const Case& c, const SimOptions& o) {
  const PlantParams plant;
  const ControllerParams ctrl;
  const SampledReference& ref = reference_samples(c.sensors);
  reference_metrics(c);  // outside the timing
  SimResult r;
  for (auto _ : state) {
    r = tb::servo::simulate(plant, ctrl, c.gains, ref, o);
    // The const overload: Google Benchmark 1.7.1's DoNotOptimize(T&) ("+m,r") corrupts a double under
    // GCC 12 -O3 (the value read after the loop was garbage), and the value is read below.
    benchmark::DoNotOptimize(std::as_const(r.rms_error_m));
  }
  if (!report(state, c, metrics_of(r))) return;
  state.counters["substeps_per_period"] = r.substeps;
  if (o.tol > 0.0) {
    state.counters["runs"] = r.runs;
    state.counters["total_substeps_per_period"] =
        static_cast<double>(r.substeps_total) / static_cast<double>(std::max<std::int64_t>(1, r.samples_planned - 1));
  }
}

SimOptions default_options(const Case& c) {
  SimOptions o;
  o.rtol = c.rtol;
  return o;
}
SimOptions fixed_options(const char* scheme, int m) {
  SimOptions o;
  o.scheme = scheme;
  o.tol = 0.0;
  o.max_step_s = ControllerParams{}.Ts / m;
  return o;
}

// ----------------------------------------------------------------------------------------------------
// The closed loop outside the project's integrator: run_closed_loop() of problems/servo/closed_loop.hpp,
// per sample, with the integration of one period supplied by the caller.

/// Integrates x over [t0, t1] with the valve target s held; false (and a message) on a solver failure.
struct PeriodFn {
  virtual ~PeriodFn() = default;
  virtual bool period(XD& x, double s, double t0, double t1, std::string& err) = 0;
};

bool state_ok(const XD& x, double L, double pmax) {
  return x.y >= 0.0 && x.y <= L && x.p1 >= 0.0 && x.p1 <= pmax && x.p2 >= 0.0 && x.p2 <= pmax && std::isfinite(x.v) &&
         std::isfinite(x.xv);
}

Metrics closed_loop(const PlantParams& plant, const ControllerParams& ctrl, const Gains& gains,
                    const SampledReference& ref, PeriodFn& integ) {
  using Tr = tb::servo::ScalarTraits<double>;
  const detail::Kernel kern(plant);
  tb::servo::CascadeController controller(ctrl, gains);
  const double Ts = ctrl.Ts;
  const auto N = static_cast<std::int64_t>(ref.samples.size()) - 1;
  const double pmax = 2.0 * plant.ps;
  const tb::servo::PlantState s0 = tb::servo::initial_state(plant, ref.samples.front().q_m);
  XD x{s0.y_m, s0.v_ms, s0.p1_Pa, s0.p2_Pa, s0.xv_V};
  Metrics m;
  double max_e = 0.0, sse = 0.0, ssu = 0.0, max_u = 0.0, max_q1 = 0.0, max_q2 = 0.0;
  std::int64_t samples = 0;
  if (!state_ok(x, plant.L, pmax)) {
    m.failed = true;
    m.reason = "initial state out of range";
    return m;
  }
  const tb::servo::SensorErrors* se = ref.sensors.active() ? &ref.sensors : nullptr;
  for (std::int64_t k = 0; k <= N; ++k) {
    const double t = static_cast<double>(k) * Ts;
    const tb::traj::RefSample& r = ref.samples[static_cast<std::size_t>(k)];
    tb::servo::ControlOutput co;
    if (se) {
      // The controller reads the sensors (noise added, then the position quantised); the metrics take the
      // true tracking error.
      const auto ki = static_cast<std::size_t>(k);
      double y_meas = se->y_m.empty() ? x.y : x.y + se->y_m[ki];
      if (se->quantum_m > 0.0) y_meas = Tr::quantize(y_meas, se->quantum_m);
      const double p1_meas = se->p1_Pa.empty() ? x.p1 : x.p1 + se->p1_Pa[ki];
      const double p2_meas = se->p2_Pa.empty() ? x.p2 : x.p2 + se->p2_Pa[ki];
      co = controller.update(y_meas, x.v, p1_meas, p2_meas, r);
      co.e_m = x.y - r.q_m;
    } else {
      co = controller.update(x.y, x.v, x.p1, x.p2, r);
    }
    if (!std::isfinite(co.u_V)) {
      m.failed = true;
      m.reason = "controller output is not finite at t = " + std::to_string(t);
      break;
    }
    const double s = kern.sat(co.u_V);
    if (kern.ideal) x.xv = s;
    XD d;
    detail::Aux<double> a0;
    kern.eval(x, s, d, a0);  // flows at t_k
    max_e = std::max(max_e, std::fabs(co.e_m));
    sse += co.e_m * co.e_m;
    ssu += co.u_V * co.u_V;
    max_u = std::max(max_u, std::fabs(co.u_V));
    max_q1 = std::max(max_q1, std::fabs(a0.q1));
    max_q2 = std::max(max_q2, std::fabs(a0.q2));
    ++samples;
    if (k < N) {
      std::string err;
      if (!integ.period(x, s, t, static_cast<double>(k + 1) * Ts, err)) {
        m.failed = true;
        m.reason = err + " in the period after t = " + std::to_string(t) + " s";
        break;
      }
      if (!state_ok(x, plant.L, pmax)) {
        m.failed = true;
        m.reason = "state left the physical range in the period after t = " + std::to_string(t) + " s";
        break;
      }
    }
  }
  const double n = static_cast<double>(std::max<std::int64_t>(samples, 1));
  m.v[0] = max_e;
  m.v[1] = std::sqrt(sse / n);
  m.v[2] = std::sqrt(ssu / n);
  m.v[3] = max_u;
  m.v[4] = max_q1;
  m.v[5] = max_q2;
  return m;
}

/// The project's own step (m fixed substeps): only for the start-up check that closed_loop() is the
/// project's loop.
struct ProjectStepPeriod final : PeriodFn {
  detail::Kernel kern;
  detail::Stepper stepper;
  int m;
  ProjectStepPeriod(const PlantParams& p, double Ts, int substeps)
      : kern(p), stepper(kern, detail::StepScheme::ros4, Ts / substeps), m(substeps) {}
  bool period(XD& x, double s, double, double, std::string&) override {
    detail::Aux<double> a;
    for (int i = 0; i < m; ++i) stepper.step(x, s, a);
    return true;
  }
};

/// Prints (stderr) how far closed_loop() with the project's ROS4 at 4 substeps is from simulate() with
/// the same settings, for every case: 0 means the replica is the project's loop bit for bit.
void check_loop_replica() {
  double worst = 0.0;
  for (const Case& c : cases()) {
    const SampledReference& ref = reference_samples(c.sensors);
    ProjectStepPeriod p(PlantParams{}, ControllerParams{}.Ts, 4);
    const Metrics mine = closed_loop({}, {}, c.gains, ref, p);
    const Metrics theirs = metrics_of(tb::servo::simulate({}, {}, c.gains, ref, fixed_options("ros4", 4)));
    if (mine.failed != theirs.failed) {
      std::fprintf(stderr, "loop replica check: %s: failure verdicts differ (%s / %s)\n", c.name.c_str(),
                   mine.reason.c_str(), theirs.reason.c_str());
      worst = HUGE_VAL;
      continue;
    }
    worst = std::max(worst, deviation(mine, theirs));
  }
  std::fprintf(stderr,
               "loop replica check: the benchmark's closed loop with the project's ROS4 (4 substeps) differs from "
               "simulate() by at most %.3g (relative, over the six metrics and all cases)\n",
               worst);
}

// ----------------------------------------------------------------------------------------------------
// SUNDIALS

#ifdef TUNEBENCH_HAVE_SUNDIALS

/// What the SUNDIALS callbacks see: the plant kernel and the valve target held over the period.
struct PlantRhs {
  const detail::Kernel* kern;
  double s = 0.0;
};

inline XD load(N_Vector v) {
  const sunrealtype* a = N_VGetArrayPointer(v);
  return {a[0], a[1], a[2], a[3], a[4]};
}
inline void store(const XD& x, N_Vector v) {
  sunrealtype* a = N_VGetArrayPointer(v);
  a[0] = x.y;
  a[1] = x.v;
  a[2] = x.p1;
  a[3] = x.p2;
  a[4] = x.xv;
}

int plant_rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
  const auto* p = static_cast<const PlantRhs*>(user);
  XD d;
  detail::Aux<double> a;
  p->kern->eval(load(y), p->s, d, a);
  store(d, ydot);
  return 0;
}

/// The exact Jacobian of Kernel::jacobian (the same one ROS4 uses), as a dense 5x5 matrix.
int plant_jac(sunrealtype, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
  const auto* p = static_cast<const PlantRhs*>(user);
  const XD x = load(y);
  XD d;
  detail::Aux<double> a;
  p->kern->eval(x, p->s, d, a);  // the auxiliaries (flows, square roots) the Jacobian needs
  const detail::Jac<double> j = p->kern->jacobian(x, d, a);
  SUNMatZero(J);
  enum { Y, V, P1, P2, XV };
  SM_ELEMENT_D(J, Y, V) = 1.0;
  SM_ELEMENT_D(J, V, V) = j.jvv;
  SM_ELEMENT_D(J, V, P1) = j.jv1;
  SM_ELEMENT_D(J, V, P2) = j.jv2;
  SM_ELEMENT_D(J, P1, Y) = j.j1y;
  SM_ELEMENT_D(J, P1, V) = j.j1v;
  SM_ELEMENT_D(J, P1, P1) = j.j11;
  SM_ELEMENT_D(J, P1, XV) = j.j1x;
  SM_ELEMENT_D(J, P2, Y) = j.j2y;
  SM_ELEMENT_D(J, P2, V) = j.j2v;
  SM_ELEMENT_D(J, P2, P2) = j.j22;
  SM_ELEMENT_D(J, P2, XV) = j.j2x;
  SM_ELEMENT_D(J, XV, XV) = j.jxx;
  return 0;
}

/// Context, vectors, dense matrix and dense linear solver shared by both SUNDIALS integrators.
struct SunCommon {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, atol = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  detail::Kernel kern;
  PlantRhs data;
  long steps = 0, rhs = 0, jacs = 0;  // accumulated over the periods (ReInit resets the solver's own counts)

  SunCommon(const PlantParams& plant, double rtol) : kern(plant), data{&kern, 0.0} {
#if SUNDIALS_VERSION_MAJOR >= 7
    SUNContext_Create(SUN_COMM_NULL, &ctx);
#else
    SUNContext_Create(nullptr, &ctx);
#endif
    y = N_VNew_Serial(5, ctx);
    atol = N_VNew_Serial(5, ctx);
    // The scales of the project's error norm (detail::ErrorScales in closed_loop.hpp: the sizes at which an
    // error starts to matter for the metrics) times the relative tolerance.
    store(XD{rtol * 1e-4, rtol * 1e-2, rtol * 1e6, rtol * 1e6, rtol * 1.0}, atol);
    A = SUNDenseMatrix(5, 5, ctx);
    LS = SUNLinSol_Dense(y, A, ctx);
  }
  ~SunCommon() {
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(atol);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  }
  SunCommon(const SunCommon&) = delete;
  SunCommon& operator=(const SunCommon&) = delete;
};

struct CvodePeriod final : PeriodFn {
  SunCommon c;
  void* mem = nullptr;

  CvodePeriod(const PlantParams& plant, double rtol) : c(plant, rtol) {
    mem = CVodeCreate(CV_BDF, c.ctx);
    CVodeInit(mem, plant_rhs, 0.0, c.y);
    CVodeSVtolerances(mem, rtol, c.atol);
    CVodeSetUserData(mem, &c.data);
    CVodeSetLinearSolver(mem, c.LS, c.A);
    CVodeSetJacFn(mem, plant_jac);
    CVodeSetMaxNumSteps(mem, 1000000);
    CVodeSetErrFile(mem, nullptr);  // failures are reported through the return flag
  }
  ~CvodePeriod() override { CVodeFree(&mem); }

  bool period(XD& x, double s, double t0, double t1, std::string& err) override {
    c.data.s = s;
    store(x, c.y);
    CVodeReInit(mem, t0, c.y);  // u jumped at t0: restart (order 1, new initial step)
    CVodeSetStopTime(mem, t1);
    sunrealtype tret = t0;
    const int flag = CVode(mem, t1, c.y, &tret, CV_NORMAL);
    long n = 0;
    CVodeGetNumSteps(mem, &n);
    c.steps += n;
    CVodeGetNumRhsEvals(mem, &n);
    c.rhs += n;
    CVodeGetNumJacEvals(mem, &n);
    c.jacs += n;
    if (flag < 0) {
      char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by SUNDIALS
      err = "CVode returned " + std::to_string(flag) + " (" + name + ")";
      std::free(name);
      return false;
    }
    x = load(c.y);
    return true;
  }
};

struct ArkodeDirkPeriod final : PeriodFn {
  SunCommon c;
  void* mem = nullptr;

  ArkodeDirkPeriod(const PlantParams& plant, double rtol) : c(plant, rtol) {
    mem = ARKStepCreate(nullptr, plant_rhs, 0.0, c.y, c.ctx);  // fe = NULL: fully implicit (DIRK)
    ARKStepSVtolerances(mem, rtol, c.atol);
    ARKStepSetUserData(mem, &c.data);
    ARKStepSetLinearSolver(mem, c.LS, c.A);
    ARKStepSetJacFn(mem, plant_jac);
    ARKStepSetMaxNumSteps(mem, 1000000);
    ARKStepSetErrFile(mem, nullptr);
    // A fresh Newton matrix I - gamma h J at every step. With the default (a matrix kept for up to 20
    // steps while gamma changes by less than 20 %) the steps, which restart small after every ReInit and
    // grow within the period, were solved with a stale matrix, and the error of one period reached 20-50
    // times the tolerance: at rtol 1e-6 and 1e-8 the deviation stayed at 4e-6 to 6e-6, no better than at
    // 1e-4 (paper box, (46.01, 3891.38, 335.96)); with it, 1.4e-7 and 1e-8. For a 5 x 5 system a Jacobian
    // and its LU cost about as much as a right-hand side: 3-10 % more time here.
    ARKStepSetLSetupFrequency(mem, 1);
  }
  ~ArkodeDirkPeriod() override { ARKStepFree(&mem); }

  bool period(XD& x, double s, double t0, double t1, std::string& err) override {
    c.data.s = s;
    store(x, c.y);
    ARKStepReInit(mem, nullptr, plant_rhs, t0, c.y);
    ARKStepSetStopTime(mem, t1);
    sunrealtype tret = t0;
    const int flag = ARKStepEvolve(mem, t1, c.y, &tret, ARK_NORMAL);
    long n = 0, nfe = 0, nfi = 0;
    ARKStepGetNumSteps(mem, &n);
    c.steps += n;
    ARKStepGetNumRhsEvals(mem, &nfe, &nfi);
    c.rhs += nfe + nfi;
    ARKStepGetNumJacEvals(mem, &n);
    c.jacs += n;
    if (flag < 0) {
      char* name = ARKStepGetReturnFlagName(flag);  // malloc'ed by SUNDIALS
      err = "ARKStepEvolve returned " + std::to_string(flag) + " (" + name + ")";
      std::free(name);
      return false;
    }
    x = load(c.y);
    return true;
  }
};

template <class Integrator>
void run_sundials(benchmark::State& state, const Case& c, double rtol) {
  const PlantParams plant;
  const ControllerParams ctrl;
  const SampledReference& ref = reference_samples(c.sensors);
  reference_metrics(c);
  Metrics m;
  long steps = 0, rhs = 0, jacs = 0;
  for (auto _ : state) {
    Integrator integ(plant, rtol);  // setup included: it is part of one simulation
    m = closed_loop(plant, ctrl, c.gains, ref, integ);
    benchmark::DoNotOptimize(std::as_const(m.v[1]));
    steps = integ.c.steps;
    rhs = integ.c.rhs;
    jacs = integ.c.jacs;
  }
  if (!report(state, c, m)) return;
  const double periods = static_cast<double>(ref.samples.size() - 1);
  state.counters["substeps_per_period"] = static_cast<double>(steps) / periods;
  state.counters["rhs_per_period"] = static_cast<double>(rhs) / periods;
  state.counters["jac_per_period"] = static_cast<double>(jacs) / periods;
}

#endif  // TUNEBENCH_HAVE_SUNDIALS

// ----------------------------------------------------------------------------------------------------
// Registration

std::string tol_name(double rtol) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0e", rtol);  // "1e-06"
  std::string s(buf);
  const auto e = s.find("e-0");
  if (e != std::string::npos) s.erase(e + 2, 1);  // "1e-6"
  return s;
}

void register_all() {
  for (const Case& c : cases()) {
    auto add = [&](const std::string& what, auto fn) {
      benchmark::RegisterBenchmark((c.name + "/" + what).c_str(), fn)->Unit(benchmark::kMillisecond);
    };
    add("default", [c](benchmark::State& s) { run_simulate(s, c, default_options(c)); });
    for (int m : {1, 2, 4, 8, 16, 32}) {
      add("ros4_fixed/" + std::to_string(m),
          [c, m](benchmark::State& s) { run_simulate(s, c, fixed_options("ros4", m)); });
    }
    for (int m : {1, 2, 4, 8, 16, 32}) {
      add("ros3_fixed/" + std::to_string(m),
          [c, m](benchmark::State& s) { run_simulate(s, c, fixed_options("ros3", m)); });
    }
    for (int m : {8, 16, 32, 64}) {
      add("rk4_fixed/" + std::to_string(m),
          [c, m](benchmark::State& s) { run_simulate(s, c, fixed_options("rk4", m)); });
    }
#ifdef TUNEBENCH_HAVE_SUNDIALS
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      add("cvode/" + tol_name(rtol), [c, rtol](benchmark::State& s) { run_sundials<CvodePeriod>(s, c, rtol); });
    }
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      add("arkode_dirk/" + tol_name(rtol),
          [c, rtol](benchmark::State& s) { run_sundials<ArkodeDirkPeriod>(s, c, rtol); });
    }
#endif
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
#ifndef TUNEBENCH_HAVE_SUNDIALS
  std::fprintf(stderr, "integrator_benchmark: built without SUNDIALS (cvode and arkode_dirk are not run)\n");
#endif
  check_loop_replica();
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
