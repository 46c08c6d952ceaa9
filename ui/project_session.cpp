#include "ui/project_session.h"

#include "db/comparison_store.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSqlError>
#include <QSqlQuery>
#include <QStandardPaths>

#include <filesystem>

#include "db/default_project.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/sweep_store.h"

namespace jw::ui {

namespace {

OutlineItem toOutlineItem(const jw::db::ItemSummary& s) {
  return {QString::number(s.id), s.name, s.detail};
}

std::vector<OutlineItem> listOutline(jw::db::Project& p, jw::db::ItemKind kind) {
  std::vector<OutlineItem> out;
  for (const auto& s : jw::db::listItems(p, kind)) out.push_back(toOutlineItem(s));
  return out;
}

}  // namespace

ProjectSession::ProjectSession(std::unique_ptr<jw::db::Project> project)
    : project_(std::move(project)), path_(QFileInfo(project_->path()).absoluteFilePath()) {}

ProjectSession::~ProjectSession() = default;

std::unique_ptr<ProjectSession> ProjectSession::open(const QString& path, bool createIfMissing, QString* error,
                                                     bool* foreignSchema) {
  const QFileInfo info(path);
  if (foreignSchema) *foreignSchema = false;
  try {
    if (!info.exists()) {
      if (!createIfMissing) throw jw::db::DbError(QObject::tr("No such project file: %1").arg(path).toStdString());
      if (!QDir().mkpath(info.absolutePath()))
        throw jw::db::DbError(QObject::tr("Cannot create folder %1").arg(info.absolutePath()).toStdString());
      jw::db::createDefaultProject(info.absoluteFilePath());
    }
    return std::unique_ptr<ProjectSession>(new ProjectSession(jw::db::Project::open(info.absoluteFilePath())));
  } catch (const jw::db::ForeignSchemaError& e) {
    if (error) *error = QString::fromStdString(e.what());
    if (foreignSchema) *foreignSchema = true;
    return nullptr;
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    return nullptr;
  }
}

ProjectOutline ProjectSession::outline() const { return readOutline(*project_, path_); }

ProjectOutline ProjectSession::readOutline(jw::db::Project& p, const QString& path) {
  ProjectOutline out;
  out.projectName = QFileInfo(path).fileName();
  for (const auto& s : jw::db::listItems(p, jw::db::ItemKind::Study)) {
    // The stored study gives the two values the views show (crank speed, shell radius).
    StudyOutline study = studyOutlineFromJson(jw::db::loadStudyJson(p, s.id));
    study.study = toOutlineItem(s);
    study.schemes.clear();
    for (const auto& sc : jw::db::listSchemes(p, s.id)) study.schemes.push_back({sc.key, sc.name, sc.description});
    out.studies.push_back(std::move(study));
  }
  out.experiments = listOutline(p, jw::db::ItemKind::Experiment);
  out.simulations = listOutline(p, jw::db::ItemKind::Simulation);
  out.comparisons = listOutline(p, jw::db::ItemKind::Comparison);
  for (const auto& sw : jw::db::listSweeps(p)) {
    const auto& c = sw.counts;
    QString name = QObject::tr("%1 (%2/%3 done").arg(sw.name).arg(c.done).arg(c.total);
    if (c.failed > 0) name += QObject::tr(", %1 failed").arg(c.failed);
    name += QLatin1Char(')');
    out.sweeps.push_back({QString::number(sw.id), name,
                          QObject::tr("Sweep %1 (%2), created %3: %4 done, %5 failed, %6 pending, %7 running")
                              .arg(sw.id)
                              .arg(sw.design, sw.created_at)
                              .arg(c.done)
                              .arg(c.failed)
                              .arg(c.pending)
                              .arg(c.running)});
  }
  return out;
}

bool ProjectSession::saveCopyAs(const QString& destination, QString* error) const {
  const QFileInfo dest(destination);
  if (dest.absoluteFilePath() == path_) {
    if (error) *error = QObject::tr("The copy would overwrite the open project itself.");
    return false;
  }
  const QString partial =
      dest.absoluteFilePath() + QStringLiteral(".partial-%1").arg(QCoreApplication::applicationPid());
  QFile::remove(partial);  // VACUUM INTO refuses an existing file
  QSqlQuery q(project_->db());
  // VACUUM INTO writes a consistent snapshot, committed WAL content included.
  if (!q.prepare(QStringLiteral("VACUUM INTO ?"))) {
    if (error) *error = q.lastError().text();
    return false;
  }
  q.addBindValue(partial);
  if (!q.exec()) {
    if (error) *error = QObject::tr("Copy failed: %1").arg(q.lastError().text());
    QFile::remove(partial);
    return false;
  }
  std::error_code ec;
  std::filesystem::rename(partial.toStdString(), dest.absoluteFilePath().toStdString(), ec);  // atomic replace
  if (ec) {
    if (error) *error = QObject::tr("Cannot move the copy into place: %1").arg(QString::fromStdString(ec.message()));
    QFile::remove(partial);
    return false;
  }
  return true;
}

ProjectSession::StoredComparison ProjectSession::loadComparison(qint64 id) const {
  StoredComparison c;
  QSqlQuery q(project_->db());
  q.prepare(QStringLiteral("SELECT ifnull(experiment_id, 0), statistics_json FROM comparisons WHERE id = ?"));
  q.addBindValue(id);
  if (!q.exec() || !q.next()) throw jw::db::DbError("no comparison " + std::to_string(id));
  c.experimentId = q.value(0).toLongLong();
  c.statisticsJson = q.value(1).toString().toUtf8();
  c.simulationIds = jw::db::comparisonSimulations(*project_, id);
  return c;
}

QString defaultProjectPath() {
  return QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation))
      .filePath(QStringLiteral("default.jwdb"));
}

}  // namespace jw::ui
