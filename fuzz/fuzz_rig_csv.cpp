// libFuzzer target: the rig-CSV parser (core/io/rig_recording.h, parseRigCsv).
// Seeds: fuzz/corpus/rig_csv (the layouts of tests/core/test_io_rig_csv.cpp and
// docs/measured-data.md).
#include <cmath>
#include <cstdint>
#include <string_view>

#include "core/io/rig_recording.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  jw::io::ReadOptions opts;
  opts.max_file_bytes = 1 << 20;
  int calls = 0;
  opts.progress = [&](double f) {
    if (!(f >= 0.0 && f <= 1.0)) std::abort();  // progress must be a fraction
    return ++calls < 1000000;
  };
  try {
    const auto rec = jw::io::parseRigCsv(text, "fuzz.csv", opts);
    // What was accepted must be well formed: finite SI samples, equal lengths.
    for (const auto& t : rec.trials) {
      if (t.channels.empty()) std::abort();
      const auto n = t.channels.front().values.size();
      for (const auto& c : t.channels) {
        if (c.values.size() != n) std::abort();
        for (double v : c.values)
          if (!std::isfinite(v)) std::abort();
      }
    }
  } catch (const jw::io::ParseError&) {
  } catch (const jw::io::Cancelled&) {
  } catch (const std::exception& e) {
    JW_FUZZ_UNEXPECTED(e.what());
  }
  return 0;
}
