#include "optimize/search/response_surface.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>
#include <tuple>

namespace orthocast::optimize {
namespace {

constexpr std::size_t kD = 0, kM = 1, kT = 2;  // design_variables() order
// The safety factor's exponent of t before the points say otherwise (a shell in bending), and the
// displacement's; each enters the fit as a pseudo-observation of weight kExponentPriorWeight: worth what
// points 0.03 apart in ln t say about the exponent, so that it decides only where the points cannot (the
// patch's measured exponent is 1.2-1.5, not the plate's 2: the ring load bends and stretches the wall).
constexpr double kSafetyExponentPrior = 2.0, kDisplacementExponentPrior = -3.0;
constexpr double kExponentPriorWeight = 1e-3;
// The largest bias of the safety-factor target by the fit's own residual (ln SF): proposals aim a little
// above the limit where the fit scatters, so that fewer of them land just under it.
constexpr double kMaxTargetBias = 0.03;
constexpr int kFailuresToConverge = 3;

double range_of(const OptimizeSettings& o, std::size_t i, int end) {
  return o.ranges.at(design_variables()[i].name)[end];
}
double scaled(const OptimizeSettings& o, std::size_t i, double v) {
  const double lo = range_of(o, i, 0), hi = range_of(o, i, 1);
  return hi > lo ? (v - lo) / (hi - lo) : 0.0;
}

// Feature rows. c(d, m): 1 | u, v | u^2, v^2, u v (level 0, 1, 2); e(d, m): 1 | u, v (level 0, 1), with
// u, v the scaled d and m.
std::vector<double> poly(double u, double v, int level) {
  std::vector<double> f = {1.0};
  if (level >= 1) f.insert(f.end(), {u, v});
  if (level >= 2) f.insert(f.end(), {u * u, v * v, u * v});
  return f;
}
std::vector<double> mass_features(double d, double m, double t, int level) {
  std::vector<double> f = {1.0, m * d * d};
  if (level >= 1) f.insert(f.end(), {t, m * d});
  if (level >= 2) f.insert(f.end(), {d, m});
  return f;
}

// Weighted least squares with optional pseudo-observations (prior rows): rows of A and b, weights w.
std::vector<double> least_squares(const std::vector<std::vector<double>>& rows, const std::vector<double>& b,
                                  const std::vector<double>& w) {
  const Eigen::Index n = static_cast<Eigen::Index>(rows.size()),
                     k = static_cast<Eigen::Index>(rows[0].size());
  Eigen::MatrixXd A(n, k);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = std::sqrt(w[i]);
    for (Eigen::Index j = 0; j < k; ++j) A(i, j) = s * rows[i][j];
    y[i] = s * b[i];
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
  return std::vector<double>(x.data(), x.data() + k);
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// Levels of the ln SF / ln u models for n valid points: (c level, e level).
std::pair<int, int> levels_for(std::size_t n) {
  if (n >= 12) return {2, 1};
  if (n >= 8) return {2, 0};
  if (n >= 4) return {1, 0};
  return {0, 0};
}

}  // namespace

std::vector<double> encode(const DesignPoint& p, const OptimizeSettings& o) {
  std::vector<double> x;
  for (std::size_t i = 0; i < p.size(); ++i) x.push_back(std::clamp(scaled(o, i, p[i]), 0.0, 1.0));
  return x;
}

DesignPoint decode(const std::vector<double>& x, const OptimizeSettings& o) {
  DesignPoint p;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lo = range_of(o, i, 0), hi = range_of(o, i, 1);
    p.push_back(lo + std::clamp(x[i], 0.0, 1.0) * (hi - lo));
  }
  return rounded(p);
}

double SurfacePrediction::safety_factor(double t) const { return std::exp(sf_at + sf_slope * std::log(t)); }
double SurfacePrediction::displacement_mm(double t) const { return std::exp(u_at + u_slope * std::log(t)); }

ResponseSurfaceSearch::ResponseSurfaceSearch(const OptimizeSettings& o, SearchLimits limits,
                                             Evaluate evaluate)
    : o_(o), limits_(limits), evaluate_(std::move(evaluate)) {
  // Its models are written on this shape: a continuous and an integer pattern variable (the fits' quadratic),
  // then the wall (the power law); the table says which is which.
  const auto& v = design_variables();
  if (v.size() != 3 || v[kD].stage != DesignStage::pattern || v[kD].integer || v[kM].stage != DesignStage::pattern ||
      !v[kM].integer || v[kT].stage != DesignStage::wall || v[kT].integer)
    throw std::logic_error(
        "the response-surface search models two pattern variables (a size and a count) and the wall");
}

DesignEvaluation ResponseSurfaceSearch::evaluate(const DesignPoint& p) {
  if (std::find(points_.begin(), points_.end(), p) == points_.end()) points_.push_back(p);
  return evaluate_(p);
}

std::vector<DesignEvaluation> ResponseSurfaceSearch::answers() const {
  std::vector<DesignEvaluation> a;
  for (const DesignPoint& p : points_) a.push_back(evaluate_(p));
  return a;
}

std::optional<DesignEvaluation> ResponseSurfaceSearch::best() const {
  std::optional<DesignEvaluation> best;
  for (const DesignEvaluation& e : answers())
    if (e.feasible && (!best || e.mass_g < best->mass_g)) best = e;
  return best;
}

void ResponseSurfaceSearch::fit(const std::vector<DesignEvaluation>& answers, const DesignPoint& centre) {
  std::vector<const DesignEvaluation*> valid;
  for (const DesignEvaluation& e : answers)
    if (e.valid_geometry && e.min_safety_factor > 0 && e.max_displacement_mm > 0 && e.mass_g > 0)
      valid.push_back(&e);
  fitted_ = valid.size() >= 2;
  if (!fitted_) return;
  std::tie(c_level_, e_level_) = levels_for(valid.size());
  mass_level_ = valid.size() >= 6 ? 2 : valid.size() >= 4 ? 1 : 0;
  const int c_level = c_level_, e_level = e_level_, mass_level = mass_level_;
  const double uc = scaled(o_, kD, centre[kD]), vc = scaled(o_, kM, centre[kM]);
  std::vector<std::vector<double>> rows;
  std::vector<double> w, ln_sf, ln_u, mass_rows_b;
  std::vector<std::vector<double>> mass_rows;
  for (const DesignEvaluation* e : valid) {
    const double u = scaled(o_, kD, e->variables[kD]), v = scaled(o_, kM, e->variables[kM]);
    const double lt = std::log(e->variables[kT]);
    std::vector<double> row = poly(u, v, c_level);
    for (double f : poly(u, v, e_level)) row.push_back(f * lt);
    rows.push_back(row);
    // Towards the trust region's centre: a point two radii away counts half.
    const double dist = std::hypot(u - uc, v - vc);
    w.push_back(1.0 / (1.0 + std::pow(dist / (2.0 * radius_), 2)));
    ln_sf.push_back(std::log(e->min_safety_factor));
    ln_u.push_back(std::log(e->displacement_scale * e->max_displacement_mm));  // against optimize's limit
    mass_rows.push_back(mass_features(e->variables[kD], e->variables[kM], e->variables[kT], mass_level));
    mass_rows_b.push_back(e->mass_g / e->variables[kT]);
  }
  // The exponents' priors: a pseudo-observation on e's constant term.
  const std::size_t nc = poly(0, 0, c_level).size(), ne = poly(0, 0, e_level).size();
  std::vector<double> prior(nc + ne, 0.0);
  prior[nc] = 1.0;
  auto with_prior = [&](const std::vector<double>& b, double exponent) {
    std::vector<std::vector<double>> r = rows;
    std::vector<double> bb = b, ww = w;
    r.push_back(prior), bb.push_back(exponent), ww.push_back(kExponentPriorWeight);
    return least_squares(r, bb, ww);
  };
  const std::vector<double> sf = with_prior(ln_sf, kSafetyExponentPrior);
  const std::vector<double> u = with_prior(ln_u, kDisplacementExponentPrior);
  sf_c_.assign(sf.begin(), sf.begin() + nc), sf_e_.assign(sf.begin() + nc, sf.end());
  u_c_.assign(u.begin(), u.begin() + nc), u_e_.assign(u.begin() + nc, u.end());
  mass_ = least_squares(mass_rows, mass_rows_b, std::vector<double>(mass_rows.size(), 1.0));
  double sum_w = 0, sum_r2 = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double r = dot(rows[i], sf) - ln_sf[i];
    sum_w += w[i], sum_r2 += w[i] * r * r;
  }
  sf_residual_ = std::sqrt(sum_r2 / sum_w);
}

SurfacePrediction ResponseSurfaceSearch::predict(double d, double m) const {
  SurfacePrediction p;
  if (!fitted_) return p;
  const double u = scaled(o_, kD, d), v = scaled(o_, kM, m);
  p.sf_at = dot(sf_c_, poly(u, v, c_level_)), p.sf_slope = dot(sf_e_, poly(u, v, e_level_));
  p.u_at = dot(u_c_, poly(u, v, c_level_)), p.u_slope = dot(u_e_, poly(u, v, e_level_));
  // mass / t is linear in t: evaluate the features at t = 0 and t = 1 for the two coefficients.
  const double at0 = dot(mass_, mass_features(d, m, 0.0, mass_level_));
  const double at1 = dot(mass_, mass_features(d, m, 1.0, mass_level_));
  p.mass_per_mm = at0, p.mass_per_mm2 = at1 - at0;
  return p;
}

double ResponseSurfaceSearch::safety_target() const {
  return limits_.min_safety_factor * std::exp(std::min(sf_residual_, kMaxTargetBias));
}

std::optional<double> ResponseSurfaceSearch::thinnest_wall(const SurfacePrediction& p) const {
  if (!(p.sf_slope > 0.2)) return std::nullopt;  // an unphysical fit
  double lt = std::log(range_of(o_, kT, 0));
  lt = std::max(lt, (std::log(safety_target()) - p.sf_at) / p.sf_slope);
  if (p.u_slope < -0.2) lt = std::max(lt, (std::log(limits_.max_displacement_mm) - p.u_at) / p.u_slope);
  const double t_res = 1.0 / design_variables()[kT].per_unit;
  const double t = std::ceil(std::exp(lt) / t_res - 1e-6) * t_res;
  if (t > range_of(o_, kT, 1) + 1e-9) return std::nullopt;
  return std::max(range_of(o_, kT, 0), t);
}

// Invalid geometry does not come back with more of the same: a point whose d and m are both at least an
// invalid design's is not proposed, whatever its wall (more and larger holes do not make room for
// ligaments; the pattern, which decides that, does not depend on the wall).
bool ResponseSurfaceSearch::dominated_by_invalid(const DesignPoint& p,
                                                 const std::vector<DesignEvaluation>& answers) {
  for (const DesignEvaluation& e : answers)
    if (!e.valid_geometry && p[kD] >= e.variables[kD] - 1e-9 && p[kM] >= e.variables[kM] - 1e-9) return true;
  return false;
}

std::optional<DesignPoint> ResponseSurfaceSearch::explore(
    const std::vector<DesignEvaluation>& answers) const {
  const double d_lo = range_of(o_, kD, 0), d_hi = range_of(o_, kD, 1);
  const long m_lo = std::lround(range_of(o_, kM, 0)), m_hi = std::lround(range_of(o_, kM, 1));
  std::optional<DesignPoint> best;
  double best_gap = 0;
  for (int i = 0; i <= 8; ++i)
    for (long m = m_lo; m <= m_hi; ++m) {
      const double d = d_lo + i * (d_hi - d_lo) / 8;
      const std::optional<double> wall = thinnest_wall(predict(d, static_cast<double>(m)));
      if (!wall) continue;
      const DesignPoint p = rounded({d, static_cast<double>(m), *wall});
      if (dominated_by_invalid(p, answers)) continue;
      double gap = std::numeric_limits<double>::infinity();
      for (const DesignPoint& q : points_)
        gap = std::min(gap, std::hypot(scaled(o_, kD, p[kD]) - scaled(o_, kD, q[kD]),
                                       scaled(o_, kM, p[kM]) - scaled(o_, kM, q[kM])));
      if (gap > best_gap) best_gap = gap, best = p;
    }
  return best;
}

std::optional<DesignPoint> ResponseSurfaceSearch::propose(const std::vector<DesignEvaluation>& answers,
                                                          const DesignPoint& centre) const {
  const double d_lo = range_of(o_, kD, 0), d_hi = range_of(o_, kD, 1);
  const double t_lo = range_of(o_, kT, 0), t_hi = range_of(o_, kT, 1);
  const long m_lo = std::lround(range_of(o_, kM, 0)), m_hi = std::lround(range_of(o_, kM, 1));
  const double t_res = 1.0 / design_variables()[kT].per_unit, d_res = 1.0 / design_variables()[kD].per_unit;
  const double sf_target = safety_target(), u_target = limits_.max_displacement_mm;
  const double d_span = (d_hi - d_lo) * radius_;
  const double m_span = std::max(radius_ * (m_hi - m_lo), 1.0);
  const double dc = centre[kD], mc = centre[kM];
  std::optional<DesignPoint> best;
  double best_mass = std::numeric_limits<double>::infinity();
  for (long m = m_lo; m <= m_hi; ++m) {
    if (std::abs(m - mc) > m_span + 1e-9) continue;
    const double lo = std::max(d_lo, dc - d_span), hi = std::min(d_hi, dc + d_span);
    // NLopt's COBYLA on the fitted models: least predicted mass over (d, t) with both predicted limits met.
    struct Sub {
      const ResponseSurfaceSearch* self;
      double m, sf_target, u_target;
    } sub{this, static_cast<double>(m), sf_target, u_target};
    nlopt::opt opt(nlopt::LN_COBYLA, 2);
    opt.set_lower_bounds({lo, t_lo});
    opt.set_upper_bounds({std::max(hi, lo), t_hi});
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
          const Sub& s = *static_cast<const Sub*>(data);
          return s.self->predict(x[0], s.m).mass_g(x[1]);
        },
        &sub);
    opt.add_inequality_constraint(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
          const Sub& s = *static_cast<const Sub*>(data);
          return std::log(s.sf_target) - std::log(s.self->predict(x[0], s.m).safety_factor(x[1]));
        },
        &sub, 1e-6);
    opt.add_inequality_constraint(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
          const Sub& s = *static_cast<const Sub*>(data);
          return std::log(s.self->predict(x[0], s.m).displacement_mm(x[1])) - std::log(s.u_target);
        },
        &sub, 1e-6);
    opt.set_xtol_abs({0.1 * d_res, 0.1 * t_res});
    opt.set_maxeval(400);
    std::vector<double> x = {std::clamp(dc, lo, std::max(hi, lo)), std::clamp(centre[kT], t_lo, t_hi)};
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      continue;  // (roundoff failures of the subproblem: this m is skipped)
    }
    // The rounded neighbours of the model's answer, each at the thinnest rounded wall the model accepts.
    for (const double d : {std::floor(x[0] / d_res) * d_res, std::ceil(x[0] / d_res) * d_res}) {
      if (d < lo - 1e-9 || d > hi + 1e-9) continue;
      const SurfacePrediction p = predict(d, static_cast<double>(m));
      const std::optional<double> t = thinnest_wall(p);
      if (!t) continue;
      const DesignPoint candidate = rounded({d, static_cast<double>(m), *t});
      if (std::find(points_.begin(), points_.end(), candidate) != points_.end() ||
          dominated_by_invalid(candidate, answers))
        continue;
      const double mass = p.mass_g(*t);
      if (mass < best_mass) best_mass = mass, best = candidate;
    }
  }
  return best;
}

std::optional<DesignPoint> ResponseSurfaceSearch::thinner(
    const std::vector<DesignEvaluation>& answers) const {
  std::vector<const DesignEvaluation*> feasible;
  for (const DesignEvaluation& e : answers)
    if (e.feasible) feasible.push_back(&e);
  std::sort(feasible.begin(), feasible.end(), [](auto* a, auto* b) { return a->mass_g < b->mass_g; });
  const double t_res = 1.0 / design_variables()[kT].per_unit, t_lo = range_of(o_, kT, 0);
  std::vector<std::pair<double, double>> pairs;  // the (d, m) of the lightest three
  for (const DesignEvaluation* e : feasible) {
    const std::pair<double, double> dm{e->variables[kD], e->variables[kM]};
    if (std::find(pairs.begin(), pairs.end(), dm) != pairs.end()) continue;
    if (pairs.size() == 3) break;
    pairs.push_back(dm);
    DesignPoint p = e->variables;
    p[kT] -= t_res;
    p = rounded(p);
    if (p[kT] < t_lo - 1e-9 || std::find(points_.begin(), points_.end(), p) != points_.end()) continue;
    return p;
  }
  return std::nullopt;
}

ResponseSurfaceSearch::Stop ResponseSurfaceSearch::run(const DesignPoint& start, const std::function<bool()>& more) {
  if (!started_) {
    started_ = true;
    const DesignEvaluation first = evaluate(start);
    // The initial design: the start's (d, m) at the wall where its safety factor would meet the limit if it
    // scaled as t^2 (at least 10 % off the start's, so that the pair measures the exponent), then four
    // (d, m) points a quarter in from the range's corners at that wall.
    double t = start[kT];
    if (first.valid_geometry && first.min_safety_factor > 0)
      t *= std::sqrt(limits_.min_safety_factor / first.min_safety_factor);
    if (std::abs(std::log(t / start[kT])) < 0.1) t = start[kT] * (t < start[kT] ? 0.9 : 1.1);
    DesignPoint second = start;
    second[kT] = t;
    if (!more()) return Stop::budget;
    evaluate(decode(encode(second, o_), o_));
    for (const auto& [fd, fm] :
         std::vector<std::pair<double, double>>{{0.25, 0.25}, {0.75, 0.75}, {0.25, 0.75}, {0.75, 0.25}}) {
      if (!more()) return Stop::budget;
      std::vector<double> x = encode(start, o_);
      x[kD] = fd, x[kM] = fm, x[kT] = scaled(o_, kT, t);
      evaluate(decode(x, o_));
    }
  }
  while (more()) {
    const std::vector<DesignEvaluation> now = answers();
    // The trust region's centre: the lightest feasible design, else the valid one closest to feasibility.
    const DesignEvaluation* centre = nullptr;
    for (const DesignEvaluation& e : now)
      if (e.feasible && (!centre || e.mass_g < centre->mass_g)) centre = &e;
    if (!centre)
      for (const DesignEvaluation& e : now)
        if (e.valid_geometry && (!centre || e.violation < centre->violation)) centre = &e;
    if (!centre) return Stop::exhausted;  // nothing valid to model
    const double best_mass = centre->feasible ? centre->mass_g : std::numeric_limits<double>::infinity();
    const DesignPoint c = centre->variables;
    fit(now, c);
    // The smallest region: two steps of d's resolution either side (m's neighbours are always in).
    const double min_radius =
        2.0 / design_variables()[kD].per_unit / (range_of(o_, kD, 1) - range_of(o_, kD, 0));
    // Converged on the model: the walls of the lightest designs are thinned a step at a time (the fit
    // smooths over the search model's scatter of a few per cent, which a single step can find).
    const bool thinning = failures_ >= kFailuresToConverge && radius_ <= min_radius * 1.0001;
    const std::optional<DesignPoint> next = thinning  ? thinner(now)
                                            : fitted_ ? propose(now, c)
                                                      : std::nullopt;
    if (!next && thinning) {
      // Converged: neither the model nor a thinner wall has a lighter design here; the caller verifies it.
      // Called again, the budget left goes to the (d, m) farthest from every design evaluated, at the
      // model's wall: the fit gains where it knows least, and a lighter design there moves the trust region.
      if (!converged_) {
        converged_ = true;
        if (converged_after_ == 0) converged_after_ = static_cast<int>(points_.size());
        return Stop::converged;
      }
      const std::optional<DesignPoint> far = explore(now);
      if (!far) return Stop::exhausted;
      const DesignEvaluation e = evaluate(*far);
      if (e.feasible && e.mass_g < best_mass - 1e-9) failures_ = 0, radius_ = 0.25, converged_ = false;
      continue;
    }
    if (!next) {
      if (radius_ >= 0.5) {  // nothing new anywhere in the model: thin the walls
        failures_ = kFailuresToConverge, radius_ = min_radius;
        continue;
      }
      radius_ = std::min(0.5, 2 * radius_);  // nothing new in this region: look wider
      continue;
    }
    const DesignEvaluation e = evaluate(*next);
    if (e.feasible && e.mass_g < best_mass - 1e-9) {
      failures_ = 0;
      radius_ = thinning ? 2 * min_radius : std::min(0.5, 1.5 * radius_);
    } else if (!thinning) {
      radius_ = std::max(min_radius, 0.5 * radius_);
      ++failures_;
    }
  }
  return Stop::budget;
}

}  // namespace orthocast::optimize
