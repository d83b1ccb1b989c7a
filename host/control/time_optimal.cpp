#include "host/control/time_optimal.hpp"

#include <glpk.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "host/text/number_format.hpp"

namespace lazo {
namespace control {

namespace {

// The largest LP solved: held inputs (columns) and check instants (rows), and its dense
// response matrix (inputs x checks doubles: 8 MB).
constexpr int kMaxInputs = 1500;
constexpr double kMaxChecks = 30000;
constexpr double kMaxEntries = 1e6;

// Time left between the settling time and the horizon in the automatic mode, s. The terminal
// equilibrium is a stronger condition than "stays in the band for ever"; with this much time to
// spare inside the band it does not bind on the RC ladders used here (the bound is the same with
// a horizon twice as long: TimeOptimal.HorizonDoesNotBind).
constexpr double kTerminalMargin = 2.0;

void requirePositiveOption(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("time-optimal bound: ") + what +
                                " must be positive and finite, got " + std::to_string(v));
  }
}

struct GlpDeleter {
  void operator()(glp_prob* p) const { glp_delete_prob(p); }
};

// y at the check instants and the state at the horizon, as affine functions of the held inputs:
// y(t_j) = yFree(j) + rows.row(j) u, x(H) = xFree + terminal u.
struct AffineResponse {
  std::vector<double> checkTimes;
  Eigen::VectorXd yFree;
  Eigen::MatrixXd rows;
  Eigen::VectorXd xFree;
  Eigen::MatrixXd terminal;
};

AffineResponse affineResponse(const lti::StateSpace& plant, const Eigen::VectorXd& x0, int inputs,
                              double ts, double checkStep) {
  const double horizon = inputs * ts;
  // Input changes and check instants, merged; a check that coincides with an input change (to
  // rounding) is the same instant, and the new input already applies there.
  const double eps = 1e-9 * std::max(ts, checkStep);
  std::vector<double> events;
  for (int k = 0; k <= inputs; ++k) events.push_back(k * ts);
  std::vector<double> checks;
  for (long j = 0;; ++j) {
    const double t = j * checkStep;
    if (t > horizon - eps) break;  // at and after H the terminal condition makes y = y1
    checks.push_back(t);
    events.push_back(t);
  }
  std::sort(events.begin(), events.end());
  std::vector<double> merged;
  for (double t : events) {
    if (merged.empty() || t - merged.back() > eps) merged.push_back(t);
  }

  const auto n = plant.states();
  AffineResponse r;
  r.checkTimes = checks;
  r.yFree.resize(static_cast<Eigen::Index>(checks.size()));
  r.rows = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(checks.size()), inputs);
  Eigen::VectorXd xFree = x0;
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(n, inputs);
  std::map<long long, lti::DiscreteStateSpace> cache;  // by step length in picoseconds
  size_t nextCheck = 0;
  const auto inputAt = [&](double t) {
    return std::min(inputs - 1, static_cast<int>(std::floor((t + eps) / ts)));
  };
  for (size_t e = 0; e < merged.size(); ++e) {
    const double t = merged[e];
    if (nextCheck < checks.size() && std::fabs(checks[nextCheck] - t) <= eps) {
      const int k = inputAt(t);
      const auto j = static_cast<Eigen::Index>(nextCheck);
      r.yFree(j) = (plant.c * xFree)(0);
      r.rows.row(j) = plant.c * s;
      r.rows(j, k) += plant.d(0, 0);
      ++nextCheck;
    }
    if (e + 1 == merged.size()) break;
    const double dt = merged[e + 1] - t;
    const long long key = std::llround(dt * 1e12);
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, lti::c2dZoh(plant, dt)).first;
    const int k = inputAt(t);
    xFree = it->second.a * xFree;
    s = it->second.a * s;
    s.col(k) += it->second.b.col(0);
  }
  r.xFree = xFree;
  r.terminal = s;
  return r;
}

// The LP: held inputs within limits, the band from a chosen check on, the equilibrium of y1 at
// the horizon. Built once; the bisection only frees the band rows before T (warm start).
class BandLp {
 public:
  BandLp(const AffineResponse& r, double y1, double halfBand, const Eigen::VectorXd& x1,
         double uMin, double uMax)
      : lp_(glp_create_prob()), checks_(static_cast<int>(r.rows.rows())) {
    glp_prob* lp = lp_.get();
    glp_set_obj_dir(lp, GLP_MIN);  // objective 0: a feasibility problem
    const int inputs = static_cast<int>(r.rows.cols());
    const int n = static_cast<int>(x1.size());
    glp_add_cols(lp, inputs);
    for (int k = 1; k <= inputs; ++k) {
      glp_set_col_bnds(lp, k, uMin == uMax ? GLP_FX : GLP_DB, uMin, uMax);
    }
    glp_add_rows(lp, checks_ + n);
    lo_.resize(checks_);
    hi_.resize(checks_);
    std::vector<int> ia{0}, ja{0};
    std::vector<double> ar{0};
    for (int j = 0; j < checks_; ++j) {
      lo_[j] = y1 - halfBand - r.yFree(j);
      hi_[j] = y1 + halfBand - r.yFree(j);
      glp_set_row_bnds(lp, j + 1, GLP_DB, lo_[j], hi_[j]);
      for (int k = 0; k < inputs; ++k) {
        if (r.rows(j, k) != 0) {
          ia.push_back(j + 1);
          ja.push_back(k + 1);
          ar.push_back(r.rows(j, k));
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      const double rhs = x1(i) - r.xFree(i);
      glp_set_row_bnds(lp, checks_ + i + 1, GLP_FX, rhs, rhs);
      for (int k = 0; k < inputs; ++k) {
        if (r.terminal(i, k) != 0) {
          ia.push_back(checks_ + i + 1);
          ja.push_back(k + 1);
          ar.push_back(r.terminal(i, k));
        }
      }
    }
    glp_load_matrix(lp, static_cast<int>(ar.size()) - 1, ia.data(), ja.data(), ar.data());
    // Scaling and the initial basis report on the terminal; this is a library.
    const int terminal = glp_term_out(GLP_OFF);
    glp_scale_prob(lp, GLP_SF_AUTO);
    glp_adv_basis(lp, 0);
    glp_term_out(terminal);
  }

  int checks() const { return checks_; }

  /// Feasible with the band enforced from check index `from` on?
  bool feasible(int from) {
    glp_prob* lp = lp_.get();
    for (int j = 0; j < checks_; ++j) {
      const bool active = j >= from;
      glp_set_row_bnds(lp, j + 1, active ? GLP_DB : GLP_FR, active ? lo_[j] : 0,
                       active ? hi_[j] : 0);
    }
    glp_smcp parm;
    glp_init_smcp(&parm);
    parm.msg_lev = GLP_MSG_OFF;
    parm.presolve = GLP_OFF;
    ++solves_;
    int rc = glp_simplex(lp, &parm);
    if (rc != 0) {
      // A warm basis gone singular after the bound changes: start from a fresh one once.
      const int terminal = glp_term_out(GLP_OFF);
      glp_adv_basis(lp, 0);
      glp_term_out(terminal);
      rc = glp_simplex(lp, &parm);
    }
    if (rc != 0) {
      throw std::runtime_error("time-optimal bound: GLPK simplex failed (code " +
                               std::to_string(rc) + ")");
    }
    const int status = glp_get_status(lp);
    if (status == GLP_OPT || status == GLP_FEAS) return true;
    if (status == GLP_NOFEAS || status == GLP_INFEAS) return false;
    throw std::runtime_error("time-optimal bound: GLPK status " + std::to_string(status));
  }

  std::vector<double> inputs() const {
    std::vector<double> u;
    for (int k = 1; k <= glp_get_num_cols(lp_.get()); ++k)
      u.push_back(glp_get_col_prim(lp_.get(), k));
    return u;
  }
  int solves() const { return solves_; }

 private:
  std::unique_ptr<glp_prob, GlpDeleter> lp_;
  int checks_;
  std::vector<double> lo_, hi_;
  int solves_ = 0;
};

}  // namespace

void equilibrium(const lti::StateSpace& plant, double y, Eigen::VectorXd& x, double& u) {
  plant.validate();
  if (plant.inputs() != 1 || plant.outputs() != 1) {
    throw std::invalid_argument("equilibrium: the plant must be SISO");
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(plant.a);
  if (!lu.isInvertible()) {
    throw std::invalid_argument("equilibrium: A is singular (an integrator): no rest state");
  }
  const Eigen::VectorXd xUnit = -lu.solve(plant.b);  // state per unit input at rest
  const double g0 = (plant.c * xUnit)(0) + plant.d(0, 0);
  if (!(std::fabs(g0) > 0) || !std::isfinite(g0)) {
    throw std::invalid_argument("equilibrium: the DC gain is zero");
  }
  u = y / g0;
  x = xUnit * u;
}

namespace {

/// The options and the edge, checked before any work.
void validate(const TimeOptimalOptions& o, double y0, double y1) {
  requirePositiveOption(o.ts, "the hold period ts");
  requirePositiveOption(o.checkStep, "the check step");
  if (!(o.band > 0 && o.band < 1)) {
    throw std::invalid_argument("time-optimal bound: the band must be in (0, 1)");
  }
  if (!(o.uMin <= o.uMax) || !std::isfinite(o.uMin) || !std::isfinite(o.uMax)) {
    throw std::invalid_argument("time-optimal bound: need finite uMin <= uMax");
  }
  if (!(o.horizon >= 0) || !std::isfinite(o.horizon)) {
    throw std::invalid_argument("time-optimal bound: the horizon must be >= 0");
  }
  if (y1 == 0 || !std::isfinite(y1) || !std::isfinite(y0)) {
    throw std::invalid_argument(
        "time-optimal bound: the target must be finite and non-zero "
        "(the band is relative to it)");
  }
}

/// The first check instant from which the band can hold to the horizon (the LP feasible with
/// the band from there on), by bisection; lp.checks() when only the horizon itself.
int firstSettledCheck(BandLp& lp) {
  if (lp.feasible(0)) return 0;
  int lo = 0, hi = lp.checks();
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    if (lp.feasible(mid)) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

}  // namespace

TimeOptimalResult minimumSettlingTime(const lti::StateSpace& plant, double y0, double y1,
                                      const TimeOptimalOptions& o) {
  validate(o, y0, y1);
  TimeOptimalResult res;
  equilibrium(plant, y0, res.x0, res.u0);
  equilibrium(plant, y1, res.x1, res.u1);
  const double slack = 1e-12 * std::max(1.0, std::fabs(o.uMax - o.uMin));
  for (double u : {res.u0, res.u1}) {
    if (u < o.uMin - slack || u > o.uMax + slack) {
      throw std::invalid_argument("time-optimal bound: the equilibrium input " + std::to_string(u) +
                                  " V is outside [" + std::to_string(o.uMin) + ", " +
                                  std::to_string(o.uMax) + "] V");
    }
  }
  const double halfBand = o.band * std::fabs(y1);
  const bool automatic = o.horizon == 0;
  int inputs = static_cast<int>(std::ceil((automatic ? 6.0 : o.horizon) / o.ts - 1e-9));
  if (inputs < 1) inputs = 1;
  for (int attempt = 0;; ++attempt) {
    // Bounded work: the LP's columns are the held inputs, its rows the check instants (the seed's
    // plant at Ts = 0.1 s: 60 and 600, solved in milliseconds; 3,000 inputs took 17 s).
    const double checks = inputs * o.ts / o.checkStep;
    if (inputs > kMaxInputs || checks > kMaxChecks || inputs * checks > kMaxEntries) {
      throw std::invalid_argument(
          "time-optimal bound: a horizon of " + text::formatNumber(inputs * o.ts) + " s is " +
          std::to_string(inputs) + " held inputs and " + std::to_string(std::lround(checks)) +
          " check instants, more than the " + std::to_string(kMaxInputs) + " and " +
          std::to_string(std::lround(kMaxChecks)) + " allowed, or a product over " +
          std::to_string(std::lround(kMaxEntries)) +
          " (a longer sample period, or a faster plant)");
    }
    const AffineResponse r = affineResponse(plant, res.x0, inputs, o.ts, o.checkStep);
    BandLp lp(r, y1, halfBand, res.x1, o.uMin, o.uMax);
    const double horizon = inputs * o.ts;
    const auto grow = [&](double atLeast) {
      if (!automatic || attempt > 8) return false;
      res.lpSolves += lp.solves();
      inputs = std::max(inputs + inputs / 2, static_cast<int>(std::ceil(atLeast / o.ts)));
      return true;
    };
    if (!lp.feasible(lp.checks())) {
      // The equilibrium of y1 cannot be reached within the horizon under the limits.
      if (grow(0)) continue;
      throw std::runtime_error("time-optimal bound: the target cannot be reached at rest within " +
                               text::formatNumber(horizon) + " s under the input limits");
    }
    const int hi = firstSettledCheck(lp);
    const double t = hi < lp.checks() ? r.checkTimes[hi] : horizon;
    if (t > horizon - kTerminalMargin && grow(t + kTerminalMargin)) continue;
    lp.feasible(hi);  // leave the solution of T in the LP
    res.settlingTime = t;
    res.horizon = horizon;
    res.inputs = lp.inputs();
    res.lpSolves += lp.solves();
    return res;
  }
}

void releaseThreadSolver() {
  glp_free_env();
}

}  // namespace control
}  // namespace lazo
