#include "components/solvers/ConjugateGradientMinimizer.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

namespace sutura {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One point of the line X + alpha d: energy (+inf when infeasible), slope d . grad E.
struct LinePoint {
  double alpha = 0, value = kInf, slope = 0;
  bool feasible() const { return value < kInf; }
};

// The energy along the search line, with the gradient at the evaluated points when the
// line search uses slopes (analytic mode).
class Line {
 public:
  Line(TimedProblem& problem, const Vector& X, const Vector& d, bool withSlopes)
      : problem_(problem), X_(X), d_(d), withSlopes_(withSlopes) {}
  LinePoint at(double alpha) {
    ++evaluations;
    LinePoint p;
    p.alpha = alpha;
    trialX_ = X_ + alpha * d_;
    if (withSlopes_) {
      double v = 0;
      if (problem_.valueAndGradient(trialX_, v, trialG_)) {
        p.value = v;
        p.slope = trialG_.dot(d_);
      }
    } else {
      p.value = problem_.value(trialX_);
    }
    if (p.feasible() && p.value < best.value) {  // the lowest point seen, with its gradient
      best = p;
      bestX = trialX_;
      if (withSlopes_) bestG = trialG_;
    }
    return p;
  }
  int evaluations = 0;
  LinePoint best;
  Vector bestX, bestG;

 private:
  TimedProblem& problem_;
  const Vector& X_;
  const Vector& d_;
  bool withSlopes_;
  Vector trialX_, trialG_;
};

// Minimiser of the cubic through two points with values and slopes, or -1 when it has none.
double cubicMinimizer(const LinePoint& a, const LinePoint& b) {
  const double d1 = a.slope + b.slope - 3 * (a.value - b.value) / (a.alpha - b.alpha);
  const double disc = d1 * d1 - a.slope * b.slope;
  if (disc < 0) return -1;
  const double d2 = std::copysign(std::sqrt(disc), b.alpha - a.alpha);
  const double denom = b.slope - a.slope + 2 * d2;
  if (denom == 0) return -1;
  return b.alpha - (b.alpha - a.alpha) * (b.slope + d2 - d1) / denom;
}

// Result of a line search: the accepted point is the Line's `best`.
struct SearchResult {
  bool ok = false;
  double alpha = 0;
};

// Strong-Wolfe line search on the energy (Nocedal & Wright, Numerical Optimization, 2nd
// ed., Alg. 3.5/3.6), c1 = 1e-4, c2 = 0.1 (the usual choice for CG). Energy comparisons
// allow a round-off slack `slack` (J), since near convergence energy differences are
// below the rounding of the energy itself and only the slope still tells (Hager & Zhang,
// "approximate Wolfe conditions", SIAM J Optim 16, 2005). Infeasible points are "too far".
SearchResult wolfeSearch(Line& line, const LinePoint& origin, double alpha0, double slack,
                         int maxEvaluations) {
  const double c1 = 1e-4, c2 = 0.1;
  const double phi0 = origin.value, dphi0 = origin.slope;
  auto sufficient = [&](const LinePoint& p) {
    return p.feasible() && p.value <= phi0 + c1 * p.alpha * dphi0 + slack;
  };
  auto curvature = [&](const LinePoint& p) { return std::abs(p.slope) <= -c2 * dphi0; };

  auto zoom = [&](LinePoint lo, LinePoint hi) -> SearchResult {
    while (line.evaluations < maxEvaluations) {
      const double a = std::min(lo.alpha, hi.alpha), b = std::max(lo.alpha, hi.alpha), w = b - a;
      double t = hi.feasible() ? cubicMinimizer(lo, hi) : -1;
      if (!(t > a + 0.1 * w && t < b - 0.1 * w)) t = 0.5 * (lo.alpha + hi.alpha);
      if (w <= 1e-15 * b) break;
      LinePoint p = line.at(t);
      if (!sufficient(p) || p.value > lo.value + slack) {
        hi = p;
      } else {
        if (curvature(p)) return {true, p.alpha};
        if (p.slope * (hi.alpha - lo.alpha) >= 0) hi = lo;
        lo = p;
      }
    }
    return {lo.alpha > 0, lo.alpha};
  };

  LinePoint previous = origin;
  double alpha = alpha0;
  while (line.evaluations < maxEvaluations) {
    LinePoint p = line.at(alpha);
    if (!sufficient(p) || (previous.alpha > 0 && p.value > previous.value + slack)) return zoom(previous, p);
    if (curvature(p)) return {true, p.alpha};
    if (p.slope >= 0) return zoom(p, previous);
    // Still going down: extrapolate (secant on the slope), between 2x and 8x.
    double next = 4 * alpha;
    if (p.slope > previous.slope)
      next = alpha - p.slope * (alpha - previous.alpha) / (p.slope - previous.slope);
    next = std::clamp(next, 2 * alpha, 8 * alpha);
    previous = p;
    alpha = next;
  }
  return {previous.alpha > 0, previous.alpha};
}

// Line search on energy values only (forward-difference mode, where a slope would cost
// one energy per unknown): bracket a minimum, then parabolic refinement (golden section
// when the parabola leaves the bracket). Accepts the lowest point found below phi0.
SearchResult valueSearch(Line& line, const LinePoint& origin, double alpha0, int maxEvaluations) {
  const double phi0 = origin.value, dphi0 = origin.slope;
  LinePoint a = origin, b, c;
  LinePoint p = line.at(alpha0);
  // Too far (infeasible or higher than phi0): shrink by a safeguarded parabola through phi0, dphi0, p.
  while (!(p.feasible() && p.value < phi0) && line.evaluations < maxEvaluations) {
    double t = 0.5 * p.alpha;
    if (p.feasible()) {
      const double curv = p.value - phi0 - dphi0 * p.alpha;
      if (curv > 0) t = std::clamp(-dphi0 * p.alpha * p.alpha / (2 * curv), 0.1 * p.alpha, 0.5 * p.alpha);
    }
    c = p;
    p = line.at(t);
  }
  if (!(p.feasible() && p.value < phi0)) return {false, 0};
  b = p;
  if (!c.feasible() && c.alpha == 0) {
    // Going down at alpha0: expand until the energy rises (or the point is infeasible).
    while (line.evaluations < maxEvaluations) {
      LinePoint q = line.at(4 * b.alpha);
      if (!(q.feasible() && q.value < b.value)) {
        c = q;
        break;
      }
      a = b;
      b = q;
    }
    if (c.alpha == 0) return {true, b.alpha};
  }
  // Bracket a < b < c with phi(b) below both ends: a few parabolic steps.
  for (int k = 0; k < 6 && line.evaluations < maxEvaluations; ++k) {
    double t = -1;
    if (c.feasible()) {
      const double r = (b.alpha - a.alpha) * (b.value - c.value),
                   q = (b.alpha - c.alpha) * (b.value - a.value);
      const double den = 2 * (q - r);
      if (den != 0) t = b.alpha - ((b.alpha - c.alpha) * q - (b.alpha - a.alpha) * r) / den;
    }
    const double lo = a.alpha + 0.05 * (c.alpha - a.alpha), hi = c.alpha - 0.05 * (c.alpha - a.alpha);
    if (!(t > lo && t < hi) || std::abs(t - b.alpha) < 1e-3 * b.alpha) {
      // Golden section into the larger side.
      t = (c.alpha - b.alpha > b.alpha - a.alpha) ? b.alpha + 0.382 * (c.alpha - b.alpha)
                                                  : b.alpha - 0.382 * (b.alpha - a.alpha);
    }
    LinePoint q = line.at(t);
    if (q.feasible() && q.value < b.value) {
      if (t > b.alpha)
        a = b;
      else
        c = b;
      b = q;
    } else {
      if (t > b.alpha)
        c = q;
      else
        a = q;
    }
    if ((c.alpha - a.alpha) < 1e-3 * b.alpha) break;
  }
  return {true, line.best.alpha};
}

// One solve: the iterate (X, E, g), the counters its report gives, and the steps of an
// iteration as functions.
class ConjugateGradientRun {
 public:
  ConjugateGradientRun(const ConjugateGradientOptions& options, MinimizationProblem& original, Vector& X,
                       const IterationObserver& observe)
      : options_(options),
        run_("ConjugateGradientSolver", original, observe),
        problem_(run_.problem),
        stop_(options.stop),
        analytic_(options.gradient == GradientMode::Analytic),
        n_(int(X.size())),
        restartEvery_(options.restartInterval > 0 ? options.restartInterval : std::max(1, n_)),
        X_(X) {}

  SolveReport solve() {
    E_ = problem_.value(X_);
    if (!(E_ < kInf) || !gradientAt(X_, E_, g_)) {
      g_.resize(0);
      return finish(false,
                    "conjugate gradients not started: the starting point is infeasible (some det F <= 0)");
    }
    if (maxNorm(g_) <= stop_.residualTolerance)
      return finish(true, "converged at the starting point: residual " + sci(maxNorm(g_)) + " N");
    return iterate();
  }

 private:
  SolveReport iterate() {
    Vector d = -g_, gNew, Xnew;
    double previousAlpha = 0, previousSlope = 0;
    bool steepest = true;  // d is -g (a failed line search along it ends the solve)
    for (int it = 1; it <= stop_.maxIterations; ++it) {
      double slope = g_.dot(d);
      if (!(slope < 0)) {  // not a descent direction: restart
        d = -g_;
        slope = -g_.squaredNorm();
        steepest = true;
        ++restarts_;
      }
      const double dmax = maxNorm(d);
      const double alpha0 = firstTrialStep(d, slope, dmax, previousAlpha, previousSlope);
      LinePoint origin;
      origin.value = E_;
      origin.slope = slope;
      Line line(problem_, X_, d, analytic_);
      const double slack = 1e-12 * std::abs(E_) + 1e-300;
      SearchResult found = analytic_
                               ? wolfeSearch(line, origin, alpha0, slack, options_.maxLineSearchEvaluations)
                               : valueSearch(line, origin, alpha0, options_.maxLineSearchEvaluations);
      lineEvaluations_ += line.evaluations;
      const bool usable = line.best.feasible() && line.best.value <= E_ + slack && line.best.alpha > 0;
      if (!found.ok || !usable) {
        if (!steepest) {  // try again along steepest descent before giving up
          d = -g_;
          steepest = true;
          ++restarts_;
          previousAlpha = 0;
          --it;
          continue;
        }
        return finish(false, "not converged: line search failed at iteration " + std::to_string(it) +
                                 " (no lower energy along steepest descent), residual " + sci(maxNorm(g_)) +
                                 " N (tolerance " + sci(stop_.residualTolerance) + " N)");
      }
      double alpha = found.alpha, Enew = 0;
      if (!acceptedPoint(line, d, alpha, Xnew, Enew, gNew))
        return finish(false, "forward-difference gradient infeasible at a feasible iterate");
      const double step = alpha * dmax;
      // Polak-Ribiere+, restarted every restartEvery iterations.
      double beta = std::max(0.0, gNew.dot(gNew - g_) / g_.squaredNorm());
      if (it % restartEvery_ == 0 || beta == 0) {
        beta = 0;
        ++restarts_;
      }
      d = -gNew + beta * d;
      steepest = beta == 0;
      X_.swap(Xnew);
      g_.swap(gNew);
      E_ = Enew;
      previousAlpha = alpha;
      previousSlope = slope;
      const double residual = maxNorm(g_);
      run_.log.record(it, X_, E_, residual, step);
      if (auto ending = stopsAfter(it, residual, step)) return *ending;
    }
    return finish(false, "not converged after " + std::to_string(stop_.maxIterations) +
                             " iterations (maxIterations): residual " + sci(maxNorm(g_)) + " N (tolerance " +
                             sci(stop_.residualTolerance) + " N)");
  }

  // Converged or stalled after iteration it: the report; otherwise none.
  std::optional<SolveReport> stopsAfter(int it, double residual, double step) {
    if (residual <= stop_.residualTolerance)
      return finish(true, "converged after " + std::to_string(it) + " iterations: residual " + sci(residual) +
                              " N (tolerance " + sci(stop_.residualTolerance) + " N)");
    if (step <= stop_.stepTolerance)
      return finish(false, "not converged: stalled after " + std::to_string(it) + " iterations, step " +
                               sci(step) + " m below stepTolerance " + sci(stop_.stepTolerance) +
                               " m, residual " + sci(residual) + " N (tolerance " +
                               sci(stop_.residualTolerance) + " N)");
    return std::nullopt;
  }

  // Forward differences (the paper's §3.4); a backward difference where the forward
  // point is infeasible (a node next to an inverting element).
  bool gradientAt(const Vector& Y, double EY, Vector& g) {
    if (analytic_) return problem_.gradient(Y, g);
    const double eps = options_.differenceStep;
    g.resize(n_);
    probe_ = Y;
    for (int l = 0; l < n_; ++l) {
      probe_[l] = Y[l] + eps;
      double e = problem_.value(probe_);
      if (e < kInf) {
        g[l] = (e - EY) / eps;
      } else {
        probe_[l] = Y[l] - eps;
        e = problem_.value(probe_);
        if (!(e < kInf)) return false;
        g[l] = (EY - e) / eps;
      }
      probe_[l] = Y[l];
    }
    return true;
  }

  // First trial step. Analytic: the line minimum of the local quadratic, from a slope
  // difference along d (one gradient). Otherwise alpha_prev * slope_prev / slope
  // (Nocedal & Wright eq. 3.60); at the start a step of 1e-4 of the size of X (m).
  double firstTrialStep(const Vector& d, double slope, double dmax, double previousAlpha,
                        double previousSlope) {
    if (!analytic_)
      return previousAlpha > 0 ? previousAlpha * previousSlope / slope
                               : 1e-4 * std::max(1e-2, maxNorm(X_)) / dmax;
    double alpha0 = 0;
    double tau = 1e-7 * std::max(1.0, maxNorm(X_)) / dmax;
    for (int k = 0; k < 30 && alpha0 == 0; ++k, tau *= 0.25) {
      Vector gp;
      if (!problem_.gradient(X_ + tau * d, gp)) continue;
      const double curvature = (gp - g_).dot(d) / tau;
      alpha0 = curvature > 0 ? -slope / curvature : (previousAlpha > 0 ? previousAlpha : 1e-4 / dmax);
    }
    if (alpha0 == 0) alpha0 = tau;  // every probe inverted an element: start tiny
    return alpha0;
  }

  // The accepted point: the search's answer for analytic mode (strong Wolfe), the lowest
  // energy seen otherwise. False when its difference gradient is infeasible.
  bool acceptedPoint(const Line& line, const Vector& d, double& alpha, Vector& Xnew, double& Enew,
                     Vector& gNew) {
    if (analytic_ && alpha == line.best.alpha) {
      Xnew = line.bestX;
      Enew = line.best.value;
      gNew = line.bestG;
    } else if (analytic_) {
      Xnew = X_ + alpha * d;
      if (!problem_.valueAndGradient(Xnew, Enew, gNew)) {
        alpha = line.best.alpha;
        Xnew = line.bestX;
        Enew = line.best.value;
        gNew = line.bestG;
      }
    } else {
      alpha = line.best.alpha;
      Xnew = line.bestX;
      Enew = line.best.value;
      if (!gradientAt(Xnew, Enew, gNew)) return false;
    }
    return true;
  }

  SolveReport finish(bool converged, std::string message) {
    std::string detail = " (gradient " + std::string(toString(options_.gradient)) + ", " +
                         std::to_string(restarts_) + " steepest-descent restarts, " +
                         std::to_string(lineEvaluations_) + " line-search evaluations)";
    if (!analytic_ && g_.size()) {
      // Say how far the forward-difference residual is from the exact one.
      Vector exact;
      if (problem_.gradient(X_, exact)) detail += "; exact-gradient residual " + sci(maxNorm(exact)) + " N";
    }
    return run_.finish(converged, std::move(message) + detail, E_, g_);
  }

  const ConjugateGradientOptions& options_;
  MinimizerRun run_;
  TimedProblem& problem_;
  const StoppingCriteria& stop_;
  const bool analytic_;
  const int n_;
  const int restartEvery_;
  Vector& X_;
  double E_ = 0;
  Vector g_;
  Vector probe_;
  long lineEvaluations_ = 0;
  int restarts_ = 0;
};

}  // namespace

ConjugateGradientMinimizer::ConjugateGradientMinimizer(ConjugateGradientOptions options)
    : options_(options) {}

SolveReport ConjugateGradientMinimizer::minimize(MinimizationProblem& original, Vector& X,
                                                 const IterationObserver& observe) {
  return ConjugateGradientRun(options_, original, X, observe).solve();
}

}  // namespace sutura
