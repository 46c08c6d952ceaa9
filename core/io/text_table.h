#pragma once
// The text layer shared by the rig-CSV and wear-measurement readers: UTF-8 BOM,
// CRLF, "# key: value" metadata lines, a header line, then rows of numbers with
// a detected delimiter (comma, semicolon with optional decimal comma, tab, runs
// of spaces). Cells may be quoted as spreadsheets and LabVIEW write them (RFC
// 4180: "a, b", "" for a quote, line breaks inside quotes); a line without a
// '"' takes the fast unquoted path. Every cell is checked; the first bad one is
// a ParseError naming its line and column.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/io/read_options.h"

namespace jw::io {

enum class Delimiter { Comma, Semicolon, Tab, Spaces };

struct TextTable {
  std::string file;
  std::vector<std::pair<std::string, std::string>> metadata;  // in file order
  Delimiter delimiter = Delimiter::Comma;
  bool decimal_comma = false;             // semicolon files may write 0,123
  std::size_t header_line = 0;            // 1-based
  std::vector<std::string> header;        // cells, trimmed
  std::vector<std::size_t> header_column; // 1-based column of each header cell's text (after its quote)
  std::vector<std::vector<double>> columns;  // columns[c][row], as written (no unit conversion)
  std::vector<std::size_t> row_line;      // 1-based line of each row (its first, if quotes span lines)
  std::vector<std::size_t> row_offset;    // byte offset of each row's line in text
  std::string_view text;                  // the parsed text; must outlive cellColumn calls

  // 1-based line and column where cell (row, col) starts (its opening quote if
  // quoted), for errors found after parsing.
  std::pair<std::size_t, std::size_t> cellPosition(std::size_t row, std::size_t col) const;
  std::size_t cellColumn(std::size_t row, std::size_t col) const;  // cellPosition(...).second
  std::size_t rows() const { return row_line.size(); }
};

// Parses text. Header cells are kept as text (the wear grid layout parses its
// numeric x positions from them).
TextTable parseTextTable(std::string_view text, const std::string& file, const ReadOptions& options);

// The metadata value for key (case-sensitive), or "" if absent.
std::string metadataValue(const TextTable& t, std::string_view key);

// Parses one number as the table parser does (decimal comma allowed when asked);
// false if cell is not entirely a finite number.
bool parseNumber(std::string_view cell, bool decimal_comma, double& value);

}  // namespace jw::io
