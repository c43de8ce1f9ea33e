#pragma once
// The three error tiers (docs/architecture.md, "Errors").
//  1. InvariantError: a broken invariant is a bug in our code (assertion that throws).
//  2. InputError: bad input at a boundary (file, flag, operation whose line misses the face).
//     The message names the file, element or value; the CLI exits with status 2.
//  3. Expected outcomes of long computations are values (report structs with a status and a
//     reason), not exceptions.

#include <stdexcept>
#include <string>

namespace papercraft {

/// Tier 2: bad input. `where` names the file / line / operation / element; `what()` gives
/// "where: reason".
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& reason)
      : std::runtime_error(where.empty() ? reason : where + ": " + reason),
        where_(std::move(where)),
        reason_(reason) {}
  explicit InputError(const std::string& reason) : InputError(std::string(), reason) {}

  const std::string& where() const noexcept { return where_; }
  const std::string& reason() const noexcept { return reason_; }

  /// The same error with an outer location prepended ("scene.json: component 'box'" + inner).
  InputError within(const std::string& outer) const {
    return InputError(where_.empty() ? outer : outer + ": " + where_, reason_);
  }

 private:
  std::string where_;
  std::string reason_;
};

/// Tier 1: a broken invariant (a bug). Thrown by check_invariants() and internal assertions.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace papercraft

/// Internal assertion that stays on in every build type (tier 1).
#define PAPERCRAFT_ASSERT(cond, msg)                                                      \
  do {                                                                                    \
    if (!(cond))                                                                          \
      throw ::papercraft::InvariantError(std::string(__FILE__) + ":" +                    \
                                         std::to_string(__LINE__) + ": " + (msg));        \
  } while (false)
