// network.cpp -- the CPG network and its CVODE integrator (SUNDIALS 6 API).
#include "cpg/network.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <stdexcept>

namespace salamander::cpg {

std::string OscillatorName(int i) {
  if (i < 0 || i >= kNumOscillators) throw std::out_of_range("no oscillator " + std::to_string(i));
  if (i < kNumAxial) return std::string(kAxialJoints[i]) + "_left";
  if (i < kNumBody) return std::string(kAxialJoints[i - kNumAxial]) + "_right";
  return kLimbs[i - kNumBody];
}

// ---------------------------------------------------------------------------------------------
// SUNDIALS objects, owned in the order they must be freed.
struct Network::Solver {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;  // wraps Network::y_ (no copy)
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix jac = nullptr;
  SUNLinearSolver ls = nullptr;
  std::string last_message;  // from CVODE's error handler

  ~Solver() {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    if (ls) SUNLinSolFree(ls);
    if (jac) SUNMatDestroy(jac);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

namespace {

int Rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
  static_cast<const Network*>(user)->Derivatives(t, N_VGetArrayPointer(y),
                                                 N_VGetArrayPointer(ydot));
  return 0;
}

struct Tolerances {
  double rtol, atol;
};

// Error weights. For amplitudes and rates the usual 1/(rtol |y| + atol). Phases grow without
// bound (2 pi nu t), so a relative tolerance on them would loosen with time; their weight uses a
// fixed scale of 1 rad instead: 1/(rtol + atol), the same accuracy at t = 1 s and t = 1 h.
int ErrorWeights(N_Vector y, N_Vector ewt, void* user) {
  const auto* net = static_cast<const Network*>(user);
  const double rtol = net->options().rtol, atol = net->options().atol;
  const double* yy = N_VGetArrayPointer(y);
  double* w = N_VGetArrayPointer(ewt);
  for (int i = 0; i < kNumStates; ++i) {
    const double scale = i < kNumOscillators ? 1.0 : std::fabs(yy[i]);
    const double denom = rtol * scale + atol;
    if (!(denom > 0.0) || !std::isfinite(denom)) return -1;
    w[i] = 1.0 / denom;
  }
  return 0;
}

void ErrorHandler(int, const char* module, const char* function, char* msg, void* user) {
  auto* text = static_cast<std::string*>(user);
  *text = std::string(module ? module : "") + "::" + (function ? function : "") + ": " +
          (msg ? msg : "");
}

std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : ("flag " + std::to_string(flag));
  std::free(name);
  return s;
}

std::string Seconds(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g s", t);
  return buf;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
Network::Network(const NetworkOptions& options, std::uint64_t seed)
    : opt_(options), seed_(seed), solver_(std::make_unique<Solver>()) {
  if (!(opt_.rtol >= 0) || !(opt_.atol >= 0))
    throw std::invalid_argument("cpg: rtol and atol must be >= 0");
  if (opt_.max_steps < 1) throw std::invalid_argument("cpg: max_steps must be >= 1");
  BuildCouplings();

  Solver& s = *solver_;
  auto check = [&](int flag, const char* fn) {
    if (flag != 0) Fail(fn, flag, 0.0);
  };
  if (SUNContext_Create(nullptr, &s.ctx) != 0) throw std::runtime_error("cpg: SUNContext_Create failed");
  s.y = N_VMake_Serial(kNumStates, y_.data(), s.ctx);
  if (!s.y) throw std::runtime_error("cpg: N_VMake_Serial failed");
  s.mem = CVodeCreate(opt_.integrator == Integrator::kBdf ? CV_BDF : CV_ADAMS, s.ctx);
  if (!s.mem) throw std::runtime_error("cpg: CVodeCreate failed");
  check(CVodeSetErrHandlerFn(s.mem, ErrorHandler, &s.last_message), "CVodeSetErrHandlerFn");
  check(CVodeInit(s.mem, Rhs, 0.0, s.y), "CVodeInit");
  check(CVodeSetUserData(s.mem, this), "CVodeSetUserData");
  check(CVodeWFtolerances(s.mem, ErrorWeights), "CVodeWFtolerances");
  check(CVodeSetMaxNumSteps(s.mem, opt_.max_steps), "CVodeSetMaxNumSteps");
  if (opt_.integrator == Integrator::kBdf) {
    s.nls = SUNNonlinSol_Newton(s.y, s.ctx);
    s.jac = SUNDenseMatrix(kNumStates, kNumStates, s.ctx);
    s.ls = SUNLinSol_Dense(s.y, s.jac, s.ctx);
    if (!s.nls || !s.jac || !s.ls) throw std::runtime_error("cpg: cannot create the Newton solver");
    check(CVodeSetNonlinearSolver(s.mem, s.nls), "CVodeSetNonlinearSolver");
    check(CVodeSetLinearSolver(s.mem, s.ls, s.jac), "CVodeSetLinearSolver");
  } else {
    s.nls = SUNNonlinSol_FixedPoint(s.y, 0, s.ctx);
    if (!s.nls) throw std::runtime_error("cpg: cannot create the fixed-point solver");
    check(CVodeSetNonlinearSolver(s.mem, s.nls), "CVodeSetNonlinearSolver");
  }
  Reset();
}

Network::~Network() = default;

void Network::BuildCouplings() {
  w_ = Eigen::MatrixXd::Zero(kNumOscillators, kNumOscillators);
  phi_ = Eigen::MatrixXd::Zero(kNumOscillators, kNumOscillators);
  // phi(i, j) = the lock value of theta_j - theta_i; always phi(j, i) = -phi(i, j).
  auto couple = [&](int i, int j, double w, double phi_ij) {
    w_(i, j) = w;
    phi_(i, j) = phi_ij;
  };
  for (int side = 0; side < 2; ++side) {
    for (int k = 0; k + 1 < kNumAxial; ++k) {
      const int head = side == 0 ? BodyLeft(k) : BodyRight(k);
      const int tail = side == 0 ? BodyLeft(k + 1) : BodyRight(k + 1);
      // Travelling wave head -> tail: the caudal neighbour lags by body_phase_lag.
      couple(head, tail, opt_.w_body, -opt_.body_phase_lag);
      couple(tail, head, opt_.w_body, +opt_.body_phase_lag);
    }
  }
  if (opt_.w_body_far != 0.0) {
    // Long-range same-side couplings, bias (m - k) lag: theta_k - theta_m = (m - k) lag at lock,
    // exactly what the chain of neighbour biases implies, so the locked wave is unchanged.
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < kNumAxial; ++k)
        for (int m = 0; m < kNumAxial; ++m) {
          if (std::abs(m - k) < 2) continue;
          const int i = side == 0 ? BodyLeft(k) : BodyRight(k);
          const int j = side == 0 ? BodyLeft(m) : BodyRight(m);
          couple(i, j, opt_.w_body_far, -(m - k) * opt_.body_phase_lag);
        }
  }
  for (int k = 0; k < kNumAxial; ++k) {  // left-right antiphase
    couple(BodyLeft(k), BodyRight(k), opt_.w_contra, kPi);
    couple(BodyRight(k), BodyLeft(k), opt_.w_contra, kPi);
  }
  // Adjacent limbs antiphase: lf-rf, lh-rh (contralateral), lf-lh, rf-rh (ipsilateral). The
  // diagonal pairs (lf-rh, rf-lh) are not coupled and lock in phase.
  const int adjacent[4][2] = {{0, 1}, {2, 3}, {0, 2}, {1, 3}};
  for (const auto& p : adjacent) {
    couple(LimbOscillator(p[0]), LimbOscillator(p[1]), opt_.w_limb, kPi);
    couple(LimbOscillator(p[1]), LimbOscillator(p[0]), opt_.w_limb, kPi);
  }
  // Limb -> body (one way), same side, own girdle: fore limbs neck..trunk0, hind limbs tail7..0.
  for (int l = 0; l < kNumLimbs; ++l) {
    const int first = IsForeLimb(l) ? 0 : kNumForeGirdle;
    const int last = IsForeLimb(l) ? kNumForeGirdle : kNumAxial;
    for (int k = first; k < last; ++k) {
      const int body = IsLeftLimb(l) ? BodyLeft(k) : BodyRight(k);
      couple(body, LimbOscillator(l), opt_.w_limb_body, opt_.limb_body_phase_bias);
    }
  }
  edges_.clear();
  for (int i = 0; i < kNumOscillators; ++i)
    for (int j = 0; j < kNumOscillators; ++j)
      if (w_(i, j) != 0.0) edges_.push_back({i, j, w_(i, j), phi_(i, j)});
}

void Network::Reset() {
  // Portable: 53 random bits -> [0, 1) without std::uniform_real_distribution (whose algorithm
  // is implementation-defined).
  std::mt19937_64 gen(seed_);
  y_.fill(0.0);
  for (int i = 0; i < kNumOscillators; ++i) {
    const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
    y_[i] = kTwoPi * u;
  }
  t_ = 0.0;
  anchored_ = false;
  failed_ = false;
  input_ = SensorInput{};
  ReInit(0.0);
  anchored_ = false;
}

void Network::ReInit(double t) {
  const int flag = CVodeReInit(solver_->mem, t, solver_->y);
  if (flag != CV_SUCCESS) Fail("CVodeReInit", flag, t);
  t_ = t;
}

void Network::Anchor(double t) {
  if (!std::isfinite(t)) throw std::invalid_argument("cpg: non-finite anchor time");
  ReInit(t);
  anchored_ = true;
  failed_ = false;
}

void Network::Fail(const char* what, int flag, double t) const {
  std::string msg = std::string("cpg: ") + what + " failed with " + FlagName(flag) + " at t = " +
                    Seconds(t);
  if (!solver_->last_message.empty()) msg += " (" + solver_->last_message + ")";
  throw std::runtime_error(msg);
}

void Network::Advance(double t_next, const SensorInput& input) {
  if (failed_)
    throw std::runtime_error("cpg: the integrator failed earlier; Reset() or RestoreState() first");
  if (!(t_next > t_))
    throw std::invalid_argument("cpg: cannot advance from " + Seconds(t_) + " to " +
                                Seconds(t_next));
  input_ = input;
  if (!anchored_) {
    Anchor(t_);
  } else if (opt_.restart_each_tick) {
    ReInit(t_);  // the tick starts from (t_, y_) alone: bit-identical continuation after restore
  }
  Solver& s = *solver_;
  s.last_message.clear();
  int flag = CVodeSetStopTime(s.mem, t_next);
  if (flag != CV_SUCCESS) Fail("CVodeSetStopTime", flag, t_);
  double tret = t_;
  for (int guard = 0; tret < t_next; ++guard) {
    flag = CVode(s.mem, t_next, s.y, &tret, CV_NORMAL);
    if (flag < 0) {
      failed_ = true;
      std::string msg = "cpg: CVode failed with " + FlagName(flag) + " at t = " + Seconds(tret) +
                        " (advancing from " + Seconds(t_) + " to " + Seconds(t_next) + ")";
      if (!s.last_message.empty()) msg += ": " + s.last_message;
      throw std::runtime_error(msg);
    }
    if (flag == CV_TSTOP_RETURN) break;
    if (guard > 1000) {
      failed_ = true;
      throw std::runtime_error("cpg: CVode made no progress at t = " + Seconds(tret));
    }
  }
  t_ = t_next;
}

double Network::Output(int i) const { return Amplitude(i) * (1.0 + std::cos(Phase(i))); }

double Network::Drive(bool left, double t) const {
  const double d0 = left ? opt_.drive_left : opt_.drive_right;
  if (!(opt_.ramp_end_s > opt_.ramp_start_s) || t <= opt_.ramp_start_s) return d0;
  if (t >= opt_.ramp_end_s) return opt_.ramp_to;
  const double s = (t - opt_.ramp_start_s) / (opt_.ramp_end_s - opt_.ramp_start_s);
  return d0 + (opt_.ramp_to - d0) * s;
}

double Network::DriveOf(int i, double t) const {
  const bool left = i < kNumBody ? i < kNumAxial : IsLeftLimb(i - kNumBody);
  return Drive(left, t);
}

double Network::Nu(int i, double t) const {
  return (i < kNumBody ? opt_.body : opt_.limb).Nu(DriveOf(i, t));
}

double Network::TargetAmplitude(int i, double t) const {
  return (i < kNumBody ? opt_.body : opt_.limb).R(DriveOf(i, t));
}

long Network::total_steps() const {
  long n = 0;
  CVodeGetNumSteps(solver_->mem, &n);
  return n;
}

void Network::Derivatives(double t, const double* y, double* ydot) const {
  constexpr int N = kNumOscillators;
  const double* theta = y;
  const double* r = y + N;
  const double* rdot = y + 2 * N;
  double* dtheta = ydot;
  double* dr = ydot + N;
  double* drdot = ydot + 2 * N;

  const double dl = Drive(true, t), dr_ = Drive(false, t);
  const double nu_body[2] = {opt_.body.Nu(dl), opt_.body.Nu(dr_)};
  const double R_body[2] = {opt_.body.R(dl), opt_.body.R(dr_)};
  const double nu_limb[2] = {opt_.limb.Nu(dl), opt_.limb.Nu(dr_)};
  const double R_limb[2] = {opt_.limb.R(dl), opt_.limb.R(dr_)};
  double R[N];
  for (int i = 0; i < N; ++i) {
    int side;  // 0 left, 1 right
    if (i < kNumBody) {
      side = i < kNumAxial ? 0 : 1;
      dtheta[i] = kTwoPi * nu_body[side];
      R[i] = R_body[side];
    } else {
      side = IsLeftLimb(i - kNumBody) ? 0 : 1;
      dtheta[i] = kTwoPi * nu_limb[side];
      R[i] = R_limb[side];
    }
  }
  for (const Edge& e : edges_) dtheta[e.i] += r[e.j] * e.w * std::sin(theta[e.j] - theta[e.i] - e.phi);

  const double k = opt_.feedback_gain;
  if (k != 0.0 && opt_.feedback == Feedback::kStretch) {
    // A bend to the left (angle > 0) stretches the right side and shortens the left one.
    for (int j = 0; j < kNumAxial; ++j) {
      const double a = input_.axial_angle_rad[j];
      dtheta[BodyLeft(j)] += -k * a * std::sin(theta[BodyLeft(j)]);
      dtheta[BodyRight(j)] += k * a * std::sin(theta[BodyRight(j)]);
    }
    for (int l = 0; l < kNumLimbs; ++l) {
      const int i = LimbOscillator(l);
      dtheta[i] += -k * input_.protraction_rad[l] * std::sin(theta[i]);
    }
  } else if (k != 0.0 && opt_.feedback == Feedback::kContact) {
    // A loaded foot brakes the limb phase in the swing half of the cycle (cos theta > 0).
    for (int l = 0; l < kNumLimbs; ++l) {
      const int i = LimbOscillator(l);
      dtheta[i] += -k * input_.foot_down[l] * std::max(0.0, std::cos(theta[i]));
    }
  }

  const double a = opt_.amplitude_rate;
  for (int i = 0; i < N; ++i) {
    dr[i] = rdot[i];
    drdot[i] = a * (0.25 * a * (R[i] - r[i]) - rdot[i]);
  }
}

// ---------------------------------------------------------------------------------------------
namespace {
constexpr std::uint32_t kMagic = 0x31475043u;  // "CPG1"
constexpr std::uint32_t kFormat = 1;
constexpr std::size_t kHeader = 4 * sizeof(std::uint32_t);
constexpr std::size_t kStateBytes = kHeader + sizeof(double) * (1 + kNumStates);
}  // namespace

std::vector<std::uint8_t> Network::Save() const {
  std::vector<std::uint8_t> out(kStateBytes);
  const std::uint32_t head[4] = {kMagic, kFormat, static_cast<std::uint32_t>(kNumStates),
                                 anchored_ ? 1u : 0u};
  std::memcpy(out.data(), head, kHeader);
  std::memcpy(out.data() + kHeader, &t_, sizeof(double));
  std::memcpy(out.data() + kHeader + sizeof(double), y_.data(), sizeof(double) * kNumStates);
  return out;
}

void Network::Restore(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() != kStateBytes)
    throw std::invalid_argument("cpg: state has " + std::to_string(bytes.size()) +
                                " bytes, expected " + std::to_string(kStateBytes));
  std::uint32_t head[4];
  std::memcpy(head, bytes.data(), kHeader);
  if (head[0] != kMagic || head[1] != kFormat || head[2] != kNumStates || head[3] > 1)
    throw std::invalid_argument("cpg: not a cpg state (bad header)");
  double t;
  std::array<double, kNumStates> y;
  std::memcpy(&t, bytes.data() + kHeader, sizeof(double));
  std::memcpy(y.data(), bytes.data() + kHeader + sizeof(double), sizeof(double) * kNumStates);
  if (!std::isfinite(t) || !std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); }))
    throw std::invalid_argument("cpg: state holds non-finite values");
  y_ = y;
  failed_ = false;
  input_ = SensorInput{};
  ReInit(t);  // CVODE restarts here: continuation agrees to the tolerance (docs/cpg.md)
  anchored_ = head[3] == 1;
}

}  // namespace salamander::cpg
