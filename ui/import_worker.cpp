#include "ui/import_worker.h"

#include "core/io/mat_reader.h"
#include "core/io/text_table.h"
#include "db/project.h"

namespace jw::ui {

namespace {

bool looksLikeWear(const std::string& text, const std::string& file) {
  try {
    std::string_view head(text);
    std::size_t cut = 0;
    for (int lines = 0; cut < head.size() && lines < 64; ++lines) {
      const auto nl = head.find('\n', cut);
      cut = nl == std::string_view::npos ? head.size() : nl + 1;
    }
    return io::isWearHeader(io::parseTextTable(head.substr(0, cut), file, {}).header);
  } catch (const io::ParseError&) {
    return false;
  }
}

std::optional<io::HeaderLine> headerOf(std::string_view text, const std::string& file, std::size_t rows) {
  try {
    return io::findHeader(text, file, rows);
  } catch (const io::ParseError&) {
    return std::nullopt;  // the reader reports the error with its place
  }
}

}  // namespace

std::vector<FilePreview> previewFiles(const QStringList& files, const ColumnMappings& mappings) {
  std::vector<FilePreview> out;
  for (const QString& path : files) {
    FilePreview fp;
    fp.path = path;
    try {
      const std::string p = path.toStdString();
      if (io::looksLikeMatFile(p)) {
        fp.recording = io::readMatFile(p);
      } else {
        std::string text = io::readTextFile(p, {});
        if (looksLikeWear(text, p)) {
          fp.wear = io::parseWearMeasurement(text, p, {});
        } else {
          const auto h = headerOf(text, p, kMappingPreviewRows);
          if (h) {
            if (auto it = mappings.find(h->text); it != mappings.end()) {
              fp.mapped = true;
              fp.header = *h;
              text = io::applyColumnMapping(text, p, it->second);
            }
          }
          try {
            fp.recording = io::parseRigCsv(text, p, {});
          } catch (const io::ParseError& e) {
            if (h && !fp.mapped && e.line == h->line) {
              fp.needs_mapping = true;
              fp.header = *h;
            }
            throw;
          }
        }
      }
    } catch (const std::exception& e) {
      fp.error = QString::fromStdString(e.what());
    }
    out.push_back(std::move(fp));
  }
  return out;
}

io::ReadOptions mappingReadOptions(const ColumnMappings& mappings) {
  io::ReadOptions o;
  if (mappings.empty()) return o;
  o.rewrite_text = [mappings](std::string& text, const std::string& path) {
    const auto h = headerOf(text, path, 0);
    if (!h) return;
    if (auto it = mappings.find(h->text); it != mappings.end()) text = io::applyColumnMapping(text, path, it->second);
  };
  return o;
}

ImportOutcome importWithMappings(const QString& projectPath, const QStringList& files, const ColumnMappings& mappings,
                                 std::shared_ptr<std::atomic<bool>> cancel, std::function<void(double)> progress) {
  ImportOutcome out;
  try {
    if (*cancel) throw io::Cancelled();
    auto project = db::Project::open(projectPath);
    db::ImportOptions opts;
    opts.read = mappingReadOptions(mappings);
    const double n = std::max<qsizetype>(files.size(), 1);
    int file = -1;  // the text file being read: readTextFile calls rewrite_text once per file
    auto rename = opts.read.rewrite_text;
    opts.read.rewrite_text = [&](std::string& text, const std::string& path) {
      if (*cancel) throw io::Cancelled();  // also between files, where no row progress is reported
      ++file;
      if (progress) progress(file / n);
      if (rename) rename(text, path);
    };
    // The db's progress is per file (every 65536 rows); returning false throws Cancelled.
    opts.read.progress = [&](double f) {
      if (progress) progress((std::max(file, 0) + f) / n);
      return !*cancel;
    };
    opts.cancelled = [&] { return cancel->load(); };  // also right before the commit
    out.report = db::importMeasuredFiles(*project, files, opts);
    out.ok = true;
    if (progress) progress(1.0);
  } catch (const io::Cancelled&) {
    out.cancelled = true;
    out.error = QStringLiteral("import cancelled, nothing stored");
  } catch (const std::exception& e) {
    out.error = QString::fromStdString(e.what());
  }
  return out;
}

}  // namespace jw::ui
