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
// explore()'s grid: this many levels of each continuous pattern variable, every count up to kCountLevels
// values (evenly spaced beyond), at most kMaxExploreGrid points in all (fewer continuous levels beyond).
constexpr int kContinuousLevels = 9, kCountLevels = 64;
constexpr double kMaxExploreGrid = 1e5;

// Feature rows of c and e over the scaled pattern variables u: 1 | u_k | u_k^2, then u_j u_k for j < k
// (level 0, 1, 2).
std::vector<double> poly(const std::vector<double>& u, int level) {
  std::vector<double> f = {1.0};
  if (level >= 1) f.insert(f.end(), u.begin(), u.end());
  if (level >= 2) {
    for (double x : u) f.push_back(x * x);
    for (std::size_t j = 0; j < u.size(); ++j)
      for (std::size_t k = j + 1; k < u.size(); ++k) f.push_back(u[j] * u[k]);
  }
  return f;
}

// Every combination of one value per list, the first list outermost.
template <class Visit>
void for_each_combination(const std::vector<std::vector<double>>& values, Visit visit) {
  for (const std::vector<double>& v : values)
    if (v.empty()) return;
  std::vector<std::size_t> at(values.size(), 0);
  std::vector<double> combination(values.size());
  while (true) {
    for (std::size_t k = 0; k < values.size(); ++k) combination[k] = values[k][at[k]];
    visit(combination);
    std::size_t k = values.size();
    while (k > 0 && ++at[k - 1] == values[k - 1].size()) at[--k] = 0;
    if (k == 0) return;
  }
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

}  // namespace

double SurfacePrediction::safety_factor(double t) const { return std::exp(sf_at + sf_slope * std::log(t)); }
double SurfacePrediction::displacement_mm(double t) const { return std::exp(u_at + u_slope * std::log(t)); }

ResponseSurfaceSearch::ResponseSurfaceSearch(const OptimizeSettings& o, SearchLimits limits,
                                             Evaluate evaluate)
    : space_(o), wall_(space_.wall()), limits_(limits), evaluate_(std::move(evaluate)) {
  for (std::size_t i = 0; i < space_.size(); ++i) {
    if (i == wall_) continue;
    pattern_.push_back(i);
    (space_[i].integer ? counts_ : continuous_).push_back(i);
  }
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

std::vector<double> ResponseSurfaceSearch::pattern_scaled(const DesignPoint& p) const {
  std::vector<double> u;
  for (const std::size_t k : pattern_) u.push_back(space_.scaled(k, p[k]));
  return u;
}

// mass / t = 1, the removed area A = prod x_k^(removed_area_power) | t, the cut's perimeter P (a count
// multiplies it as it does A, a length enters it once where A has its square) | each pattern variable.
std::vector<double> ResponseSurfaceSearch::mass_features(const DesignPoint& p, int level) const {
  double area = 1, perimeter = 1;
  bool removes = false, perimeter_differs = false;
  for (const std::size_t k : pattern_) {
    const int power = space_[k].removed_area_power;
    if (power <= 0) continue;
    removes = true;
    const int perimeter_power = space_[k].integer ? power : power - 1;
    perimeter_differs |= perimeter_power != power;
    area *= std::pow(p[k], power);
    perimeter *= std::pow(p[k], perimeter_power);
  }
  std::vector<double> f = {1.0};
  if (removes) f.push_back(area);
  if (level >= 1) {
    f.push_back(p[wall_]);
    if (removes && perimeter_differs) f.push_back(perimeter);
  }
  if (level >= 2)
    for (const std::size_t k : pattern_) f.push_back(p[k]);
  return f;
}

std::pair<int, int> ResponseSurfaceSearch::levels_for(std::size_t n) const {
  const std::vector<double> zero(pattern_.size(), 0.0);
  auto unknowns = [&](int c, int e) { return poly(zero, c).size() + poly(zero, e).size(); };
  // A linear exponent takes a few more points than it has unknowns: it is read off differences in ln t.
  if (n >= unknowns(2, 1) + pattern_.size() + 1) return {2, 1};
  if (n >= unknowns(2, 0) + 1) return {2, 0};
  if (n >= unknowns(1, 0)) return {1, 0};
  return {0, 0};
}

double ResponseSurfaceSearch::smallest_radius() const {
  double radius = 0;
  for (const std::size_t k : continuous_)
    radius = std::max(radius, 2.0 / space_[k].per_unit / (space_.range(k)[1] - space_.range(k)[0]));
  if (radius == 0)  // counts alone: their neighbours are always in the region
    for (const std::size_t k : counts_)
      radius = std::max(radius, 1.0 / (space_.range(k)[1] - space_.range(k)[0]));
  return radius > 0 ? radius : 1.0;
}

void ResponseSurfaceSearch::fit(const std::vector<DesignEvaluation>& answers, const DesignPoint& centre) {
  std::vector<const DesignEvaluation*> valid;
  for (const DesignEvaluation& e : answers)
    if (e.valid_geometry && e.min_safety_factor > 0 && e.max_displacement_mm > 0 && e.mass_g > 0)
      valid.push_back(&e);
  fitted_ = valid.size() >= 2;
  if (!fitted_) return;
  std::tie(c_level_, e_level_) = levels_for(valid.size());
  mass_level_ = 0;
  for (int level = 2; level > 0 && mass_level_ == 0; --level)
    if (mass_features(centre, level).size() <= valid.size()) mass_level_ = level;
  const int c_level = c_level_, e_level = e_level_, mass_level = mass_level_;
  const std::vector<double> uc = pattern_scaled(centre);
  std::vector<std::vector<double>> rows;
  std::vector<double> w, ln_sf, ln_u, mass_rows_b;
  std::vector<std::vector<double>> mass_rows;
  for (const DesignEvaluation* e : valid) {
    const std::vector<double> u = pattern_scaled(e->variables);
    const double lt = std::log(e->variables[wall_]);
    std::vector<double> row = poly(u, c_level);
    for (double f : poly(u, e_level)) row.push_back(f * lt);
    rows.push_back(row);
    // Towards the trust region's centre: a point two radii away counts half.
    double dist2 = 0;
    for (std::size_t k = 0; k < u.size(); ++k) dist2 += (u[k] - uc[k]) * (u[k] - uc[k]);
    w.push_back(1.0 / (1.0 + dist2 / std::pow(2.0 * radius_, 2)));
    ln_sf.push_back(std::log(e->min_safety_factor));
    ln_u.push_back(std::log(e->displacement_scale * e->max_displacement_mm));  // against optimize's limit
    mass_rows.push_back(mass_features(e->variables, mass_level));
    mass_rows_b.push_back(e->mass_g / e->variables[wall_]);
  }
  // The exponents' priors: a pseudo-observation on e's constant term.
  const std::vector<double> zero(pattern_.size(), 0.0);
  const std::size_t nc = poly(zero, c_level).size(), ne = poly(zero, e_level).size();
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

SurfacePrediction ResponseSurfaceSearch::predict(const DesignPoint& p) const {
  SurfacePrediction out;
  if (!fitted_) return out;
  const std::vector<double> u = pattern_scaled(p);
  out.sf_at = dot(sf_c_, poly(u, c_level_)), out.sf_slope = dot(sf_e_, poly(u, e_level_));
  out.u_at = dot(u_c_, poly(u, c_level_)), out.u_slope = dot(u_e_, poly(u, e_level_));
  // mass / t is linear in t: evaluate the features at t = 0 and t = 1 for the two coefficients.
  DesignPoint at = p;
  at[wall_] = 0.0;
  const double at0 = dot(mass_, mass_features(at, mass_level_));
  at[wall_] = 1.0;
  const double at1 = dot(mass_, mass_features(at, mass_level_));
  out.mass_per_mm = at0, out.mass_per_mm2 = at1 - at0;
  return out;
}

double ResponseSurfaceSearch::safety_target() const {
  return limits_.min_safety_factor * std::exp(std::min(sf_residual_, kMaxTargetBias));
}

std::optional<double> ResponseSurfaceSearch::thinnest_wall(const SurfacePrediction& p) const {
  if (!(p.sf_slope > 0.2)) return std::nullopt;  // an unphysical fit
  const auto [t_lo, t_hi] = space_.range(wall_);
  double lt = std::log(t_lo);
  lt = std::max(lt, (std::log(safety_target()) - p.sf_at) / p.sf_slope);
  if (p.u_slope < -0.2) lt = std::max(lt, (std::log(limits_.max_displacement_mm) - p.u_at) / p.u_slope);
  const double t_res = 1.0 / space_[wall_].per_unit;
  const double t = std::ceil(std::exp(lt) / t_res - 1e-6) * t_res;
  if (t > t_hi + 1e-9) return std::nullopt;
  return std::max(t_lo, t);
}

// Invalid geometry does not come back with more of the same: a point at least as large as an invalid
// design in every variable that crowds the ligaments, and equal to it in the others, is not proposed,
// whatever its wall (more and larger holes do not make room for ligaments; the pattern, which decides that,
// does not depend on the wall).
bool ResponseSurfaceSearch::dominated_by_invalid(const DesignPoint& p,
                                                 const std::vector<DesignEvaluation>& answers) const {
  for (const DesignEvaluation& e : answers) {
    if (e.valid_geometry) continue;
    bool dominated = true;
    for (const std::size_t k : pattern_)
      dominated &= space_[k].crowds_ligaments ? p[k] >= e.variables[k] - 1e-9
                                              : std::abs(p[k] - e.variables[k]) <= 1e-9;
    if (dominated) return true;
  }
  return false;
}

std::optional<DesignPoint> ResponseSurfaceSearch::explore(
    const std::vector<DesignEvaluation>& answers) const {
  std::vector<std::vector<double>> levels;
  double grid = 1;
  for (const std::size_t k : counts_) {
    const long lo = std::lround(space_.range(k)[0]), hi = std::lround(space_.range(k)[1]);
    const long n = std::min<long>(hi - lo + 1, kCountLevels);
    grid *= static_cast<double>(n);
  }
  int continuous_levels = kContinuousLevels;
  while (continuous_levels > 2 && grid * std::pow(continuous_levels, continuous_.size()) > kMaxExploreGrid)
    --continuous_levels;
  for (const std::size_t k : pattern_) {
    const auto [lo, hi] = space_.range(k);
    std::vector<double> values;
    if (space_[k].integer) {
      const long l = std::lround(lo), h = std::lround(hi), n = std::min<long>(h - l + 1, kCountLevels);
      for (long i = 0; i < n; ++i)
        values.push_back(
            static_cast<double>(n == h - l + 1 ? l + i : std::lround(l + i * double(h - l) / (n - 1))));
    } else {
      for (int i = 0; i < continuous_levels; ++i)
        values.push_back(lo + i * (hi - lo) / (continuous_levels - 1));
    }
    levels.push_back(std::move(values));
  }
  std::optional<DesignPoint> best;
  double best_gap = 0;
  DesignPoint at(space_.size(), 0.0);
  for_each_combination(levels, [&](const std::vector<double>& values) {
    for (std::size_t j = 0; j < pattern_.size(); ++j) at[pattern_[j]] = values[j];
    const std::optional<double> wall = thinnest_wall(predict(at));
    if (!wall) return;
    at[wall_] = *wall;
    const DesignPoint p = space_.rounded(at);
    if (dominated_by_invalid(p, answers)) return;
    const std::vector<double> u = pattern_scaled(p);
    double gap = std::numeric_limits<double>::infinity();
    for (const DesignPoint& q : points_) {
      const std::vector<double> v = pattern_scaled(q);
      double d2 = 0;
      for (std::size_t k = 0; k < u.size(); ++k) d2 += (u[k] - v[k]) * (u[k] - v[k]);
      gap = std::min(gap, std::sqrt(d2));
    }
    if (gap > best_gap) best_gap = gap, best = p;
  });
  return best;
}

namespace {

// One COBYLA subproblem of propose(): the fitted models over the continuous pattern variables and the wall,
// the counts fixed.
struct Subproblem {
  std::function<SurfacePrediction(const DesignPoint&)> predict;
  DesignPoint at;                       // the counts set
  std::vector<std::size_t> continuous;  // the variables x[0 .. n-1] set; x[n] is the wall
  double sf_target, u_target;
  SurfacePrediction at_x(const std::vector<double>& x) {
    for (std::size_t j = 0; j < continuous.size(); ++j) at[continuous[j]] = x[j];
    return predict(at);
  }
};

// NLopt's COBYLA on the fitted models: least predicted mass over x = (the continuous variables, the wall)
// within [lower, upper] with both predicted limits met, from x; none on a roundoff failure of the subproblem.
std::optional<std::vector<double>> lightest_on_fits(Subproblem& sub, const std::vector<double>& lower,
                                                    const std::vector<double>& upper,
                                                    const std::vector<double>& xtol, std::vector<double> x) {
  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        Subproblem& s = *static_cast<Subproblem*>(data);
        return s.at_x(x).mass_g(x.back());
      },
      &sub);
  opt.add_inequality_constraint(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        Subproblem& s = *static_cast<Subproblem*>(data);
        return std::log(s.sf_target) - std::log(s.at_x(x).safety_factor(x.back()));
      },
      &sub, 1e-6);
  opt.add_inequality_constraint(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        Subproblem& s = *static_cast<Subproblem*>(data);
        return std::log(s.at_x(x).displacement_mm(x.back())) - std::log(s.u_target);
      },
      &sub, 1e-6);
  opt.set_xtol_abs(xtol);
  opt.set_maxeval(400);
  double f = 0;
  try {
    opt.optimize(x, f);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return x;
}

}  // namespace

ResponseSurfaceSearch::TrustRegion ResponseSurfaceSearch::trust_region(const DesignPoint& centre) const {
  TrustRegion region{std::vector<double>(space_.size()), std::vector<double>(space_.size()), {}};
  for (const std::size_t k : continuous_) {
    const auto [lo, hi] = space_.range(k);
    const double span = (hi - lo) * radius_;
    region.lo[k] = std::max(lo, centre[k] - span);
    region.hi[k] = std::max(std::min(hi, centre[k] + span), region.lo[k]);
  }
  for (const std::size_t k : counts_) {
    const auto [lo, hi] = space_.range(k);
    const double span = std::max(radius_ * (hi - lo), 1.0);
    std::vector<double> values;
    for (long m = std::lround(lo); m <= std::lround(hi); ++m)
      if (std::abs(m - centre[k]) <= span + 1e-9) values.push_back(static_cast<double>(m));
    region.count_values.push_back(std::move(values));
  }
  return region;
}

std::optional<DesignPoint> ResponseSurfaceSearch::propose(const std::vector<DesignEvaluation>& answers,
                                                          const DesignPoint& centre) const {
  const auto [t_lo, t_hi] = space_.range(wall_);
  const TrustRegion region = trust_region(centre);
  std::vector<double> lower, upper, xtol, start;
  for (const std::size_t k : continuous_) {
    lower.push_back(region.lo[k]), upper.push_back(region.hi[k]), xtol.push_back(0.1 / space_[k].per_unit);
    start.push_back(std::clamp(centre[k], region.lo[k], region.hi[k]));
  }
  lower.push_back(t_lo), upper.push_back(t_hi), xtol.push_back(0.1 / space_[wall_].per_unit);
  start.push_back(std::clamp(centre[wall_], t_lo, t_hi));
  Subproblem sub{[this](const DesignPoint& p) { return predict(p); }, centre, continuous_, safety_target(),
                 limits_.max_displacement_mm};
  std::optional<DesignPoint> best;
  double best_mass = std::numeric_limits<double>::infinity();
  for_each_combination(region.count_values, [&](const std::vector<double>& counts) {
    for (std::size_t j = 0; j < counts_.size(); ++j) sub.at[counts_[j]] = counts[j];
    const std::optional<std::vector<double>> x = lightest_on_fits(sub, lower, upper, xtol, start);
    if (!x) return;  // (these counts are skipped)
    // The rounded neighbours of the model's answer (each continuous variable's resolution step below and
    // above), each at the thinnest rounded wall the model accepts.
    std::vector<std::vector<double>> neighbours;
    for (std::size_t j = 0; j < continuous_.size(); ++j) {
      const double res = 1.0 / space_[continuous_[j]].per_unit;
      neighbours.push_back({std::floor((*x)[j] / res) * res, std::ceil((*x)[j] / res) * res});
    }
    for_each_combination(neighbours, [&](const std::vector<double>& values) {
      DesignPoint p = sub.at;
      for (std::size_t j = 0; j < continuous_.size(); ++j) {
        const std::size_t k = continuous_[j];
        if (values[j] < region.lo[k] - 1e-9 || values[j] > region.hi[k] + 1e-9) return;
        p[k] = values[j];
      }
      const SurfacePrediction prediction = predict(p);
      const std::optional<double> t = thinnest_wall(prediction);
      if (!t) return;
      p[wall_] = *t;
      const DesignPoint candidate = space_.rounded(p);
      if (std::find(points_.begin(), points_.end(), candidate) != points_.end() ||
          dominated_by_invalid(candidate, answers))
        return;
      const double mass = prediction.mass_g(*t);
      if (mass < best_mass) best_mass = mass, best = candidate;
    });
  });
  return best;
}

std::optional<DesignPoint> ResponseSurfaceSearch::thinner(
    const std::vector<DesignEvaluation>& answers) const {
  std::vector<const DesignEvaluation*> feasible;
  for (const DesignEvaluation& e : answers)
    if (e.feasible) feasible.push_back(&e);
  std::sort(feasible.begin(), feasible.end(), [](auto* a, auto* b) { return a->mass_g < b->mass_g; });
  const double t_res = 1.0 / space_[wall_].per_unit, t_lo = space_.range(wall_)[0];
  std::vector<DesignPoint> patterns;  // the pattern variables of the lightest three (the wall zeroed)
  for (const DesignEvaluation* e : feasible) {
    DesignPoint pattern = e->variables;
    pattern[wall_] = 0;
    if (std::find(patterns.begin(), patterns.end(), pattern) != patterns.end()) continue;
    if (patterns.size() == 3) break;
    patterns.push_back(pattern);
    DesignPoint p = e->variables;
    p[wall_] -= t_res;
    p = space_.rounded(p);
    if (p[wall_] < t_lo - 1e-9 || std::find(points_.begin(), points_.end(), p) != points_.end()) continue;
    return p;
  }
  return std::nullopt;
}

bool ResponseSurfaceSearch::evaluate_initial_design(const DesignPoint& start,
                                                    const std::function<bool()>& more) {
  const DesignEvaluation first = evaluate(start);
  // The start's pattern at the wall where its safety factor would meet the limit if it scaled as t^2 (at
  // least 10 % off the start's, so that the pair measures the exponent), then the corners of the box a
  // quarter in from the ranges at that wall: the lowest, the highest, then the mixed ones (for more than
  // three pattern variables, each alone high instead of every mix).
  double t = start[wall_];
  if (first.valid_geometry && first.min_safety_factor > 0)
    t *= std::sqrt(limits_.min_safety_factor / first.min_safety_factor);
  if (std::abs(std::log(t / start[wall_])) < 0.1) t = start[wall_] * (t < start[wall_] ? 0.9 : 1.1);
  DesignPoint second = start;
  second[wall_] = t;
  if (!more()) return false;
  evaluate(space_.decode(space_.encode(second)));
  const unsigned all = (1u << pattern_.size()) - 1;
  std::vector<unsigned> corners;
  if (!pattern_.empty()) corners = {0u, all};
  if (pattern_.size() <= 3)
    for (unsigned mask = all - 1; mask >= 1 && mask < all; --mask) corners.push_back(mask);
  else
    for (std::size_t j = 0; j < pattern_.size(); ++j) corners.push_back(1u << j);
  for (const unsigned mask : corners) {
    if (!more()) return false;
    std::vector<double> x = space_.encode(start);
    for (std::size_t j = 0; j < pattern_.size(); ++j) x[pattern_[j]] = (mask >> j & 1u) ? 0.75 : 0.25;
    x[wall_] = space_.scaled(wall_, t);
    evaluate(space_.decode(x));
  }
  return true;
}

ResponseSurfaceSearch::Stop ResponseSurfaceSearch::run(const DesignPoint& start,
                                                       const std::function<bool()>& more) {
  if (!started_) {
    started_ = true;
    if (!evaluate_initial_design(start, more)) return Stop::budget;
  }
  const double min_radius = smallest_radius();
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
    // Converged on the model: the walls of the lightest designs are thinned a step at a time (the fit
    // smooths over the search model's scatter of a few per cent, which a single step can find).
    const bool thinning = failures_ >= kFailuresToConverge && radius_ <= min_radius * 1.0001;
    const std::optional<DesignPoint> next = thinning  ? thinner(now)
                                            : fitted_ ? propose(now, c)
                                                      : std::nullopt;
    if (!next && thinning) {
      // Converged: neither the model nor a thinner wall has a lighter design here; the caller verifies it.
      // Called again, the budget left goes to the pattern farthest from every design evaluated, at the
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
