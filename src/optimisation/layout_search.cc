#include "optimisation/layout_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "random/random_stream.h"

namespace posebudget {
namespace {

// The min-max polish (epigraph form) constrains only what is near active
// at its start: the drill holes whose RMS is at least this fraction of the
// worst's, and the zone, keep-out, spacing and box constraints within this
// distance of their limit. Whatever ends violated joins, and the polish
// resumes.
constexpr double kPolishHoleFraction = 0.9;
constexpr double kPolishMarginMm = 20.0;

std::string HoleId(int i) { return "R" + std::to_string(i + 1); }

bool Interrupted(const SearchControl& control) {
  return control.interrupt != nullptr && control.interrupt->load(std::memory_order_relaxed);
}

// Thrown by the exchange's evaluation once the interrupt is set.
struct ExchangeStopped {};

// The continuous problem as NLopt sees it: x = [u1, v1, ..., uk, vk].
struct ContinuousProblem {
  const LayoutObjective* objective = nullptr;
  const WorkpieceSurface* surface = nullptr;
  const std::vector<SurfaceZone>* zones = nullptr;
  PointSet drill_holes;
  int k = 0;
  std::int64_t evaluations = 0;
  const SearchControl* control = nullptr;
  int start = 0, starts = 0;
  std::vector<Vec3> positions, normals;

  // One more objective evaluation: reports progress now and then, and stops
  // NLopt (its forced stop, which optimize() reports as FORCED_STOP) once
  // the interrupt is set.
  void Count() {
    ++evaluations;
    if (control->interrupt != nullptr && control->interrupt->load(std::memory_order_relaxed)) {
      throw nlopt::forced_stop();
    }
    if (control->progress && evaluations % kSearchProgressEvery == 0) {
      control->progress(start, starts, evaluations);
    }
  }

  // The epigraph form: every constraint at the last point (the 3k above,
  // then each drill hole's RMS), and which of them the polish sees.
  std::vector<double> all_g;
  std::vector<int> active;
  std::vector<double> penalty_g;
  std::vector<double> mapped;  // the x that positions and normals belong to
  void Map(const double* x) {
    // ISRES asks for the objective and the constraints at the same x, one
    // after the other: map it once.
    if (std::equal(mapped.begin(), mapped.end(), x)) return;
    for (int i = 0; i < k; ++i) {
      surface->PointAndNormal(Vec2(x[2 * i], x[2 * i + 1]), &positions[static_cast<std::size_t>(i)],
                              &normals[static_cast<std::size_t>(i)]);
    }
    mapped.assign(x, x + 2 * k);
  }
  int ConstraintCount() const { return 3 * k; }
  // Zone of hole i, its keep-out from the drill holes, its spacing: <= 0.
  void Constraints(const double* x, double* g) {
    Map(x);
    int c = 0;
    for (int i = 0; i < k; ++i) {
      const Vec2 uv(x[2 * i], x[2 * i + 1]);
      double d = std::numeric_limits<double>::infinity();
      for (const SurfaceZone& z : *zones)
        d = std::min(d, PolygonSignedDistance(z.polygon_uv_mm, uv));
      g[c++] = d;
    }
    for (int i = 0; i < k; ++i) {
      // The nearest by squared distance, one square root (the same value).
      const double nearest = (drill_holes.colwise() - positions[static_cast<std::size_t>(i)])
                                 .colwise()
                                 .squaredNorm()
                                 .minCoeff();
      g[c++] = surface->keep_out.drill_hole_mm - std::sqrt(nearest);
    }
    // Spacing: one constraint per hole, its nearest neighbour (k constraints
    // instead of k(k-1)/2 pairs: COBYLA's work grows with their number).
    for (int i = 0; i < k; ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (int j = 0; j < k; ++j) {
        if (j == i) continue;
        nearest = std::min(nearest, (positions[static_cast<std::size_t>(i)] -
                                     positions[static_cast<std::size_t>(j)])
                                        .squaredNorm());
      }
      g[c++] = surface->keep_out.reference_hole_mm - std::sqrt(nearest);
    }
  }
};

double ObjectiveThunk(unsigned, const double* x, double*, void* data) {
  auto* p = static_cast<ContinuousProblem*>(data);
  p->Map(x);
  p->Count();
  return p->objective->Evaluate(p->positions, p->normals);
}

void ConstraintThunk(unsigned, double* result, unsigned, const double* x, double*, void* data) {
  static_cast<ContinuousProblem*>(data)->Constraints(x, result);
}

// The global stage's objective: CRS2 takes no constraints, so violations
// add to the objective, 1 per mm (an exact penalty: the objective changes by
// ~1e-4 of a mm per mm of hole position, so no violated layout can win).
double PenaltyThunk(unsigned n, const double* x, double* grad, void* data) {
  auto* p = static_cast<ContinuousProblem*>(data);
  const double f = ObjectiveThunk(n, x, grad, data);
  p->penalty_g.resize(static_cast<std::size_t>(p->ConstraintCount()));
  p->Constraints(x, p->penalty_g.data());
  double violation = 0.0;
  for (const double g : p->penalty_g) violation += std::max(0.0, g);
  return f + violation;
}

// The min-max objective in epigraph form, for the local search: minimise t
// over [x, t] subject to RMS_h(x) <= t at every drill hole. The worst hole's
// RMS has kinks where the worst hole changes, which stall a
// derivative-free local method; the epigraph's objective and constraints
// are smooth, and its optimum is the min-max layout.
double EpigraphObjectiveThunk(unsigned n, const double* x, double*, void*) { return x[n - 1]; }

// Every constraint at x into p->all_g (one objective evaluation).
void AllConstraints(ContinuousProblem* p, const double* x) {
  p->Constraints(x, p->all_g.data());
  p->Count();
  double* rms = p->all_g.data() + p->ConstraintCount();
  if (!p->objective->HoleRms(p->positions, p->normals, rms)) {
    std::fill(rms, rms + p->objective->hole_count(), kDegenerateLayoutObjective);
  }
}

void EpigraphConstraintThunk(unsigned, double* result, unsigned n, const double* x, double*,
                             void* data) {
  auto* p = static_cast<ContinuousProblem*>(data);
  AllConstraints(p, x);
  const int geometric = p->ConstraintCount();
  for (std::size_t j = 0; j < p->active.size(); ++j) {
    const int c = p->active[j];
    result[j] = p->all_g[static_cast<std::size_t>(c)] - (c < geometric ? 0.0 : x[n - 1]);
  }
}

// Runs `opt` from x, mapping NLopt's exceptions to a status.
nlopt::result Optimise(nlopt::opt& opt, std::vector<double>& x, double* value, std::string* error) {
  try {
    return opt.optimize(x, *value);
  } catch (const nlopt::roundoff_limited&) {
    return nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    return nlopt::FORCED_STOP;
  } catch (const std::invalid_argument& e) {
    throw std::logic_error(std::string("NLopt rejected the layout problem: ") + e.what());
  } catch (const std::bad_alloc&) {
    return nlopt::OUT_OF_MEMORY;
  } catch (const std::runtime_error& e) {
    *error = e.what();
    return nlopt::FAILURE;
  }
}

void SortAndDeduplicate(std::vector<FoundLayout>* layouts) {
  std::stable_sort(layouts->begin(), layouts->end(),
                   [](const FoundLayout& a, const FoundLayout& b) {
                     if (a.feasible != b.feasible) return a.feasible;
                     if (a.objective_mm != b.objective_mm) return a.objective_mm < b.objective_mm;
                     return a.start < b.start;
                   });
  std::vector<FoundLayout> distinct;
  for (FoundLayout& l : *layouts) {
    bool seen = false;
    for (const FoundLayout& d : distinct) seen = seen || SameLayout(d.holes, l.holes, 1.0);
    if (!seen) distinct.push_back(std::move(l));
  }
  *layouts = std::move(distinct);
}

}  // namespace

std::string NloptStatusText(int result, bool* converged) {
  *converged = false;
  switch (result) {
    case nlopt::SUCCESS:
      *converged = true;
      return "converged";
    case nlopt::STOPVAL_REACHED:
      *converged = true;
      return "converged (objective target reached)";
    case nlopt::FTOL_REACHED:
      *converged = true;
      return "converged (objective tolerance)";
    case nlopt::XTOL_REACHED:
      *converged = true;
      return "converged (position tolerance)";
    case nlopt::MAXEVAL_REACHED:
      return "not converged: evaluation limit reached";
    case nlopt::MAXTIME_REACHED:
      return "not converged: time limit reached";
    case nlopt::ROUNDOFF_LIMITED:
      return "not converged: stopped by round-off (result usable)";
    case nlopt::FORCED_STOP:
      return "not converged: stopped";
    case nlopt::OUT_OF_MEMORY:
      return "failed: out of memory";
    case nlopt::FAILURE:
      return "failed: NLopt failure";
    default:
      return "failed: NLopt status " + std::to_string(result);
  }
}

std::int64_t PlannedEvaluations(const SearchBudget& budget) {
  return static_cast<std::int64_t>(budget.starts) *
         (static_cast<std::int64_t>(budget.global_evaluations) + budget.local_evaluations);
}

bool SameLayout(const std::vector<ReferenceHole>& a, const std::vector<ReferenceHole>& b,
                double tolerance_mm) {
  if (a.size() != b.size()) return false;
  for (const ReferenceHole& h : a) {
    bool near = false;
    for (const ReferenceHole& g : b) {
      near = near || (h.position_mm - g.position_mm).norm() <= tolerance_mm;
    }
    if (!near) return false;
  }
  return true;
}

SearchOutcome SearchContinuousLayouts(const LayoutObjective& objective,
                                      const WorkpieceSurface& surface,
                                      const std::vector<SurfaceZone>& zones, int k,
                                      const SearchBudget& budget, const SearchControl& control) {
  if (zones.empty() || k < 3)
    throw std::invalid_argument("SearchContinuousLayouts: no zone or k < 3");
  const auto start_time = std::chrono::steady_clock::now();
  ContinuousProblem problem;
  problem.objective = &objective;
  problem.surface = &surface;
  problem.zones = &zones;
  problem.control = &control;
  problem.starts = budget.starts;
  problem.drill_holes = objective.drill_positions();
  problem.k = k;
  problem.positions.resize(static_cast<std::size_t>(k));
  problem.normals.resize(static_cast<std::size_t>(k));
  problem.all_g.resize(
      static_cast<std::size_t>(problem.ConstraintCount() + objective.hole_count()));
  problem.mapped.assign(static_cast<std::size_t>(2 * k), std::numeric_limits<double>::quiet_NaN());

  // Bounds: the box around every allowed zone.
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const SurfaceZone& z : zones) {
    for (const Vec2& p : z.polygon_uv_mm) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const unsigned n = static_cast<unsigned>(2 * k);
  std::vector<double> lower(n), upper(n);
  for (int i = 0; i < k; ++i) {
    lower[2 * i] = lo.x();
    lower[2 * i + 1] = lo.y();
    upper[2 * i] = hi.x();
    upper[2 * i + 1] = hi.y();
  }
  const std::vector<double> tolerances(static_cast<std::size_t>(problem.ConstraintCount()), 1e-6);
  std::vector<double> g(tolerances.size());

  SearchOutcome outcome;
  for (int s = 0; s < budget.starts && !Interrupted(control); ++s) {
    problem.start = s;
    if (control.progress) control.progress(s, budget.starts, problem.evaluations);
    // A start inside the zones: each hole uniform in the box, redrawn until
    // it falls in a zone (the local search sees to the keep-outs).
    RandomStream stream(budget.seed, kLayoutSearchStreamId, static_cast<std::uint64_t>(k),
                        static_cast<std::uint64_t>(s));
    std::vector<double> x(n);
    for (int i = 0; i < k; ++i) {
      for (int attempt = 0; attempt < 100000; ++attempt) {
        const Vec2 uv(stream.Uniform(lo.x(), hi.x()), stream.Uniform(lo.y(), hi.y()));
        x[2 * i] = uv.x();
        x[2 * i + 1] = uv.y();
        bool inside = false;
        for (const SurfaceZone& z : zones) inside = inside || PolygonContains(z.polygon_uv_mm, uv);
        if (inside) break;
      }
    }
    double value = 0.0;
    std::string error;
    nlopt::srand(static_cast<unsigned long>(budget.seed * 1000003ULL + static_cast<unsigned>(s) +
                                            1000ULL * static_cast<unsigned>(k)));
    if (budget.global_evaluations > 0) {
      nlopt::opt global(nlopt::GN_CRS2_LM, n);
      global.set_lower_bounds(lower);
      global.set_upper_bounds(upper);
      global.set_min_objective(PenaltyThunk, &problem);
      global.set_maxeval(budget.global_evaluations);
      const nlopt::result r = Optimise(global, x, &value, &error);
      if (r < 0 && r != nlopt::ROUNDOFF_LIMITED && r != nlopt::FORCED_STOP) {
        bool converged;
        throw std::runtime_error("layout search (global, CRS2): " + NloptStatusText(r, &converged) +
                                 (error.empty() ? "" : ": " + error));
      }
    }
    // Local refinement: COBYLA on the objective as it is, then, for the
    // min-max objective, a polish in epigraph form (see above), which is
    // where the kinks would stall the plain form; it costs more per step
    // (a constraint per drill hole), so it gets a quarter of the budget.
    const bool epigraph = objective.kind() == LayoutObjectiveKind::kWorstHole;
    const int plain_budget =
        std::max(1, epigraph ? budget.local_evaluations * 3 / 4 : budget.local_evaluations);
    nlopt::opt local(nlopt::LN_COBYLA, n);
    local.set_lower_bounds(lower);
    local.set_upper_bounds(upper);
    local.set_min_objective(ObjectiveThunk, &problem);
    local.add_inequality_mconstraint(ConstraintThunk, &problem, tolerances);
    local.set_xtol_abs(budget.position_tolerance_mm);
    local.set_maxeval(plain_budget);
    nlopt::result r = Optimise(local, x, &value, &error);
    if (epigraph && r > 0) {
      // [x, t], t starting at the objective of x. COBYLA's work per step
      // grows with the number of constraints (bounds included), so the
      // polish sees only those near active (kPolishHoleFraction,
      // kPolishMarginMm); a constraint left out that ends violated joins
      // and the polish resumes from there, so the result meets them all.
      const int geometric = problem.ConstraintCount();
      const int all = geometric + objective.hole_count();
      std::vector<double> xt = x;
      AllConstraints(&problem, x.data());
      xt.push_back(*std::max_element(problem.all_g.begin() + geometric, problem.all_g.end()));
      std::vector<bool> in(static_cast<std::size_t>(all), false);
      for (int c = 0; c < all; ++c) {
        const double v = problem.all_g[static_cast<std::size_t>(c)];
        in[static_cast<std::size_t>(c)] =
            c < geometric ? v > -kPolishMarginMm : v >= kPolishHoleFraction * xt.back();
      }
      // Bounds: only those near x (the t column has none: t >= RMS >= 0).
      constexpr double kInf = std::numeric_limits<double>::infinity();
      std::vector<double> lower_t(n + 1, -kInf), upper_t(n + 1, kInf);
      for (unsigned i = 0; i < n; ++i) {
        if (x[i] - lower[i] < kPolishMarginMm) lower_t[i] = lower[i];
        if (upper[i] - x[i] < kPolishMarginMm) upper_t[i] = upper[i];
      }
      std::vector<double> xtol(n, budget.position_tolerance_mm);
      xtol.push_back(1e-9);
      // Small first steps: the plain search has brought x close.
      std::vector<double> step(n, 2.0);
      step.push_back(0.01 * xt.back());
      int remaining = std::max(1, budget.local_evaluations - plain_budget);
      while (true) {
        problem.active.clear();
        std::vector<double> tolerances_t;
        for (int c = 0; c < all; ++c) {
          if (!in[static_cast<std::size_t>(c)]) continue;
          problem.active.push_back(c);
          tolerances_t.push_back(c < geometric ? tolerances[static_cast<std::size_t>(c)] : 1e-9);
        }
        nlopt::opt polish(nlopt::LN_COBYLA, n + 1);
        polish.set_lower_bounds(lower_t);
        polish.set_upper_bounds(upper_t);
        polish.set_min_objective(EpigraphObjectiveThunk, &problem);
        polish.add_inequality_mconstraint(EpigraphConstraintThunk, &problem, tolerances_t);
        polish.set_xtol_abs(xtol);
        polish.set_initial_step(step);
        polish.set_maxeval(remaining);
        r = Optimise(polish, xt, &value, &error);
        remaining -= polish.get_numevals();
        if (r < 0 || remaining <= 0) break;
        // What was left out and is now violated joins.
        AllConstraints(&problem, xt.data());
        bool joined = false;
        for (int c = 0; c < all; ++c) {
          const double v = problem.all_g[static_cast<std::size_t>(c)];
          if (!in[static_cast<std::size_t>(c)] &&
              (c < geometric ? v > tolerances[static_cast<std::size_t>(c)]
                             : v > xt.back() + 1e-9)) {
            in[static_cast<std::size_t>(c)] = joined = true;
          }
        }
        for (unsigned i = 0; i < n; ++i) {
          if (xt[i] < lower[i] && lower_t[i] == -kInf) lower_t[i] = lower[i], joined = true;
          if (xt[i] > upper[i] && upper_t[i] == kInf) upper_t[i] = upper[i], joined = true;
        }
        if (!joined) break;
        for (unsigned i = 0; i < n; ++i) xt[i] = std::clamp(xt[i], lower[i], upper[i]);
      }
      x.assign(xt.begin(), xt.begin() + n);
      for (unsigned i = 0; i < n; ++i) x[i] = std::clamp(x[i], lower[i], upper[i]);
    }

    FoundLayout found;
    found.k = k;
    found.start = s;
    found.status = NloptStatusText(r, &found.converged);
    if (!error.empty()) found.status += ": " + error;
    problem.Constraints(x.data(), g.data());
    found.max_violation_mm = std::max(0.0, *std::max_element(g.begin(), g.end()));
    found.feasible = found.max_violation_mm <= kLayoutFeasibilityToleranceMm;
    problem.Map(x.data());
    found.objective_mm = objective.Evaluate(problem.positions, problem.normals);
    ++problem.evaluations;
    found.feasible = found.feasible && found.objective_mm < kDegenerateLayoutObjective;
    for (int i = 0; i < k; ++i) {
      const Vec2 uv(x[2 * i], x[2 * i + 1]);
      found.holes.push_back(ReferenceHole{HoleId(i), surface.Point(uv), surface.Normal(uv), std::nullopt});
      found.uv_mm.push_back(uv);
      std::string zone;
      double best = std::numeric_limits<double>::infinity();
      for (const SurfaceZone& z : zones) {
        const double d = PolygonSignedDistance(z.polygon_uv_mm, uv);
        if (d < best) {
          best = d;
          zone = z.name;
        }
      }
      found.zones.push_back(zone);
    }
    outcome.layouts.push_back(std::move(found));
  }
  SortAndDeduplicate(&outcome.layouts);
  outcome.interrupted = Interrupted(control);
  outcome.evaluations = problem.evaluations;
  outcome.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return outcome;
}

SearchOutcome ExchangeSearch(const LayoutObjective& objective,
                             const std::vector<LayoutCandidate>& candidates, int k,
                             double spacing_mm, const SearchBudget& budget,
                             const SearchControl& control) {
  const int n = static_cast<int>(candidates.size());
  if (k < 3 || k > n) throw std::invalid_argument("ExchangeSearch: need 3 <= k <= candidates");
  const auto start_time = std::chrono::steady_clock::now();
  std::vector<Mat3> covariance;
  for (const LayoutCandidate& c : candidates) {
    covariance.push_back(objective.model().DesignCovariance(c.position_mm, c.normal));
  }
  auto clear = [&](int a, int b) {
    return (candidates[static_cast<std::size_t>(a)].position_mm -
            candidates[static_cast<std::size_t>(b)].position_mm)
               .norm() >= spacing_mm;
  };
  std::vector<Vec3> positions(static_cast<std::size_t>(k));
  std::vector<Mat3> covariances(static_cast<std::size_t>(k));
  std::int64_t evaluations = 0;
  int current_start = 0;
  auto evaluate = [&](const std::vector<int>& chosen) {
    for (int i = 0; i < k; ++i) {
      positions[static_cast<std::size_t>(i)] =
          candidates[static_cast<std::size_t>(chosen[static_cast<std::size_t>(i)])].position_mm;
      covariances[static_cast<std::size_t>(i)] =
          covariance[static_cast<std::size_t>(chosen[static_cast<std::size_t>(i)])];
    }
    if (Interrupted(control)) throw ExchangeStopped{};
    ++evaluations;
    if (control.progress && evaluations % kSearchProgressEvery == 0) {
      control.progress(current_start, budget.starts, evaluations);
    }
    return objective.EvaluateWithCovariances(positions, covariances);
  };

  SearchOutcome outcome;
  constexpr int kMaxPasses = 1000;
  try {
  for (int s = 0; s < budget.starts; ++s) {
    current_start = s;
    if (control.progress) control.progress(s, budget.starts, evaluations);
    RandomStream stream(budget.seed, kLayoutSearchStreamId, static_cast<std::uint64_t>(k),
                        static_cast<std::uint64_t>(s));
    // A random k-subset that keeps the spacing: a shuffled order, taken
    // greedily.
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
    for (int i = n - 1; i > 0; --i) {
      const int j = static_cast<int>(stream.NextBits() % static_cast<std::uint64_t>(i + 1));
      std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
    }
    std::vector<int> chosen;
    std::vector<bool> in(static_cast<std::size_t>(n), false);
    for (const int c : order) {
      if (static_cast<int>(chosen.size()) == k) break;
      bool ok = true;
      for (const int d : chosen) ok = ok && clear(c, d);
      if (ok) {
        chosen.push_back(c);
        in[static_cast<std::size_t>(c)] = true;
      }
    }
    if (static_cast<int>(chosen.size()) < k) continue;  // no spaced subset from this order
    double current = evaluate(chosen);
    int pass = 0;
    for (; pass < kMaxPasses; ++pass) {
      double best = current;
      int best_i = -1, best_j = -1;
      for (int i = 0; i < k; ++i) {
        const int out = chosen[static_cast<std::size_t>(i)];
        for (int j = 0; j < n; ++j) {
          if (in[static_cast<std::size_t>(j)]) continue;
          bool ok = true;
          for (int m = 0; m < k && ok; ++m)
            ok = m == i || clear(j, chosen[static_cast<std::size_t>(m)]);
          if (!ok) continue;
          chosen[static_cast<std::size_t>(i)] = j;
          const double value = evaluate(chosen);
          chosen[static_cast<std::size_t>(i)] = out;
          // Strict improvement beyond rounding, so the exchange terminates.
          if (value < best - 1e-12 * std::abs(best)) {
            best = value;
            best_i = i;
            best_j = j;
          }
        }
      }
      if (best_i < 0) break;
      in[static_cast<std::size_t>(chosen[static_cast<std::size_t>(best_i)])] = false;
      in[static_cast<std::size_t>(best_j)] = true;
      chosen[static_cast<std::size_t>(best_i)] = best_j;
      current = best;
    }
    FoundLayout found;
    found.k = k;
    found.start = s;
    found.converged = pass < kMaxPasses;
    found.status = found.converged ? "converged (no improving exchange)"
                                   : "not converged: exchange pass limit reached";
    std::sort(chosen.begin(), chosen.end());
    for (const int c : chosen) {
      const LayoutCandidate& cand = candidates[static_cast<std::size_t>(c)];
      found.holes.push_back(ReferenceHole{cand.id, cand.position_mm, cand.normal, std::nullopt});
    }
    found.objective_mm = current;
    found.feasible = current < kDegenerateLayoutObjective;
    outcome.layouts.push_back(std::move(found));
  }
  } catch (const ExchangeStopped&) {
    outcome.interrupted = true;  // the layouts so far are incomplete
  }
  SortAndDeduplicate(&outcome.layouts);
  outcome.evaluations = evaluations;
  outcome.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return outcome;
}

}  // namespace posebudget
