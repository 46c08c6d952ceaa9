#include "core/io/column_mapping.h"

#include <algorithm>
#include <array>

namespace jw::io {

namespace {

bool blank(char c) { return c == ' ' || c == '\t'; }

// End of the record starting at pos: the first line break outside quotes
// (RFC 4180: a doubled quote toggles twice, so plain toggling is exact).
std::size_t recordEnd(std::string_view text, std::size_t pos, bool quotes) {
  bool in = false;
  for (; pos < text.size(); ++pos) {
    const char c = text[pos];
    if (quotes && c == '"') in = !in;
    else if (c == '\n' && !in) return pos;
  }
  return pos;
}

bool unitFits(ColumnRole role, const std::string& u) {
  static const std::array<const char*, 2> time{"s", "ms"}, angle{"deg", "rad"};
  static const std::array<const char*, 3> accel{"m/s^2", "mm/s^2", "g"};
  auto in = [&](const auto& list) { return std::any_of(list.begin(), list.end(), [&](const char* x) { return u == x; }); };
  switch (role) {
    case ColumnRole::Time: return in(time);
    case ColumnRole::Angle: return in(angle);
    case ColumnRole::Acceleration: return in(accel);
    default: return true;  // pulse and trial take any unit; unused is dropped
  }
}

}  // namespace

HeaderLine findHeader(std::string_view text, const std::string& file, std::size_t preview_rows) {
  HeaderLine h;
  std::size_t headerRecordEnd = text.size();  // the header's line end ('\n'), past a CR
  std::size_t pos = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  // The same skip rules as parseTextTable: blank lines, "#" lines as written,
  // and a quoted first cell starting with '#' (a spreadsheet's metadata line).
  while (pos < text.size()) {
    std::size_t b = pos;
    while (b < text.size() && (blank(text[b]) || text[b] == '\r')) ++b;
    if (b < text.size() && text[b] == '\n') {
      pos = b + 1;
      continue;
    }
    if (b < text.size() && text[b] == '#') {
      pos = recordEnd(text, b, false) + 1;
      continue;
    }
    std::size_t q = b + 1;
    while (q < text.size() && blank(text[q])) ++q;
    const bool quoted_meta = b < text.size() && text[b] == '"' && q < text.size() && text[q] == '#';
    const std::size_t end = recordEnd(text, pos, true);
    if (quoted_meta) {
      pos = end + 1;
      continue;
    }
    h.begin = pos;
    h.end = end > pos && text[end - 1] == '\r' ? end - 1 : end;
    headerRecordEnd = end;
    break;
  }
  // Cells, delimiter and line from the text layer itself, on the header and a
  // few rows only (a data row is needed, else it reports "no data rows").
  std::size_t cut = headerRecordEnd;
  for (std::size_t r = 0; r < std::max<std::size_t>(preview_rows, 1) && cut < text.size(); ++r)
    cut = recordEnd(text, cut + 1, true);
  const TextTable t = parseTextTable(text.substr(0, std::min(cut + 1, text.size())), file, {});
  h.text = std::string(text.substr(h.begin, h.end - h.begin));
  h.cells = t.header;
  h.line = t.header_line;
  h.delimiter = t.delimiter;
  for (std::size_t r = 0; r < std::min(preview_rows, t.rows()); ++r) {
    std::vector<double> row;
    for (const auto& c : t.columns) row.push_back(c[r]);
    h.rows.push_back(std::move(row));
  }
  return h;
}

std::string checkColumnMapping(const ColumnMapping& m, std::size_t cells) {
  if (m.columns.size() != cells)
    return "the mapping has " + std::to_string(m.columns.size()) + " columns, the header " + std::to_string(cells);
  int n[6] = {};
  for (std::size_t c = 0; c < m.columns.size(); ++c) {
    const auto& col = m.columns[c];
    ++n[static_cast<int>(col.role)];
    if (!unitFits(col.role, col.unit))
      return "column " + std::to_string(c + 1) + ": unit '" + col.unit + "' does not fit a " + roleName(col.role) + " column";
  }
  auto count = [&](ColumnRole r) { return n[static_cast<int>(r)]; };
  if (count(ColumnRole::Time) != 1) return "choose exactly one time column";
  if (count(ColumnRole::Angle) > 1 || count(ColumnRole::Pulse) > 1 || count(ColumnRole::Trial) > 1)
    return "choose at most one angle, one pulse and one trial column";
  if (count(ColumnRole::Angle) + count(ColumnRole::Pulse) == 0) return "choose an angle or a pulse column";
  if (count(ColumnRole::Acceleration) == 0) return "choose at least one acceleration column";
  return {};
}

std::vector<std::string> mappedHeaderNames(const ColumnMapping& m) {
  static const char* const axes[] = {"x", "y", "z"};
  std::vector<std::string> out;
  int accel = 0;
  for (std::size_t c = 0; c < m.columns.size(); ++c) {
    const auto& col = m.columns[c];
    switch (col.role) {
      case ColumnRole::Time: out.push_back("time[" + col.unit + "]"); break;
      case ColumnRole::Angle: out.push_back("crank_angle[" + col.unit + "]"); break;
      case ColumnRole::Pulse: out.push_back("tach"); break;
      case ColumnRole::Trial: out.push_back("trial"); break;
      case ColumnRole::Acceleration:
        // x, y, z first: the comparison looks for accel_x_mps2 and friends.
        out.push_back("accel_" + (accel < 3 ? std::string(axes[accel]) : std::to_string(accel + 1)) + "[" + col.unit + "]");
        ++accel;
        break;
      case ColumnRole::Unused: out.push_back("unused_" + std::to_string(c + 1)); break;
    }
  }
  return out;
}

std::string applyColumnMapping(std::string_view text, const std::string& file, const ColumnMapping& m) {
  const HeaderLine h = findHeader(text, file);
  if (const std::string why = checkColumnMapping(m, h.cells.size()); !why.empty())
    throw ParseError(file, h.line, 0, "column mapping: " + why);
  const char sep = h.delimiter == Delimiter::Semicolon ? ';'
                   : h.delimiter == Delimiter::Tab    ? '\t'
                   : h.delimiter == Delimiter::Spaces ? ' '
                                                      : ',';
  std::string header;
  for (const std::string& name : mappedHeaderNames(m)) {
    if (!header.empty()) header += sep;
    header += name;  // none of the mapped names holds a delimiter, a blank or a quote
  }
  std::string out;
  out.reserve(text.size() + header.size());
  out.append(text.substr(0, h.begin)).append(header).append(text.substr(h.end));
  return out;
}

const char* roleName(ColumnRole role) {
  switch (role) {
    case ColumnRole::Time: return "time";
    case ColumnRole::Angle: return "angle";
    case ColumnRole::Pulse: return "pulse";
    case ColumnRole::Trial: return "trial";
    case ColumnRole::Acceleration: return "acceleration";
    case ColumnRole::Unused: break;
  }
  return "unused";
}

bool roleFromName(std::string_view name, ColumnRole& role) {
  for (ColumnRole r : {ColumnRole::Unused, ColumnRole::Time, ColumnRole::Angle, ColumnRole::Pulse, ColumnRole::Trial,
                       ColumnRole::Acceleration})
    if (name == roleName(r)) {
      role = r;
      return true;
    }
  return false;
}

}  // namespace jw::io
