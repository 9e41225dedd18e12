// Fuzzes ParseDxfMap, the DXF map reader (core/map_dxf.h): the bytes are the
// drawing, read with every layer and again with only layer "0" (the layer
// filter changes which entities are checked).

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/internal/map_dxf.h"
#include "core/map.h"
#include "fuzz/fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  lrfcal::DxfOptions every_layer;
  lrfcal::DxfOptions layer_0;
  layer_0.layers = {"0"};
  for (const lrfcal::DxfOptions* options : {&every_layer, &layer_0}) {
    lrfcal::fuzz::RunReader([&] {
      std::istringstream in(text);
      std::vector<std::string> warnings;
      lrfcal::fuzz::ExpectValidMap(
          lrfcal::ParseDxfMap(in, "fuzz.dxf", *options, &warnings));
    });
  }
  return 0;
}
