#include "core/io/text_table.h"

#include <fast_float/fast_float.h>

#include <cmath>
#include <cstring>

namespace jw::io {

namespace {

bool isBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (isBlank(s.front()) || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (isBlank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

struct Cell {
  std::string_view text;
  std::size_t column;  // 1-based
};

// Splits one line (without its line end) into trimmed cells.
void splitLine(std::string_view line, Delimiter d, std::vector<Cell>& cells) {
  cells.clear();
  const char* base = line.data();
  if (d == Delimiter::Spaces) {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && isBlank(line[i])) ++i;
      if (i >= line.size()) break;
      const std::size_t start = i;
      while (i < line.size() && !isBlank(line[i])) ++i;
      cells.push_back({line.substr(start, i - start), start + 1});
    }
    return;
  }
  const char sep = d == Delimiter::Comma ? ',' : d == Delimiter::Semicolon ? ';' : '\t';
  std::size_t start = 0;
  while (true) {
    const char* hit = static_cast<const char*>(std::memchr(base + start, sep, line.size() - start));
    const std::size_t end = hit ? static_cast<std::size_t>(hit - base) : line.size();
    std::string_view raw = line.substr(start, end - start);
    std::size_t lead = 0;
    while (lead < raw.size() && isBlank(raw[lead])) ++lead;
    cells.push_back({trim(raw), start + lead + 1});
    if (!hit) break;
    start = end + 1;
  }
}

std::string_view nextLine(std::string_view text, std::size_t& pos) {
  const char* hit = static_cast<const char*>(std::memchr(text.data() + pos, '\n', text.size() - pos));
  const std::size_t end = hit ? static_cast<std::size_t>(hit - text.data()) : text.size();
  std::string_view line = text.substr(pos, end - pos);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos = hit ? end + 1 : text.size();
  return line;
}

std::string cellPreview(std::string_view s) {
  std::string out(s.substr(0, 40));
  if (s.size() > 40) out += "...";
  return out;
}

}  // namespace

bool parseNumber(std::string_view cell, bool decimal_comma, double& value) {
  const char* first = cell.data();
  const char* last = first + cell.size();
  if (first != last && *first == '+') ++first;  // fast_float refuses a leading '+'
  if (first == last) return false;
  auto r = fast_float::from_chars_advanced(first, last, value,
                                           fast_float::parse_options(fast_float::chars_format::general,
                                                                     decimal_comma ? ',' : '.'));
  if (decimal_comma && r.ec == std::errc() && r.ptr != last && *r.ptr == '.')
    r = fast_float::from_chars(first, last, value);  // a semicolon file written with decimal points
  return r.ec == std::errc() && r.ptr == last && std::isfinite(value);
}

std::size_t TextTable::cellColumn(std::size_t row, std::size_t col) const {
  std::size_t pos = row_offset.at(row);
  std::string_view line = nextLine(text, pos);
  std::vector<Cell> cells;
  splitLine(line, delimiter, cells);
  return col < cells.size() ? cells[col].column : 0;
}

std::string metadataValue(const TextTable& t, std::string_view key) {
  for (const auto& [k, v] : t.metadata)
    if (k == key) return v;
  return {};
}

TextTable parseTextTable(std::string_view text, const std::string& file, const ReadOptions& options) {
  TextTable t;
  t.file = file;
  t.text = text;
  std::size_t pos = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;  // UTF-8 byte-order mark
  std::size_t line_no = 0;
  std::vector<Cell> cells;

  // Metadata lines, then the header.
  while (pos < text.size()) {
    std::string_view line = nextLine(text, pos);
    ++line_no;
    std::string_view body = trim(line);
    if (body.empty()) continue;
    if (body.front() == '#') {
      body = trim(body.substr(1));
      const auto colon = body.find(':');
      if (colon == std::string_view::npos)
        t.metadata.emplace_back(std::string(body), "");
      else
        t.metadata.emplace_back(std::string(trim(body.substr(0, colon))), std::string(trim(body.substr(colon + 1))));
      continue;
    }
    t.header_line = line_no;
    if (line.find('\t') != std::string_view::npos)
      t.delimiter = Delimiter::Tab;
    else if (line.find(';') != std::string_view::npos)
      t.delimiter = Delimiter::Semicolon;
    else if (line.find(',') != std::string_view::npos)
      t.delimiter = Delimiter::Comma;
    else
      t.delimiter = Delimiter::Spaces;
    t.decimal_comma = t.delimiter == Delimiter::Semicolon;
    splitLine(line, t.delimiter, cells);
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].text.empty() && c > 0)
        throw ParseError(file, line_no, cells[c].column, "empty column name in the header");
      t.header.emplace_back(cells[c].text);
      t.header_column.push_back(cells[c].column);
    }
    break;
  }
  if (t.header.empty()) throw ParseError(file, line_no == 0 ? 1 : line_no, 1, "empty file: no header line");

  const std::size_t ncol = t.header.size();
  t.columns.resize(ncol);
  // Rows are about as long as the header: reserve to avoid regrowth on big files.
  const std::size_t guess = (text.size() - pos) / std::max<std::size_t>(8, t.header.size() * 6) + 16;
  for (auto& c : t.columns) c.reserve(guess);
  t.row_line.reserve(guess);
  t.row_offset.reserve(guess);

  std::size_t rows_since_progress = 0;
  while (pos < text.size()) {
    const std::size_t line_start = pos;
    std::string_view line = nextLine(text, pos);
    ++line_no;
    std::size_t first = 0;
    while (first < line.size() && isBlank(line[first])) ++first;
    if (first == line.size() || line[first] == '#') continue;  // blank or comment line
    splitLine(line, t.delimiter, cells);
    if (cells.size() != ncol) {
      const std::size_t col = cells.size() > ncol ? cells[ncol].column : line.size() + 1;
      throw ParseError(file, line_no, col,
                       "row has " + std::to_string(cells.size()) + " cells, the header has " + std::to_string(ncol));
    }
    for (std::size_t c = 0; c < ncol; ++c) {
      double v;
      if (!parseNumber(cells[c].text, t.decimal_comma, v)) {
        std::string reason;
        if (cells[c].text.empty())
          reason = "empty cell";
        else if (double probe; parseNumber(cells[c].text, t.decimal_comma, probe) ||
                               (fast_float::from_chars(cells[c].text.data(), cells[c].text.data() + cells[c].text.size(), probe).ptr ==
                                    cells[c].text.data() + cells[c].text.size() &&
                                !std::isfinite(probe)))
          reason = "NaN or infinite value '" + cellPreview(cells[c].text) + "'";
        else
          reason = "'" + cellPreview(cells[c].text) + "' is not a number";
        throw ParseError(file, line_no, cells[c].column, reason + " (column '" + t.header[c] + "')");
      }
      t.columns[c].push_back(v);
    }
    t.row_line.push_back(line_no);
    t.row_offset.push_back(line_start);
    if (options.progress && ++rows_since_progress >= 65536) {
      rows_since_progress = 0;
      if (!options.progress(static_cast<double>(pos) / static_cast<double>(text.size()))) throw Cancelled();
    }
  }
  if (t.row_line.empty()) throw ParseError(file, t.header_line, 0, "no data rows after the header");
  return t;
}

}  // namespace jw::io
