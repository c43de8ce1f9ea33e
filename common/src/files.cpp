#include "papercraft/common/files.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "papercraft/common/errors.hpp"

namespace papercraft {
namespace fs = std::filesystem;

namespace {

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

}  // namespace

void write_file_atomically(const fs::path& path, std::string_view content) {
  require_directory(path);
  const fs::path tmp = temporary_sibling(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string(), "cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(path.string(), "write failed (disk full?)");
    }
  }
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
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

OutputSet::OutputSet(fs::path directory) : directory_(std::move(directory)) {
  if (directory_.empty()) throw InputError("output directory", "empty path");
  fs::path absolute = fs::absolute(directory_).lexically_normal();
  if (absolute.filename().empty()) absolute = absolute.parent_path();
  const fs::path parent = absolute.parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    throw InputError(directory_.string(),
                     "parent directory '" + parent.string() + "' does not exist");
  }
  if (fs::exists(absolute, ec) && !fs::is_directory(absolute, ec)) {
    throw InputError(directory_.string(), "exists and is not a directory");
  }
  staging_ = parent / ("." + absolute.filename().string() + ".staging-" +
                       std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec) {
    throw InputError(directory_.string(), "cannot create a staging directory beside it");
  }
}

OutputSet::~OutputSet() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputSet::add_text(const std::string& name, std::string_view content) {
  std::error_code ec;
  fs::create_directories((staging_ / name).parent_path(), ec);
  write_file_atomically(staging_ / name, content);
  names_.push_back(name);
}

void OutputSet::add_file(const std::string& name,
                         const std::function<void(const fs::path&)>& writer) {
  std::error_code ec;
  fs::create_directories((staging_ / name).parent_path(), ec);
  write_via_temporary(staging_ / name, writer);
  names_.push_back(name);
}

void OutputSet::commit() {
  if (committed_) return;
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec) throw InputError(directory_.string(), "cannot create directory: " + ec.message());
  for (const auto& name : names_) {
    fs::create_directories((directory_ / name).parent_path(), ec);
    rename_into_place(staging_ / name, directory_ / name);
  }
  committed_ = true;
  // Stale files go only after every new one is in place: a failed rename above leaves the
  // earlier run's files as they were.
  const std::set<std::string> written(names_.begin(), names_.end());
  for (const auto& [subfolder, owns] : claims_) {
    const fs::path folder = subfolder.empty() ? directory_ : directory_ / subfolder;
    if (!fs::is_directory(folder, ec)) continue;
    std::vector<std::string> stale;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
      if (!entry.is_regular_file(ec)) continue;
      const std::string file = entry.path().filename().string();
      const std::string name = subfolder.empty() ? file : (fs::path(subfolder) / file).generic_string();
      if (owns(file) && written.count(name) == 0) stale.push_back(name);
    }
    for (const std::string& name : stale) {
      if (fs::remove(directory_ / name, ec)) {
        removed_.push_back(name);
      } else if (ec) {
        kept_.push_back(name + " (" + ec.message() + ")");
      }
    }
  }
  std::sort(removed_.begin(), removed_.end());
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

}  // namespace papercraft
