#include "ui/study_form.h"

#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QToolButton>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "core/study/rssp_geometry.h"
#include "core/study/rssp_geometry_edit.h"
#include "core/study/study.h"

namespace jw::ui {

using nlohmann::json;

class SetFieldCommand : public QUndoCommand {
 public:
  SetFieldCommand(StudyForm* form, QString pointer, json before, json after, const QString& text)
      : QUndoCommand(text), form_(form), pointer_(std::move(pointer)), before_(std::move(before)), after_(std::move(after)) {}
  void redo() override { form_->setValue(pointer_, after_); }
  void undo() override { form_->setValue(pointer_, before_); }

 private:
  StudyForm* form_;
  QString pointer_;
  json before_, after_;
};

StudyForm::StudyForm(QWidget* parent) : QWidget(parent) {
  undo_ = new QUndoStack(this);
  build();
}

void StudyForm::build() {
  auto num = [](QString ptr, QString dotted, QString label, QString unit, double scale = 1.0, bool integer = false) {
    Field f;
    f.pointer = std::move(ptr);
    f.dotted = std::move(dotted);
    f.label = std::move(label);
    f.unit = std::move(unit);
    f.scale = scale;
    f.integer = integer;
    return f;
  };
  auto choice = [](QString ptr, QString dotted, QString label, QStringList choices) {
    Field f;
    f.pointer = std::move(ptr);
    f.dotted = std::move(dotted);
    f.label = std::move(label);
    f.choices = std::move(choices);
    return f;
  };
  struct Group {
    QString title;
    std::vector<Field> fields;
    bool geometry = false;
  };
  std::vector<Group> groups;
  // The rig's own dimensions (docs/model.md, "Frame, bodies, joints"): each
  // edit re-assembles the R-S-S-P (points A-D, body positions and frames)
  // through study::withRsspGeometry; x is the guide by the frame's definition.
  Group geo{tr("Rig geometry"), {}, true};
  for (const char* c : {"x", "y", "z"})
    geo.fields.push_back(num(QStringLiteral("geometry/crank_pivot_%1_m").arg(QLatin1String(c)), "geometry.crank_pivot",
                             tr("crank pivot A %1").arg(QLatin1String(c)), "mm", 1e3));
  geo.fields.push_back(num("geometry/crank_length_m", "geometry.crank_length", tr("crank length AB"), "mm", 1e3));
  geo.fields.push_back(num("geometry/rod_length_m", "geometry.rod_length", tr("rod length BC"), "mm", 1e3));
  {
    Field dir = num("geometry/guide_direction", "geometry.guide_direction", tr("guide direction"), "–");
    dir.readOnly = true;
    geo.fields.push_back(dir);
  }
  geo.fields.push_back(num("geometry/guide_y_m", "geometry.guide", tr("guide point y"), "mm", 1e3));
  geo.fields.push_back(num("geometry/guide_z_m", "geometry.guide", tr("guide point z"), "mm", 1e3));
  geo.fields.push_back(num("geometry/initial_angle_deg", "geometry.initial_angle", tr("initial crank angle"), "deg"));
  geo.fields.push_back(num("/joints/C/ball_radius_m", "joints.C.ball_radius_m", tr("ball radius R1"), "mm", 1e3));
  // The study format's sensor sits at its body's centre of mass: body and axis, no position.
  geo.fields.push_back(choice("/sensor/body", "sensor.body", tr("sensor body"), {"slider", "rod", "crank"}));
  for (int k = 0; k < 3; ++k)
    geo.fields.push_back(num(QStringLiteral("/sensor/axis/%1").arg(k), "sensor.axis",
                             tr("sensor axis %1").arg(QLatin1Char("xyz"[k])), "–"));
  groups.push_back(geo);
  Group mech{tr("Mechanism"), {}};
  for (const char* b : {"crank", "rod", "slider"}) {
    const QString B = QString::fromLatin1(b);
    mech.fields.push_back(num("/bodies/" + B + "/mass_kg", "bodies." + B + ".mass_kg", tr("%1 mass").arg(B), "kg"));
    const char* axes[] = {"Ixx", "Iyy", "Izz"};
    for (int k = 0; k < 3; ++k)
      mech.fields.push_back(num(QStringLiteral("/bodies/%1/inertia_kgm2/%2").arg(B).arg(k), "bodies." + B + ".inertia_kgm2",
                                tr("%1 %2").arg(B, QLatin1String(axes[k])), "kg·m²"));
  }
  groups.push_back(mech);
  groups.push_back({tr("Clearance joint C"),
                    {num("/joints/C/radial_clearance_m", "joints.C.radial_clearance_m", tr("radial clearance c"), "mm", 1e3),
                     choice("/joints/C/ball_material", "joints.C.ball_material", tr("ball material"), {"steel", "ptfe"}),
                     choice("/joints/C/shell_material", "joints.C.shell_material", tr("shell material"), {"steel", "ptfe"}),
                     num("/joints/C/substrate_thickness_m", "joints.C.substrate_thickness_m", tr("shell substrate l_s"), "mm", 1e3),
                     choice("/joints/C/coating/material", "joints.C.coating", tr("coating material"), {"", "ptfe", "steel"}),
                     num("/joints/C/coating/thickness_m", "joints.C.coating.thickness_m", tr("coating thickness l_c"), "mm", 1e3)}});
  Group mats{tr("Materials"), {}};
  for (const char* m : {"steel", "ptfe"}) {
    const QString M = QString::fromLatin1(m);
    mats.fields.push_back(num("/materials/" + M + "/youngs_modulus_Pa", "materials." + M + ".youngs_modulus_Pa",
                              tr("%1 Young's modulus E").arg(M), "GPa", 1e-9));
    mats.fields.push_back(num("/materials/" + M + "/poisson_ratio", "materials." + M + ".poisson_ratio",
                              tr("%1 Poisson ratio ν").arg(M), "–"));
    mats.fields.push_back(num("/materials/" + M + "/hardness_Pa", "materials." + M + ".hardness_Pa",
                              tr("%1 hardness H").arg(M), "GPa", 1e-9));
  }
  groups.push_back(mats);
  groups.push_back({tr("Contact and friction"),
                    {choice("/joints/C/contact/elastic_model", "joints.C.contact.elastic_model", tr("normal force model"),
                            {"hertz", "elastic_foundation", "coating_published", "coating_foundation"}),
                     choice("/joints/C/contact/damping_model", "joints.C.contact.damping_model", tr("damping model"),
                            {"flores", "lankarani_nikravesh", "hu_guo", "none"}),
                     num("/joints/C/contact/restitution", "joints.C.contact.restitution", tr("restitution cr"), "–"),
                     num("/joints/C/contact/impact_velocity_floor_mps", "joints.C.contact.impact_velocity_floor_mps",
                         tr("impact velocity floor v0"), "mm/s", 1e3),
                     choice("/joints/C/friction/model", "joints.C.friction.model", tr("friction model"), {"ambrosio", "none"}),
                     num("/joints/C/friction/coefficient", "joints.C.friction.coefficient", tr("friction coefficient μ"), "–"),
                     num("/joints/C/wear/coefficient_m2_per_N", "joints.C.wear", tr("wear coefficient k"), "m²/N")}});
  groups.push_back({tr("Driver and solver"),
                    {num("/driver/speed_rpm", "driver.speed_rpm", tr("crank speed"), "r/min"),
                     num("/solver/relative_tolerance", "solver.relative_tolerance", tr("relative tolerance"), "–"),
                     num("/solver/max_step_s", "solver.max_step_s", tr("max step"), "ms", 1e3),
                     num("/solver/settling_cycles", "solver.settling_cycles", tr("settling cycles"), "cycles", 1.0, true),
                     num("/solver/cycles", "solver.cycles", tr("recorded cycles"), "cycles", 1.0, true),
                     num("/outputs/sample_rate_hz", "outputs.sample_rate_hz", tr("output sample rate"), "Hz")}});

  auto* inner = new QWidget;
  auto* innerLayout = new QVBoxLayout(inner);
  innerLayout->setContentsMargins(4, 4, 4, 4);
  for (Group& g : groups) {
    auto* box = new QGroupBox(g.title);
    auto* form = new QFormLayout(box);
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    form->setVerticalSpacing(2);
    for (Field& f : g.fields) {
      auto* row = new QWidget;
      auto* v = new QVBoxLayout(row);
      v->setContentsMargins(0, 0, 0, 0);
      v->setSpacing(0);
      auto* h = new QHBoxLayout;
      h->setContentsMargins(0, 0, 0, 0);
      const QString ptr = f.pointer;
      if (f.choices.isEmpty()) {
        f.edit = new QLineEdit;
        f.edit->setObjectName(ptr);
        f.edit->setToolTip(f.dotted);
        if (f.readOnly) {
          f.edit->setReadOnly(true);
          f.edit->setToolTip(tr("The guide is world x: the frame is defined by it (docs/model.md)."));
        }
        h->addWidget(f.edit, 1);
        connect(f.edit, &QLineEdit::editingFinished, this, [this, ptr] {
          Field* fl = field(ptr);
          if (fl && fl->edit->isModified()) {
            fl->edit->setModified(false);
            editField(ptr, fl->edit->text());
          }
        });
      } else {
        f.combo = new QComboBox;
        f.combo->setObjectName(ptr);
        for (const QString& c : f.choices) f.combo->addItem(c.isEmpty() ? tr("(none)") : c, c);
        h->addWidget(f.combo, 1);
        connect(f.combo, &QComboBox::activated, this, [this, ptr](int i) {
          Field* fl = field(ptr);
          if (fl) editField(ptr, fl->combo->itemData(i).toString());
        });
      }
      auto* unit = new QLabel(f.unit);
      unit->setMinimumWidth(44);
      h->addWidget(unit);
      v->addLayout(h);
      f.error = new QLabel;
      f.error->setWordWrap(true);
      f.error->setStyleSheet(QStringLiteral("color: #b00020;"));
      f.error->hide();
      v->addWidget(f.error);
      form->addRow(f.label, row);
      fields_.push_back(f);
    }
    if (g.geometry) {
      closure_ = new QLabel;
      closure_->setObjectName(QStringLiteral("rigGeometryClosure"));
      closure_->setWordWrap(true);
      closure_->setToolTip(tr("Largest distance of joints B and C from where the closed form of this geometry puts "
                              "them at the initial crank angle"));
      form->addRow(tr("closure error"), closure_);
    }
    innerLayout->addWidget(box);
  }
  innerLayout->addStretch(1);
  auto* scroll = new QScrollArea;
  scroll->setWidget(inner);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);

  title_ = new QLabel(tr("Select a study in the project tree."));
  title_->setWordWrap(true);
  QFont tf = title_->font();
  tf.setBold(true);
  title_->setFont(tf);
  status_ = new QLabel;
  status_->setWordWrap(true);
  auto* undoBtn = new QToolButton;
  undoBtn->setDefaultAction(undo_->createUndoAction(this, tr("Undo")));
  undoBtn->defaultAction()->setShortcut(QKeySequence::Undo);
  undoBtn->defaultAction()->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  auto* redoBtn = new QToolButton;
  redoBtn->setDefaultAction(undo_->createRedoAction(this, tr("Redo")));
  redoBtn->defaultAction()->setShortcut(QKeySequence::Redo);
  redoBtn->defaultAction()->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  addAction(undoBtn->defaultAction());
  addAction(redoBtn->defaultAction());
  store_ = new QPushButton(tr("Store as new study…"));
  store_->setObjectName(QStringLiteral("storeStudy"));
  store_->setEnabled(false);
  connect(store_, &QPushButton::clicked, this, [this] {
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("Store Study"), tr("Name of the variant:"), QLineEdit::Normal,
                                               tr("%1 (variant)").arg(name_), &ok);
    if (ok && !name.isEmpty()) emit storeRequested(name, studyJson());
  });
  auto* bar = new QHBoxLayout;
  bar->addWidget(undoBtn);
  bar->addWidget(redoBtn);
  bar->addStretch(1);
  bar->addWidget(store_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(title_);
  layout->addLayout(bar);
  layout->addWidget(status_);
  layout->addWidget(scroll, 1);
  setEnabled(true);
}

void StudyForm::setStudy(qint64 id, const QString& name, const QByteArray& text) {
  try {
    json_ = study::parseStudyJson(text.toStdString(), name.toStdString());
  } catch (const std::exception& e) {
    status_->setText(QString::fromStdString(e.what()));
    return;
  }
  studyId_ = id;
  name_ = name;
  undo_->clear();
  title_->setText(tr("Study %1: %2").arg(id).arg(name));
  status_->setText(tr("Edits are checked by the study reader; store the edited copy as a new study to run it."));
  store_->setEnabled(true);
  clearErrors();
  setEnabled(true);
  for (Field& f : fields_) fieldWidget(f)->setEnabled(true);  // showValues disables what does not apply
  showValues();
  emit studyChanged();
}

void StudyForm::clear() {
  studyId_ = 0;
  name_.clear();
  json_ = json::object();
  undo_->clear();  // its commands edit a study that is no longer shown
  title_->setText(tr("Select a study in the project tree."));
  status_->clear();
  store_->setEnabled(false);
  clearErrors();
  for (Field& f : fields_) {
    if (f.edit) {
      f.edit->clear();
      f.edit->setModified(false);
    }
    if (f.combo) f.combo->setCurrentIndex(-1);
    fieldWidget(f)->setEnabled(false);
  }
  if (closure_) closure_->clear();
  setEnabled(false);
  emit studyChanged();  // studyId() 0: views of the study's geometry let it go
}

QWidget* StudyForm::fieldWidget(Field& f) {
  return f.edit ? static_cast<QWidget*>(f.edit) : static_cast<QWidget*>(f.combo);
}

QByteArray StudyForm::studyJson() const { return QByteArray::fromStdString(json_.dump(2)); }

StudyForm::Field* StudyForm::field(const QString& p) {
  for (Field& f : fields_)
    if (f.pointer == p) return &f;
  return nullptr;
}
const StudyForm::Field* StudyForm::field(const QString& p) const {
  for (const Field& f : fields_)
    if (f.pointer == p) return &f;
  return nullptr;
}

QLineEdit* StudyForm::lineEdit(const QString& p) const {
  const Field* f = field(p);
  return f ? f->edit : nullptr;
}
QComboBox* StudyForm::comboBox(const QString& p) const {
  const Field* f = field(p);
  return f ? f->combo : nullptr;
}
QString StudyForm::fieldError(const QString& p) const {
  const Field* f = field(p);
  return f && !f->error->isHidden() ? f->error->text() : QString();
}

QString StudyForm::closureText() const { return closure_ ? closure_->text() : QString(); }

void StudyForm::showValues() {
  for (Field& f : fields_) showValue(f);
  if (!closure_) return;
  try {
    const double e_m = study::rsspClosureError_m(json_);
    closure_->setText(tr("%1 mm at the initial crank angle").arg(QString::number(e_m * 1e3, 'g', 3)));
  } catch (const std::exception& e) {
    closure_->setText(tr("not an R-S-S-P the geometry fields describe: %1").arg(QString::fromStdString(e.what())));
  }
}

void StudyForm::showGeometryValue(Field& f) {
  QString text;
  bool ok = true;
  if (f.pointer == QLatin1String("geometry/guide_direction")) {
    const json::json_pointer a("/joints/D/axis");
    if (json_.contains(a) && json_.at(a).is_array() && json_.at(a).size() == 3) {
      QStringList c;
      for (const json& v : json_.at(a)) c << (v.is_number() ? QString::number(v.get<double>(), 'g', 6) : QStringLiteral("?"));
      text = c.join(QStringLiteral(", "));
    }
  } else {
    try {
      const rssp::RsspGeometry g = study::readRsspGeometry(json_);
      const QString key = f.pointer.mid(9);  // after "geometry/"
      double v = 0.0;
      if (key == QLatin1String("crank_pivot_x_m")) v = g.crank_pivot_x_m;
      else if (key == QLatin1String("crank_pivot_y_m")) v = g.crank_pivot_y_m;
      else if (key == QLatin1String("crank_pivot_z_m")) v = g.crank_pivot_z_m;
      else if (key == QLatin1String("crank_length_m")) v = g.crank_length_m;
      else if (key == QLatin1String("rod_length_m")) v = g.rod_length_m;
      else if (key == QLatin1String("guide_y_m")) v = g.guide_offset_y_m;
      else if (key == QLatin1String("guide_z_m")) v = g.guide_offset_z_m;
      else if (key == QLatin1String("initial_angle_deg")) {
        const json::json_pointer d("/driver/initial_angle_deg");
        v = json_.contains(d) && json_.at(d).is_number() ? json_.at(d).get<double>() : 0.0;
      }
      text = QString::number(v * f.scale, 'g', 8);
    } catch (const std::exception&) {
      ok = false;  // not an R-S-S-P: the closure line says why
    }
  }
  f.edit->setText(text);
  f.edit->setModified(false);
  f.edit->setEnabled(ok);
}

void StudyForm::showValue(Field& f) {
  if (isGeometry(f.pointer)) {
    showGeometryValue(f);
    return;
  }
  const json::json_pointer ptr(f.pointer.toStdString());
  const bool has = json_.contains(ptr) && !json_.at(ptr).is_null();
  if (f.combo) {
    const QString v = has && json_.at(ptr).is_string() ? QString::fromStdString(json_.at(ptr).get<std::string>()) : QString();
    const int i = f.combo->findData(v);
    f.combo->setCurrentIndex(i >= 0 ? i : 0);
    return;
  }
  QString text;
  if (has && json_.at(ptr).is_number()) text = QString::number(json_.at(ptr).get<double>() * f.scale, 'g', 8);
  f.edit->setText(text);
  f.edit->setModified(false);
  // The coating thickness only matters with a coating.
  if (f.pointer == QLatin1String("/joints/C/coating/thickness_m")) {
    const json::json_pointer c("/joints/C/coating");
    f.edit->setEnabled(json_.contains(c) && json_.at(c).is_object());
  }
}

std::pair<QString, QString> StudyForm::validate(const json& candidate) const {
  try {
    study::buildStudy(candidate, std::nullopt);
    for (const auto& s : study::listSchemes(candidate)) study::buildStudy(candidate, s.id);
  } catch (const std::exception& e) {
    const QString msg = QString::fromStdString(e.what());
    const QString path = msg.section(QStringLiteral(": "), 0, 0);
    // The field the message names: exact path first, then the closest enclosing one.
    const Field* best = nullptr;
    for (const Field& f : fields_)
      if (f.dotted == path || (path.startsWith(f.dotted + '.') && (!best || f.dotted.size() > best->dotted.size())))
        best = &f;
    if (!best)
      for (const Field& f : fields_)
        if (f.dotted.startsWith(path + '.')) {
          best = &f;
          break;
        }
    return {best ? best->pointer : QString(), msg};
  }
  return {};
}

bool StudyForm::editField(const QString& pointer, const QString& text) {
  Field* f = field(pointer);
  if (!f || studyId_ == 0) return false;
  clearErrors();
  if (f->readOnly) {
    refuseAt(*f, tr("the guide is world x: the study's frame is defined by it (move the guide with its point y, z)"));
    return false;
  }
  json value;
  if (f->combo) {
    if (f->pointer == QLatin1String("/joints/C/coating/material")) {
      // The coating is an object or null: choosing a material creates it (0.1 mm by default).
      const json::json_pointer c("/joints/C/coating");
      json before = json_.contains(c) ? json_.at(c) : json();
      json after;
      if (!text.isEmpty()) {
        after = before.is_object() ? before : json{{"thickness_m", 1e-4}};
        after["material"] = text.toStdString();
      }
      json candidate = json_;
      candidate[c] = after;
      const auto [where, why] = validate(candidate);
      if (!why.isEmpty()) {
        Field* at = where.isEmpty() ? f : field(where);
        at->error->setText(why);
        at->error->show();
        showValue(*f);
        return false;
      }
      undo_->push(new SetFieldCommand(this, QStringLiteral("/joints/C/coating"), before, after,
                                      tr("coating: %1").arg(text.isEmpty() ? tr("none") : text)));
      return true;
    }
    value = text.toStdString();
  } else {
    bool ok = false;
    const double shown = QLocale::c().toDouble(text.trimmed(), &ok);
    if (!ok || !std::isfinite(shown)) {
      f->error->setText(tr("'%1' is not a number (%2)").arg(text, f->unit));
      f->error->show();
      showValue(*f);
      return false;
    }
    if (isGeometry(f->pointer)) return commitGeometry(*f, shown / f->scale);
    if (f->integer) {
      if (shown != std::floor(shown)) {
        f->error->setText(tr("must be a whole number"));
        f->error->show();
        showValue(*f);
        return false;
      }
      value = static_cast<int>(shown);
    } else {
      value = shown / f->scale;
    }
  }
  return commit(*f, value);
}

bool StudyForm::commit(Field& f, const json& value) {
  const json::json_pointer ptr(f.pointer.toStdString());
  const json before = json_.contains(ptr) ? json_.at(ptr) : json();
  if (before == value) return true;
  json candidate = json_;
  candidate[ptr] = value;
  const auto [where, why] = validate(candidate);
  if (!why.isEmpty()) {
    Field* at = where.isEmpty() ? &f : field(where);
    at->error->setText(why);
    at->error->show();
    if (at != &f) {  // named elsewhere: say so at the edited field too
      f.error->setText(tr("refused: %1").arg(why));
      f.error->show();
    }
    showValue(f);  // the refused value stays out
    status_->setText(tr("Refused: %1").arg(why));
    return false;
  }
  undo_->push(new SetFieldCommand(this, f.pointer, before, value,
                                  tr("%1 = %2 %3").arg(f.label, f.edit ? f.edit->text() : QString::fromStdString(value.dump()), f.unit)));
  status_->setText(tr("%1 edits (undo with Ctrl+Z)").arg(undo_->count()));
  return true;
}

void StudyForm::refuseAt(Field& f, const QString& why) {
  f.error->setText(why);
  f.error->show();
  showValue(f);  // the refused value stays out
  status_->setText(tr("Refused: %1").arg(why));
}

bool StudyForm::commitGeometry(Field& f, double value) {
  rssp::RsspGeometry g;
  try {
    g = study::readRsspGeometry(json_);
  } catch (const std::exception& e) {
    refuseAt(f, QString::fromStdString(e.what()));
    return false;
  }
  const json::json_pointer d("/driver/initial_angle_deg");
  double initial_deg = json_.contains(d) && json_.at(d).is_number() ? json_.at(d).get<double>() : 0.0;
  const QString key = f.pointer.mid(9);  // after "geometry/"
  double* target = nullptr;
  if (key == QLatin1String("crank_pivot_x_m")) target = &g.crank_pivot_x_m;
  else if (key == QLatin1String("crank_pivot_y_m")) target = &g.crank_pivot_y_m;
  else if (key == QLatin1String("crank_pivot_z_m")) target = &g.crank_pivot_z_m;
  else if (key == QLatin1String("crank_length_m")) target = &g.crank_length_m;
  else if (key == QLatin1String("rod_length_m")) target = &g.rod_length_m;
  else if (key == QLatin1String("guide_y_m")) target = &g.guide_offset_y_m;
  else if (key == QLatin1String("guide_z_m")) target = &g.guide_offset_z_m;
  else if (key == QLatin1String("initial_angle_deg")) target = &initial_deg;  // the closed form's curve stays
  if (!target) return false;
  // Unchanged (to rounding of the shown units): nothing to re-assemble.
  if (std::abs(*target - value) <= 1e-15 * std::max(1.0, std::abs(value))) {
    showValue(f);
    return true;
  }
  *target = value;
  json candidate;
  try {
    candidate = study::withRsspGeometry(json_, g, initial_deg);
  } catch (const std::exception& e) {  // cannot assemble: the reason, at the field
    refuseAt(f, QString::fromStdString(e.what()));
    return false;
  }
  if (candidate == json_) {
    showValue(f);
    return true;
  }
  // Also every scheme must build (the load-time assembly check among the rest).
  if (const auto [where, why] = validate(candidate); !why.isEmpty()) {
    refuseAt(f, why);
    return false;
  }
  // The whole document is the command's value: one geometry edit moves many points.
  undo_->push(new SetFieldCommand(this, QString(), json_, candidate,
                                  tr("%1 = %2 %3").arg(f.label, QString::number(value * f.scale, 'g', 8), f.unit)));
  status_->setText(tr("%1 edits (undo with Ctrl+Z)").arg(undo_->count()));
  return true;
}

void StudyForm::setValue(const QString& pointer, const json& value) {
  if (pointer.isEmpty()) json_ = value;  // a geometry edit: the whole document
  else json_[json::json_pointer(pointer.toStdString())] = value;
  clearErrors();
  showValues();
  emit studyChanged();
}

void StudyForm::clearErrors() {
  for (Field& f : fields_) f.error->hide();
}

}  // namespace jw::ui
