// The mixlab_image_codec module: OpenCV's imgcodecs behind a C interface for dlopen()
// (see codec.h for why). Exceptions never cross the module boundary; errors come back as text.
//
// PNG is decoded here with libpng directly rather than through cv::imdecode, because OpenCV
// installs libpng's default error and warning handlers, which print "libpng error: ..." (and
// warnings such as "iCCP: known incorrect sRGB profile") on stderr: a PNG whose chunks and CRCs
// are intact but whose compressed data is corrupt then gave two lines instead of mixlab's one.
// With our own handlers the libpng message becomes the error text and warnings are dropped.
// The decoded Mat follows cv::imdecode(IMREAD_ANYDEPTH | IMREAD_ANYCOLOR): 8 or 16 bits, grey
// as 1 channel (an alpha channel stripped), colour and palette images as BGR, RGBA as BGRA.
#include <csetjmp>
#include <cstddef>
#include <cstring>
#include <exception>
#include <vector>

#include <png.h>
#include <opencv2/imgcodecs.hpp>

namespace {
void copy_error(const char* what, char* error, std::size_t error_size) {
  if (error_size == 0) return;
  std::strncpy(error, what, error_size - 1);
  error[error_size - 1] = '\0';
}

// Plain data only: libpng's errors longjmp back into decode_png, which skips destructors, so
// nothing between setjmp and a longjmp may own resources except through these pointers.
struct PngSource {
  const unsigned char* data;
  std::size_t size;
  std::size_t at;
  char message[256];
};

void png_fail(png_structp png, png_const_charp what) {
  auto* src = static_cast<PngSource*>(png_get_error_ptr(png));
  copy_error(what, src->message, sizeof src->message);
  png_longjmp(png, 1);
}
void png_ignore_warning(png_structp, png_const_charp) {}

void png_read_memory(png_structp png, png_bytep out, png_size_t count) {
  auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
  if (count > src->size - src->at) png_error(png, "the PNG data ends early");
  std::memcpy(out, src->data + src->at, count);
  src->at += count;
}

// Decodes a PNG into *out; returns false with src->message set when libpng reports an error.
bool decode_png(PngSource* src, cv::Mat* out) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, src, png_fail, png_ignore_warning);
  if (png == nullptr) {
    copy_error("libpng could not start", src->message, sizeof src->message);
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    copy_error("libpng could not start", src->message, sizeof src->message);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    out->release();
    return false;
  }
  png_set_read_fn(png, src, png_read_memory);
  png_read_info(png, info);
  const png_byte colour = png_get_color_type(png, info);
  const png_byte depth = png_get_bit_depth(png, info);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (colour == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_strip_alpha(png);
  if (depth == 16) png_set_swap(png);  // PNG stores 16-bit samples big-endian
  png_set_bgr(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int channels = png_get_channels(png, info);
  const int type = CV_MAKETYPE(depth == 16 ? CV_16U : CV_8U, channels);
  out->create(static_cast<int>(height), static_cast<int>(width), type);
  for (int pass = 0; pass < passes; ++pass)
    for (png_uint_32 y = 0; y < height; ++y)
      png_read_row(png, out->ptr<png_byte>(static_cast<int>(y)), nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

bool is_png(const unsigned char* data, std::size_t size) {
  static constexpr unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  return size >= 8 && std::memcmp(data, signature, 8) == 0;
}
}  // namespace

extern "C" {

// Returns 1 on success (out may still be empty if OpenCV cannot decode), 0 on an exception or a
// libpng error. PNG ignores `flags` and decodes as IMREAD_ANYDEPTH | IMREAD_ANYCOLOR (see top).
__attribute__((visibility("default"))) int mixlab_codec_decode(const unsigned char* data,
                                                               std::size_t size, int flags,
                                                               cv::Mat* out, char* error,
                                                               std::size_t error_size) {
  try {
    if (is_png(data, size)) {
      PngSource src{data, size, 0, {}};
      if (decode_png(&src, out)) return 1;
      copy_error(src.message, error, error_size);
      return 0;
    }
    const cv::Mat buffer(1, static_cast<int>(size), CV_8U, const_cast<unsigned char*>(data));
    *out = cv::imdecode(buffer, flags);
    return 1;
  } catch (const std::exception& e) {
    copy_error(e.what(), error, error_size);
    return 0;
  }
}

// Returns 1 on success, 0 on failure (error filled).
__attribute__((visibility("default"))) int mixlab_codec_encode(const char* extension,
                                                               const cv::Mat* image,
                                                               std::vector<unsigned char>* out,
                                                               char* error,
                                                               std::size_t error_size) {
  try {
    if (cv::imencode(extension, *image, *out)) return 1;
    copy_error("OpenCV could not encode the image", error, error_size);
    return 0;
  } catch (const std::exception& e) {
    copy_error(e.what(), error, error_size);
    return 0;
  }
}

}  // extern "C"
