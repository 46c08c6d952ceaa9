// libFuzzer target: the wear-measurement parser (core/io/wear_measurement.h).
// Seeds: fuzz/corpus/wear (tests/core/test_io_wear.cpp layouts: regions, x/y/z
// height map, grid).
#include <cmath>
#include <cstdint>
#include <string_view>

#include "core/io/wear_measurement.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  jw::io::ReadOptions opts;
  opts.max_file_bytes = 1 << 20;
  try {
    const auto w = jw::io::parseWearMeasurement(text, "fuzz.csv", opts);
    if (!std::isfinite(w.max_depth_m)) std::abort();
    for (const auto& r : w.regions)
      if (!std::isfinite(r.from_deg) || !std::isfinite(r.to_deg) || !std::isfinite(r.max_depth_m)) std::abort();
    const auto& m = w.height_map;
    if (m.x_m.size() != m.y_m.size() || m.x_m.size() != m.z_m.size()) std::abort();
  } catch (const jw::io::ParseError&) {
  } catch (const jw::io::Cancelled&) {
  } catch (const std::exception& e) {
    JW_FUZZ_UNEXPECTED(e.what());
  }
  return 0;
}
