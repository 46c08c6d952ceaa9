#pragma once
// What every measured-data reader shares: the error it throws for bad input,
// the cancel exception, and the options (memory limit, progress callback).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace jw::io {

// Bad input. what() reads "FILE:LINE:COLUMN: REASON"; line and column are
// 1-based (column counts characters in the line; 0 when a whole line or the
// whole file is meant). For .mat files, line is the element index and column
// the variable number.
struct ParseError : std::runtime_error {
  ParseError(std::string file_, std::size_t line_, std::size_t column_, std::string reason_);
  std::string file;
  std::size_t line;
  std::size_t column;
  std::string reason;
};

// Thrown when the progress callback asked to stop.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("import cancelled") {}
};

// Called with the fraction done in [0, 1]; return false to cancel.
using ProgressFn = std::function<bool(double fraction_done)>;

struct ReadOptions {
  std::uint64_t max_file_bytes = 4ull << 30;  // files larger than this are refused (memory limit)
  ProgressFn progress;                        // may be empty
  // Called by readTextFile on the text it read, before any parsing: the import
  // dialog renames the header cells of files mapped by hand (core/io/column_mapping.h).
  // May throw (a ParseError, or Cancelled). May be empty.
  std::function<void(std::string& text, const std::string& path)> rewrite_text;
};

// Reads a whole file, refusing a missing, empty, too large or non-text (NUL
// bytes) file with a ParseError.
std::string readTextFile(const std::string& path, const ReadOptions& options);

}  // namespace jw::io
