#include "ui/wear_panel.h"

#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QResizeEvent>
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

#include "ui/report/wear_map_geometry.h"
#include "ui/report/wear_render.h"
#include "ui/shell_surface.h"
#include "ui/vtk_view.h"
#include "ui/wear_unwrapped_view.h"

namespace jw::ui {

namespace {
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
                                                     std::vector<std::array<double, 3>>* centres_mm,
                                                     const std::array<double, 3>& side,
                                                     const std::array<double, 3>& towardsViewer) {
  const double r_mm = shellRadius_m * 1e3;
  auto append = vtkSmartPointer<vtkAppendPolyData>::New();
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const double off = kSpacing * r_mm * (static_cast<double>(i) - 0.5 * static_cast<double>(maps.size() - 1));
    const std::array<double, 3> c{off * side[0], off * side[1], off * side[2]};
    if (centres_mm) centres_mm->push_back(c);
    append->AddInputData(translated(withField(makeWearMapSurface(maps[i].map, shellRadius_m)), c));
    // Measured quadrant q: centred at azimuth 45 + 90 q deg about the socket x axis,
    // from +y towards +z (the quadrant convention of the wear measurements).
    const auto& d = towardsViewer;
    const bool viewed = d[0] != 0.0 || d[1] != 0.0 || d[2] != 0.0;
    for (int q = 0; q < 4; ++q) {
      if (!std::isfinite(measured_m[q])) continue;
      const double psi = (45.0 + 90.0 * q) * std::numbers::pi / 180.0;
      std::array<double, 3> at{0.0, std::cos(psi), std::sin(psi)};
      if (viewed) {
        // Beside the shell's outline as the camera sees it, on the quadrant's side: a marker in
        // front of the shell would hide the worn zone it faces. The quadrant facing the camera
        // (no side to speak of) gets its marker below the shell.
        const double along = at[0] * d[0] + at[1] * d[1] + at[2] * d[2];
        std::array<double, 3> across{at[0] - along * d[0], at[1] - along * d[1], at[2] - along * d[2]};
        double n = std::hypot(across[0], across[1], across[2]);
        if (n < 0.2) {  // -(screen up) = -(d x side)
          across = {-(d[1] * side[2] - d[2] * side[1]), -(d[2] * side[0] - d[0] * side[2]), -(d[0] * side[1] - d[1] * side[0])};
          n = std::hypot(across[0], across[1], across[2]);
        }
        for (double& v : across) v /= n;
        at = across;
      }
      auto s = vtkSmartPointer<vtkSphereSource>::New();
      s->SetRadius(0.09 * r_mm);
      s->SetThetaResolution(16);
      s->SetPhiResolution(12);
      s->SetCenter(c[0] + 1.18 * r_mm * at[0], c[1] + 1.18 * r_mm * at[1], c[2] + 1.18 * r_mm * at[2]);
      s->Update();
      append->AddInputData(withField(s->GetOutput(), measured_m[q] * 1e6));
    }
  }
  append->Update();
  vtkSmartPointer<vtkPolyData> out = append->GetOutput();
  return out;
}

QString noWearMessage() {
  return QObject::tr("No wear predicted for the runs shown:\nright-click a scheme,\nPredict wear (7.5 h)");
}

WearPanel::WearPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* split = new QSplitter(Qt::Vertical);
  view_ = new VtkView;
  view_->setObjectName(QStringLiteral("shellView"));
  unwrapped_ = new WearUnwrappedView;
  unwrapped_->setObjectName(QStringLiteral("unwrappedWearView"));
  unwrapped_->hide();  // until a comparison has wear maps
  maps_ = new QSplitter(Qt::Vertical);
  maps_->setChildrenCollapsible(false);
  maps_->addWidget(view_);
  maps_->addWidget(unwrapped_);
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
  split->addWidget(maps_);
  split->addWidget(bottom);
  split->setStretchFactor(0, 4);
  split->setStretchFactor(1, 1);
  layout->addWidget(split);
}

void WearPanel::resizeEvent(QResizeEvent* e) {
  QWidget::resizeEvent(e);
  // The unwrapped maps beside the shells where the panel is wide, below them where it is tall.
  const Qt::Orientation o = e->size().width() > 1.3 * e->size().height() ? Qt::Horizontal : Qt::Vertical;
  if (maps_->orientation() != o) maps_->setOrientation(o);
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
  // The home camera looks at the deepest wear of all shells from outside; the shells lie
  // along its screen horizontal, so they stay side by side on screen.
  std::vector<const results::WearMap*> maps;
  for (const auto& m : data.shellMaps) maps.push_back(&m.map);
  const report::ViewFrame frame =
      report::viewFrameTowards(report::wornDirection(maps).value_or(report::defaultViewDirection()));
  scene.towardsViewer = frame.towardsViewer;
  scene.up = frame.up;
  scene.right = frame.right;
  for (const auto& m : data.shellMaps) scene.scaleTop_m = std::max(scene.scaleTop_m, report::maxDepth_m(m.map));
  for (double q : data.measuredQuadrantMax_m)
    if (std::isfinite(q)) scene.scaleTop_m = std::max(scene.scaleTop_m, q);
  if (!data.shellMaps.empty())
    scene.surface = makeWearComparisonScene(data.shellMaps, data.shellRadius_m, data.measuredQuadrantMax_m,
                                            &scene.centres_mm, scene.right, scene.towardsViewer);
  return scene;
}

void WearPanel::showComparison(const ComparisonData& data) {
  if (sceneKey(data) != key_) return showComparison(data, buildScene(data));
  fillTable(data);
}

void WearPanel::showComparison(const ComparisonData& data, const WearScene& scene) {
  const double radius_m = data.shellRadius_m;
  fillTable(data);
  if (scene.key == key_) return;
  key_ = scene.key;
  view_->edit([old = labels_](vtkRenderer* r) {
    for (const auto& l : old) r->RemoveActor(l);
  });
  labels_.clear();
  shells_ = scene.surface ? static_cast<int>(data.shellMaps.size()) : 0;
  if (shells_ == 0) {
    // No shell at all (a sphere coloured by anything but wear would be read as wear).
    message_ = noWearMessage();
    view_->setHomeView(report::defaultViewDirection(), {0.0, 0.0, 1.0});
    view_->setSurface(nullptr, kWearScalarName, QString());
    view_->setCaption(QString());
    view_->setMessage(message_);
    unwrapped_->setMaps({}, data.measuredQuadrantMax_m, NAN);
    unwrapped_->hide();
    return;
  }
  message_.clear();
  view_->setMessage(QString());
  view_->setHomeView(scene.towardsViewer, scene.up);
  // One scale from 0 to the deepest map or measured depth, as the unwrapped maps have it.
  const double top_um = std::max(scene.scaleTop_m, 1e-12) * 1e6;
  view_->setSurface(scene.surface, kWearScalarName, tr("wear depth [µm]"), 0.0, top_um);
  const auto& centres = scene.centres_mm;
  std::vector<WearUnwrappedView::Entry> unwrapped;
  for (std::size_t i = 0; i < centres.size() && i < data.shellMaps.size(); ++i) {
    auto label = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    // Short: the full run names are in the table's header and the project tree.
    const auto& m = data.shellMaps[i];
    const QString title = tr("Scheme %1 (sim %2)").arg(m.schemeKey).arg(m.simulationId);
    unwrapped.push_back({m.map, title});
    label->SetInput(title.toUtf8().constData());
    const double above = 1.45 * radius_m * 1e3;
    label->SetPosition(centres[i][0] + above * scene.up[0], centres[i][1] + above * scene.up[1],
                       centres[i][2] + above * scene.up[2]);
    label->GetTextProperty()->SetFontSize(13);
    label->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
    label->GetTextProperty()->SetJustificationToCentered();
    view_->edit([label](vtkRenderer* r) { r->AddActor(label); });
    labels_.push_back(label);
  }
  unwrapped_->setMaps(std::move(unwrapped), data.measuredQuadrantMax_m, scene.scaleTop_m);
  unwrapped_->show();
  const bool measured = std::any_of(data.measuredQuadrantMax_m.begin(), data.measuredQuadrantMax_m.end(),
                                    [](double v) { return std::isfinite(v); });
  view_->setCaption(tr("Wear depth of the socket shell, inner radius %1 mm; one colour scale for all shells\n"
                       "facing the deepest wear (r: back to this view)%2")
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
