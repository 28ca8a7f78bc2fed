#include "codec.h"

#include <dlfcn.h>

#include <cstdlib>

#include "message.h"
#include "mixlab/dem/specimen/errors.h"

namespace mixlab::dem::specimen::detail {
namespace {

using DecodeFn = int (*)(const unsigned char*, std::size_t, int, cv::Mat*, char*, std::size_t);
using EncodeFn = int (*)(const char*, const cv::Mat*, std::vector<unsigned char>*, char*,
                         std::size_t);

// dlopen() keeps one reference count per call and returns the same handle, so there is no state
// of ours to keep: the module stays loaded for the life of the process (it is never dlclose()d:
// unloading GDAL's static state is not safe).
void* symbol(const char* name) {
  const char* override_path = std::getenv("MIXLAB_IMAGE_CODEC");
  const char* path = override_path != nullptr && *override_path != '\0' ? override_path
                                                                        : MIXLAB_IMAGE_CODEC_MODULE;
  void* handle = ::dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    throw SpecimenError(message("cannot load the image codec module ", path, ": ",
                                why != nullptr ? why : "unknown error",
                                " (rebuild mixlab, or set MIXLAB_IMAGE_CODEC)"));
  }
  void* fn = ::dlsym(handle, name);
  if (fn == nullptr) throw SpecimenError(message("image codec module ", path, " has no ", name));
  return fn;
}

}  // namespace

cv::Mat decode_image(const std::vector<unsigned char>& bytes, int flags, const std::string& name) {
  auto decode = reinterpret_cast<DecodeFn>(symbol("mixlab_codec_decode"));
  cv::Mat out;
  char error[512] = {0};
  if (decode(bytes.data(), bytes.size(), flags, &out, error, sizeof error) == 0) {
    // OpenCV's messages span lines ("...\n)"); the CLI promises one error line.
    std::string why(error);
    for (char& c : why)
      if (c == '\n' || c == '\r') c = ' ';
    while (!why.empty() && why.back() == ' ') why.pop_back();
    throw SpecimenInputError(message("image ", name, ": cannot be decoded (", why, ")"));
  }
  return out;
}

std::vector<unsigned char> encode_image(const std::string& extension, const cv::Mat& image) {
  auto encode = reinterpret_cast<EncodeFn>(symbol("mixlab_codec_encode"));
  std::vector<unsigned char> out;
  char error[512] = {0};
  if (encode(extension.c_str(), &image, &out, error, sizeof error) == 0)
    throw SpecimenError(message(extension, " encoding failed: ", error));
  return out;
}

}  // namespace mixlab::dem::specimen::detail
