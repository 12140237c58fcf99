// libFuzzer target: io::read_png on arbitrary bytes. Must return an image within io::max_png_pixels or throw
// io_error; never crash, leak, hit UB or allocate for a size the file cannot hold.
#include "fuzz_util.hpp"
#include "paintsph/io/png.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = fuzz::write_input("png", data, size);
  (void)fuzz::clear_error([&] {
    const paintsph::image img = paintsph::io::read_png(path);
    fuzz::require(img.width() > 0 && img.height() > 0, "read_png returned an empty image");
    fuzz::require(img.width() * img.height() <= paintsph::io::max_png_pixels, "read_png returned more than max_png_pixels");
    fuzz::require(img.pixels().size() == img.width() * img.height(), "read_png returned a pixel count that is not width x height");
  });
  return 0;
}
