#pragma once
// An open project file as the GUI sees it: its path, the outline for the tree, and a
// safe "save a copy" (Save As). The only ui file that talks to the project database.
#include <QString>

#include <memory>
#include <vector>

#include <QByteArray>

#include "ui/project_outline.h"

namespace jw::db {
class Project;
}

namespace jw::ui {

class ProjectSession {
 public:
  // Opens `path` (migrating an older file); if it does not exist and `createIfMissing`,
  // creates it as a new project holding the reference study. Returns null and sets `error` on failure;
  // `foreignSchema` tells a file refused for objects JointWear did not make (db::ForeignSchemaError),
  // which db::Project::removeUnknownObjects() can clean.
  static std::unique_ptr<ProjectSession> open(const QString& path, bool createIfMissing, QString* error,
                                              bool* foreignSchema = nullptr);
  ~ProjectSession();
  ProjectSession(const ProjectSession&) = delete;
  ProjectSession& operator=(const ProjectSession&) = delete;

  const QString& path() const { return path_; }
  ProjectOutline outline() const;  // reads the GUI thread's connection
  // The outline of the project file at `path` through `project` (any thread's own
  // connection): what workers read so that the GUI thread does not wait on the database.
  static ProjectOutline readOutline(jw::db::Project& project, const QString& path);

  // Writes a consistent copy of the project to `destination` (replacing it): the copy is
  // made next to it under a temporary name by SQLite (VACUUM INTO) and renamed into place
  // only once complete, so `destination` is never a half-written file.
  bool saveCopyAs(const QString& destination, QString* error) const;

  // The GUI thread's connection (workers open their own).
  jw::db::Project& project() const { return *project_; }
  // A stored comparison: its experiment (0: none), simulations and statistics JSON.
  struct StoredComparison {
    qint64 experimentId = 0;
    std::vector<qint64> simulationIds;
    QByteArray statisticsJson;
  };
  StoredComparison loadComparison(qint64 comparisonId) const;

 private:
  explicit ProjectSession(std::unique_ptr<jw::db::Project> project);
  std::unique_ptr<jw::db::Project> project_;
  QString path_;
};

// The project opened when none is given: <AppDataLocation>/default.jwdb.
QString defaultProjectPath();

}  // namespace jw::ui
