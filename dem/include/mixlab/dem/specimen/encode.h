#pragma once
// Images of a specimen, encoded in memory (the library never writes files; the app writes the
// bytes atomically). All are PNG.
#include <cstdint>
#include <random>
#include <vector>

#include "mixlab/dem/specimen/image.h"
#include "mixlab/dem/specimen/raster.h"

namespace mixlab::dem::specimen {

/// 8-bit grey phase image, one pixel per raster pixel: aggregate 255, matrix 128, void 64,
/// outside 0. Reading it back with levels 96,192 gives the same phases inside the geometry.
std::vector<unsigned char> encode_phase_png(const Raster& raster);

/// 16-bit grain-label image: the grain id of each pixel (0 = no grain). Throws SpecimenError if
/// there are more than 65535 grains.
std::vector<unsigned char> encode_grain_label_png(const Raster& raster);

/// A picture like the seed's figure 3.4: each grain in its own colour (a fixed function of its
/// id), matrix grey, voids and outside white; every raster pixel drawn as scale x scale pixels;
/// stone-on-stone contacts (pixel edges shared by two grains) drawn in black.
/// Throws SpecimenInputError unless 1 <= scale <= 16.
std::vector<unsigned char> encode_grain_picture_png(const Raster& raster, int scale);

/// Encodes a grey image (8 or 16 bit) as PNG.
std::vector<unsigned char> encode_grey_png(const GreyImage& image);

/// A CT-like grey slice of a raster, to exercise the image path with a known answer: aggregate
/// around 190, matrix around 95, voids and outside around 25 (8-bit), each grain with its own
/// mean offset (mineral density varies), plus pixel noise (sd 10) and a 3x3 Gaussian blur (the
/// scanner's point spread), with a border of margin_px background pixels on every side (so that
/// cropping is exercised). Deterministic for the engine state. Throws SpecimenInputError unless
/// 0 <= margin_px <= 10000.
GreyImage ct_like_image(const Raster& raster, int margin_px, std::mt19937_64& engine);

}  // namespace mixlab::dem::specimen
