#ifndef LRFCAL_TESTS_PLOT_TEST_HELPERS_H_
#define LRFCAL_TESTS_PLOT_TEST_HELPERS_H_

// Shared by the plot tests: a temporary folder, and a PNG read back with
// cairo to check its size and the colours of its pixels.

#include <cairo.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "plot/plot.h"

namespace lrfcal {
namespace test {

inline std::string PlotTempDir() {
  static const std::string dir = [] {
    char pattern[] = "/tmp/lrfcal_plot_test_XXXXXX";
    return std::string(mkdtemp(pattern));
  }();
  return dir;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A PNG as cairo reads it back: 0xAARRGGBB per pixel, row by row.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint32_t> pixels;

  uint32_t At(int x, int y) const {
    return pixels[static_cast<size_t>(y) * width + x];
  }
};

inline Image ReadPng(const std::string& path) {
  Image image;
  cairo_surface_t* surface = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(surface), CAIRO_STATUS_SUCCESS) << path;
  if (cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(surface);
    image.width = cairo_image_surface_get_width(surface);
    image.height = cairo_image_surface_get_height(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    image.pixels.resize(static_cast<size_t>(image.width) * image.height);
    for (int y = 0; y < image.height; ++y) {
      const uint32_t* row =
          reinterpret_cast<const uint32_t*>(data + y * stride);
      for (int x = 0; x < image.width; ++x) {
        image.pixels[static_cast<size_t>(y) * image.width + x] = row[x];
      }
    }
  }
  cairo_surface_destroy(surface);
  return image;
}

// Success when the pixel that holds image point 'p' has colour 'expected'
// within 'tolerance' (0..255) in every channel.
inline ::testing::AssertionResult PixelIs(const Image& image,
                                          const Eigen::Vector2d& p,
                                          const Rgb& expected,
                                          int tolerance = 8) {
  const int x = static_cast<int>(std::floor(p.x()));
  const int y = static_cast<int>(std::floor(p.y()));
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) {
    return ::testing::AssertionFailure()
           << "pixel (" << x << ", " << y << ") is outside the " << image.width
           << " x " << image.height << " image";
  }
  const uint32_t c = image.At(x, y);
  const int actual[3] = {static_cast<int>((c >> 16) & 255),
                         static_cast<int>((c >> 8) & 255),
                         static_cast<int>(c & 255)};
  const int want[3] = {static_cast<int>(std::lround(255 * expected.r)),
                       static_cast<int>(std::lround(255 * expected.g)),
                       static_cast<int>(std::lround(255 * expected.b))};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(actual[k] - want[k]) > tolerance) {
      return ::testing::AssertionFailure()
             << "pixel (" << x << ", " << y << ") is rgb(" << actual[0] << ", "
             << actual[1] << ", " << actual[2] << "), want rgb(" << want[0]
             << ", " << want[1] << ", " << want[2] << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

// How many pixels of column 'x' have colour 'expected' (as PixelIs).
inline int PixelsInColumn(const Image& image, int x, const Rgb& expected) {
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    n += static_cast<bool>(
        PixelIs(image, Eigen::Vector2d(x + 0.5, y + 0.5), expected));
  }
  return n;
}

}  // namespace test
}  // namespace lrfcal

#endif  // LRFCAL_TESTS_PLOT_TEST_HELPERS_H_
