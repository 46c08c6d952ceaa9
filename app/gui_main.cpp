// jointwear: the workbench GUI. Usage: jointwear [FILE.jwdb | --project PATH] [--help] [--version]
#include <QApplication>
#include <QCommandLineParser>
#include <QIcon>
#include <QMessageBox>
#include <QTimer>

#include <cstdio>
#include <cstring>

#include "jw/version.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/project_session.h"

namespace {

const char* const kUsage =
    "Usage: jointwear [FILE.jwdb | --project PATH]\n"
    "JointWear workbench: clearance spherical joint dynamics, wear prediction and test-rig comparison.\n"
    "\n"
    "  FILE.jwdb       open the project file FILE.jwdb (as a file manager does)\n"
    "  --project PATH  open the project file PATH (created with the reference study if missing);\n"
    "                  default: default.jwdb in the application data folder\n"
    "  -h, --help      show this help and exit\n"
    "  -v, --version   show the version and exit\n";

}  // namespace

int main(int argc, char** argv) {
  // --help and --version must work without a display, so they are answered before
  // QApplication (which needs one) exists.
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (!std::strcmp(argv[i], "--version") || !std::strcmp(argv[i], "-v")) {
      std::printf("jointwear %s\n", jw::kVersion);
      return 0;
    }
  }

  QCoreApplication::setOrganizationName(QStringLiteral("JointWear"));
  QCoreApplication::setApplicationName(QStringLiteral("jointwear"));
  QCoreApplication::setApplicationVersion(QString::fromLatin1(jw::kVersion));
  // VTK inside QOpenGLWidget needs this format, and it must be the default before
  // QApplication creates the shared context.
  jw::ui::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QApplication::setApplicationDisplayName(QStringLiteral("JointWear"));
  QApplication::setWindowIcon(QIcon(QStringLiteral(":/icons/jointwear.svg")));
  QGuiApplication::setDesktopFileName(QStringLiteral("jointwear"));  // ties the window to jointwear.desktop

  // Parsed after QApplication so Qt's own options (-platform, -style, ...) are removed.
  QCommandLineParser parser;
  const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file to open."),
                                   QStringLiteral("PATH"));
  parser.addOption(project);
  QString why = parser.parse(QApplication::arguments()) ? QString() : parser.errorText();
  if (why.isEmpty() && parser.positionalArguments().size() > 1)
    why = QStringLiteral("give one project file, not %1").arg(parser.positionalArguments().size());
  if (why.isEmpty() && parser.positionalArguments().size() == 1 && parser.isSet(project))
    why = QStringLiteral("give the project file either as FILE.jwdb or with --project, not both");
  if (!why.isEmpty()) {
    std::fprintf(stderr, "jointwear: %s\n%s", qPrintable(why), kUsage);
    return 2;
  }
  // A file given by name (a file manager's "Open with") must exist: only the
  // default project and --project are created when missing.
  const bool named = parser.positionalArguments().size() == 1;
  const QString path = named                  ? parser.positionalArguments().front()
                       : parser.isSet(project) ? parser.value(project)
                                               : jw::ui::defaultProjectPath();

  jw::ui::MainWindow window;
  window.restoreWindowLayout();
  QString error;
  bool foreignSchema = false;
  const bool opened = window.openProject(path, /*createIfMissing=*/!named, &error, &foreignSchema);
  window.show();
  if (!opened) {
    QTimer::singleShot(0, &window, [&window, error, path, foreignSchema] {
      if (foreignSchema)
        window.offerSchemaCleanup(path, error);
      else
        QMessageBox::warning(&window, QStringLiteral("JointWear"), error);
    });
  }
  return QApplication::exec();
}
