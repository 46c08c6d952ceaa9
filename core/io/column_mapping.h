#pragma once
// Headers mapped by hand (docs/measured-data.md lists it under "Not implemented yet"): for
// a rig file whose column names are not ours (`Zeit;Winkel;Kanal 1`), the user
// says which column is the time, crank angle, pulse, trial or an acceleration
// and in which unit. The mapping renames the header cells to names the rig-CSV
// reader knows; the rows are not touched, so the reader then parses the file as
// usual (delimiter, decimal comma, quoting, errors with line and column).
#include <string>
#include <string_view>
#include <vector>

#include "core/io/text_table.h"

namespace jw::io {

enum class ColumnRole { Unused, Time, Angle, Pulse, Trial, Acceleration };

struct MappedColumn {
  ColumnRole role = ColumnRole::Unused;
  std::string unit;  // time: s, ms; angle: deg, rad; acceleration: m/s^2, mm/s^2, g; else ignored
};

struct ColumnMapping {
  std::vector<MappedColumn> columns;  // one per header cell, in file order
};

// The header of a text table as written, and its first rows.
struct HeaderLine {
  std::string text;                      // the header's bytes (no BOM, no CR/LF): the key of a stored mapping
  std::vector<std::string> cells;        // as the text layer reads them
  std::size_t begin = 0, end = 0;        // byte range of the header record in the text
  std::size_t line = 0;                  // 1-based
  Delimiter delimiter = Delimiter::Comma;
  std::vector<std::vector<double>> rows; // up to preview_rows data rows, rows[r][c]
};

// Finds the header (after BOM, blank and "#" metadata lines, also quoted ones).
// ParseError as the text layer reports it if the head of the file is not a table.
HeaderLine findHeader(std::string_view text, const std::string& file, std::size_t preview_rows = 0);

// "" if m can map a header of `cells` columns: exactly one time column, at most
// one angle, pulse and trial column, an angle or a pulse (or both), at least one
// acceleration, and units the reader accepts for each role. Else why not.
std::string checkColumnMapping(const ColumnMapping& m, std::size_t cells);

// The names m gives: time[s], crank_angle[deg], tach, trial, accel_x[g], accel_y,
// accel_z, then accel_4...; an unused column becomes the unitless channel unused_<column>.
std::vector<std::string> mappedHeaderNames(const ColumnMapping& m);

// text with its header replaced by the mapped names, joined by the file's own
// delimiter. ParseError at the header line if m does not fit (checkColumnMapping).
std::string applyColumnMapping(std::string_view text, const std::string& file, const ColumnMapping& m);

// For storing a mapping: "time", "angle", ... and back (false if unknown).
const char* roleName(ColumnRole role);
bool roleFromName(std::string_view name, ColumnRole& role);

}  // namespace jw::io
