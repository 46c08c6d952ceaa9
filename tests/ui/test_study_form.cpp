// The study form: an edit goes through core's study reader and onto the undo stack;
// undo and redo restore the values; a refused value stays out and the reader's
// message is shown at the field it names; the edited copy is stored as a new study.
#include <QApplication>
#include <QLabel>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QLineEdit>
#include <QPushButton>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTreeView>
#include <QUndoStack>
#include <QtTest>

#include <nlohmann/json.hpp>

#include "core/study/rssp_geometry.h"
#include "db/project_items.h"
#include "db/study_store.h"
#include "ui/gl_format.h"
#include "ui/item_actions.h"
#include "ui/main_window.h"
#include "ui/project_session.h"
#include "ui/project_tree_model.h"
#include "ui/study_form.h"

class TestStudyForm : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void editUndoRedo();
  void invalidValueIsRefusedAtTheNamedField();
  void storeAsNewStudy();
  void duplicateSchemeThenAddTheCoatingGivesScheme3();
  void rigGeometryBuildsTheOtherRig();
  void emptiedWhenItsStudyIsDeletedOrTheProjectCloses();

 private:
  // Blank and disabled everywhere, nothing of the last study left.
  void verifyEmpty();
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

namespace {
// The first difference between two JSON documents ("" if none); numbers equal to 1e-12 relative
// (the form converts shown units back, 0.1 mm -> 1e-4 m, which need not be bit-identical).
std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b, const std::string& at = "") {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y)) ? "" : at + ": " + a.dump() + " vs " + b.dump();
  }
  if (a.type() != b.type()) return at + ": " + a.dump() + " vs " + b.dump();
  if (a.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) return at + "/" + k + ": missing on the right";
      if (auto d = firstDifference(v, b.at(k), at + "/" + k); !d.empty()) return d;
    }
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) return at + "/" + k + ": missing on the left";
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return at + ": sizes differ";
    for (size_t i = 0; i < a.size(); ++i)
      if (auto d = firstDifference(a[i], b[i], at + "/" + std::to_string(i)); !d.empty()) return d;
    return "";
  }
  return a == b ? "" : at + ": " + a.dump() + " vs " + b.dump();
}
}  // namespace

// Issue 6: "Scheme 2 -> Scheme 3 is 'copy, add a coating'". Scheme 2 duplicated as a study of its
// own, then the coating and its contact settings entered in the form and stored: the stored study is
// the reference study's Scheme 3 (resolved from resources/studies/rssp-reference.json by the db layer).
void TestStudyForm::duplicateSchemeThenAddTheCoatingGivesScheme3() {
  jw::db::Project& p = w_->session()->project();
  const qint64 reference = jw::db::listItems(p, jw::db::ItemKind::Study).front().id;
  const std::string referenceJson = jw::db::loadStudyJson(p, reference).toStdString();
  const size_t before = jw::db::listItems(p, jw::db::ItemKind::Study).size();

  const qint64 copy = w_->duplicateSchemeAsStudy(reference, "2");
  QVERIFY(copy > 0);
  QCOMPARE(jw::db::listItems(p, jw::db::ItemKind::Study).size(), before + 1);
  QVERIFY(jw::db::listSchemes(p, copy).empty());  // a study of its own, no schemes
  const auto scheme2 = nlohmann::json::parse(jw::db::schemeStudyJson(referenceJson, "2"));
  const auto stored = nlohmann::json::parse(jw::db::loadStudyJson(p, copy).toStdString());
  QVERIFY2(firstDifference(stored, scheme2).empty(), firstDifference(stored, scheme2).c_str());
  // It is open in the form, selected in the tree.
  QCOMPARE(form()->studyId(), copy);
  QCOMPARE(w_->projectTree()->currentIndex().data(jw::ui::ProjectTreeModel::IdRole).toLongLong(), copy);
  QVERIFY(form()->lineEdit("/joints/C/coating/thickness_m")->text().isEmpty() ||
          !form()->lineEdit("/joints/C/coating/thickness_m")->isEnabled());  // no coating yet

  // Add the coating as a user would, field by field (each checked by the study reader).
  QVERIFY(form()->editField("/joints/C/coating/material", "ptfe"));
  QCOMPARE(form()->lineEdit("/joints/C/coating/thickness_m")->text(), QStringLiteral("0.1"));  // mm
  QVERIFY(form()->editField("/joints/C/contact/elastic_model", "coating_published"));
  QVERIFY(form()->editField("/joints/C/contact/restitution", "0.7"));
  QVERIFY(form()->editField("/joints/C/friction/coefficient", "0.08"));
  QVERIFY(form()->editField("/joints/C/wear/coefficient_m2_per_N", "6.378e-15"));  // scheme 3's calibrated PTFE k
  emit form()->storeRequested("Scheme 2 + PTFE coating", form()->studyJson());

  const auto studies = jw::db::listItems(p, jw::db::ItemKind::Study);
  QCOMPARE(studies.back().name, QStringLiteral("Scheme 2 + PTFE coating"));
  const auto variant = nlohmann::json::parse(jw::db::loadStudyJson(p, studies.back().id).toStdString());
  const auto scheme3 = nlohmann::json::parse(jw::db::schemeStudyJson(referenceJson, "3"));
  QVERIFY2(firstDifference(variant, scheme3).empty(), firstDifference(variant, scheme3).c_str());
  // And not merely scheme 2 unchanged: the coating is there.
  QCOMPARE(variant.at(nlohmann::json::json_pointer("/joints/C/coating/material")).get<std::string>(), std::string("ptfe"));
  QTest::qWait(100);
  QVERIFY(w_->grab().save("screenshots/study_form_scheme3_variant.png"));
}

// Issue 18: a user's own R-S-S-P (crank 70 mm, rod 280 mm, crank pivot (0, 90, 110) mm,
// 50 r/min, clearance 0.20 mm) entered in the dock's rig geometry fields, not as JSON: the
// stored study's geometry (read back by core's reader) is that rig, a rod too short to
// assemble is refused at its field with the reason and stores nothing, undo restores all.
void TestStudyForm::rigGeometryBuildsTheOtherRig() {
  const QByteArray before = form()->studyJson();
  const int n0 = form()->undoStack()->count();
  QVERIFY(form()->lineEdit("geometry/crank_length_m"));
  // The reference rig's drawing, in mm (docs/model.md).
  QCOMPARE(form()->lineEdit("geometry/crank_length_m")->text(), QStringLiteral("80"));
  QCOMPARE(form()->lineEdit("geometry/rod_length_m")->text(), QStringLiteral("300"));
  QCOMPARE(form()->lineEdit("geometry/crank_pivot_y_m")->text(), QStringLiteral("100"));
  QCOMPARE(form()->lineEdit("geometry/crank_pivot_z_m")->text(), QStringLiteral("120"));
  QCOMPARE(form()->lineEdit("geometry/guide_direction")->text(), QStringLiteral("1, 0, 0"));
  QVERIFY(form()->closureText().contains("mm"));

  // Typed like a user for one field, the others through the same path.
  QLineEdit* y = form()->lineEdit("geometry/crank_pivot_y_m");
  y->setFocus();
  y->selectAll();
  QTest::keyClicks(y, "90");
  QTest::keyClick(y, Qt::Key_Return);
  QCOMPARE(form()->undoStack()->count(), n0 + 1);
  QVERIFY(form()->editField("geometry/crank_pivot_z_m", "110"));
  QVERIFY(form()->editField("geometry/crank_length_m", "70"));
  QVERIFY(form()->editField("geometry/rod_length_m", "280"));
  QVERIFY(form()->editField("/driver/speed_rpm", "50"));
  QVERIFY(form()->editField("/joints/C/radial_clearance_m", "0.20"));
  QCOMPARE(form()->undoStack()->count(), n0 + 6);

  nlohmann::json s = nlohmann::json::parse(form()->studyJson().toStdString());
  const jw::rssp::RsspGeometry g = jw::study::readRsspGeometry(s);
  QVERIFY(std::abs(g.crank_pivot_x_m) < 1e-12);
  QVERIFY(std::abs(g.crank_pivot_y_m - 0.09) < 1e-12);
  QVERIFY(std::abs(g.crank_pivot_z_m - 0.11) < 1e-12);
  QVERIFY(std::abs(g.crank_length_m - 0.07) < 1e-12);
  QVERIFY(std::abs(g.rod_length_m - 0.28) < 1e-12);
  QVERIFY(std::abs(g.guide_offset_y_m) < 1e-12 && std::abs(g.guide_offset_z_m) < 1e-12);
  QVERIFY(std::abs(g.crank_angle_offset_rad) < 1e-12);
  // By hand: C on the guide at x = sqrt(L^2 - yB^2 - zB^2), B = (0, 0.09, 0.18); slider and rod centre follow.
  const double xC = std::sqrt(0.28 * 0.28 - 0.09 * 0.09 - 0.18 * 0.18);
  QVERIFY(std::abs(at(form()->studyJson(), "/joints/C/point_m/0") - xC) < 1e-12);
  QVERIFY(std::abs(at(form()->studyJson(), "/bodies/slider/position_m/0") - xC) < 1e-12);
  QVERIFY(std::abs(at(form()->studyJson(), "/bodies/rod/position_m/0") - 0.5 * xC) < 1e-12);
  QCOMPARE(at(form()->studyJson(), "/driver/speed_rpm"), 50.0);
  QVERIFY(std::abs(at(form()->studyJson(), "/joints/C/radial_clearance_m") - 2e-4) < 1e-15);
  QCOMPARE(form()->lineEdit("geometry/crank_length_m")->text(), QStringLiteral("70"));
  QVERIFY2(form()->closureText().contains("mm at the initial crank angle"), qPrintable(form()->closureText()));

  // A rod that cannot reach the guide: refused at its field with the reason, nothing stored.
  const QByteArray good = form()->studyJson();
  QVERIFY(!form()->editField("geometry/rod_length_m", "50"));
  QVERIFY2(form()->fieldError("geometry/rod_length_m").contains("rod length 0.05 m is shorter than"),
           qPrintable(form()->fieldError("geometry/rod_length_m")));
  QVERIFY(form()->fieldError("geometry/rod_length_m").contains("cannot assemble"));
  QCOMPARE(form()->studyJson(), good);
  QCOMPARE(form()->undoStack()->count(), n0 + 6);
  QCOMPARE(form()->lineEdit("geometry/rod_length_m")->text(), QStringLiteral("280"));
  // The guide direction is the frame's x: not editable.
  QVERIFY(!form()->editField("geometry/guide_direction", "0"));
  QCOMPARE(form()->studyJson(), good);

  // The initial crank angle: the crank assembled at 30 deg, the geometry (its closed form) unchanged.
  QVERIFY(form()->editField("geometry/initial_angle_deg", "30"));
  QCOMPARE(at(form()->studyJson(), "/driver/initial_angle_deg"), 30.0);
  const double phi = 30.0 * 3.14159265358979323846 / 180.0;
  QVERIFY(std::abs(at(form()->studyJson(), "/joints/B/point_m/1") - (0.09 - 0.07 * std::sin(phi))) < 1e-12);
  QVERIFY(std::abs(at(form()->studyJson(), "/joints/B/point_m/2") - (0.11 + 0.07 * std::cos(phi))) < 1e-12);
  s = nlohmann::json::parse(form()->studyJson().toStdString());
  QVERIFY(std::abs(jw::study::readRsspGeometry(s).crank_angle_offset_rad) < 1e-12);
  QTest::qWait(100);
  QVERIFY(w_->findChild<QDockWidget*>("studyDock")->grab().save("screenshots/study_form_geometry.png"));

  // Undo restores the study as it was, edit by edit.
  for (int k = 0; k < 7; ++k) form()->undoStack()->undo();
  QCOMPARE(form()->undoStack()->index(), n0);
  QCOMPARE(form()->studyJson(), before);
  QCOMPARE(form()->lineEdit("geometry/crank_length_m")->text(), QStringLiteral("80"));
  QCOMPARE(form()->lineEdit("geometry/initial_angle_deg")->text(), QStringLiteral("0"));
}

void TestStudyForm::verifyEmpty() {
  QCOMPARE(form()->studyId(), qint64(0));
  QVERIFY(!form()->isEnabled());
  for (const char* p : {"geometry/crank_length_m", "geometry/rod_length_m", "/joints/C/radial_clearance_m", "/driver/speed_rpm"}) {
    QVERIFY2(form()->lineEdit(p)->text().isEmpty(), p);
    QVERIFY2(!form()->lineEdit(p)->isEnabled(), p);
  }
  QVERIFY(form()->closureText().isEmpty());
  QCOMPARE(form()->undoStack()->count(), 0);
  QVERIFY(!form()->editField("/driver/speed_rpm", "50"));  // nothing to edit
  QVERIFY(!form()->findChild<QPushButton*>("storeStudy")->isEnabled());
}

// The selected study deleted, then (with another study shown) the project closed: the
// form is emptied each time, and a study selected afterwards fills it again.
void TestStudyForm::emptiedWhenItsStudyIsDeletedOrTheProjectCloses() {
  const qint64 shown = form()->studyId();
  QVERIFY(shown > 0);
  QVERIFY(form()->editField("/driver/speed_rpm", "55"));  // an edit of the study about to go
  QVERIFY(!form()->closureText().isEmpty());
  QString why;
  QVERIFY2(w_->itemActions()->remove(jw::db::ItemKind::Study, shown, true, &why), qPrintable(why));
  verifyEmpty();

  // A study of another project fills it (enabled) again.
  QVERIFY(w_->openProject(dir_.filePath("other.jwdb"), true));
  QVERIFY(w_->waitForComparison());
  QAbstractItemModel* m = w_->projectTree()->model();
  w_->projectTree()->setCurrentIndex(m->index(0, 0, m->index(0, 0)));
  QVERIFY(form()->studyId() > 0);
  QVERIFY(form()->isEnabled() && form()->lineEdit("/driver/speed_rpm")->isEnabled());
  QCOMPARE(form()->lineEdit("geometry/crank_length_m")->text(), QStringLiteral("80"));
  QVERIFY(form()->closureText().contains("mm at the initial crank angle"));

  // Opening another project closes this one: its study goes from the form.
  QVERIFY(w_->openProject(dir_.filePath("third.jwdb"), true));
  verifyEmpty();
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
