#include "papercraft/common/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>  // renameat2, RENAME_EXCHANGE, RENAME_NOREPLACE (glibc 2.28+, _GNU_SOURCE)
#include <array>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/limits.hpp"

namespace papercraft {
namespace fs = std::filesystem;

namespace {

std::string errno_message(int error) { return std::generic_category().message(error); }

// A temporary name next to `path` (same directory, so rename() is atomic on POSIX).
fs::path temporary_sibling(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  fs::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return tmp;
}

void require_directory(const fs::path& file) {
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(file.string(), "output directory '" + dir.string() + "' does not exist");
  }
}

void rename_into_place(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) {
    fs::remove(from, ec);
    throw InputError(to.string(), "cannot move the finished file into place: " + ec.message());
  }
}

// Writes all of `content` to a new file `tmp`; on failure removes it and throws InputError naming
// `path` with the system's reason ("No space left on device", "File too large").
void write_whole_file(const fs::path& path, const fs::path& tmp, std::string_view content) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw InputError(path.string(), "cannot open for writing: " + errno_message(errno));
  int error = 0;
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = errno;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    throw InputError(path.string(), "write failed: " + errno_message(error));
  }
}

// The staging directories of `target` are ".NAME.staging-PID-N" beside it.
std::string staging_prefix(const fs::path& target) {
  return "." + target.filename().string() + ".staging-";
}

// Removes the staging directories beside `target` whose process no longer runs (a run killed
// before or during its commit). Those of running processes (a concurrent run) are left alone.
void remove_abandoned_stagings(const fs::path& target) {
  const std::string prefix = staging_prefix(target);
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const char* first = name.data() + prefix.size();
    const char* last = name.data() + name.size();
    long pid = 0;
    const auto [end, parse_error] = std::from_chars(first, last, pid);
    if (parse_error != std::errc() || end == first || (end != last && *end != '-')) continue;
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code remove_error;
    fs::remove_all(entry.path(), remove_error);
  }
}

// Gives the directory `to` the permissions and (where allowed) the owner of `from`.
void copy_directory_attributes(const fs::path& from, const fs::path& to) {
  struct stat st {};
  if (::stat(from.c_str(), &st) != 0) return;
  ::chmod(to.c_str(), st.st_mode & 07777);
  if (::geteuid() == 0) static_cast<void>(::chown(to.c_str(), st.st_uid, st.st_gid));
}

// Puts into `to` (the new directory, holding this run's files) every entry of `from` (the current
// directory) that the run keeps: all but the names in `replaced` (rewritten by this run, or claimed
// as stale). Files are hard-linked (copied where a link is impossible); folders are recreated and
// filled the same way. False when an entry can be neither linked nor copied, or a file of one
// directory stands where the other has a folder.
bool keep_entries(const fs::path& from, const fs::path& to, const std::string& prefix,
                  const std::set<std::string>& replaced) {
  std::error_code ec;
  fs::directory_iterator entries(from, ec);
  if (ec) return false;
  for (const fs::directory_entry& entry : entries) {
    const std::string file = entry.path().filename().string();
    const std::string name = prefix + file;
    const fs::path dest = to / file;
    const fs::file_status status = entry.symlink_status(ec);
    if (ec) return false;
    const fs::file_status there = fs::symlink_status(dest, ec);
    if (fs::is_directory(status)) {
      if (!fs::exists(there)) {
        if (!fs::create_directory(dest, ec)) return false;
        copy_directory_attributes(entry.path(), dest);
      } else if (!fs::is_directory(there)) {
        return false;
      }
      if (!keep_entries(entry.path(), dest, name + "/", replaced)) return false;
      continue;
    }
    if (replaced.count(name) != 0) continue;
    if (fs::exists(there)) return false;
    if (::link(entry.path().c_str(), dest.c_str()) == 0) continue;
    if (fs::is_symlink(status)) {
      fs::copy_symlink(entry.path(), dest, ec);
    } else if (fs::is_regular_file(status)) {
      fs::copy_file(entry.path(), dest, ec);
    } else {
      return false;
    }
    if (ec) return false;
  }
  return true;
}

// The process's working directory relative to `target` when it lies inside it ("." for the
// directory itself), else empty: after the exchange it is re-entered in the new directory.
fs::path working_directory_inside(const fs::path& target) {
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (ec) return {};
  const fs::path canonical_target = fs::canonical(target, ec);
  if (ec) return {};
  const fs::path inside = cwd.lexically_relative(canonical_target);
  if (inside.empty() || *inside.begin() == "..") return {};
  return inside;
}

}  // namespace

void write_file_atomically(const fs::path& path, std::string_view content) {
  require_directory(path);
  const fs::path tmp = temporary_sibling(path);
  write_whole_file(path, tmp, content);
  rename_into_place(tmp, path);
}

void write_via_temporary(const fs::path& path,
                         const std::function<void(const fs::path&)>& writer) {
  require_directory(path);
  // Keep the extension last: several writers (VTK, OpenImageIO) choose the format by it.
  fs::path tmp = path.parent_path() /
                 (".tmp-" + std::to_string(::getpid()) + "-" + path.filename().string());
  std::error_code ec;
  try {
    writer(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (!fs::exists(tmp, ec)) {
    throw InputError(path.string(), "the writer produced no file");
  }
  rename_into_place(tmp, path);
}

std::string read_text_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string(), "no such file");
  if (fs::is_directory(path, ec)) throw InputError(path.string(), "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open for reading");
  // Sized from the file (one allocation, not a stream's doublings), within the input bound.
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec) {
    check_size(path.string(), "bytes", static_cast<std::size_t>(size), static_cast<std::size_t>(kMaxInputFileBytes),
               "an input file is read whole into memory");
    std::string text(static_cast<std::size_t>(size), '\0');
    in.read(text.data(), static_cast<std::streamsize>(size));
    if (in.gcount() == static_cast<std::streamsize>(size) && in.peek() == std::char_traits<char>::eof()) return text;
    in.clear();
    in.seekg(0);
  }
  // A file whose size is not known ahead (a pipe) or changed while read: as a stream.
  std::ostringstream ss;
  ss << in.rdbuf();
  if (ss.tellp() > static_cast<std::streamoff>(kMaxInputFileBytes)) {
    check_size(path.string(), "bytes", static_cast<std::size_t>(ss.tellp()), static_cast<std::size_t>(kMaxInputFileBytes),
               "an input file is read whole into memory");
  }
  return ss.str();
}

OutputSet::OutputSet(fs::path directory) : directory_(std::move(directory)) {
  if (directory_.empty()) throw InputError("output directory", "empty path");
  target_ = fs::absolute(directory_).lexically_normal();
  if (target_.filename().empty()) target_ = target_.parent_path();
  const fs::path parent = target_.parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    throw InputError(directory_.string(),
                     "parent directory '" + parent.string() + "' does not exist");
  }
  if (fs::exists(target_, ec) && !fs::is_directory(target_, ec)) {
    throw InputError(directory_.string(), "exists and is not a directory");
  }
  // Refused before any work: a read-only file system (even for root) or a directory without
  // write permission. access() also reports EROFS where root ignores the mode bits.
  if (fs::exists(target_, ec) && ::access(target_.c_str(), W_OK) != 0) {
    throw InputError(directory_.string(), "cannot write into the output directory: " + errno_message(errno));
  }
  remove_abandoned_stagings(target_);
  static std::atomic<unsigned> counter{0};
  staging_ = parent / (staging_prefix(target_) + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec) {
    throw InputError(directory_.string(), "cannot create a staging directory beside it in '" + parent.string() +
                                              "': " + (ec ? ec.message() : std::string("it exists")));
  }
}

OutputSet::~OutputSet() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputSet::add_text(const std::string& name, std::string_view content) {
  std::error_code ec;
  fs::create_directories((staging_ / name).parent_path(), ec);
  try {
    write_file_atomically(staging_ / name, content);
  } catch (const InputError& e) {
    throw InputError((directory_ / name).string(), e.reason());  // the user's name, not the staging one
  }
  names_.push_back(name);
}

void OutputSet::add_file(const std::string& name,
                         const std::function<void(const fs::path&)>& writer) {
  std::error_code ec;
  fs::create_directories((staging_ / name).parent_path(), ec);
  try {
    write_via_temporary(staging_ / name, writer);
  } catch (const InputError& e) {
    throw InputError((directory_ / name).string(), e.reason());
  }
  names_.push_back(name);
}

std::vector<std::string> OutputSet::stale_names() const {
  const std::set<std::string> written(names_.begin(), names_.end());
  std::vector<std::string> stale;
  std::error_code ec;
  for (const auto& [subfolder, owns] : claims_) {
    const fs::path folder = subfolder.empty() ? target_ : target_ / subfolder;
    if (!fs::is_directory(folder, ec)) continue;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
      if (!entry.is_regular_file(ec)) continue;
      const std::string file = entry.path().filename().string();
      const std::string name = subfolder.empty() ? file : (fs::path(subfolder) / file).generic_string();
      if (owns(file) && written.count(name) == 0) stale.push_back(name);
    }
  }
  std::sort(stale.begin(), stale.end());
  stale.erase(std::unique(stale.begin(), stale.end()), stale.end());
  return stale;
}

bool OutputSet::exchange_directories(const std::vector<std::string>& stale) {
  std::set<std::string> replaced(names_.begin(), names_.end());
  replaced.insert(stale.begin(), stale.end());
  if (!keep_entries(target_, staging_, "", replaced)) return false;
  copy_directory_attributes(target_, staging_);
  const fs::path inside = working_directory_inside(target_);
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) return false;
  // The new directory is in place; staging_ now holds the earlier one.
  if (!inside.empty() && ::chdir((target_ / inside).c_str()) != 0) static_cast<void>(::chdir(target_.c_str()));
  std::error_code ec;
  fs::remove_all(staging_, ec);
  return true;
}

void OutputSet::commit_file_by_file(const std::vector<std::string>& stale) {
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec) throw InputError(directory_.string(), "cannot create directory: " + ec.message());
  for (const auto& name : names_) {
    fs::create_directories((directory_ / name).parent_path(), ec);
    rename_into_place(staging_ / name, directory_ / name);
  }
  // Stale files go only after every new one is in place: a failed rename above leaves the
  // earlier run's files as they were.
  for (const std::string& name : stale) {
    if (fs::remove(directory_ / name, ec)) {
      removed_.push_back(name);
    } else if (ec) {
      kept_.push_back(name + " (" + ec.message() + ")");
    }
  }
}

void OutputSet::commit() {
  if (committed_) return;
  std::error_code ec;
  if (!fs::exists(target_, ec)) {
    // A new directory: the staging directory becomes it, in one rename that never replaces a
    // directory created meanwhile (by another run: then it is exchanged like any other).
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) == 0) {
      committed_ = true;
      return;
    }
    fs::create_directories(target_, ec);
    if (ec) throw InputError(directory_.string(), "cannot create directory: " + ec.message());
  }
  if (::access(target_.c_str(), W_OK) != 0) {
    throw InputError(directory_.string(), "cannot write into the output directory: " + errno_message(errno));
  }
  const std::vector<std::string> stale = stale_names();
  if (exchange_directories(stale)) {
    removed_ = stale;
  } else {
    commit_file_by_file(stale);
  }
  committed_ = true;
}

void OutputSet::replaces(std::string subfolder, std::function<bool(const std::string&)> owns) {
  PAPERCRAFT_ASSERT(!committed_, "replaces() after commit()");
  claims_.emplace_back(std::move(subfolder), std::move(owns));
}

void OutputSet::replaces(std::string subfolder, const std::string& prefix, const std::string& suffix) {
  replaces(std::move(subfolder), [prefix, suffix](const std::string& file) {
    return file.size() > prefix.size() + suffix.size() && file.compare(0, prefix.size(), prefix) == 0 &&
           file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0;
  });
}

std::string OutputSet::removed_message() const {
  std::string text;
  const auto list = [&text](const char* what, const std::vector<std::string>& names) {
    if (names.empty()) return;
    text += what + std::to_string(names.size()) + " files of an earlier run: ";
    for (std::size_t i = 0; i < names.size(); ++i) text += (i == 0 ? "" : ", ") + names[i];
    text += "\n";
  };
  list("removed ", removed_);
  list("could not remove ", kept_);
  return text;
}

void require_complete_png(const std::filesystem::path& path, const std::string& name) {
  // The last 12 bytes of every PNG: the IEND chunk's zero length, its type and its CRC.
  static constexpr std::array<unsigned char, 12> kIend{0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::array<unsigned char, 12> tail{};
  bool complete = false;
  if (!ec && size >= tail.size()) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(size - tail.size()));
    in.read(reinterpret_cast<char*>(tail.data()), static_cast<std::streamsize>(tail.size()));
    complete = in && tail == kIend;
  }
  if (!complete) {
    throw InputError(name, "write failed: the PNG was cut short at " + std::to_string(ec ? 0 : size) +
                               " bytes (a full disk or a file size limit)");
  }
}

}  // namespace papercraft
