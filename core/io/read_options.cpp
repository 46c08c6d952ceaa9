#include "core/io/read_options.h"

#include <cstring>
#include <filesystem>
#include <fstream>

namespace jw::io {

ParseError::ParseError(std::string file_, std::size_t line_, std::size_t column_, std::string reason_)
    : std::runtime_error(file_ + ":" + std::to_string(line_) + ":" + std::to_string(column_) + ": " + reason_),
      file(std::move(file_)),
      line(line_),
      column(column_),
      reason(std::move(reason_)) {}

std::string readTextFile(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ParseError(path, 0, 0, "cannot read the file: " + ec.message());
  if (size == 0) throw ParseError(path, 1, 1, "empty file");
  if (size > options.max_file_bytes)
    throw ParseError(path, 0, 0,
                     "file of " + std::to_string(size) + " bytes exceeds the memory limit of " +
                         std::to_string(options.max_file_bytes) + " bytes");
  std::string text(size, '\0');
  std::ifstream in(path, std::ios::binary);
  if (!in.read(text.data(), static_cast<std::streamsize>(size)))
    throw ParseError(path, 0, 0, "cannot read the file");
  // A NUL byte never occurs in text: report where the first one is.
  if (const void* nul = std::memchr(text.data(), '\0', text.size())) {
    const std::size_t offset = static_cast<const char*>(nul) - text.data();
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < offset; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw ParseError(path, line, column, "the file is not text (NUL byte)");
  }
  if (options.rewrite_text) options.rewrite_text(text, path);
  return text;
}

}  // namespace jw::io
