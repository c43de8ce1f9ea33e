#include "papercraft/common/limits.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft {

namespace {

// Sanitizer runtimes reserve terabytes of shadow address space; a limit on it breaks them.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

}  // namespace

void check_size(const std::string& source, const std::string& what, std::size_t count,
                std::size_t bound, const std::string& why) {
  if (count <= bound) return;
  throw InputError(source, std::to_string(count) + " " + what + ": more than the " +
                               std::to_string(bound) + " papercraft handles (" + why + ")");
}

std::uint64_t memory_bound_bytes() {
  if (const char* text = std::getenv("PAPERCRAFT_MEMORY_GIB")) {
    char* end = nullptr;
    const double gib = std::strtod(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(gib) || gib <= 0.0 || gib > 1e6) {
      throw InputError(
          "PAPERCRAFT_MEMORY_GIB",
          "is '" + std::string(text) + "'; give the memory bound in GiB, a positive number");
    }
    return static_cast<std::uint64_t>(gib * kGiB);
  }
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) / 4 * 3 * static_cast<std::uint64_t>(page);
}

std::uint64_t apply_memory_bound() {
  const std::uint64_t bound = memory_bound_bytes();
  if (kSanitized || bound == 0) return 0;
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0) return 0;
  // Never raise a limit the caller set lower.
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur <= bound) return limit.rlim_cur;
  limit.rlim_cur = static_cast<rlim_t>(bound);
  if (limit.rlim_max != RLIM_INFINITY && limit.rlim_cur > limit.rlim_max)
    limit.rlim_cur = limit.rlim_max;
  if (setrlimit(RLIMIT_AS, &limit) != 0) return 0;
  return limit.rlim_cur;
}

std::string memory_bound_text(std::uint64_t bytes) {
  return format_significant(static_cast<double>(bytes) / kGiB, 3) + " GiB";
}

}  // namespace papercraft
