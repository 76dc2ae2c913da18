#include "study/config/layout_optimisation_settings.h"

#include <set>

#include "io/number_format.h"
#include "study/config/piece_configs.h"
#include "study/config/study.h"

namespace posebudget {
namespace {

const std::vector<Metric> kDefaultMetrics = {Metric::kPositionInplane, Metric::kNormality};

void ReadK(const ConfigReader& r, LayoutOptimisationSettings* s) {
  const ConfigNode* k = r.Node("k");
  if (k && k->kind == ConfigNode::Kind::kMap) {
    r.ReadMap("k", [&](const ConfigReader& range) {
      s->k_min = static_cast<int>(range.Integer("from", InRange(3, 8)));
      s->k_max = static_cast<int>(range.Integer("to", InRange(3, 8)));
      if (s->k_max < s->k_min) range.Fail("to", "must be >= from");
    });
  } else {
    s->k_min = s->k_max = static_cast<int>(r.Integer("k", 4, InRange(3, 8)));
  }
}

}  // namespace

namespace {

// The search's budget (layout_optimisation.search) and seed, refused when
// it plans hours of objective evaluations.
void ReadSearchBudget(const ConfigReader& r, LayoutOptimisationSettings* s) {
  s->search.seed = static_cast<std::uint64_t>(r.Integer("seed", 1, IntegerAtLeast(0)));
  const auto search = [&](const ConfigReader& q) {
    s->search.starts = static_cast<int>(q.Integer("starts", 6, InRange(1, 1000)));
    s->search.global_evaluations =
        static_cast<int>(q.Integer("global_evaluations", 20000, InRange(0, 100000000)));
    s->search.local_evaluations =
        static_cast<int>(q.Integer("local_evaluations", 6000, InRange(1, 100000000)));
    s->search.position_tolerance_mm = q.Number("position_tolerance_mm", 1e-3, InRange(1e-6, 10));
  };
  if (!r.ReadOptionalMap("search", search)) {
    const ConfigNode empty = ConfigNode::Map();
    search(ConfigReader(empty, r.KeyPath("search"),
                        r.resolved() ? &r.resolved()->Set("search", ConfigNode::Map()) : nullptr));
  }
  if (!r.Has("candidates")) {
    const std::int64_t planned =
        PlannedEvaluations(s->search) * static_cast<std::int64_t>(s->k_max - s->k_min + 1);
    if (planned > kMaxSearchEvaluations) {
      r.Fail("search", "the search plans " + FormatNumber(static_cast<double>(planned)) +
                           " objective evaluations (starts x (global_evaluations + "
                           "local_evaluations) x the k tried), more than the " +
                           FormatNumber(static_cast<double>(kMaxSearchEvaluations)) +
                           " allowed (hours of search): lower starts or the evaluations");
    }
  }
}

// The discrete search's candidate holes, none within the keep-out of a
// drill hole, and at least k of them.
void ReadCandidates(const ConfigReader& r, const WorkpieceDesign& workpiece,
                    const std::optional<WorkpieceSurface>& surface, LayoutOptimisationSettings* s) {
  if (r.Has("zones")) r.Fail("zones", "give either zones (continuous) or candidates, not both");
  std::set<std::string> ids;
  r.ForEachMap("candidates", [&](const ConfigReader& c, int) {
    LayoutCandidate candidate;
    candidate.id = c.String("id");
    if (!ids.insert(candidate.id).second) c.Fail("id", "duplicate candidate id");
    if (c.Has("uv_mm")) {
      if (!surface) c.Fail("uv_mm", "(u, v) needs the workpiece's surface model");
      const std::vector<double> uv = c.Numbers("uv_mm", 2);
      candidate.position_mm = surface->Point(Vec2(uv[0], uv[1]));
      candidate.normal = surface->Normal(Vec2(uv[0], uv[1]));
    } else {
      candidate.position_mm = ReadPoint(c, "position_mm");
      candidate.normal = ReadDirection(c, "normal");
    }
    const double keep_out = surface ? surface->keep_out.drill_hole_mm : 0.0;
    for (const DrillHole& h : workpiece.drill_holes) {
      if ((h.o_T_h.translation() - candidate.position_mm).norm() < keep_out) {
        c.Fail("", "candidate '" + candidate.id + "' is within " + FormatNumber(keep_out) +
                       " mm (keep_out.drill_hole_mm) of drill hole " + h.id);
      }
    }
    s->candidates.push_back(candidate);
  });
  s->spacing_mm = surface ? surface->keep_out.reference_hole_mm : 0.0;
  if (s->k_max > static_cast<int>(s->candidates.size())) {
    r.Fail("k", "k = " + std::to_string(s->k_max) + " is larger than the " +
                    std::to_string(s->candidates.size()) + " candidates");
  }
}

// The continuous search's zones: the named ones of the workpiece surface,
// or all of them.
void ReadZones(const ConfigReader& r, const std::optional<WorkpieceSurface>& surface,
               LayoutOptimisationSettings* s) {
  if (!surface || surface->zones.empty()) {
    r.Fail("",
           "a continuous search needs the workpiece piece's surface with zones "
           "(surface.zones), or give candidates");
  }
  if (r.Has("zones")) {
    const ConfigNode& list = r.Required("zones");
    if (list.kind != ConfigNode::Kind::kSequence || list.items.empty()) {
      r.Fail("zones", "expected a list of zone names");
    }
    std::string known;
    for (const SurfaceZone& z : surface->zones) known += (known.empty() ? "" : ", ") + z.name;
    for (const ConfigNode& item : list.items) {
      const SurfaceZone* found = nullptr;
      for (const SurfaceZone& z : surface->zones) found = z.name == item.scalar ? &z : found;
      if (!found) {
        throw ConfigError(
            item.mark, r.KeyPath("zones"),
            "no zone '" + item.scalar + "' in the workpiece surface (zones: " + known + ")");
      }
      s->zones.push_back(*found);
    }
    if (r.resolved()) r.resolved()->Set("zones", list);
  } else {
    s->zones = surface->zones;
  }
}

// The user's layouts, verified beside the found ones.
void ReadUserLayouts(const ConfigReader& r, LayoutOptimisationSettings* s) {
  std::set<std::string> names = {"workpiece"};
  if (r.Has("user_layouts")) {
    r.ForEachMap("user_layouts", [&](const ConfigReader& v, int) {
      NamedLayout layout;
      layout.name = v.String("name");
      if (!names.insert(layout.name).second) v.Fail("name", "duplicate layout name");
      try {
        layout.holes = ReadReferenceHoles(v, "reference_holes");
      } catch (const ConfigError& e) {
        throw InputError(std::string(e.what()) + " (layout '" + layout.name + "')");
      }
      s->user_layouts.push_back(layout);
    });
  }
}

}  // namespace

void ReadLayoutOptimisation(const ConfigReader& r, const WorkpieceDesign& workpiece,
                            const std::optional<WorkpieceSurface>& surface,
                            LayoutOptimisationSettings* s) {
  ReadK(r, s);
  if (r.Has("target_mm")) {
    s->target_mm = r.Number("target_mm", GreaterThan(0));
    if (s->k_min == s->k_max) r.Fail("target_mm", "a target needs a range of k: k: {from, to}");
  }
  const std::string objective = r.Choice("objective", {"worst_hole", "mean", "p95"}, "worst_hole");
  s->objective = objective == "worst_hole" ? LayoutObjectiveKind::kWorstHole
                 : objective == "mean"     ? LayoutObjectiveKind::kMeanHole
                                           : LayoutObjectiveKind::kPanelP95;
  s->component = r.Choice("error", {"inplane", "3d"}, "inplane") == "3d"
                     ? FrameErrorComponent::k3d
                     : FrameErrorComponent::kInPlane;
  s->metrics = ReadMetrics(r, "metrics", kDefaultMetrics);
  s->verify = static_cast<int>(r.Integer("verify", 3, InRange(1, 20)));
  ReadBootstrapSettings(r, /*none_allowed=*/false, &s->bootstrap_resamples, &s->confidence);
  ReadSearchBudget(r, s);
  s->discrete = r.Has("candidates");
  if (s->discrete) {
    ReadCandidates(r, workpiece, surface, s);
  } else {
    ReadZones(r, surface, s);
  }
  ReadUserLayouts(r, s);
}

std::int64_t LayoutOptimisationRuns(const Study& study) {
  const LayoutOptimisationSettings& s = study.layout_optimisation;
  const int per_k = s.target_mm || s.k_min == s.k_max ? s.verify : 1;
  const int found = s.target_mm || s.k_min == s.k_max ? per_k : (s.k_max - s.k_min + 1);
  return 1 + static_cast<std::int64_t>(s.user_layouts.size()) + found;
}

}  // namespace posebudget
