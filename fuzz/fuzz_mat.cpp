// libFuzzer target: the MATLAB .mat reader (core/io/mat_reader.h). libmatio
// reads from a path, so each input is written to a file in a RAM directory
// ($TMPDIR, /dev/shm by default) and read back with readMatFile.
// Seeds: fuzz/corpus/mat (v5 files as tests/core/test_io_mat.cpp writes them,
// uncompressed and compressed, with metadata structs).
// Note: libmatio (Debian's build) is not instrumented; ASan still catches its
// wild reads/writes through the allocator and interceptors, and libFuzzer the
// crashes, hangs and leaks.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/io/mat_reader.h"
#include "fuzz_common.h"

namespace {
std::string tempPath() {
  const char* dir = std::getenv("JW_FUZZ_TMPDIR");
  std::string d = dir ? dir : (access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
  return d + "/jw-fuzz-mat-" + std::to_string(getpid()) + ".mat";
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = tempPath();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  jw::io::ReadOptions opts;
  opts.max_file_bytes = 1 << 20;
  try {
    (void)jw::io::looksLikeMatFile(path);
    const auto rec = jw::io::readMatFile(path, opts);
    for (const auto& t : rec.trials)
      for (const auto& c : t.channels)
        for (double v : c.values)
          if (!std::isfinite(v)) std::abort();
  } catch (const jw::io::ParseError&) {
  } catch (const jw::io::Cancelled&) {
  } catch (const std::exception& e) {
    std::remove(path.c_str());
    JW_FUZZ_UNEXPECTED(e.what());
  }
  return 0;
}
