#pragma once
// File output that never leaves anything half-written: content goes to a temporary file in the
// destination's directory and is renamed into place only when complete (docs/architecture.md,
// "Errors").

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

// Number text lives in format.hpp; most writers of files need both.
#include "papercraft/common/format.hpp"

namespace papercraft {

/// Writes `content` to `path` atomically (temporary file + rename). Throws InputError naming the
/// path when the directory does not exist or cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Calls `writer(temporary_path)` to produce the file (for libraries such as VTK or OpenImageIO
/// that write by file name), then renames it to `path`. If `writer` throws or leaves no file, the
/// temporary is removed and nothing appears at `path`.
void write_via_temporary(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path&)>& writer);

/// Reads a whole text file; throws InputError naming the path when it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

/// InputError naming `name` unless the PNG at `path` ends with its IEND chunk. OpenImageIO's PNG
/// writer does not report a failed write (a full disk, a file size limit), so a file cut short
/// would otherwise pass as written.
void require_complete_png(const std::filesystem::path& path, const std::string& name);

/// A set of output files committed together: every file is first written to a staging directory
/// beside the output directory, and only commit() makes them visible. If the set is destroyed
/// without commit(), the staging directory is removed, so a failed job leaves no partial output
/// (docs/architecture.md, "Errors").
///
/// commit() replaces the whole directory at once: the staging directory receives everything of
/// the current directory that this run keeps (the user's files, the earlier run's files that this
/// run neither rewrites nor claims as stale; hard links, or copies across file systems), then the
/// two are exchanged with one renameat2(RENAME_EXCHANGE). A process killed at any point leaves
/// either the complete earlier directory or the complete new one (docs/reliability-faults.md).
/// Where the exchange is impossible (a file system without it, a directory that is a mount point,
/// an entry that can be neither linked nor copied) the files are renamed into place one by one.
/// Staging directories left by killed runs (".NAME.staging-PID-N", PID no longer running) are
/// removed by the next OutputSet for the same directory.
class OutputSet {
 public:
  /// Throws InputError naming `directory` when its parent does not exist, it is not a directory,
  /// or it (or its parent) cannot be written (read-only file system, no permission).
  explicit OutputSet(std::filesystem::path directory);
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();

  /// Stages a text file named `name` inside the directory (`name` may hold subfolders).
  void add_text(const std::string& name, std::string_view content);
  /// Stages a file produced by `writer(temporary_path)`.
  void add_file(const std::string& name,
                const std::function<void(const std::filesystem::path&)>& writer);
  /// Claims the files of an earlier run: at commit(), files directly inside `subfolder` of the
  /// directory ("" for the directory itself) whose names `owns` accepts and that this set did
  /// not write are removed, so that the directory holds one run's outputs, not a mix (e.g. a
  /// fourth sheet's PNG left from a run that needed four sheets). Only names claimed here are
  /// touched; other files (a user's notes) are left alone.
  void replaces(std::string subfolder, std::function<bool(const std::string& file_name)> owns);
  /// The same for the names `prefix` + at least one character + `suffix` ("shelf_supported_",
  /// ".png": the renders of every view).
  void replaces(std::string subfolder, const std::string& prefix, const std::string& suffix);
  /// Makes every staged file visible and removes the claimed files of an earlier run (replaces()),
  /// in one atomic step where the file system allows it (see above). The directory is created if
  /// needed. Throws InputError naming the directory when it cannot be replaced.
  void commit();
  /// Names (relative to the directory) that commit() removed as left from an earlier run, sorted.
  const std::vector<std::string>& removed() const { return removed_; }
  /// "removed N files of an earlier run: a, b\n" for the terminal (and a line naming those that
  /// could not be removed, with the reason), or "" when there were none.
  std::string removed_message() const;

  const std::filesystem::path& directory() const { return directory_; }

 private:
  std::vector<std::string> stale_names() const;
  bool exchange_directories(const std::vector<std::string>& stale);
  void commit_file_by_file(const std::vector<std::string>& stale);

  std::filesystem::path directory_;
  std::filesystem::path target_;   // directory_, absolute
  std::filesystem::path staging_;  // beside target_, on the same file system
  std::vector<std::string> names_;
  std::vector<std::pair<std::string, std::function<bool(const std::string&)>>> claims_;
  std::vector<std::string> removed_;
  std::vector<std::string> kept_;  // claimed and stale, but the removal failed: "name (reason)"
  bool committed_ = false;
};

}  // namespace papercraft
