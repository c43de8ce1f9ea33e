// The support flags' check, shared by the fabrication and the physics command families.
#include <string>
#include <utility>

#include "fab_commands.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::cli {

void check_support_flags(const SupportFlags& flags) {
  const std::pair<const char*, const std::optional<double>&> weights[] = {
      {"--kI", flags.k_visibility}, {"--kD", flags.k_deformation}};
  for (const auto& [flag, value] : weights) {
    if (value && !(*value >= 0.0 && *value <= 1.0)) {
      throw InputError(std::string(flag) + " " + format_double(*value), "must be in [0, 1] (Eq. 9: kI + kD = 1)");
    }
  }
  if (flags.ring_views < 0 || flags.ring_views > 360) {
    throw InputError("--ring-views " + std::to_string(flags.ring_views), "must be 0..360 (0: no ring views)");
  }
}

}  // namespace papercraft::cli
