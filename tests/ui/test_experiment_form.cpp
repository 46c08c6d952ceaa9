// Experiment setup: a new experiment is created with its fields checked (a bad
// one is named and nothing is stored); in the form every confirmed edit is written
// to the project and undone/redone through the QUndoStack; a refused value stays
// out with the reason at its field; an imported date in another format does not
// block editing another field.
#include <QAction>
#include <QApplication>
#include <QDate>
#include <QStandardPaths>
#include <QLineEdit>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>

#include "db/default_project.h"
#include "db/experiment_store.h"
#include "db/project.h"
#include "db/project_items.h"
#include "db/study_store.h"
#include "ui/experiment_form.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"

class TestExperimentForm : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void newExperimentIsCheckedBeforeStoring();
  void editsAreStoredAndUndoable();
  void refusedValueStaysOutWithReason();
  void importedDateDoesNotBlockOtherEdits();
  void workbenchCreatesAndEditsAnExperiment();

 private:
  QTemporaryDir dir_;
  QString path_;
  std::unique_ptr<jw::db::Project> p_;
  qint64 id_ = 0;
  jw::db::ExperimentInfo stored() { return jw::db::loadExperiment(*p_, id_); }
};

void TestExperimentForm::initTestCase() {
  QVERIFY(dir_.isValid());
  path_ = dir_.filePath("setup.jwdb");
  p_ = jw::db::Project::open(path_);
  jw::db::addStudy(*p_, "reference", jw::db::referenceStudyJson());  // schemes 0-3
}

void TestExperimentForm::newExperimentIsCheckedBeforeStoring() {
  const size_t before = jw::db::listItems(*p_, jw::db::ItemKind::Experiment).size();
  jw::db::ExperimentInfo s;
  s.name = "  ";
  QVERIFY_THROWS_EXCEPTION(jw::db::DbError, jw::db::addExperiment(*p_, s));
  s.name = "RSSP-1 scheme 2, December";
  s.date = "13/12/2026";
  try {
    jw::db::addExperiment(*p_, s);
    QFAIL("a non-ISO date was accepted");
  } catch (const jw::db::DbError& e) {
    QVERIFY2(QString(e.what()).contains("experiment date"), e.what());
  }
  s.date = "2026-12-13";
  s.scheme = "7";
  QVERIFY_THROWS_EXCEPTION(jw::db::DbError, jw::db::addExperiment(*p_, s));
  QCOMPARE(jw::db::listItems(*p_, jw::db::ItemKind::Experiment).size(), before);  // nothing stored
  s.scheme = "2";
  s.rig = "RSSP-1";
  id_ = jw::db::addExperiment(*p_, s);
  QVERIFY(id_ > 0);
  const auto e = stored();
  QCOMPARE(e.name, s.name);
  QCOMPARE(e.scheme, QString("2"));
  QCOMPARE(e.date, QString("2026-12-13"));
  QVERIFY(jw::db::listTrials(*p_, id_).empty());
}

void TestExperimentForm::editsAreStoredAndUndoable() {
  jw::ui::ExperimentForm f;
  f.setExperiment(p_.get(), id_);
  QVERIFY(f.isEnabled());
  QCOMPARE(f.lineEdit("rig")->text(), QString("RSSP-1"));
  QSignalSpy changed(&f, &jw::ui::ExperimentForm::experimentChanged);
  QVERIFY(f.editField("rig", "RSSP-2"));
  QVERIFY(f.editField("operator", "A. Tester"));
  QCOMPARE(stored().rig, QString("RSSP-2"));
  QCOMPARE(stored().operator_name, QString("A. Tester"));
  QCOMPARE(f.undoStack()->count(), 2);
  f.undoStack()->undo();
  QCOMPARE(stored().operator_name, QString(""));
  QCOMPARE(f.lineEdit("operator")->text(), QString(""));
  f.undoStack()->undo();
  QCOMPARE(stored().rig, QString("RSSP-1"));
  f.undoStack()->redo();
  QCOMPARE(stored().rig, QString("RSSP-2"));
  QCOMPARE(f.lineEdit("rig")->text(), QString("RSSP-2"));
  QVERIFY(changed.count() >= 5);
  // Typing and pressing Enter goes the same way.
  f.show();
  QVERIFY(QTest::qWaitForWindowExposed(&f));
  QLineEdit* notes = f.lineEdit("notes");
  notes->clear();
  QTest::keyClicks(notes, "accelerometer on the slider top");
  QTest::keyClick(notes, Qt::Key_Return);
  QCOMPARE(stored().notes, QString("accelerometer on the slider top"));
  QDir().mkpath("screenshots");
  QVERIFY(f.grab().save("screenshots/experiment_form.png"));
}

void TestExperimentForm::refusedValueStaysOutWithReason() {
  jw::ui::ExperimentForm f;
  f.setExperiment(p_.get(), id_);
  const auto before = stored();
  QVERIFY(!f.editField("date", "2026-02-30"));  // no 30 February
  QVERIFY2(f.fieldError("date").contains("YYYY-MM-DD"), qPrintable(f.fieldError("date")));
  QCOMPARE(f.lineEdit("date")->text(), before.date);
  QVERIFY(!f.editField("scheme", "7"));
  QVERIFY2(f.fieldError("scheme").contains("'7'"), qPrintable(f.fieldError("scheme")));
  QVERIFY(!f.editField("name", ""));
  QVERIFY(!f.fieldError("name").isEmpty());
  const auto after = stored();
  QCOMPARE(after.date, before.date);
  QCOMPARE(after.scheme, before.scheme);
  QCOMPARE(after.name, before.name);
  QCOMPARE(f.undoStack()->count(), 0);
  QVERIFY(f.editField("date", "2026-12-14"));  // a good value clears the error
  QVERIFY(f.fieldError("date").isEmpty());
}

void TestExperimentForm::importedDateDoesNotBlockOtherEdits() {
  QSqlQuery q(p_->db());
  q.prepare("UPDATE experiments SET date = '01.12.2026' WHERE id = ?");  // as a rig file may write it
  q.addBindValue(id_);
  QVERIFY(q.exec());
  jw::ui::ExperimentForm f;
  f.setExperiment(p_.get(), id_);
  QVERIFY(f.editField("notes", "second run"));
  QCOMPARE(stored().notes, QString("second run"));
  QCOMPARE(stored().date, QString("01.12.2026"));
  jw::db::ExperimentInfo missing = stored();
  missing.id = 99999;
  QVERIFY_THROWS_EXCEPTION(jw::db::DbError, jw::db::updateExperimentSetup(*p_, missing));
}

void TestExperimentForm::workbenchCreatesAndEditsAnExperiment() {
  QStandardPaths::setTestModeEnabled(true);
  jw::ui::MainWindow w;
  w.setAutoRunNewProjects(false);
  QVERIFY(w.openProject(dir_.filePath("workbench.jwdb"), true));
  QVERIFY(w.findChild<QAction*>("newExperimentAction"));
  const qint64 id = w.newExperiment("Bench run, December");
  QVERIFY(id > 0);
  QCOMPARE(w.experimentForm()->experimentId(), id);
  QVERIFY(w.experimentForm()->editField("operator", "B. Tester"));
  auto p = jw::db::Project::open(dir_.filePath("workbench.jwdb"));
  const auto e = jw::db::loadExperiment(*p, id);
  QCOMPARE(e.name, QString("Bench run, December"));
  QCOMPARE(e.operator_name, QString("B. Tester"));
  QCOMPARE(e.date, QDate::currentDate().toString(Qt::ISODate));
  // Opening another project clears the form (it must not point into the closed one).
  QVERIFY(w.openProject(path_, false));
  QCOMPARE(w.experimentForm()->experimentId(), qint64(0));
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_experiment_form");
  QApplication app(argc, argv);
  TestExperimentForm t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_experiment_form.moc"
