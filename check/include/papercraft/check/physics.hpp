#pragma once
// Placement that passes verification (docs/verify.md, "fabricate --physics shell"): the paper's
// greedy search (§6.1, Eq. 11), then verification as built (verify.hpp); where a model sags,
// has a support that buckles or is unstable, supports from the same candidate pool near the
// failing region are added, ranked by the same objective Z = kI·I + kD·D (Eq. 9) with the shell
// model's sag in place of Eq. 6's distance term where it is known, and the scene is verified
// again, until every model is verified or no candidate helps (a reason per model).
//
// Lives in check/ (above fab): fab's search knows nothing of the shell model.

#include <string>
#include <vector>

#include "papercraft/check/verify.hpp"
#include "papercraft/fab/fabricate.hpp"

namespace papercraft::check {

struct PhysicsOptions {
  VerifyOptions verify;
  /// Verifications after the paper's placement, at most (each is a shell solve).
  int max_rounds = 6;
  /// Supports added to one model in one round, at most, before verifying again.
  int max_added_per_round = 8;
  /// InputError naming the bad value.
  void validate() const;
};

/// One model: the paper's placement against the verified one.
struct PhysicsModel {
  std::string name;
  Verdict paper_verdict = Verdict::Verified, verdict = Verdict::Verified;
  std::string reason;      ///< the final verdict's figures (ModelCheck::reason)
  std::string stop;        ///< why no more supports were added, "" when verified
  std::vector<int> added;  ///< candidate ids added, in order
  int paper_supports = 0, supports = 0;
  /// Eq. 7 with the model's own supports, over every key view and from each alone.
  double paper_visibility = 0.0, visibility = 0.0;
  std::vector<double> paper_view_visibility, view_visibility;
  double paper_largest_sag_m = 0.0, largest_sag_m = 0.0;
  int paper_samples_over_d_m = 0, samples_over_d_m = 0;
};

/// One verification of the loop.
struct PhysicsRound {
  int added = 0;           ///< supports added before it
  int failing_models = 0;  ///< models not verified after it
  int samples_over_d_m = 0;
  /// Its supports were kept: some model given one fails less (the last round's may not be).
  bool kept = true;
  double seconds = 0.0;
};

struct PhysicsPlacement {
  fab::PlacedSupports paper;       ///< §6.1's placement
  fab::PlacedSupports placed;      ///< with the supports verification added
  Verification check;              ///< the last verification (of `placed`)
  std::vector<std::string> views;  ///< the key views of the visibility figures
  std::vector<PhysicsModel> models;
  std::vector<PhysicsRound> rounds;  ///< the paper's placement's verification first
  double seconds = 0.0;
  bool all_verified() const;
  int added() const;
};

/// The shell model of --physics needs the paper type's moduli: E (the bending modulus every
/// paper type has) and a Poisson ratio (md_cd or cd_md), which the shell's membrane and
/// bending stiffness take (docs/fem.md). InputError naming the paper type otherwise.
void require_shell_moduli(const fab::LoadedScene& loaded);

/// The paper's placement with `options`, then the loop above. InputError as run_verification.
PhysicsPlacement place_verified_supports(const fab::LoadedScene& loaded,
                                         const fab::SupportOptions& options,
                                         const PhysicsOptions& physics);

/// The "physics" object of supports.json and fabricate.json: per model the verdicts, the
/// supports added, I per key view and the sags, paper's against verified; the rounds.
fab::Json physics_json(const fab::LoadedScene& loaded, const PhysicsPlacement& placement,
                       bool times);

}  // namespace papercraft::check
