#pragma once
// Internal: reading texture images' sizes from their headers (PNG, JPEG, Netpbm).
#include <string>

namespace papercraft::model::detail {

struct ImageSize {
  int width_px = 0, height_px = 0, channels = 0;
};
/// InputError naming the file if it is missing or not a PNG, JPEG or Netpbm image.
ImageSize probe_image(const std::string& path);

}  // namespace papercraft::model::detail
