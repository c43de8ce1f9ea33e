#include "texture.hpp"

#include <jpeglib.h>
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "papercraft/common/errors.hpp"

// The model needs only a texture's size (its aspect ratio maps it onto the sheet); the pixels
// are decoded where they are drawn (fab's sheets, viz's renders). Reading the header with
// libpng and libjpeg keeps the image libraries' many dependencies out of every program that
// only loads scenes, such as `papercraft info` (docs/architecture.md, "How commands load").

namespace papercraft::model::detail {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

struct PngFailure {
  std::jmp_buf jump;
  char message[200] = {};
};

void png_fail(png_structp png, png_const_charp message) {
  auto* failure = static_cast<PngFailure*>(png_get_error_ptr(png));
  std::snprintf(failure->message, sizeof failure->message, "%s", message);
  std::longjmp(failure->jump, 1);
}
void png_ignore_warning(png_structp, png_const_charp) {}

// Only plain data between setjmp and longjmp (no destructors are skipped).
bool read_png_header(std::FILE* file, ImageSize& size, PngFailure& failure) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &failure, png_fail, png_ignore_warning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(failure.jump) != 0) {
    png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  size.width_px = static_cast<int>(png_get_image_width(png, info));
  size.height_px = static_cast<int>(png_get_image_height(png, info));
  size.channels = png_get_channels(png, info);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

struct JpegFailure {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
};

void jpeg_fail(j_common_ptr info) {
  auto* failure = reinterpret_cast<JpegFailure*>(info->err);
  (*info->err->format_message)(info, failure->message);
  std::longjmp(failure->jump, 1);
}

bool read_jpeg_header(std::FILE* file, ImageSize& size, JpegFailure& failure) {
  jpeg_decompress_struct info{};
  info.err = jpeg_std_error(&failure.manager);
  failure.manager.error_exit = jpeg_fail;
  if (setjmp(failure.jump) != 0) {
    jpeg_destroy_decompress(&info);
    return false;
  }
  jpeg_create_decompress(&info);
  jpeg_stdio_src(&info, file);
  jpeg_read_header(&info, TRUE);
  size.width_px = static_cast<int>(info.image_width);
  size.height_px = static_cast<int>(info.image_height);
  size.channels = info.num_components;
  jpeg_destroy_decompress(&info);
  return true;
}

// Netpbm (PBM, PGM, PPM: P1-P6): the header is whitespace-separated numbers with # comments.
bool read_netpbm_header(const std::string& path, ImageSize& size) {
  std::ifstream in(path, std::ios::binary);
  char magic[2] = {};
  if (!in.read(magic, 2) || magic[0] != 'P' || magic[1] < '1' || magic[1] > '6') return false;
  auto next_number = [&in](int& value) {
    for (;;) {
      in >> std::ws;
      if (in.peek() != '#') break;
      in.ignore(1 << 20, '\n');
    }
    return static_cast<bool>(in >> value);
  };
  if (!next_number(size.width_px) || !next_number(size.height_px)) return false;
  size.channels = (magic[1] == '3' || magic[1] == '6') ? 3 : 1;
  return true;
}

}  // namespace

ImageSize probe_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "no such texture image");
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) throw InputError(path, std::string("cannot open the texture image: ") + std::strerror(errno));
  unsigned char signature[8] = {};
  const std::size_t got = std::fread(signature, 1, sizeof signature, file.get());
  std::rewind(file.get());
  ImageSize size;
  std::string failure = "not a PNG, JPEG or Netpbm (PPM, PGM, PBM) image";
  if (got == 8 && png_sig_cmp(signature, 0, 8) == 0) {
    PngFailure png;
    if (!read_png_header(file.get(), size, png)) failure = std::string("not a readable PNG: ") + png.message;
  } else if (got >= 3 && signature[0] == 0xFF && signature[1] == 0xD8 && signature[2] == 0xFF) {
    JpegFailure jpeg;
    if (!read_jpeg_header(file.get(), size, jpeg)) failure = std::string("not a readable JPEG: ") + jpeg.message;
  } else {
    read_netpbm_header(path, size);
  }
  if (size.width_px <= 0 || size.height_px <= 0) {
    throw InputError(path, size.channels > 0 ? "the image is empty" : failure);
  }
  return size;
}

}  // namespace papercraft::model::detail
