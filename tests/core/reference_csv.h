#pragma once
// The reference CSV files of tests/data/ ('#' comments, a header, numbers),
// read with core's table parser (a ParseError naming the line on a bad file);
// the columns by header name.
#include <map>
#include <string>
#include <vector>

#include "core/io/read_options.h"
#include "core/io/text_table.h"

namespace jwtest {

using ReferenceColumns = std::map<std::string, std::vector<double>>;

inline ReferenceColumns readReferenceCsv(const std::string& path) {
  const std::string text = jw::io::readTextFile(path, {});
  const jw::io::TextTable t = jw::io::parseTextTable(text, path, {});
  ReferenceColumns out;
  for (std::size_t c = 0; c < t.header.size(); ++c) out[t.header[c]] = t.columns[c];
  return out;
}

}  // namespace jwtest
