#include "db/measured_import.h"

#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <map>
#include <variant>

#include "core/io/mat_reader.h"
#include "core/io/rig_recording.h"
#include "core/io/text_table.h"
#include "core/io/wear_measurement.h"
#include "db/sql_util.h"

namespace jw::db {

using detail::exec;

namespace {

using Parsed = std::variant<io::RigRecording, io::WearMeasurement>;

// Peeks at the header line to tell a wear layout from a rig CSV.
bool isWearText(const std::string& text, const std::string& file, const io::ReadOptions& opts) {
  // Parse only the first few kilobytes' worth of lines for the header.
  std::string_view head(text);
  std::size_t cut = 0, lines = 0;
  while (cut < head.size() && lines < 64) {
    const auto nl = head.find('\n', cut);
    if (nl == std::string_view::npos) {
      cut = head.size();
      break;
    }
    cut = nl + 1;
    ++lines;
  }
  try {
    io::ReadOptions quiet = opts;
    quiet.progress = {};
    const auto t = io::parseTextTable(head.substr(0, cut), file, quiet);
    return io::isWearHeader(t.header);
  } catch (const io::ParseError&) {
    return false;  // the full parse reports the error with its place
  }
}

Parsed parseFile(const QString& path, const io::ReadOptions& opts) {
  const std::string p = path.toStdString();
  if (io::looksLikeMatFile(p)) return io::readMatFile(p, opts);
  const std::string text = io::readTextFile(p, opts);
  if (isWearText(text, p, opts)) return io::parseWearMeasurement(text, p, opts);
  return io::parseRigCsv(text, p, opts);
}

QString metadataJson(const std::vector<std::pair<std::string, std::string>>& md) {
  QJsonObject o;
  for (const auto& [k, v] : md) o.insert(QString::fromStdString(k), QString::fromStdString(v));
  return QString::fromUtf8(QJsonDocument(o).toJson(QJsonDocument::Compact));
}

std::string metaOf(const std::vector<std::pair<std::string, std::string>>& md, const std::string& key) {
  for (const auto& [k, v] : md)
    if (k == key) return v;
  return {};
}

struct ExperimentKey {
  std::string rig, scheme;
  auto operator<=>(const ExperimentKey&) const = default;
};

}  // namespace

ImportReport importMeasuredFiles(Project& project, const QStringList& files, const ImportOptions& options) {
  if (files.isEmpty()) throw DbError("no files to import");
  auto stopIfCancelled = [&] {
    if (options.cancelled && options.cancelled()) throw io::Cancelled();
  };
  std::vector<Parsed> parsed;
  for (const QString& f : files) {
    stopIfCancelled();
    parsed.push_back(parseFile(f, options.read));  // throws before any write
  }

  ImportReport report;
  QSqlDatabase d = project.db();
  project.transaction([&] {
    std::map<ExperimentKey, qint64> experiments;
    std::map<std::string, qint64> by_scheme;
    auto experimentFor = [&](const std::vector<std::pair<std::string, std::string>>& md, const std::string& file,
                             bool wear) -> qint64 {
      const ExperimentKey key{metaOf(md, "rig"), metaOf(md, "scheme")};
      if (wear) {
        if (auto it = by_scheme.find(key.scheme); it != by_scheme.end()) return it->second;
      } else if (auto it = experiments.find(key); it != experiments.end()) {
        return it->second;
      }
      QString name = options.experiment_name;
      if (name.isEmpty())
        name = key.rig.empty() && key.scheme.empty()
                   ? QFileInfo(QString::fromStdString(file)).completeBaseName()
                   : QString::fromStdString((key.rig.empty() ? std::string("rig") : key.rig) + " scheme " +
                                            (key.scheme.empty() ? std::string("?") : key.scheme));
      exec(d, QStringLiteral("INSERT INTO experiments (project_id, name, rig, scheme, date, operator, notes, "
                             "metadata_json, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)"),
           {project.projectId(), detail::text(name), detail::text(QString::fromStdString(key.rig)),
            detail::text(QString::fromStdString(key.scheme)), detail::text(QString::fromStdString(metaOf(md, "date"))),
            detail::text(QString::fromStdString(metaOf(md, "operator"))),
            detail::text(QString::fromStdString(metaOf(md, "notes"))), metadataJson(md), detail::nowIso()});
      const qint64 id = detail::scalar(d, QStringLiteral("SELECT last_insert_rowid()")).toLongLong();
      report.experiment_ids.push_back(id);
      if (!wear) experiments[key] = id;
      by_scheme.emplace(key.scheme, id);
      return id;
    };
    // Time series first, so wear files of the same scheme find their experiment.
    for (const auto& p : parsed) {
      const auto* rec = std::get_if<io::RigRecording>(&p);
      if (!rec) continue;
      const qint64 exp = experimentFor(rec->metadata, rec->file, false);
      for (const auto& trial : rec->trials) {
        exec(d, QStringLiteral("INSERT INTO trials (experiment_id, number, source_file, angle_source, metadata_json) "
                               "VALUES (?, ?, ?, ?, ?)"),
             {exp, trial.number, QString::fromStdString(rec->file), detail::text(QString::fromStdString(trial.angle_source)),
              metadataJson(rec->metadata)});
        const qint64 tid = detail::scalar(d, QStringLiteral("SELECT last_insert_rowid()")).toLongLong();
        for (const auto& c : trial.channels)
          exec(d, QStringLiteral("INSERT INTO trial_channels (trial_id, name, unit, sample_rate_hz, start_time_s, "
                                 "sample_count, samples) VALUES (?, ?, ?, ?, ?, ?, ?)"),
               {tid, QString::fromStdString(c.name), QString::fromStdString(c.unit), c.sample_rate_hz,
                c.start_time_s, static_cast<qint64>(c.values.size()), detail::encodeFloat64(c.values)});
        ++report.trials;
        report.notes << QStringLiteral("%1: %2, trial %3, %4 samples, angle from %5")
                            .arg(QString::fromStdString(rec->file), QString::fromStdString(rec->format))
                            .arg(trial.number)
                            .arg(trial.channels.front().values.size())
                            .arg(QString::fromStdString(trial.angle_source));
      }
    }
    for (const auto& p : parsed) {
      const auto* w = std::get_if<io::WearMeasurement>(&p);
      if (!w) continue;
      const qint64 exp = experimentFor(w->metadata, w->file, true);
      QJsonObject data;
      const bool regions = w->kind == io::WearMeasurement::Kind::Regions;
      if (regions) {
        QJsonArray arr;
        for (const auto& r : w->regions)
          arr.append(QJsonObject{{"from_deg", r.from_deg}, {"to_deg", r.to_deg}, {"max_depth_m", r.max_depth_m}});
        data.insert("regions", arr);
      } else {
        data.insert("points", static_cast<qint64>(w->height_map.z_m.size()));
        auto toArr = [](const std::vector<double>& v) {
          QJsonArray a;
          for (double x : v) a.append(x);
          return a;
        };
        data.insert("x_m", toArr(w->height_map.x_m));
        data.insert("y_m", toArr(w->height_map.y_m));
        data.insert("z_m", toArr(w->height_map.z_m));
      }
      exec(d, QStringLiteral("INSERT INTO wear_measurements (experiment_id, kind, source_file, metadata_json, data_json, "
                             "max_depth_m) VALUES (?, ?, ?, ?, ?, ?)"),
           {exp, regions ? QStringLiteral("regions") : QStringLiteral("height_map"), QString::fromStdString(w->file),
            metadataJson(w->metadata), QString::fromUtf8(QJsonDocument(data).toJson(QJsonDocument::Compact)),
            w->max_depth_m});
      ++report.wear_measurements;
      report.notes << QStringLiteral("%1: wear %2, max depth %3 m")
                          .arg(QString::fromStdString(w->file), regions ? "regions" : "height map")
                          .arg(w->max_depth_m);
    }
    // A cancel that came while the rows were written: thrown here, the transaction rolls back.
    if (options.read.progress && !options.read.progress(1.0)) throw io::Cancelled();
    stopIfCancelled();
  });
  return report;
}

}  // namespace jw::db
