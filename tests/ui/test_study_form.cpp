// The study form: an edit goes through core's study reader and onto the undo stack;
// undo and redo restore the values; a refused value stays out and the reader's
// message is shown at the field it names; the edited copy is stored as a new study.
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QLineEdit>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTreeView>
#include <QUndoStack>
#include <QtTest>

#include <nlohmann/json.hpp>

#include "db/project_items.h"
#include "ui/gl_format.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/study_form.h"

class TestStudyForm : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void editUndoRedo();
  void invalidValueIsRefusedAtTheNamedField();
  void storeAsNewStudy();

 private:
  QTemporaryDir dir_;
  std::unique_ptr<jw::ui::MainWindow> w_;
  jw::ui::StudyForm* form() { return w_->studyForm(); }
  static double at(const QByteArray& json, const char* ptr) {
    return nlohmann::json::parse(json.toStdString()).at(nlohmann::json::json_pointer(ptr)).get<double>();
  }
};

void TestStudyForm::initTestCase() {
  QVERIFY(dir_.isValid());
  QStandardPaths::setTestModeEnabled(true);
  QDir().mkpath("screenshots");
  w_ = std::make_unique<jw::ui::MainWindow>();
  w_->setAutoRunNewProjects(false);
  QVERIFY(w_->openProject(dir_.filePath("form.jwdb"), true));
  QVERIFY(w_->waitForComparison());
  // Selecting the study in the tree loads it into the form.
  QAbstractItemModel* m = w_->projectTree()->model();
  const QModelIndex study = m->index(0, 0, m->index(0, 0));
  w_->projectTree()->setCurrentIndex(study);
  QVERIFY(form()->studyId() > 0);
  w_->show();
  QVERIFY(QTest::qWaitForWindowExposed(w_.get()));
  w_->findChild<QDockWidget*>("studyDock")->raise();
  w_->resizeDocks({w_->findChild<QDockWidget*>("studyDock")}, {460}, Qt::Horizontal);
}

void TestStudyForm::editUndoRedo() {
  QLineEdit* c = form()->lineEdit("/joints/C/radial_clearance_m");
  QVERIFY(c);
  QCOMPARE(c->text(), QStringLiteral("0.25"));  // shown in mm
  // Typed and confirmed like a user: select all, type, Enter.
  c->setFocus();
  c->selectAll();
  QTest::keyClicks(c, "0.3");
  QTest::keyClick(c, Qt::Key_Return);
  QCOMPARE(form()->undoStack()->count(), 1);
  QVERIFY(qFuzzyCompare(at(form()->studyJson(), "/joints/C/radial_clearance_m"), 0.0003));
  QVERIFY(form()->editField("/driver/speed_rpm", "90"));
  QCOMPARE(form()->undoStack()->count(), 2);
  form()->undoStack()->undo();
  QCOMPARE(at(form()->studyJson(), "/driver/speed_rpm"), 60.0);
  form()->undoStack()->undo();
  QVERIFY(qFuzzyCompare(at(form()->studyJson(), "/joints/C/radial_clearance_m"), 0.00025));
  QCOMPARE(c->text(), QStringLiteral("0.25"));
  form()->undoStack()->redo();
  QCOMPARE(c->text(), QStringLiteral("0.3"));
  form()->undoStack()->undo();
}

void TestStudyForm::invalidValueIsRefusedAtTheNamedField() {
  const QByteArray before = form()->studyJson();
  // Clearance larger than the ball: the reader names joints.C.radial_clearance_m.
  QVERIFY(!form()->editField("/joints/C/radial_clearance_m", "12"));
  QVERIFY2(form()->fieldError("/joints/C/radial_clearance_m").contains("joints.C.radial_clearance_m"),
           qPrintable(form()->fieldError("/joints/C/radial_clearance_m")));
  QCOMPARE(form()->lineEdit("/joints/C/radial_clearance_m")->text(), QStringLiteral("0.25"));
  QCOMPARE(form()->studyJson(), before);
  // A zero mass.
  QVERIFY(!form()->editField("/bodies/slider/mass_kg", "0"));
  QVERIFY(form()->fieldError("/bodies/slider/mass_kg").contains("must be positive"));
  // Not a number at all.
  QVERIFY(!form()->editField("/solver/relative_tolerance", "abc"));
  QVERIFY(form()->fieldError("/solver/relative_tolerance").contains("not a number"));
  // A model that needs a coating, on a base study without one: refused, with the reason.
  QVERIFY(!form()->editField("/joints/C/contact/elastic_model", "coating_published"));
  QVERIFY2(form()->fieldError("/joints/C/contact/elastic_model").contains("needs a coating"),
           qPrintable(form()->fieldError("/joints/C/contact/elastic_model")));
  QCOMPARE(form()->studyJson(), before);
  QVERIFY(!form()->editField("/bodies/slider/mass_kg", "0"));
  QTest::qWait(100);
  QVERIFY(w_->grab().save("screenshots/study_form_refused.png"));
}

void TestStudyForm::storeAsNewStudy() {
  QVERIFY(form()->editField("/bodies/slider/mass_kg", "2.1"));
  QVERIFY(form()->editField("/joints/C/coating/material", "ptfe"));  // adds a 0.1 mm coating
  QVERIFY(form()->lineEdit("/joints/C/coating/thickness_m")->isEnabled());
  QCOMPARE(form()->lineEdit("/joints/C/coating/thickness_m")->text(), QStringLiteral("0.1"));
  emit form()->storeRequested("Heavier slider", form()->studyJson());
  const auto studies = jw::db::listItems(w_->session()->project(), jw::db::ItemKind::Study);
  QCOMPARE(studies.size(), size_t(2));
  QCOMPARE(studies.back().name, QStringLiteral("Heavier slider"));
  const QByteArray stored = jw::db::loadStudyJson(w_->session()->project(), studies.back().id);
  QCOMPARE(at(stored, "/bodies/slider/mass_kg"), 2.1);
  QCOMPARE(w_->projectTree()->model()->rowCount(w_->projectTree()->model()->index(0, 0)), 2);
  QVERIFY(w_->grab().save("screenshots/study_form.png"));
}

int main(int argc, char** argv) {
  jw::ui::setDefaultSurfaceFormat();
  QCoreApplication::setOrganizationName("JointWearTest");
  QCoreApplication::setApplicationName("ui_test_study_form");
  QApplication app(argc, argv);
  TestStudyForm t;
  const int rc = QTest::qExec(&t, argc, argv);
  return rc;
}

#include "test_study_form.moc"
