#pragma once
// The front end's side of the command families (command_entry.hpp): opens the family's shared
// module on first use and calls its command. Built with PAPERCRAFT_CLI_PLUGINS off (sanitizer
// and fuzz trees), the families are linked into the program and found in it instead.

#include <string>

namespace papercraft::cli {

/// Runs `papercraft_command_<command>` of the family `family` with `options` (the command's
/// options struct) and returns its exit status. InvariantError if the family's module or the
/// command is missing (a broken installation, named with its path).
int run_command_in_family(const std::string& family, const std::string& command, const void* options);

template <typename Options>
int run_command(const std::string& family, const std::string& command, const Options& options) {
  return run_command_in_family(family, command, &options);
}

}  // namespace papercraft::cli
