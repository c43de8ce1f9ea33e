// Start-up of `papercraft`: the goal is `papercraft --help` and `papercraft info SCENE` under
// 30 ms and 30 MB (docs/architecture.md, "How commands load"). One iteration starts the real
// process (posix_spawn, output to /dev/null) and waits for it; the counter peak_rss_mb is the
// child's largest resident set (wait4's ru_maxrss). The peers, in the same run on the same work:
// `papercraft-linked`, the same program with every command family linked in (how it was built
// before the families became shared modules), and /bin/true, the floor of starting any process.
// Run: build/bin/bench_startup.

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

const std::string kBin = std::string(PAPERCRAFT_BINARY_DIR) + "/bin/";
const std::string kStageSet = std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/stage_set.json";

// Runs argv to completion with stdout and stderr on /dev/null; returns the child's peak RSS (KiB).
long run_once(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error("cannot start " + args[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error(args[0] + " failed");
  return usage.ru_maxrss;
}

void run_process(benchmark::State& state, const std::vector<std::string>& args) {
  long peak_kib = 0;
  try {
    for (auto _ : state) peak_kib = std::max(peak_kib, run_once(args));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  state.counters["peak_rss_mb"] = static_cast<double>(peak_kib) / 1024.0;
}

void BM_Help(benchmark::State& state) { run_process(state, {kBin + "papercraft", "--help"}); }
void BM_HelpLinked(benchmark::State& state) { run_process(state, {kBin + "papercraft-linked", "--help"}); }
void BM_InfoStageSet(benchmark::State& state) { run_process(state, {kBin + "papercraft", "info", kStageSet}); }
void BM_InfoStageSetLinked(benchmark::State& state) {
  run_process(state, {kBin + "papercraft-linked", "info", kStageSet});
}
void BM_TrueFloor(benchmark::State& state) { run_process(state, {"/bin/true"}); }

BENCHMARK(BM_Help)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_HelpLinked)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_InfoStageSet)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_InfoStageSetLinked)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_TrueFloor)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
