// papercraft-support-study: one row of the study of docs/verify.md ("Study"): a scene placed at a
// scale by one configuration of the support search, verified as built by the shell model
// (check/verify.hpp), and its figures written as CSV for scripts/support-study to tabulate and
// plot.
//
//   papercraft-support-study SCENE SCALE CONFIG OUT_DIR
//
// CONFIG: paper (fabricate as is: §6.1 with the paper's fold rule), shell (fabricate --physics
// shell), supported_far_side (§6.1 with fold_rule supported_far_side), supported_far_side_shell
// (both). Writes OUT_DIR/STEM_CONFIG_{summary,models,views,samples}.csv (replacing them):
//   summary: supports, models, verified, samples over d_m, largest sag, lowest buckling factor,
//            wall seconds (placement, verification, and the shell model's parts of the last one)
//   models:  per model its verdict, supports, largest sag, samples over d_m, lowest buckling factor
//   views:   Eq. 7's I per model (its own supports) from each key view alone and from all
//   samples: per §5.3 sample the shell's sag, Eq. 4's at its support distance and at its distance
//            to the nearest node the shell model holds, Eq. 6 over the supports, and the fold term
//            under each rule (SupportProblem::sample_baseline)
//   buckling: per support its buckling analysis's size and wall time (where verification's time goes)
// Exit status 0 on success (whatever the verdicts), 2 on bad input.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <exception>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "papercraft/check/physics.hpp"
#include "papercraft/check/verify.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/fab/fabricate.hpp"

namespace {

using namespace papercraft;
using Clock = std::chrono::steady_clock;

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return format_double(v);
}

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Run {
  fab::PlacedSupports placed;
  check::Verification verification;
  double place_seconds = 0.0, verify_seconds = 0.0;
  int verifications = 1;
  std::string error;  ///< why the placement could not be verified ("" when it was)
};

Run run(const fab::LoadedScene& loaded, const fab::SupportProblem& problem, const fab::SupportOptions& options,
        bool shell) {
  Run r;
  if (shell) {
    const Clock::time_point t = Clock::now();
    check::PhysicsPlacement p = check::place_verified_supports(loaded, options, check::PhysicsOptions{});
    r.place_seconds = since(t);  // the whole loop: the search and every verification
    r.placed = std::move(p.placed);
    r.verification = std::move(p.check);
    r.verifications = static_cast<int>(p.rounds.size());
    return r;
  }
  Clock::time_point t = Clock::now();
  r.placed = fab::place_supports(loaded, problem, options);
  r.place_seconds = since(t);
  t = Clock::now();
  try {
    r.verification = check::verify_placement(loaded, problem, r.placed, check::VerifyOptions{});
  } catch (const InputError& e) {
    r.error = e.what();  // a placement too large for the shell model is a finding, not a failure
    r.verifications = 0;
  }
  r.verify_seconds = since(t);
  return r;
}

int chosen_supports(const fab::SupportResult& result, int m) {
  int n = 0;
  for (int id : result.models[static_cast<std::size_t>(m)].chosen) n += result.candidates[static_cast<std::size_t>(id)].kind != fab::Candidate::Kind::Ground;
  return n;
}

void write_csvs(const std::filesystem::path& prefix, const std::string& scene, const std::string& config,
                const fab::LoadedScene& loaded, const fab::SupportProblem& problem, const Run& r) {
  const check::Verification& v = r.verification;
  const fab::SupportResult& result = r.placed.result;
  std::ostringstream models, views, samples, summary;
  models << "scene,config,model,verdict,supports,largest_sag_m,sag_is_lower_bound,samples,samples_over_d_m,lowest_buckling_factor\n";
  views << "scene,config,model,view,visibility\n";
  std::map<std::string, const check::ModelCheck*> by_name;
  for (const check::ModelCheck& mc : v.models) by_name[mc.name] = &mc;
  int verified = 0, supports = 0;
  const std::size_t model_count = loaded.fab.models.size();
  double largest = 0.0, lowest_factor = INFINITY;
  for (std::size_t m = 0; m < loaded.fab.models.size(); ++m) {
    const std::string& name = loaded.fab.models[m].name;
    const check::ModelCheck* mc = by_name.count(name) ? by_name[name] : nullptr;
    const int n = chosen_supports(result, static_cast<int>(m));
    supports += n;
    if (mc) {
      verified += mc->verdict == check::Verdict::Verified;
      largest = std::max(largest, mc->largest_sag_m);
      lowest_factor = std::min(lowest_factor, mc->lowest_buckling_factor);
    }
    models << scene << ',' << config << ',' << fab::csv_field(name) << ',' << (mc ? check::to_string(mc->verdict) : "?") << ','
           << n << ',' << num(mc ? mc->largest_sag_m : NAN) << ',' << (mc && mc->lower_bound ? 1 : 0) << ','
           << (mc ? mc->samples : 0) << ',' << (mc ? mc->samples_over_d_m : 0) << ','
           << num(mc ? mc->lowest_buckling_factor : NAN) << '\n';
    const std::vector<int>& own = result.models[m].chosen;
    const std::vector<double> per_view = problem.visibility_per_view(static_cast<int>(m), own);
    for (std::size_t k = 0; k < per_view.size(); ++k) {
      views << scene << ',' << config << ',' << fab::csv_field(name) << ',' << problem.views()[k].name << ',' << num(per_view[k]) << '\n';
    }
    views << scene << ',' << config << ',' << fab::csv_field(name) << ",all," << num(problem.visibility(static_cast<int>(m), own)) << '\n';
  }
  samples << "scene,config,model,sample,tilt_deg,sag_m,shell_sag_m,shell_sag_nonlinear_m,l_m,support_distance_m,"
             "eq4_sag_m,clamp_distance_m,eq4_clamp_sag_m,d_d_supports,d_d_fold_paper,d_d_fold_supported_far_side\n";
  std::map<int, std::vector<double>> paper_terms, far_terms;
  for (const check::DeformationRow& row : v.rows) {
    if (!paper_terms.count(row.model)) {
      paper_terms[row.model] = problem.sample_baseline(row.model, fab::SupportOptions::FoldRule::Paper);
      far_terms[row.model] = problem.sample_baseline(row.model, fab::SupportOptions::FoldRule::SupportedFarSide);
    }
    const check::ModelCheck* mc = by_name.count(row.model_name) ? by_name[row.model_name] : nullptr;
    const double sag = mc && mc->sag_nonlinear ? row.shell_sag_nonlinear_m : row.shell_sag_m;  // as verify counts
    samples << scene << ',' << config << ',' << fab::csv_field(row.model_name) << ',' << row.sample << ',' << num(row.tilt_deg) << ','
            << num(sag) << ',' << num(row.shell_sag_m) << ',' << num(row.shell_sag_nonlinear_m) << ',' << num(row.l_m) << ','
            << num(row.support_distance_m) << ',' << num(row.eq4_sag_m) << ',' << num(row.clamp_distance_m) << ','
            << num(row.eq4_clamp_sag_m) << ',' << num(row.d_d_supports) << ','
            << num(paper_terms[row.model].at(static_cast<std::size_t>(row.sample))) << ','
            << num(far_terms[row.model].at(static_cast<std::size_t>(row.sample))) << '\n';
  }
  const check::SimulationResult& sim = v.result;
  summary << "scene,config,scale,d_m_m,supports,models,verified,samples,samples_over_d_m,largest_sag_m,lowest_buckling_factor,"
             "verifications,place_seconds,verify_seconds,mesh_seconds,static_seconds,buckling_seconds,nonlinear_seconds,note\n";
  summary << scene << ',' << config << ',' << num(loaded.fab.physical_scale) << ',' << num(r.placed.options.d_m_m) << ',' << supports << ',' << model_count << ','
          << verified << ',' << v.rows.size() << ',' << v.samples_over_d_m << ',' << num(largest) << ',' << num(lowest_factor)
          << ',' << r.verifications << ',' << num(r.place_seconds) << ',' << num(r.verify_seconds) << ',' << num(sim.mesh_seconds)
          << ',' << num(sim.static_seconds) << ',' << num(sim.buckling_seconds) << ',' << num(sim.nonlinear_seconds) << ','
          << fab::csv_field(r.error) << '\n';
  // Where the verification's buckling time goes: each support's own analysis (a congruent one's
  // reused: cached, no time of its own).
  std::ostringstream buckling;
  buckling << "scene,config,support,dofs,triangles,cached,seconds,factor\n";
  for (std::size_t k = 0; k < sim.buckling.size(); ++k) {
    const check::SupportBuckling& b = sim.buckling[k];
    buckling << scene << ',' << config << ',' << k << ',' << b.dofs << ',' << b.triangles << ',' << (b.cached ? 1 : 0) << ','
             << num(b.seconds) << ',' << num(b.factor) << '\n';
  }
  for (const auto& [what, text] : {std::pair{"summary", summary.str()}, std::pair{"models", models.str()},
                                   std::pair{"views", views.str()}, std::pair{"samples", samples.str()},
                                   std::pair{"buckling", buckling.str()}}) {
    write_file_atomically(prefix.string() + "_" + what + ".csv", text);
  }
}

int usage(const char* message) {
  std::fprintf(stderr,
               "papercraft-support-study: error: %s\n"
               "usage: papercraft-support-study SCENE SCALE paper|shell|supported_far_side|supported_far_side_shell OUT_DIR\n",
               message);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) return usage("four arguments expected");
  const std::filesystem::path scene = argv[1];
  const std::string config = argv[3];
  const std::filesystem::path out_dir = argv[4];
  char* end = nullptr;
  const double scale = std::strtod(argv[2], &end);
  if (end == argv[2] || *end != '\0' || !(scale > 0.0)) return usage("SCALE must be a positive number");
  const bool shell = config == "shell" || config == "supported_far_side_shell";
  const bool far_side = config == "supported_far_side" || config == "supported_far_side_shell";
  if (!shell && !far_side && config != "paper") return usage("unknown CONFIG");
  try {
    const fab::LoadedScene loaded = fab::load_for_fabrication(scene, {}, scale);
    fab::SupportOverrides overrides;
    overrides.fold_rule = far_side ? "supported_far_side" : "paper";
    const fab::SupportOptions options = fab::resolve_support_options(loaded.scene, overrides);
    const std::unique_ptr<fab::SupportProblem> problem = fab::make_support_problem(loaded, options);
    const Run r = run(loaded, *problem, options, shell);
    std::filesystem::create_directories(out_dir);
    write_csvs(out_dir / (loaded.stem() + "_" + config), loaded.stem(), config, loaded, *problem, r);
    std::printf("%s %s: %zu models, %d samples over d_m, %.1f s\n", loaded.stem().c_str(), config.c_str(),
                r.verification.models.size(), r.verification.samples_over_d_m, r.place_seconds + r.verify_seconds);
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "papercraft-support-study: %s\n", e.what());
    return 2;
  }
}
