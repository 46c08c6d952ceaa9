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
  std::string_view text;  // trimmed; quotes removed and "" unescaped for a quoted cell
  std::size_t column;     // 1-based, where the cell starts (its opening quote if quoted)
  std::size_t line = 0;   // lines after the record's first (a line break inside quotes)
  bool quoted = false;
};

// Splits one line (without its line end and without any '"') into trimmed cells.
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

// The RFC 4180 splitter, for a record with a '"' somewhere: a cell whose first
// non-blank character is '"' runs to the next '"' not doubled ("" is one '"'),
// across delimiters and line breaks; after it only blanks may come before the
// delimiter or the record's end. A '"' inside an unquoted cell is kept as
// written. Splits the record starting at text[pos] (line line_no of file) and
// returns the position after its line end; extra_lines counts the line breaks
// inside quotes, last_line_length the length of the record's last line.
// Every step advances, and every index is checked against text.size().
std::size_t splitQuotedRecord(std::string_view text, std::size_t pos, Delimiter d, const std::string& file,
                              std::size_t line_no, std::vector<Cell>& cells, std::string& scratch,
                              std::size_t& extra_lines, std::size_t& last_line_length) {
  cells.clear();
  scratch.clear();
  struct Unescaped { std::size_t cell, offset, length; };
  std::vector<Unescaped> unescaped;
  const std::size_t n = text.size();
  const char sep = d == Delimiter::Comma ? ',' : d == Delimiter::Semicolon ? ';' : d == Delimiter::Tab ? '\t' : ' ';
  const bool spaces = d == Delimiter::Spaces;
  auto blank = [&](char c) { return c == ' ' || (c == '\t' && sep != '\t'); };
  auto eol = [&](std::size_t i) { return i >= n || text[i] == '\n' || (text[i] == '\r' && (i + 1 >= n || text[i + 1] == '\n')); };
  std::size_t i = pos, line_start = pos, rel_line = 0;
  while (true) {
    while (i < n && blank(text[i])) ++i;
    if (spaces && eol(i)) break;  // trailing blanks
    const std::size_t column = i - line_start + 1, cell_line = rel_line;
    if (i < n && text[i] == '"') {
      const std::size_t content = ++i;
      bool doubled = false;
      std::size_t close;
      while (true) {
        const char* q = i < n ? static_cast<const char*>(std::memchr(text.data() + i, '"', n - i)) : nullptr;
        if (!q) throw ParseError(file, line_no + cell_line, column, "quote not closed");
        const std::size_t at = static_cast<std::size_t>(q - text.data());
        if (at + 1 < n && text[at + 1] == '"') {
          doubled = true;
          i = at + 2;
          continue;
        }
        close = at;
        i = at + 1;
        break;
      }
      // Line breaks inside the quotes.
      for (std::size_t k = content; k < close;) {
        const char* nl = static_cast<const char*>(std::memchr(text.data() + k, '\n', close - k));
        if (!nl) break;
        k = static_cast<std::size_t>(nl - text.data()) + 1;
        line_start = k;
        ++rel_line;
      }
      std::string_view body = text.substr(content, close - content);
      if (doubled) {
        const std::size_t offset = scratch.size();
        for (std::size_t k = 0; k < body.size(); ++k) {
          scratch.push_back(body[k]);
          if (body[k] == '"') ++k;  // the second of a pair
        }
        unescaped.push_back({cells.size(), offset, scratch.size() - offset});
      }
      cells.push_back({body, column, cell_line, true});
      const std::size_t after = i;
      while (i < n && blank(text[i])) ++i;
      if (eol(i)) break;
      if (spaces ? i > after : text[i] == sep) {
        if (!spaces) ++i;
        continue;
      }
      throw ParseError(file, line_no + rel_line, i - line_start + 1, "text after the closing quote of a quoted cell");
    }
    const std::size_t start = i;
    while (i < n && text[i] != '\n' && (spaces ? !isBlank(text[i]) : text[i] != sep)) ++i;
    cells.push_back({trim(text.substr(start, i - start)), column, cell_line, false});
    if (i < n && text[i] != '\n' && !spaces) {  // at a delimiter: another cell follows
      ++i;
      continue;
    }
    if (spaces && !eol(i)) continue;  // at a blank
    break;
  }
  // The record's end: i is at '\n', "\r\n", a final '\r' or the end of text.
  std::size_t end = i;
  while (end < n && text[end] != '\n') ++end;
  last_line_length = end - line_start;
  if (last_line_length > 0 && text[end - 1] == '\r') --last_line_length;
  for (const auto& u : unescaped) cells[u.cell].text = std::string_view(scratch).substr(u.offset, u.length);
  for (auto& c : cells)
    if (c.quoted) c.text = trim(c.text);
  extra_lines = rel_line;
  return end < n ? end + 1 : n;
}

std::string_view nextLine(std::string_view text, std::size_t& pos) {
  const char* hit = static_cast<const char*>(std::memchr(text.data() + pos, '\n', text.size() - pos));
  const std::size_t end = hit ? static_cast<std::size_t>(hit - text.data()) : text.size();
  std::string_view line = text.substr(pos, end - pos);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos = hit ? end + 1 : text.size();
  return line;
}

// The header's delimiter, from the characters outside quotes of the record at
// pos: a tab if it has one, else a semicolon, else a comma, else runs of spaces.
Delimiter detectDelimiter(std::string_view text, std::size_t pos) {
  bool quoted = false, tab = false, semicolon = false, comma = false;
  for (std::size_t i = pos; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') quoted = !quoted;
    else if (quoted) continue;
    else if (c == '\n') break;
    else if (c == '\t') tab = true;
    else if (c == ';') semicolon = true;
    else if (c == ',') comma = true;
  }
  return tab ? Delimiter::Tab : semicolon ? Delimiter::Semicolon : comma ? Delimiter::Comma : Delimiter::Spaces;
}

// Whether text[from, to) holds a '"', with one memchr per quote in the file
// rather than one per line: `next` caches the position of the next quote.
struct QuoteFinder {
  explicit QuoteFinder(std::string_view t) : text(t) { find(0); }
  bool any(std::size_t from, std::size_t to) {
    if (next < from) find(from);
    return next < to;
  }
  void find(std::size_t from) {
    const char* q = from < text.size() ? static_cast<const char*>(std::memchr(text.data() + from, '"', text.size() - from)) : nullptr;
    next = q ? static_cast<std::size_t>(q - text.data()) : text.size();
  }
  std::string_view text;
  std::size_t next = 0;
};

// A "# key: value" line; spreadsheets pad a row with empty cells (",,,").
void addMetadata(std::vector<std::pair<std::string, std::string>>& metadata, std::string_view body) {
  body = trim(body.substr(1));
  while (!body.empty() && (body.back() == ',' || body.back() == ';' || isBlank(body.back()))) body.remove_suffix(1);
  const auto colon = body.find(':');
  if (colon == std::string_view::npos)
    metadata.emplace_back(std::string(body), "");
  else
    metadata.emplace_back(std::string(trim(body.substr(0, colon))), std::string(trim(body.substr(colon + 1))));
}

std::string cellPreview(std::string_view s) {
  std::string out(s.substr(0, 40));
  if (s.size() > 40) out += "...";
  return out;
}

// Splits the record at pos: the fast splitter when its line has no '"', else
// the RFC 4180 one. Returns the position after the record.
std::size_t splitRecord(std::string_view text, std::size_t pos, bool has_quote, Delimiter d, const std::string& file,
                        std::size_t line_no, std::vector<Cell>& cells, std::string& scratch, std::size_t& extra_lines,
                        std::size_t& last_line_length) {
  if (has_quote) return splitQuotedRecord(text, pos, d, file, line_no, cells, scratch, extra_lines, last_line_length);
  const std::string_view line = nextLine(text, pos);
  splitLine(line, d, cells);
  extra_lines = 0;
  last_line_length = line.size();
  return pos;
}

bool lineHasQuote(std::string_view text, std::size_t pos) {
  const char* nl = static_cast<const char*>(std::memchr(text.data() + pos, '\n', text.size() - pos));
  const std::size_t end = nl ? static_cast<std::size_t>(nl - text.data()) : text.size();
  return std::memchr(text.data() + pos, '"', end - pos) != nullptr;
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

std::pair<std::size_t, std::size_t> TextTable::cellPosition(std::size_t row, std::size_t col) const {
  const std::size_t pos = row_offset.at(row);
  std::vector<Cell> cells;
  std::string scratch;
  std::size_t extra = 0, last = 0;
  splitRecord(text, pos, lineHasQuote(text, pos), delimiter, file, row_line.at(row), cells, scratch, extra, last);
  if (col >= cells.size()) return {row_line.at(row), 0};
  return {row_line.at(row) + cells[col].line, cells[col].column};
}

std::size_t TextTable::cellColumn(std::size_t row, std::size_t col) const { return cellPosition(row, col).second; }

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
  std::string scratch;
  std::size_t extra = 0, last_length = 0;
  QuoteFinder quotes(text);

  // Metadata lines, then the header.
  while (pos < text.size()) {
    const std::size_t line_start = pos;
    std::string_view line = nextLine(text, pos);
    ++line_no;
    std::string_view body = trim(line);
    if (body.empty()) continue;
    if (body.front() == '#') {  // as written: a '"' in it is text
      addMetadata(t.metadata, body);
      continue;
    }
    const Delimiter d = detectDelimiter(text, line_start);
    const bool has_quote = quotes.any(line_start, pos);
    pos = splitRecord(text, line_start, has_quote, d, file, line_no, cells, scratch, extra, last_length);
    if (!cells.empty() && cells.front().quoted && !cells.front().text.empty() && cells.front().text.front() == '#') {
      addMetadata(t.metadata, cells.front().text);  // a spreadsheet's quoted "# key: value" cell
      line_no += extra;
      continue;
    }
    t.header_line = line_no;
    t.delimiter = d;
    t.decimal_comma = t.delimiter == Delimiter::Semicolon;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].text.empty() && c > 0)
        throw ParseError(file, line_no + cells[c].line, cells[c].column, "empty column name in the header");
      t.header.emplace_back(cells[c].text);
      t.header_column.push_back(cells[c].column + (cells[c].quoted ? 1 : 0));
    }
    line_no += extra;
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
    if (quotes.any(line_start, pos)) {  // the slow path: RFC 4180 quoting
      pos = splitQuotedRecord(text, line_start, t.delimiter, file, line_no, cells, scratch, extra, last_length);
      if (!cells.empty() && cells.front().quoted && !cells.front().text.empty() && cells.front().text.front() == '#') {
        line_no += extra;  // a quoted comment
        continue;
      }
    } else {
      splitLine(line, t.delimiter, cells);
      extra = 0;
      last_length = line.size();
    }
    if (cells.size() != ncol) {
      const std::size_t l = cells.size() > ncol ? line_no + cells[ncol].line : line_no + extra;
      const std::size_t col = cells.size() > ncol ? cells[ncol].column : last_length + 1;
      throw ParseError(file, l, col,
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
        throw ParseError(file, line_no + cells[c].line, cells[c].column, reason + " (column '" + t.header[c] + "')");
      }
      t.columns[c].push_back(v);
    }
    t.row_line.push_back(line_no);
    t.row_offset.push_back(line_start);
    line_no += extra;
    if (options.progress && ++rows_since_progress >= 65536) {
      rows_since_progress = 0;
      if (!options.progress(static_cast<double>(pos) / static_cast<double>(text.size()))) throw Cancelled();
    }
  }
  if (t.row_line.empty()) throw ParseError(file, t.header_line, 0, "no data rows after the header");
  return t;
}

}  // namespace jw::io
