#pragma once
// The gesture-session subcommand of `papercraft` (docs/gestures.md), with a plain
// options struct (no CLI11 here: only main.cpp includes it). Returns the exit status; bad input
// throws papercraft::InputError, which main turns into "papercraft: error: ..." and status 2.

#include <filesystem>

namespace papercraft::cli {

struct ReplayOptions {
  std::filesystem::path session;  // a "papercraft3d-gestures" file
  std::filesystem::path output;   // the scene file to write
  bool verbose = false;           // print every event's effects
};
/// Replays a recorded gesture session (§3.1, §4.1, §4.2 gestures) and writes the resulting scene
/// as an ordinary scene file, atomically: nothing is written when any event is refused.
int run_replay(const ReplayOptions& options);

}  // namespace papercraft::cli
