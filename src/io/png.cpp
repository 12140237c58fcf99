#include "paintsph/io/png.hpp"

#include <png.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "file_buffer.hpp"
#include "paintsph/core/error.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io {

namespace {
struct file_closer {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};
using file_ptr = std::unique_ptr<std::FILE, file_closer>;

[[noreturn]] void png_error_fn(png_structp png, png_const_charp msg) {
  auto* text = static_cast<std::string*>(png_get_error_ptr(png));
  if (text != nullptr) *text = msg;
  png_longjmp(png, 1);
}
void png_warning_fn(png_structp, png_const_charp) {}
}  // namespace

void write_png(const std::filesystem::path& path, const image& img) {
  if (img.width() == 0 || img.height() == 0) throw io_error(fmt::format("cannot write {}: the image is empty", path.string()));
  const detail::staged_output staged(path);  // a failed write leaves an existing file untouched
  file_ptr f(staged.open());
  std::string message;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &message, png_error_fn, png_warning_fn);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    f.reset();
    staged.discard();
    throw io_error("libpng could not allocate a writer");
  }
  std::vector<png_bytep> rows(img.height());
  // libpng reports errors by longjmp; nothing with a destructor is created between setjmp and the end.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    f.reset();
    staged.discard();
    throw io_error(fmt::format("cannot write {}: {}", path.string(), message));
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width()), static_cast<png_uint_32>(img.height()), 8, PNG_COLOR_TYPE_RGB_ALPHA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  for (std::size_t y = 0; y < img.height(); ++y) {
    rows[y] = const_cast<png_bytep>(reinterpret_cast<const png_byte*>(&img.at(0, y)));
  }
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const bool closed = std::fclose(f.release()) == 0;
  if (!closed) {
    const int why = errno;
    staged.discard();
    throw io_error(fmt::format("cannot write {}: {}", path.string(), std::strerror(why)));
  }
  staged.commit();
}

image read_png(const std::filesystem::path& path) {
  file_ptr f(std::fopen(path.c_str(), "rb"));
  if (!f) throw io_error(fmt::format("cannot open {}: no such file or not readable", path.string()));
  std::error_code size_ec;
  const std::uintmax_t size = std::filesystem::file_size(path, size_ec);
  const std::uintmax_t file_bytes = size_ec ? 0 : size;  // 0: unknown (a pipe), then only max_png_pixels bounds the size
  png_byte header[8] = {};
  if (std::fread(header, 1, 8, f.get()) != 8 || png_sig_cmp(header, 0, 8) != 0)
    throw io_error(fmt::format("{} is not a PNG file (bad signature)", path.string()));
  std::string message;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &message, png_error_fn, png_warning_fn);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw io_error("libpng could not allocate a reader");
  }
  image* result = new image();  // owned below; raw across setjmp so longjmp skips no destructor
  std::vector<png_bytep>* rows = new std::vector<png_bytep>();
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    delete result;
    delete rows;
    throw io_error(fmt::format("cannot read {}: {}", path.string(), message));
  }
  png_init_io(png, f.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);  // the transforms keep the size
  auto refuse = [&](const std::string& why) {                                                 // before anything is allocated for the pixels
    png_destroy_read_struct(&png, &info, nullptr);
    delete result;
    delete rows;
    throw io_error(fmt::format("cannot read {}: its header claims {} x {} pixels, {}", path.string(), w, h, why));
  };
  if (static_cast<double>(w) * static_cast<double>(h) > static_cast<double>(max_png_pixels))
    refuse(fmt::format("more than io::max_png_pixels = {}", max_png_pixels));
  // Deflate expands at most 1032:1, so a file of n bytes holds at most 1032 n bytes of pixel data: a header that
  // claims more (16000 x 16000 pixels in a 100-byte file) is refused before its 1 GiB of pixels is allocated.
  const double claimed_bytes = static_cast<double>(w) * static_cast<double>(h) * static_cast<double>(png_get_channels(png, info)) *
                               static_cast<double>(png_get_bit_depth(png, info)) / 8;
  if (file_bytes > 0 && claimed_bytes > 1032.0 * static_cast<double>(file_bytes))
    refuse(fmt::format("{} bytes of pixel data, more than its {} bytes can hold compressed (deflate expands at most 1032:1)", claimed_bytes,
                       file_bytes));
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  *result = image(w, h);
  rows->resize(h);
  for (png_uint_32 y = 0; y < h; ++y) (*rows)[y] = reinterpret_cast<png_bytep>(&result->at(0, y));
  png_read_image(png, rows->data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  image out = std::move(*result);
  delete result;
  delete rows;
  return out;
}

}  // namespace io

namespace shapes {

shape image_mask(const std::filesystem::path& png, const image_mask_settings& s) {
  s.validate();
  const image img = io::read_png(png);  // io_error naming the path: missing, not a PNG, corrupt
  return image_mask(img, s, "image_mask(" + png.string() + ")");
}

}  // namespace shapes

PAINTSPH_NAMESPACE_END
