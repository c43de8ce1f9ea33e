// The size and memory bounds (papercraft/common/limits.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/limits.hpp"

namespace papercraft {
namespace {

std::string message_of(const std::string& source, std::size_t count, std::size_t bound) {
  try {
    check_size(source, "polygons", count, bound, "why");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Limits, ASizeAboveItsBoundNamesTheSourceTheCountAndTheBound) {
  EXPECT_EQ(message_of("mesh.off", 5, 5), "");
  EXPECT_EQ(message_of("mesh.off", 6, 5),
            "mesh.off: 6 polygons: more than the 5 papercraft handles (why)");
}

// Restores an environment variable at the end of a test.
struct ScopedEnv {
  explicit ScopedEnv(const char* value) {
    if (const char* old = std::getenv("PAPERCRAFT_MEMORY_GIB")) saved = old, had = true;
    if (value) {
      ::setenv("PAPERCRAFT_MEMORY_GIB", value, 1);
    } else {
      ::unsetenv("PAPERCRAFT_MEMORY_GIB");
    }
  }
  ~ScopedEnv() {
    if (had) {
      ::setenv("PAPERCRAFT_MEMORY_GIB", saved.c_str(), 1);
    } else {
      ::unsetenv("PAPERCRAFT_MEMORY_GIB");
    }
  }
  std::string saved;
  bool had = false;
};

TEST(Limits, TheMemoryBoundIsThreeQuartersOfTheMachineOrTheEnvironmentsGiB) {
  {
    const ScopedEnv env(nullptr);
    const double machine =
        static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
    EXPECT_NEAR(static_cast<double>(memory_bound_bytes()) / machine, 0.75, 1e-6);
  }
  {
    const ScopedEnv env("1.5");
    EXPECT_EQ(memory_bound_bytes(), std::uint64_t{3} << 29);
    EXPECT_EQ(memory_bound_text(memory_bound_bytes()), "1.5 GiB");
  }
  for (const char* bad : {"", "abc", "0", "-2", "1e400", "2 GiB"}) {
    const ScopedEnv env(bad);
    try {
      memory_bound_bytes();
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("PAPERCRAFT_MEMORY_GIB: is '") + bad +
                                           "'; give the memory bound in GiB, a positive number");
    }
  }
}

}  // namespace
}  // namespace papercraft
