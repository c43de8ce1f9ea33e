#pragma once
// What every fuzz target shares (docs/reliability.md): bad input must end in papercraft::InputError;
// anything else escaping a reader or the kernel (InvariantError, another exception) is reported
// and aborts, so libFuzzer records the input as a crash, as it does for sanitizer reports.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "papercraft/common/errors.hpp"

namespace papercraft::fuzz {

/// Stops the run with the kind and the message of what escaped.
[[noreturn]] inline void report(const char* kind, const char* what) {
  std::fprintf(stderr, "papercraft fuzz finding: %s: %s\n", kind, what);
  std::abort();
}

/// Runs `body`; InputError is a normal outcome, everything else is a finding.
template <class Body>
void expect_input_error_only(Body&& body) {
  try {
    body();
  } catch (const InputError&) {
    // The reader refused the input with a message: what it promises.
  } catch (const InvariantError& e) {
    report("InvariantError", e.what());
  } catch (const std::exception& e) {
    report("exception", e.what());
  } catch (...) {
    report("exception", "not derived from std::exception");
  }
}

/// The fuzz input as text.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// The folder of the source tree's data/ (scenes, papers), for readers that resolve names.
inline std::string data_directory() { return PAPERCRAFT_SOURCE_DIR "/data"; }

}  // namespace papercraft::fuzz
