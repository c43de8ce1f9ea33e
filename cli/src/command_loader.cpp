#include "command_loader.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <filesystem>
#include <map>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/limits.hpp"

namespace papercraft::cli {
namespace {

using CommandEntry = int (*)(const void*);

#ifdef PAPERCRAFT_CLI_PLUGINS
// The families sit in ../lib/papercraft beside the program (the build tree's bin/ and lib/, and
// an installation's, alike), found from the program's own path, not from the search path.
std::filesystem::path family_module_path(const std::string& family) {
  char self[PATH_MAX] = {};
  const ssize_t length = readlink("/proc/self/exe", self, sizeof self - 1);
  if (length <= 0) throw InvariantError("cannot find the papercraft program's own path (/proc/self/exe)");
  const std::filesystem::path program(std::string(self, static_cast<std::size_t>(length)));
  return program.parent_path().parent_path() / "lib" / "papercraft" / ("libpapercraft_cmd_" + family + ".so");
}

void* open_family(const std::string& family) {
  static std::map<std::string, void*> opened;  // kept open until exit: their objects may outlive a call
  auto found = opened.find(family);
  if (found != opened.end()) return found->second;
  const std::filesystem::path path = family_module_path(family);
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw InvariantError("cannot load the '" + family + "' commands (" + path.string() +
                         "): " + (why != nullptr ? why : "unknown reason") +
                         "; rebuild or reinstall papercraft");
  }
  opened.emplace(family, handle);
  return handle;
}
#else
void* open_family(const std::string&) { return RTLD_DEFAULT; }  // linked into the program
#endif

}  // namespace

int run_command_in_family(const std::string& family, const std::string& command, const void* options) {
  void* handle = open_family(family);
  const std::string symbol = "papercraft_command_" + command;
  void* entry = dlsym(handle, symbol.c_str());
  if (entry == nullptr) {
    throw InvariantError("the '" + family + "' commands have no '" + command + "' (" + symbol + ")");
  }
  // The memory bound (papercraft/common/limits.hpp) is for the command's work: set it once the
  // family's libraries are mapped, as they were at start when every family was linked in.
  apply_memory_bound();
  return reinterpret_cast<CommandEntry>(entry)(options);
}

}  // namespace papercraft::cli
