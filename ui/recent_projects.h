#pragma once
// The "Open Recent" list, kept in QSettings, newest first.
#include <QStringList>

namespace jw::ui {

inline constexpr int kMaxRecentProjects = 8;

QStringList recentProjects();
// Moves `path` to the front, drops duplicates, keeps kMaxRecentProjects.
void addRecentProject(const QString& path);
void removeRecentProject(const QString& path);
void clearRecentProjects();

}  // namespace jw::ui
