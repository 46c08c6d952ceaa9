#include "ui/recent_projects.h"

#include <QFileInfo>
#include <QSettings>

namespace jw::ui {

namespace {
const QString kKey = QStringLiteral("recentProjects");
void store(const QStringList& list) { QSettings().setValue(kKey, list); }
}  // namespace

QStringList recentProjects() { return QSettings().value(kKey).toStringList().mid(0, kMaxRecentProjects); }

void addRecentProject(const QString& path) {
  const QString abs = QFileInfo(path).absoluteFilePath();
  QStringList list = recentProjects();
  list.removeAll(abs);
  list.prepend(abs);
  store(list.mid(0, kMaxRecentProjects));
}

void removeRecentProject(const QString& path) {
  QStringList list = recentProjects();
  list.removeAll(QFileInfo(path).absoluteFilePath());
  store(list);
}

void clearRecentProjects() { store({}); }

}  // namespace jw::ui
