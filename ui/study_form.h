#pragma once
// The study form: rig geometry (crank pivot, crank and rod lengths, guide,
// initial crank angle, ball radius, sensor; an edit re-assembles the whole
// R-S-S-P through study::withRsspGeometry, core/study/rssp_geometry_edit.h),
// mechanism (masses, inertias), clearance joint (clearance, coating material
// and thickness), materials, contact and friction
// models, driver speed and solver settings, each with its unit. An edit is checked
// by core's study reader (the base study and every scheme are built); a refused
// value stays out and the reader's message is shown at the field it names. Every
// accepted edit is a QUndoStack command. "Store as new study" saves the edited
// copy as a variant (the stored study and its runs are never changed).
#include <QByteArray>
#include <QString>
#include <QWidget>

#include <nlohmann/json.hpp>

#include <vector>

class QComboBox;
class QLabel;
class QLineEdit;
class QUndoStack;
class QPushButton;

namespace jw::ui {

class StudyForm : public QWidget {
  Q_OBJECT
 public:
  explicit StudyForm(QWidget* parent = nullptr);

  void setStudy(qint64 studyId, const QString& name, const QByteArray& json);
  // No study (none selected, or the project closed): every field blank and disabled, no
  // closure line or message of the last study, nothing to undo or store. studyId() is 0.
  void clear();
  qint64 studyId() const { return studyId_; }
  QByteArray studyJson() const;  // the edited copy
  QUndoStack* undoStack() const { return undo_; }

  // Test hooks: the editor and error label of the field at JSON pointer `pointer`
  // (e.g. "/joints/C/radial_clearance_m"), or of a rig geometry field
  // ("geometry/crank_length_m", "geometry/rod_length_m", "geometry/crank_pivot_{x,y,z}_m",
  // "geometry/guide_{y,z}_m", "geometry/initial_angle_deg"; "geometry/guide_direction" is read-only).
  QLineEdit* lineEdit(const QString& pointer) const;
  QComboBox* comboBox(const QString& pointer) const;
  QString fieldError(const QString& pointer) const;
  // The read-only closure error line of the rig geometry group.
  QString closureText() const;
  // Applies `text` to the field as if typed and confirmed; false if refused.
  bool editField(const QString& pointer, const QString& text);

 signals:
  void storeRequested(const QString& name, const QByteArray& json);
  // The edited copy changed: a study shown or cleared, an accepted edit, undo or redo (e.g. the 3D
  // mechanism view redraws the geometry being edited).
  void studyChanged();

 private:
  struct Field {
    QString pointer;   // JSON pointer
    QString dotted;    // the study reader's path ("joints.C.radial_clearance_m")
    QString label, unit;
    double scale = 1.0;  // shown = stored * scale
    bool integer = false;
    QStringList choices;  // combo box when not empty ("" = null)
    bool readOnly = false;
    QLineEdit* edit = nullptr;
    QComboBox* combo = nullptr;
    QLabel* error = nullptr;
  };
  friend class SetFieldCommand;
  void build();
  void showValues();
  void showValue(Field& f);
  Field* field(const QString& pointer);
  const Field* field(const QString& pointer) const;
  // Validates `candidate`; empty if fine, else (field pointer or "", message).
  std::pair<QString, QString> validate(const nlohmann::json& candidate) const;
  bool commit(Field& f, const nlohmann::json& value);
  // A rig geometry field ("geometry/..."): the value in m or deg, applied through withRsspGeometry.
  static bool isGeometry(const QString& pointer) { return pointer.startsWith(QLatin1String("geometry/")); }
  bool commitGeometry(Field& f, double value);
  void showGeometryValue(Field& f);
  void refuseAt(Field& f, const QString& why);
  void setValue(const QString& pointer, const nlohmann::json& value);  // no validation (undo/redo)
  void clearErrors();
  static QWidget* fieldWidget(Field& f);  // its line edit or combo box

  qint64 studyId_ = 0;
  QString name_;
  nlohmann::json json_;
  std::vector<Field> fields_;
  QUndoStack* undo_ = nullptr;
  QLabel* title_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* closure_ = nullptr;  // rig geometry: the assembly residual at the initial angle
  QPushButton* store_ = nullptr;
};

}  // namespace jw::ui
