// jointwear-cli's command line: unknown options and bad values are usage errors
// (exit 2) naming the option; a bad output path fails before any simulation;
// list / stats / sweep-table --json print one JSON document; every command's
// --help documents every option it accepts, with the exit codes; progress off
// a terminal is plain lines (no '\r'); a build without MPI refuses sweep --mpi.
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <set>

#include <nlohmann/json.hpp>

#include "core/rssp/rssp_closed_form.h"

using json = nlohmann::json;

namespace {
const QString kCli = QStringLiteral(JW_BIN_DIR "/jointwear-cli");
const QString kStudy = QStringLiteral(JW_SOURCE_DIR "/resources/studies/rssp-reference.json");

struct Ran {
  int code = -1;
  QString out, err;
  double seconds = 0;
};

Ran run(const QStringList& args, int timeout_ms = 120000) {
  QProcess p;
  QElapsedTimer t;
  t.start();
  p.start(kCli, args);
  Ran r;
  if (!p.waitForFinished(timeout_ms)) {
    p.kill();
    p.waitForFinished();
    r.err = "timed out";
    return r;
  }
  r.seconds = t.elapsed() / 1000.0;
  r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromLocal8Bit(p.readAllStandardOutput());
  r.err = QString::fromLocal8Bit(p.readAllStandardError());
  return r;
}

QString show(const Ran& r) { return QString("exit %1\nstdout:\n%2\nstderr:\n%3").arg(r.code).arg(r.out, r.err); }

// A small rig recording: 60 r/min, 2 kHz, 8 s after a 1 s start-up, slider acceleration plus a little noise.
QString writeRigCsv(const QString& path) {
  std::ofstream out(path.toStdString());
  out << "# rig: RSSP-1\n# scheme: 2\n# crank_speed_rpm: 60\n# sample_rate_hz: 2000\n# trial: 1\n"
         "time_s,crank_angle_deg,accel_x[m/s^2],accel_y[m/s^2],accel_z[m/s^2]\n";
  const double rate = 2000.0, omega = 2.0 * std::numbers::pi;
  const jw::rssp::RsspGeometry g;
  double angle = 0.0;
  char line[160];
  for (long i = 0; i < static_cast<long>(9 * rate); ++i) {
    const double t = i / rate;
    const double w = omega * std::min(1.0, t / 1.0);
    angle += w / rate;
    const auto k = jw::rssp::sliderKinematics(g, angle, w);
    const double n = 0.01 * std::sin(1234.5 * t);
    std::snprintf(line, sizeof line, "%.4f,%.3f,%.4f,%.4f,%.4f\n", t,
                  std::fmod(angle, 2.0 * std::numbers::pi) * 180.0 / std::numbers::pi, k.a_mps2 + n, n, -n);
    out << line;
  }
  return path;
}

// Command names from `jointwear-cli --help` ("  NAME ..." lines, each followed by its summary).
QStringList commandNames() {
  const Ran r = run({"--help"});
  QStringList names;
  bool inCommands = false;
  for (const QString& line : r.out.split('\n')) {
    if (line.startsWith("Commands:")) {
      inCommands = true;
      continue;
    }
    if (inCommands && line.isEmpty()) break;
    if (inCommands && line.startsWith("  ") && !line.startsWith("   ")) names << line.trimmed().section(' ', 0, 0);
  }
  return names;
}

// The options of `COMMAND --help`'s "Options:" section.
QStringList helpOptions(const QString& help) {
  QStringList opts;
  const int from = help.indexOf("\nOptions:\n");
  const int to = help.indexOf("\nExit codes:", from);
  const QString section = help.mid(from, to - from);
  static const QRegularExpression re(QStringLiteral("^  (?:-h, )?--([a-z0-9-]+)"), QRegularExpression::MultilineOption);
  for (auto it = re.globalMatch(section); it.hasNext();) opts << it.next().captured(1);
  return opts;
}

bool cliHasMpi() { return !run({"--version"}).out.contains("without MPI"); }
}  // namespace

class TestCliArgs : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QVERIFY2(QFileInfo(kCli).isExecutable(), "build the jointwear-cli target"); }

  void unknownOptionIsAUsageError() {
    const Ran r = run({"simulate", kStudy, "--bogus-option", "--out", "x.csv"});
    QVERIFY2(r.code == 2, qPrintable(show(r)));
    QVERIFY2(r.err.contains("--bogus-option"), qPrintable(show(r)));
    QVERIFY2(r.err.contains("Usage: jointwear-cli simulate"), qPrintable(show(r)));
    const Ran c = run({"no-such-command"});
    QCOMPARE(c.code, 2);
  }

  void badNumberNamesTheOption() {
    const Ran r = run({"stats", "/nonexistent.jwdb", "--experiment", "abc"});
    QVERIFY2(r.code == 2, qPrintable(show(r)));
    QVERIFY2(r.err.contains("--experiment expects an integer id, got 'abc'"), qPrintable(show(r)));
    QVERIFY2(!r.err.contains("stoll"), qPrintable(show(r)));
    const Ran s = run({"sweep-table", "/nonexistent.jwdb", "--sweep", "1x"});
    QVERIFY2(s.code == 2 && s.err.contains("--sweep expects an integer id, got '1x'"), qPrintable(show(s)));
    const Ran c = run({"simulate", kStudy, "--cycles", "0", "--out", "x.csv"});
    QVERIFY2(c.code == 2 && c.err.contains("--cycles"), qPrintable(show(c)));
    const Ran t = run({"simulate", kStudy, "--rtol", "fast", "--out", "x.csv"});
    QVERIFY2(t.code == 2 && t.err.contains("--rtol expects a number, got 'fast'"), qPrintable(show(t)));
    const Ran m = run({"simulate", kStudy, "--out"});
    QVERIFY2(m.code == 2 && m.err.contains("--out"), qPrintable(show(m)));
  }

  void badOutputFailsBeforeSimulating() {
    const Ran r = run({"simulate", kStudy, "--scheme", "2", "--cycles", "5", "--out", "/nonexistent-dir/x.csv"});
    QVERIFY2(r.code == 1 || r.code == 2, qPrintable(show(r)));
    QVERIFY2(r.err.contains("/nonexistent-dir/x.csv"), qPrintable(show(r)));
    QVERIFY2(r.seconds < 1.0, qPrintable(QString("took %1 s").arg(r.seconds)));
    const Ran w = run({"wear", "/nonexistent-study.json", "--out", QDir::tempPath() + "/jw-unused"});
    QVERIFY2(w.code == 1 && w.err.contains("/nonexistent-study.json"), qPrintable(show(w)));
    QTemporaryDir dir;
    const Ran e = run({"explain", kStudy, "--scheme", "0", dir.filePath("missing.csv")});
    QVERIFY2(e.code == 1 && e.err.contains("missing.csv") && e.seconds < 1.0, qPrintable(show(e)));
  }

  void jsonOutputs() {
    QTemporaryDir dir;
    const QString project = dir.filePath("p.jwdb");
    const QString csv = writeRigCsv(dir.filePath("trial1.csv"));
    const Ran imp = run({"import", project, csv});
    QVERIFY2(imp.code == 0, qPrintable(show(imp)));

    const Ran l = run({"list", project, "--experiments", "--json"});
    QVERIFY2(l.code == 0, qPrintable(show(l)));
    const json j = json::parse(l.out.toStdString());
    QCOMPARE(j["kind"].get<std::string>(), std::string("experiments"));
    QCOMPARE(j["items"].size(), std::size_t(1));
    QVERIFY(j["items"][0]["id"].get<long long>() > 0);
    QVERIFY(j["items"][0].contains("name"));
    const Ran ls = run({"list", project, "--studies", "--json"});
    QVERIFY2(ls.code == 0, qPrintable(show(ls)));
    QVERIFY(json::parse(ls.out.toStdString())["items"].is_array());

    const QString id = QString::number(j["items"][0]["id"].get<long long>());
    const Ran st = run({"stats", project, "--experiment", id, "--json"});
    QVERIFY2(st.code == 0, qPrintable(show(st)));
    const json s = json::parse(st.out.toStdString());
    QCOMPARE(s["experiments"].size(), std::size_t(1));
    QVERIFY2(s["experiments"][0]["rms_mps2"].is_number(), qPrintable(st.out));
    QVERIFY(s["experiments"][0]["rms_mps2"].get<double>() > 1.0);  // r w^2 scale of the slider
    QVERIFY(s["changes"].empty());
    // Text output unchanged: the table.
    const Ran stText = run({"stats", project, "--experiment", id});
    QVERIFY2(stText.code == 0 && stText.out.contains("rms[m/s^2]"), qPrintable(show(stText)));

    const Ran sw = run({"sweep-table", project, "--json"});
    QVERIFY2(sw.code == 0, qPrintable(show(sw)));
    QVERIFY(json::parse(sw.out.toStdString())["sweeps"].empty());
  }

  void helpDocumentsEveryOption() {
    const QStringList commands = commandNames();
    QVERIFY2(commands.size() >= 12, qPrintable(commands.join(' ')));
    const Ran top = run({"--help"});
    QVERIFY(top.out.contains("Exit codes:"));
    for (const char* code : {"  0 ", "  1 ", "  2 ", "  3 ", "  130 "}) QVERIFY2(top.out.contains(code), code);

    // Options that scripts, tests and the README use (and those the issue found undocumented).
    const std::map<QString, QStringList> known{
        {"simulate", {"scheme", "cycles", "settling", "out", "rtol", "contact-radius-factor", "quiet"}},
        {"wear", {"scheme", "hours", "cycles", "out", "tolerance", "mesh-nodes", "sample-rate", "k-scale", "calibrate",
                  "quiet", "cycle-by-cycle"}},
        {"explain", {"scheme", "json", "channel", "threads", "alpha", "max-effects", "project", "comparison", "simulation", "quiet"}},
        {"sweep", {"project", "jobs", "csv", "heartbeat", "worker-timeout", "mpi", "retry-failed", "quiet"}},
        {"sweep-table", {"sweep", "out", "json"}},
        {"stats", {"experiment", "channel", "points-per-rev", "speed-tolerance", "json"}},
        {"list", {"studies", "experiments", "simulations", "comparisons", "reports", "json"}},
        {"import", {"name", "max-mb"}},
        {"bench", {"study", "scheme", "repeat", "no-reference"}},
        {"benchmark", {"out", "study"}},
        {"demo-project", {"quiet"}},
        {"run-default", {"study"}},
        {"bench-import", {"mb"}},
        {"report", {"comparison", "pdf", "html", "csv", "page", "title", "no-wear-images", "store", "quiet"}}};
    static const QRegularExpression usageOpt(QStringLiteral("--([a-z0-9-]+)"));
    for (const QString& c : commands) {
      const Ran h = run({c, "--help"});
      QVERIFY2(h.code == 0, qPrintable(c + ": " + show(h)));
      QVERIFY2(h.out.startsWith("Usage: jointwear-cli " + c), qPrintable(h.out));
      QVERIFY2(h.out.contains("Exit codes:"), qPrintable(c));
      const QStringList opts = helpOptions(h.out);
      QVERIFY2(opts.contains("help"), qPrintable(c + ": " + h.out));
      // Every option of the usage line, and every known one, has its own help line.
      const QString usage = h.out.section('\n', 0, 0);
      for (auto it = usageOpt.globalMatch(usage); it.hasNext();) {
        const QString o = it.next().captured(1);
        QVERIFY2(opts.contains(o), qPrintable(c + ": --" + o + " in the usage but not in the options"));
      }
      if (auto k = known.find(c); k != known.end())
        for (const QString& o : k->second) QVERIFY2(opts.contains(o), qPrintable(c + ": --" + o + " undocumented"));
      // Every documented option is accepted (not "unknown option"): with --help the parser still runs.
      for (const QString& o : opts) {
        if (o == "help") continue;
        const Ran a = run({c, "--" + o, "1", "--help"});
        QVERIFY2(a.code == 0 && !a.err.contains("unknown option"), qPrintable(c + " --" + o + ": " + show(a)));
      }
    }
    // The "(default: ...)" of an option with one.
    const Ran s = run({"simulate", "--help"});
    QVERIFY2(s.out.contains(QRegularExpression("--cycles <K>\\s+Crank cycles recorded after settling \\(default: ")),
             qPrintable(s.out));
  }

  void progressOffATerminalHasNoCarriageReturn() {
    QTemporaryDir dir;
    // Scheme 2, enough cycles for a few seconds (progress lines start after the first second).
    const Ran r = run({"simulate", kStudy, "--scheme", "2", "--cycles", "30", "--settling", "0", "--out", dir.filePath("s.csv")});
    QVERIFY2(r.code == 0, qPrintable(show(r)));
    QVERIFY2(!r.err.contains('\r') && !r.out.contains('\r'), qPrintable(show(r)));
    if (r.seconds > 2.0) {
      static const QRegularExpression line(QStringLiteral("^simulate .*: \\d+ % done, \\d+ s left$"),
                                           QRegularExpression::MultilineOption);
      QVERIFY2(r.err.contains(line), qPrintable(show(r)));
    }
    QVERIFY(QFile::exists(dir.filePath("s.csv")));
  }

  void cleanProjectListsThenRemovesATriggerAfterABackup() {
    QTemporaryDir dir;
    const QString project = dir.filePath("shared.jwdb");
    const Ran imp = run({"import", project, writeRigCsv(dir.filePath("trial1.csv"))});
    QVERIFY2(imp.code == 0, qPrintable(show(imp)));
    {
      QSqlDatabase d = QSqlDatabase::addDatabase("QSQLITE", "hostile");
      d.setDatabaseName(project);
      QVERIFY(d.open());
      QVERIFY(QSqlQuery(d).exec("CREATE TRIGGER wipe AFTER INSERT ON trials BEGIN DELETE FROM experiments; END"));
      d.close();
    }
    QSqlDatabase::removeDatabase("hostile");
    const Ran refused = run({"list", project, "--experiments"});
    QVERIFY2(refused.code == 1 && refused.err.contains("wipe"), qPrintable(show(refused)));
    const Ran listed = run({"clean-project", project});
    QVERIFY2(listed.code == 1 && listed.out.contains("trigger 'wipe'"), qPrintable(show(listed)));
    QVERIFY(!QFile::exists(project + ".before-cleanup.bak"));  // without --yes nothing is written
    const Ran cleaned = run({"clean-project", project, "--yes"});
    QVERIFY2(cleaned.code == 0, qPrintable(show(cleaned)));
    QVERIFY(QFile::exists(project + ".before-cleanup.bak"));
    const Ran after = run({"list", project, "--experiments"});
    QVERIFY2(after.code == 0 && after.out.count('\n') == 1, qPrintable(show(after)));
  }

  void mpiRefusedWithoutMpi() {
    if (cliHasMpi()) QSKIP("this jointwear-cli has MPI");
    QTemporaryDir dir;
    const Ran r = run({"sweep", JW_SOURCE_DIR "/resources/sweeps/clearance-speed-contact.json", "--project",
                       dir.filePath("p.jwdb"), "--mpi"});
    QVERIFY2(r.code == 1 && r.err.contains("built without MPI"), qPrintable(show(r)));
  }
};

QTEST_GUILESS_MAIN(TestCliArgs)
#include "test_cli_args.moc"
