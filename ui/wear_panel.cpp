#include "ui/wear_panel.h"

#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <vtkAppendPolyData.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include "ui/shell_surface.h"
#include "ui/vtk_view.h"

namespace jw::ui {

namespace {
// Shells are placed along the screen's horizontal of VtkView's default camera
// (looking from (1, -1.6, 0.9) with z up): the direction (1.6, 1, 0).
constexpr double kSideX = 0.8480, kSideY = 0.5300;
constexpr double kSpacing = 2.7;  // centre distance in shell radii

vtkSmartPointer<vtkPolyData> translated(vtkPolyData* in, const std::array<double, 3>& by) {
  auto t = vtkSmartPointer<vtkTransform>::New();
  t->Translate(by[0], by[1], by[2]);
  auto f = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
  f->SetInputData(in);
  f->SetTransform(t);
  f->Update();
  vtkSmartPointer<vtkPolyData> out = f->GetOutput();
  return out;
}

// Keeps only the wear field, so that every appended piece has the same arrays.
vtkSmartPointer<vtkPolyData> withField(vtkPolyData* in, double value_um = NAN) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(in->GetPoints());
  out->SetPolys(in->GetPolys());
  auto field = vtkSmartPointer<vtkDoubleArray>::New();
  field->SetName(kWearScalarName.toUtf8().constData());
  field->SetNumberOfValues(in->GetNumberOfPoints());
  vtkDataArray* src = in->GetPointData()->GetArray(kWearScalarName.toUtf8().constData());
  for (vtkIdType i = 0; i < in->GetNumberOfPoints(); ++i)
    field->SetValue(i, std::isfinite(value_um) ? value_um : (src ? src->GetTuple1(i) : 0.0));
  out->GetPointData()->AddArray(field);
  return out;
}

QString um(double v_m) { return std::isfinite(v_m) ? QString::number(v_m * 1e6, 'g', 4) : QStringLiteral("–"); }
}  // namespace

vtkSmartPointer<vtkPolyData> makeWearComparisonScene(const std::vector<ShellWearMap>& maps, double shellRadius_m,
                                                     const std::array<double, 4>& measured_m,
                                                     std::vector<std::array<double, 3>>* centres_mm) {
  const double r_mm = shellRadius_m * 1e3;
  auto append = vtkSmartPointer<vtkAppendPolyData>::New();
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const double off = kSpacing * r_mm * (static_cast<double>(i) - 0.5 * static_cast<double>(maps.size() - 1));
    const std::array<double, 3> c{off * kSideX, off * kSideY, 0.0};
    if (centres_mm) centres_mm->push_back(c);
    append->AddInputData(translated(withField(makeWearMapSurface(maps[i].map, shellRadius_m)), c));
    // Measured quadrant q: centred at azimuth 45 + 90 q deg about the socket x axis,
    // from +y towards +z (the quadrant convention of the wear measurements).
    for (int q = 0; q < 4; ++q) {
      if (!std::isfinite(measured_m[q])) continue;
      const double psi = (45.0 + 90.0 * q) * std::numbers::pi / 180.0;
      auto s = vtkSmartPointer<vtkSphereSource>::New();
      s->SetRadius(0.09 * r_mm);
      s->SetThetaResolution(16);
      s->SetPhiResolution(12);
      s->SetCenter(c[0], c[1] + 1.18 * r_mm * std::cos(psi), c[2] + 1.18 * r_mm * std::sin(psi));
      s->Update();
      append->AddInputData(withField(s->GetOutput(), measured_m[q] * 1e6));
    }
  }
  append->Update();
  vtkSmartPointer<vtkPolyData> out = append->GetOutput();
  return out;
}

WearPanel::WearPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* split = new QSplitter(Qt::Vertical);
  view_ = new VtkView;
  view_->setObjectName(QStringLiteral("shellView"));
  table_ = new QTableWidget;
  table_->setObjectName(QStringLiteral("quadrantTable"));
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->setVisible(false);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  note_ = new QLabel;  // one line; the details are in its tooltip
  auto* bottom = new QWidget;
  auto* bl = new QVBoxLayout(bottom);
  bl->setContentsMargins(4, 0, 4, 0);
  bl->addWidget(table_);
  bl->addWidget(note_);
  split->addWidget(view_);
  split->addWidget(bottom);
  split->setStretchFactor(0, 4);
  split->setStretchFactor(1, 1);
  layout->addWidget(split);
}

QString WearPanel::sceneKey(const ComparisonData& data) {
  QString key = QStringLiteral("%1|").arg(data.shellRadius_m);
  for (const auto& m : data.shellMaps) key += QString::number(m.simulationId) + QLatin1Char(',');
  for (double q : data.measuredQuadrantMax_m) key += QString::number(q) + QLatin1Char(',');
  return key;
}

WearScene WearPanel::buildScene(const ComparisonData& data) {
  WearScene scene;
  scene.key = sceneKey(data);
  if (data.shellMaps.empty()) scene.surface = makeShellSurface(data.shellRadius_m);
  else
    scene.surface = makeWearComparisonScene(data.shellMaps, data.shellRadius_m, data.measuredQuadrantMax_m,
                                            &scene.centres_mm);
  return scene;
}

void WearPanel::showComparison(const ComparisonData& data) {
  if (sceneKey(data) != key_) return showComparison(data, buildScene(data));
  fillTable(data);
}

void WearPanel::showComparison(const ComparisonData& data, const WearScene& scene) {
  const double radius_m = data.shellRadius_m;
  fillTable(data);
  if (scene.key == key_ || !scene.surface) return;
  key_ = scene.key;
  view_->edit([old = labels_](vtkRenderer* r) {
    for (const auto& l : old) r->RemoveActor(l);
  });
  labels_.clear();
  shells_ = static_cast<int>(data.shellMaps.size());
  if (data.shellMaps.empty()) {
    view_->setSurface(scene.surface, kPlaceholderScalarName, tr("z [µm]"));
    view_->setCaption(tr("Socket shell of joint C, inner radius %1 mm\n"
                         "PLACEHOLDER colouring: shell z coordinate in µm, not wear\n"
                         "(no stored wear map for the runs shown: right-click a scheme, Predict wear)")
                          .arg(radius_m * 1e3, 0, 'f', 2));
    return;
  }
  const auto& centres = scene.centres_mm;
  view_->setSurface(scene.surface, kWearScalarName, tr("wear depth [µm]"));
  for (std::size_t i = 0; i < centres.size() && i < data.shellMaps.size(); ++i) {
    auto label = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    // Short: the full run names are in the table's header and the project tree.
    const auto& m = data.shellMaps[i];
    label->SetInput(tr("Scheme %1 (sim %2)").arg(m.schemeKey).arg(m.simulationId).toUtf8().constData());
    label->SetPosition(centres[i][0], centres[i][1], centres[i][2] + 1.45 * radius_m * 1e3);
    label->GetTextProperty()->SetFontSize(13);
    label->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
    label->GetTextProperty()->SetJustificationToCentered();
    view_->edit([label](vtkRenderer* r) { r->AddActor(label); });
    labels_.push_back(label);
  }
  const bool measured = std::any_of(data.measuredQuadrantMax_m.begin(), data.measuredQuadrantMax_m.end(),
                                    [](double v) { return std::isfinite(v); });
  view_->setCaption(tr("Wear depth of the socket shell, inner radius %1 mm; one colour scale for all shells%2")
                        .arg(radius_m * 1e3, 0, 'f', 2)
                        .arg(measured ? tr("\nspheres: the rig's measured maximum depth per quadrant (same scale)")
                                      : QString()));
  view_->resetCamera();
}

void WearPanel::fillTable(const ComparisonData& data) {
  const int maps = static_cast<int>(data.shellMaps.size());
  table_->clear();
  table_->setRowCount(4);
  table_->setColumnCount(2 + maps);
  QStringList header{tr("quadrant [deg]"), tr("measured [µm]")};
  for (const auto& m : data.shellMaps) header << tr("sim %1 (scheme %2) [µm]").arg(m.simulationId).arg(m.schemeKey);
  table_->setHorizontalHeaderLabels(header);
  for (int i = 0; i < maps; ++i) table_->horizontalHeaderItem(2 + i)->setToolTip(data.shellMaps[static_cast<size_t>(i)].label);
  for (int q = 0; q < 4; ++q) {
    table_->setItem(q, 0, new QTableWidgetItem(QStringLiteral("%1–%2").arg(90 * q).arg(90 * (q + 1))));
    table_->setItem(q, 1, new QTableWidgetItem(um(data.measuredQuadrantMax_m[q])));
    for (int i = 0; i < maps; ++i)
      table_->setItem(q, 2 + i, new QTableWidgetItem(um(data.shellMaps[static_cast<size_t>(i)].quadrantMax_m[q])));
  }
  // Header and the four quadrant rows always in full (no scrolling for four rows).
  table_->resizeRowsToContents();
  int h = table_->horizontalHeader()->sizeHint().height() + 2 * table_->frameWidth();
  for (int q = 0; q < 4; ++q) h += table_->rowHeight(q);
  table_->setFixedHeight(h);
  note_->setText(data.measuredWearSource.isEmpty() ? tr("Maximum depth per quadrant; no measured wear in the comparison")
                                                   : tr("Maximum depth per quadrant; measured: %1")
                                                         .arg(QFileInfo(data.measuredWearSource).fileName()));
  note_->setToolTip(tr("Quadrants by azimuth about the socket x axis, from +y towards +z. Measured: %1")
                        .arg(data.measuredWearSource.isEmpty() ? tr("none") : data.measuredWearSource));
}

QString WearPanel::quadrantCsv() const {
  QString csv;
  for (int c = 0; c < table_->columnCount(); ++c)
    csv += (c ? QStringLiteral(",") : QString()) + table_->horizontalHeaderItem(c)->text().replace(QStringLiteral("µm"), QStringLiteral("um"));
  csv += QLatin1Char('\n');
  for (int r = 0; r < table_->rowCount(); ++r) {
    for (int c = 0; c < table_->columnCount(); ++c) {
      QString t = table_->item(r, c) ? table_->item(r, c)->text() : QString();
      if (t == QStringLiteral("–")) t.clear();
      csv += (c ? QStringLiteral(",") : QString()) + t.replace(QChar(0x2013), QLatin1Char('-'));
    }
    csv += QLatin1Char('\n');
  }
  return csv;
}

}  // namespace jw::ui
