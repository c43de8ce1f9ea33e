// Placement that passes verification (check/include/papercraft/check/physics.hpp).
#include "papercraft/check/physics.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <set>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/common/progress.hpp"

namespace papercraft::check {
namespace {

using fab::Candidate;
using fab::SupportProblem;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Model m's contacts as the greedy search keeps them: its ground pieces, then its chosen supports.
std::vector<int> contacts(const fab::SupportResult& r, int m) {
  std::vector<int> out;
  for (const Candidate& c : r.candidates) {
    if (c.model == m && c.kind == Candidate::Kind::Ground) out.push_back(c.id);
  }
  const std::vector<int>& chosen = r.models[static_cast<std::size_t>(m)].chosen;
  out.insert(out.end(), chosen.begin(), chosen.end());
  return out;
}

// Eq. 4 gives the sag of a cantilever of length l as d ∝ l⁴, with d = d_m at l = l_m; so a sample
// the shell model sags by s stands where Eq. 6's distance term is (s / d_m)^(1/4) − 1 (at most 1,
// Eq. 6's far branch). This is "the FEM sag in place of D where it is known".
double fem_term(double sag_m, double d_m_m) {
  if (!(sag_m > 0.0)) return -1.0;
  return std::min(1.0, std::pow(sag_m / d_m_m, 0.25) - 1.0);
}

// What the loop knows of one failing model while it picks supports.
struct Target {
  int model = -1;
  std::vector<Eigen::Vector3d> points;  // its §5.3 samples
  std::vector<double> reach_m;          // each one's l_m(v)
  std::vector<double> term;             // each one's Eq. 6 term, from the shell sag where known
  std::vector<char> failing;            // the shell model sags it more than d_m
};

Target sag_target(const SupportProblem& problem, const Verification& v, int m) {
  Target t;
  t.model = m;
  t.points = problem.sample_points(m);
  t.reach_m = problem.sample_reach_m(m);
  // Where the shell model gives no sag (a sample off its parts), Eq. 6 as the search has it.
  t.term.assign(t.points.size(), 1.0);
  const std::vector<double> baseline = problem.sample_baseline(m);
  for (std::size_t k = 0; k < t.term.size(); ++k) t.term[k] = baseline[k];
  t.failing.assign(t.points.size(), 0);
  const bool nonlinear = v.models[static_cast<std::size_t>(m)].sag_nonlinear;
  for (const DeformationRow& r : v.rows) {
    if (r.model != m || r.sample < 0 || static_cast<std::size_t>(r.sample) >= t.points.size())
      continue;
    const double sag = nonlinear && std::isfinite(r.shell_sag_nonlinear_m) ? r.shell_sag_nonlinear_m
                                                                           : r.shell_sag_m;
    t.term[static_cast<std::size_t>(r.sample)] = fem_term(sag, v.d_m_m);
    t.failing[static_cast<std::size_t>(r.sample)] = sag > v.d_m_m;
  }
  return t;
}

// Eq. 5 over the target's terms with candidate c's reach (Eq. 6) taken in; `fixes`: it brings
// a failing sample within l_m.
double deformation_with(const Target& t, const Candidate& c, bool* fixes) {
  double sum = 0.0;
  *fixes = false;
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const double d = fab::deformation_term((c.top - t.points[k]).norm(), t.reach_m[k]);
    if (t.failing[k] && d <= 0.0 && t.term[k] > d) *fixes = true;
    sum += std::min(t.term[k], d);
  }
  return t.points.empty() ? 0.0 : sum / static_cast<double>(t.points.size());
}

// The candidates of model m still free: not a ground piece, not chosen, clashing with no support
// placed (§6.1) or picked this round.
std::vector<int> free_candidates(const SupportProblem& problem, const fab::SupportResult& r,
                                 const std::vector<int>& taken, int m) {
  std::vector<int> out;
  for (const Candidate& c : r.candidates) {
    if (c.model != m || c.kind == Candidate::Kind::Ground) continue;
    const bool clash = std::any_of(taken.begin(), taken.end(),
                                   [&](int id) { return id == c.id || problem.clashes(id, c.id); });
    if (!clash) out.push_back(c.id);
  }
  return out;
}

std::vector<int> every_support(const fab::SupportResult& r,
                               const std::vector<std::vector<int>>& extra) {
  std::vector<int> out;
  for (const fab::ModelSupports& s : r.models)
    out.insert(out.end(), s.chosen.begin(), s.chosen.end());
  for (const std::vector<int>& e : extra) out.insert(out.end(), e.begin(), e.end());
  return out;
}

// The pick of one round for model m: candidates that help (`helps`), the one with the lowest
// Z = kI·I + kD·D (Eq. 9, D from the target's terms), taken in turn while `more` holds.
struct Pick {
  std::vector<int> ids;
  std::vector<double> delta_z;
};

Pick pick_supports(const SupportProblem& problem, const fab::SupportResult& r,
                   const fab::SupportOptions& o, Target& t,
                   const std::vector<std::vector<int>>& extra, int limit, Verdict verdict,
                   const Eigen::Vector3d& near, double near_m) {
  Pick pick;
  const int m = t.model;
  std::vector<int> mine = r.models[static_cast<std::size_t>(m)].chosen;
  double z_now = o.k_deformation * [&] {
    double sum = 0.0;
    for (double x : t.term) sum += x;
    return t.points.empty() ? 0.0 : sum / static_cast<double>(t.points.size());
  }() + o.k_visibility * problem.visibility(m, mine);
  for (int round = 0; round < limit; ++round) {
    std::vector<int> taken = every_support(r, extra);
    taken.insert(taken.end(), pick.ids.begin(), pick.ids.end());
    const std::vector<int> pool = free_candidates(problem, r, taken, m);
    std::vector<int> helping;
    std::vector<double> dz;
    std::vector<int> base = contacts(r, m);
    base.insert(base.end(), pick.ids.begin(), pick.ids.end());
    const double margin_now = problem.margin_m(m, base);
    for (int id : pool) {
      const Candidate& c = r.candidates[static_cast<std::size_t>(id)];
      bool fixes = false;
      const double d = deformation_with(t, c, &fixes);
      bool helps = false;
      if (verdict == Verdict::Sags) helps = fixes;
      if (verdict == Verdict::SupportBuckles)
        helps = c.kind != Candidate::Kind::Curvature && (c.top - near).norm() <= near_m;
      if (verdict == Verdict::Unstable) {
        std::vector<int> with = base;
        with.push_back(id);
        helps =
            c.kind != Candidate::Kind::Curvature && problem.margin_m(m, with) > margin_now + 1e-9;
      }
      if (!helps) continue;
      helping.push_back(id);
      dz.push_back(d);
    }
    if (helping.empty()) break;
    std::vector<int> with_mine = mine;
    with_mine.insert(with_mine.end(), pick.ids.begin(), pick.ids.end());
    const std::vector<double> vis = problem.visibility_with_each(m, with_mine, helping);
    std::size_t best = 0;
    for (std::size_t k = 0; k < helping.size(); ++k) {
      const double z = o.k_visibility * vis[k] + o.k_deformation * dz[k];
      dz[k] = z;
      if (z < dz[best]) best = k;  // ties: the lower candidate id (the pool's order)
    }
    const int id = helping[best];
    pick.ids.push_back(id);
    pick.delta_z.push_back(z_now - dz[best]);
    z_now = dz[best];
    const Candidate& c = r.candidates[static_cast<std::size_t>(id)];
    for (std::size_t k = 0; k < t.points.size(); ++k) {
      const double d = fab::deformation_term((c.top - t.points[k]).norm(), t.reach_m[k]);
      if (d <= 0.0) t.failing[k] = 0;  // within l_m of the new support: Eq. 4 holds it to d_m
      t.term[k] = std::min(t.term[k], d);
    }
    if (verdict != Verdict::Sags) break;  // one support, then the shell model says what it did
    if (std::none_of(t.failing.begin(), t.failing.end(), [](char f) { return f != 0; })) break;
  }
  return pick;
}

}  // namespace

namespace {

// `base` with `extra[m]` appended to model m's supports: their terms, loads and steps (the
// step's ΔZ is Eq. 11's with the shell-sag D), and the supports as components again.
fab::PlacedSupports extend_placement(const fab::LoadedScene& loaded, const SupportProblem& problem,
                                     const fab::PlacedSupports& base,
                                     const std::vector<Pick>& extra) {
  fab::PlacedSupports placed = base;
  fab::SupportResult& r = placed.result;
  for (std::size_t m = 0; m < extra.size(); ++m) {
    if (extra[m].ids.empty()) continue;
    const int model = static_cast<int>(m);
    fab::ModelSupports& s = r.models[m];
    int step = 0;
    for (const fab::SupportStep& st : r.steps)
      step = st.model == model ? std::max(step, st.step) : step;
    for (std::size_t k = 0; k < extra[m].ids.size(); ++k) {
      s.chosen.push_back(extra[m].ids[k]);
      const std::vector<int> with = contacts(r, model);
      fab::SupportStep log;
      log.model = model;
      log.step = ++step;
      log.candidate = extra[m].ids[k];
      log.delta_z = extra[m].delta_z[k];
      log.visibility = problem.visibility(model, s.chosen);
      log.deformation = problem.deformation(model, with);
      log.stability_m = problem.stability_m(model, with);
      log.margin_m = problem.margin_m(model, with);
      r.steps.push_back(log);
      s.visibility = log.visibility;
      s.deformation = log.deformation;
      s.stability_m = log.stability_m;
      s.margin_m = log.margin_m;
    }
    for (const auto& [id, load] : problem.support_loads(model, contacts(r, model))) {
      r.support_load_n[static_cast<std::size_t>(id)] = load;
      r.support_critical_n[static_cast<std::size_t>(id)] = problem.critical_load_n(id);
    }
  }
  placed.supported = loaded.scene;
  placed.added =
      fab::add_supports_to_scene(placed.supported, loaded.fab, r, loaded.paper.thickness_m.value);
  return placed;
}

// The candidate of the weakest buckling support of model m (-1 for a tab or none).
int buckling_candidate(const Verification& v, const ModelCheck& mc) {
  if (mc.weakest_support < 0) return -1;
  return v.result.supports[static_cast<std::size_t>(mc.weakest_support)].candidate;
}

bool fixable(Verdict verdict) {
  return verdict == Verdict::Sags || verdict == Verdict::SupportBuckles ||
         verdict == Verdict::Unstable;
}

// One round's picks for every failing model still open; a model with none gets its reason.
std::vector<Pick> pick_round(const SupportProblem& problem, const fab::PlacedSupports& placed,
                             const Verification& v, const PhysicsOptions& physics,
                             std::vector<PhysicsModel>& models) {
  const fab::SupportResult& r = placed.result;
  std::vector<Pick> picks(r.models.size());
  std::vector<std::vector<int>> taken(r.models.size());
  for (std::size_t m = 0; m < v.models.size(); ++m) {
    const ModelCheck& mc = v.models[m];
    PhysicsModel& pm = models[m];
    if (mc.verdict == Verdict::Verified || !pm.stop.empty()) continue;
    if (!fixable(mc.verdict)) {
      pm.stop = "a mechanism: a support from the pool holds no joint (" + mc.reason + ")";
      continue;
    }
    Target t = sag_target(problem, v, static_cast<int>(m));
    Eigen::Vector3d near = Eigen::Vector3d::Zero();
    double near_m = 0.0;
    if (mc.verdict == Verdict::SupportBuckles) {
      const int id = buckling_candidate(v, mc);
      if (id >= 0) {
        const Candidate& c = r.candidates[static_cast<std::size_t>(id)];
        near = c.top;
        // Eq. 6's reach: a support within 2 l_m of the buckling one shares its load.
        near_m = 2.0 * problem.max_unsupported_length_m(0.0);
      }
    }
    picks[m] = pick_supports(problem, r, placed.options, t, taken, physics.max_added_per_round,
                             mc.verdict, near, near_m);
    taken[m] = picks[m].ids;
    if (picks[m].ids.empty()) {
      pm.stop = "no candidate of the pool near the failing region helps (" + to_string(mc.verdict) +
                ": " + mc.reason + ")";
    }
    pm.added.insert(pm.added.end(), picks[m].ids.begin(), picks[m].ids.end());
  }
  return picks;
}

// Whether a model given supports this round fails less by the shell model's figures.
bool any_improved(const Verification& before, const Verification& after,
                  const std::vector<Pick>& picks) {
  for (std::size_t m = 0; m < picks.size(); ++m) {
    if (picks[m].ids.empty()) continue;
    const ModelCheck& a = before.models[m];
    const ModelCheck& b = after.models[m];
    // The figure of the failure the supports were added for (decide() in verify.cpp).
    const bool better =
        b.verdict != a.verdict ||
        (a.verdict == Verdict::Sags &&
         (b.samples_over_d_m < a.samples_over_d_m || b.largest_sag_m < 0.99 * a.largest_sag_m)) ||
        (a.verdict == Verdict::Unstable &&
         b.support_polygon_margin_m > a.support_polygon_margin_m + 1e-6) ||
        (a.verdict == Verdict::SupportBuckles &&
         b.lowest_buckling_factor > 1.01 * a.lowest_buckling_factor);
    if (better) return true;
  }
  return false;
}

// A round whose supports did not help: each model that had some keeps the reason.
void drop_round(const Verification& before, const std::vector<Pick>& picks,
                std::vector<PhysicsModel>& models) {
  for (std::size_t m = 0; m < picks.size(); ++m) {
    if (picks[m].ids.empty()) continue;
    PhysicsModel& pm = models[m];
    pm.added.resize(pm.added.size() - picks[m].ids.size());
    pm.stop = "the " + std::to_string(picks[m].ids.size()) +
              " support(s) the pool offers near the failing region change none of the shell "
              "model's figures, so "
              "none is kept (" +
              to_string(before.models[m].verdict) + ": " + before.models[m].reason + ")";
  }
}

PhysicsRound round_of(const Verification& v, int added) {
  PhysicsRound round;
  round.added = added;
  round.samples_over_d_m = v.samples_over_d_m;
  round.seconds = v.seconds;
  for (const ModelCheck& mc : v.models) round.failing_models += mc.verdict != Verdict::Verified;
  return round;
}

// The figures of the paper's placement (`first`) and the final one, per model.
void fill_figures(const SupportProblem& problem, const PhysicsPlacement& p,
                  const Verification& first, std::vector<PhysicsModel>& models) {
  for (std::size_t m = 0; m < models.size(); ++m) {
    PhysicsModel& pm = models[m];
    const int model = static_cast<int>(m);
    const std::vector<int>& paper = p.paper.result.models[m].chosen;
    const std::vector<int>& now = p.placed.result.models[m].chosen;
    pm.name = p.check.models[m].name;
    pm.paper_verdict = first.models[m].verdict;
    pm.verdict = p.check.models[m].verdict;
    pm.reason = p.check.models[m].reason;
    if (pm.verdict == Verdict::Verified) pm.stop.clear();
    pm.paper_supports = static_cast<int>(paper.size());
    pm.supports = static_cast<int>(now.size());
    pm.paper_view_visibility = problem.visibility_per_view(model, paper);
    pm.view_visibility = problem.visibility_per_view(model, now);
    pm.paper_visibility = problem.visibility(model, paper);
    pm.visibility = problem.visibility(model, now);
    pm.paper_largest_sag_m = first.models[m].largest_sag_m;
    pm.largest_sag_m = p.check.models[m].largest_sag_m;
    pm.paper_samples_over_d_m = first.models[m].samples_over_d_m;
    pm.samples_over_d_m = p.check.models[m].samples_over_d_m;
  }
}

}  // namespace

void PhysicsOptions::validate() const {
  verify.validate();
  if (max_rounds < 0 || max_rounds > 100) {
    throw InputError("physics max_rounds " + std::to_string(max_rounds), "must be 0..100");
  }
  if (max_added_per_round < 1 || max_added_per_round > 1000) {
    throw InputError("physics max_added_per_round " + std::to_string(max_added_per_round),
                     "must be 1..1000");
  }
}

bool PhysicsPlacement::all_verified() const { return check.all_verified(); }

int PhysicsPlacement::added() const {
  int n = 0;
  for (const PhysicsModel& m : models) n += static_cast<int>(m.added.size());
  return n;
}

void require_shell_moduli(const fab::LoadedScene& loaded) {
  const sim::PaperType& p = loaded.paper;
  if (!(p.young_modulus_bending_pa.value > 0.0)) {
    throw InputError("paper type '" + p.name + "'",
                     "has no Young's modulus: --physics shell needs it for the shell model");
  }
  if (!p.poisson_ratio_md_cd && !p.poisson_ratio_cd_md) {
    throw InputError(
        "paper type '" + p.name + "'",
        "has no Poisson ratio (poisson_ratio md_cd or cd_md): --physics shell needs the shell "
        "model's moduli E and nu from the paper type (docs/fem.md), not a default");
  }
}

PhysicsPlacement place_verified_supports(const fab::LoadedScene& loaded,
                                         const fab::SupportOptions& options,
                                         const PhysicsOptions& physics) {
  physics.validate();
  require_shell_moduli(loaded);
  const auto start = std::chrono::steady_clock::now();
  PhysicsPlacement p;
  const std::unique_ptr<SupportProblem> problem = fab::make_support_problem(loaded, options);
  p.paper = fab::place_supports(loaded, *problem, options);
  p.placed = p.paper;
  p.check = verify_placement(loaded, *problem, p.placed, physics.verify);
  const Verification first = p.check;
  p.rounds.push_back(round_of(p.check, 0));
  p.models.resize(p.check.models.size());
  for (const fab::ViewCamera& view : problem->views()) p.views.push_back(view.name);
  Progress progress("verifying placement", static_cast<std::size_t>(physics.max_rounds));
  for (int round = 0; round < physics.max_rounds && !p.check.all_verified(); ++round) {
    const std::vector<Pick> picks = pick_round(*problem, p.placed, p.check, physics, p.models);
    int added = 0;
    for (const Pick& pick : picks) added += static_cast<int>(pick.ids.size());
    if (added == 0) break;
    fab::PlacedSupports extended = extend_placement(loaded, *problem, p.placed, picks);
    Verification again = verify_placement(loaded, *problem, extended, physics.verify);
    p.rounds.push_back(round_of(again, added));
    if (!any_improved(p.check, again, picks)) {
      // The shell model says the round's supports changed nothing that fails: not kept.
      drop_round(p.check, picks, p.models);
      p.rounds.back().kept = false;
      break;
    }
    p.placed = std::move(extended);
    p.check = std::move(again);
    progress.update(static_cast<std::size_t>(round + 1));
  }
  progress.finish();
  for (std::size_t m = 0; m < p.models.size(); ++m) {
    if (p.check.models[m].verdict != Verdict::Verified && p.models[m].stop.empty()) {
      p.models[m].stop =
          "round limit (" + std::to_string(physics.max_rounds) + " verifications) reached";
    }
  }
  fill_figures(*problem, p, first, p.models);
  p.seconds = seconds_since(start);
  return p;
}

fab::Json physics_json(const fab::LoadedScene& loaded, const PhysicsPlacement& p, bool times) {
  (void)loaded;
  fab::Json models = fab::Json::array();
  for (const PhysicsModel& m : p.models) {
    fab::Json views = fab::Json::object();
    for (std::size_t v = 0; v < p.views.size(); ++v) {
      views[p.views[v]] = {{"paper", m.paper_view_visibility.at(v)},
                           {"verified", m.view_visibility.at(v)}};
    }
    models.push_back(
        {{"name", m.name},
         {"paper_verdict", to_string(m.paper_verdict)},
         {"verdict", to_string(m.verdict)},
         {"reason", m.reason},
         {"stop", m.stop.empty() ? fab::Json(nullptr) : fab::Json(m.stop)},
         {"paper_supports", m.paper_supports},
         {"supports", m.supports},
         {"supports_added", m.added.size()},
         {"added_candidates", m.added},
         {"visibility", {{"paper", m.paper_visibility}, {"verified", m.visibility}}},
         {"visibility_per_view", views},
         {"largest_sag_m", {{"paper", m.paper_largest_sag_m}, {"verified", m.largest_sag_m}}},
         {"samples_over_d_m",
          {{"paper", m.paper_samples_over_d_m}, {"verified", m.samples_over_d_m}}}});
  }
  fab::Json rounds = fab::Json::array();
  for (const PhysicsRound& r : p.rounds) {
    fab::Json j = {{"supports_added", r.added},
                   {"failing_models", r.failing_models},
                   {"samples_over_d_m", r.samples_over_d_m},
                   {"kept", r.kept}};
    if (times) j["seconds"] = r.seconds;
    rounds.push_back(j);
  }
  fab::Json out = {{"model", "shell"},
                   {"all_verified", p.all_verified()},
                   {"supports_added", p.added()},
                   {"paper_supports", p.paper.support_count()},
                   {"supports", p.placed.support_count()},
                   {"d_m_m", p.check.d_m_m},
                   {"analysis", p.check.analysis},
                   {"verifications", rounds},
                   {"models", models}};
  if (times) out["seconds"] = p.seconds;
  return out;
}

}  // namespace papercraft::check
