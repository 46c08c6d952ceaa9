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

#include <cmath>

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
  };
  std::vector<Group> groups;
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
                    {num("/joints/C/ball_radius_m", "joints.C.ball_radius_m", tr("ball radius R1"), "mm", 1e3),
                     num("/joints/C/radial_clearance_m", "joints.C.radial_clearance_m", tr("radial clearance c"), "mm", 1e3),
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
  showValues();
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

void StudyForm::showValues() {
  for (Field& f : fields_) showValue(f);
}

void StudyForm::showValue(Field& f) {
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

void StudyForm::setValue(const QString& pointer, const json& value) {
  json_[json::json_pointer(pointer.toStdString())] = value;
  clearErrors();
  showValues();
}

void StudyForm::clearErrors() {
  for (Field& f : fields_) f.error->hide();
}

}  // namespace jw::ui
