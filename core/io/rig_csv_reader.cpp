#include "core/io/rig_recording.h"
#include "core/io/text_table.h"

namespace jw::io {

namespace {
struct TableLocator : CellLocator {
  explicit TableLocator(const TextTable& t) : table(t) {}
  std::pair<std::size_t, std::size_t> locate(std::size_t row, std::size_t col) const override {
    return table.cellPosition(row, col);
  }
  const TextTable& table;
};
}  // namespace

RigRecording parseRigCsv(std::string_view text, const std::string& file, const ReadOptions& options) {
  TextTable table = parseTextTable(text, file, options);
  std::vector<RawColumn> cols(table.header.size());
  for (std::size_t c = 0; c < cols.size(); ++c) {
    cols[c].header = table.header[c];
    cols[c].header_line = table.header_line;
    cols[c].header_column = table.header_column[c];
    cols[c].values = std::move(table.columns[c]);
  }
  RigRecording rec = buildRigRecording(file, table.metadata, std::move(cols), TableLocator(table));
  rec.format = "rig CSV";
  return rec;
}

RigRecording readRigCsv(const std::string& path, const ReadOptions& options) {
  const std::string text = readTextFile(path, options);
  return parseRigCsv(text, path, options);
}

}  // namespace jw::io
