#include "ui/mechanism_view.h"

#include <QFutureWatcher>
#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QSpinBox>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <numbers>

#include <vtkActor.h>
#include <vtkArrowSource.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCubeSource.h>
#include <vtkCylinderSource.h>
#include <vtkMatrix4x4.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>

#include "core/study/mechanism_layout.h"
#include "db/project_items.h"
#include "ui/vtk_view.h"

namespace jw::ui {

using math::Vec3;
using Matrix = std::array<double, 16>;  // row-major 4x4

namespace {

constexpr double kRevolution_s = 4.0;  // playback: one crank revolution in this time
constexpr int kTick_ms = 40;

// A spin box stepping by decades (1, 10, 100, 1000): the gap is a fraction of a
// millimetre in a rig of decimetres, so useful factors differ by orders of magnitude.
class DecadeSpinBox : public QSpinBox {
 public:
  using QSpinBox::QSpinBox;
  void stepBy(int steps) override {
    int v = value();
    for (; steps > 0; --steps) v = std::min(maximum(), v * 10);
    for (; steps < 0; ++steps) v = std::max(minimum(), v / 10);
    setValue(v);
  }
};

// Columns: the images of the source's x, y, z axes, then the translation.
Matrix frame(const Vec3& ex, const Vec3& ey, const Vec3& ez, const Vec3& t) {
  return {ex.x(), ey.x(), ez.x(), t.x(), ex.y(), ey.y(), ez.y(), t.y(), ex.z(), ey.z(), ez.z(), t.z(), 0, 0, 0, 1};
}

// Two unit vectors completing unit d to a right-handed frame (d, u, w).
void perpendiculars(const Vec3& d, Vec3* u, Vec3* w) {
  const Vec3 ref = std::abs(d.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitY();
  *u = ref.cross(d).normalized();
  *w = d.cross(*u);
}

// vtkCylinderSource (radius 1, height 1, along y, centred) from p to q.
Matrix cylinder(const Vec3& p, const Vec3& q, double radius) {
  Vec3 d = q - p;
  const double len = std::max(d.norm(), 1e-9);
  d /= len;
  Vec3 u, w;
  perpendiculars(d, &u, &w);
  return frame(radius * w, len * d, radius * u, 0.5 * (p + q));
}

Matrix sphere(const Vec3& c, double radius) {  // vtkSphereSource of radius 1
  return frame(radius * Vec3::UnitX(), radius * Vec3::UnitY(), radius * Vec3::UnitZ(), c);
}

Matrix box(const Vec3& c, const Vec3& size) {  // vtkCubeSource of side 1
  return frame(size.x() * Vec3::UnitX(), size.y() * Vec3::UnitY(), size.z() * Vec3::UnitZ(), c);
}

Matrix arrow(const Vec3& from, const Vec3& dir, double len) {  // vtkArrowSource: along x, length 1
  const Vec3 d = dir.normalized();
  Vec3 u, w;
  perpendiculars(d, &u, &w);
  return frame(len * d, len * u, len * w, from);
}

vtkSmartPointer<vtkActor> makeActor(vtkPolyDataAlgorithm* source, const std::array<double, 3>& rgb,
                                    double opacity = 1.0) {
  source->Update();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(source->GetOutput());
  auto a = vtkSmartPointer<vtkActor>::New();
  a->SetMapper(mapper);
  a->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
  a->GetProperty()->SetOpacity(opacity);
  a->GetProperty()->SetAmbient(0.25);  // parts turned away from the headlight keep their colour
  a->GetProperty()->SetDiffuse(0.8);
  a->GetProperty()->SetSpecular(0.35);
  a->GetProperty()->SetSpecularPower(25);
  return a;
}

}  // namespace

// The actors (made once, moved by their user matrices) and the latest frame's
// matrices, handed to the render thread: one edit is queued at a time, and it
// draws whatever pose is latest when it runs.
struct MechanismView::Scene {
  enum Part { Guide, Bearing, Crank, Rod, JointA, JointB, JointC, Socket, Slider, Sensor, Arrow, PartCount };
  enum Label { LabelA, LabelB, LabelC, LabelCrank, LabelRod, LabelSlider, LabelSensor, LabelGuide, LabelCount };
  std::array<vtkSmartPointer<vtkActor>, PartCount> actors;
  std::array<vtkSmartPointer<vtkBillboardTextActor3D>, LabelCount> labels;

  struct Frame {
    std::array<Matrix, PartCount> m{};
    std::array<bool, PartCount> visible{};
    std::array<Vec3, LabelCount> labelAt{};
    std::array<bool, LabelCount> labelVisible{};
    std::array<QString, LabelCount> text;  // e.g. "C (clearance)"
    bool reframe = false;
    std::array<double, 3> towardsViewer{0.9, -1.3, 0.7};  // sees the crank's circle and the guide
  };
  std::mutex mutex;
  Frame latest;       // guarded by mutex
  bool queued = false;  // guarded by mutex: an edit will apply `latest`

  void apply(vtkRenderer* r) {
    Frame f;
    {
      std::lock_guard lock(mutex);
      f = latest;
      latest.reframe = false;
      queued = false;
    }
    for (int i = 0; i < PartCount; ++i) {
      auto m = vtkSmartPointer<vtkMatrix4x4>::New();
      m->DeepCopy(f.m[i].data());
      actors[i]->SetUserMatrix(m);
      actors[i]->SetVisibility(f.visible[i]);
    }
    for (int i = 0; i < LabelCount; ++i) {
      labels[i]->SetInput(f.text[i].toUtf8().constData());
      labels[i]->SetPosition(f.labelAt[i].x(), f.labelAt[i].y(), f.labelAt[i].z());
      labels[i]->SetVisibility(f.labelVisible[i]);
    }
    if (f.reframe) {
      vtkCamera* cam = r->GetActiveCamera();
      cam->SetFocalPoint(0, 0, 0);
      cam->SetPosition(f.towardsViewer[0], f.towardsViewer[1], f.towardsViewer[2]);
      cam->SetViewUp(0, 0, 1);
      r->ResetCamera();
      // ResetCamera fits the bounding sphere: generous for a long, flat rig in a wide view, just
      // enough across a narrow one (the rig lies across the screen).
      cam->Zoom(std::clamp(r->GetTiledAspectRatio(), 1.0, 1.35));
      r->ResetCameraClippingRange();
    }
  }
};

MechanismView::MechanismView(QWidget* parent) : QWidget(parent), scene_(std::make_shared<Scene>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(4, 2, 4, 0);
  play_ = new QToolButton;
  play_->setObjectName(QStringLiteral("mechanismPlay"));
  play_->setCheckable(true);
  play_->setText(tr("Play"));
  play_->setToolTip(tr("Play the crank revolution shown (pause: click again)"));
  scrub_ = new QSlider(Qt::Horizontal);
  scrub_->setObjectName(QStringLiteral("mechanismScrub"));
  scrub_->setRange(0, 3599);  // tenths of a degree over one revolution
  scrub_->setToolTip(tr("Crank angle over the revolution shown"));
  angleLabel_ = new QLabel;
  angleLabel_->setObjectName(QStringLiteral("mechanismAngle"));
  gap_ = new DecadeSpinBox;
  gap_->setObjectName(QStringLiteral("mechanismGap"));
  gap_->setRange(1, 1000);
  gap_->setValue(100);
  gap_->setPrefix(tr("gap × "));
  gap_->setToolTip(tr("Magnification of the clearance joint's gap (ball offset and clearance)"));
  // Two rows: the scrub slider keeps the whole width when the view is a narrow tab.
  bar->addWidget(play_);
  bar->addWidget(angleLabel_, 1);
  bar->addWidget(gap_);
  layout->addLayout(bar);
  auto* scrubRow = new QHBoxLayout;
  scrubRow->setContentsMargins(4, 0, 4, 0);
  scrubRow->addWidget(scrub_);
  layout->addLayout(scrubRow);
  view_ = new VtkView;
  view_->setObjectName(QStringLiteral("mechanismVtkView"));
  view_->setHomeView(scene_->latest.towardsViewer, {0.0, 0.0, 1.0});
  layout->addWidget(view_, 1);

  timer_ = new QTimer(this);
  timer_->setInterval(kTick_ms);
  connect(timer_, &QTimer::timeout, this,
          [this] { moveTo(angle_deg_ + 360.0 * kTick_ms / (1000.0 * kRevolution_s), true); });
  connect(play_, &QToolButton::toggled, this, [this](bool on) { on ? play() : pause(); });
  connect(scrub_, &QSlider::valueChanged, this, [this](int v) { moveTo(v / 10.0, true); });
  connect(gap_, &QSpinBox::valueChanged, this, [this] { redraw(); });

  // The parts: unit primitives placed by their matrices.
  auto cyl = vtkSmartPointer<vtkCylinderSource>::New();
  cyl->SetResolution(32);
  auto sph = vtkSmartPointer<vtkSphereSource>::New();
  sph->SetThetaResolution(40);
  sph->SetPhiResolution(28);
  auto cube = vtkSmartPointer<vtkCubeSource>::New();
  auto arr = vtkSmartPointer<vtkArrowSource>::New();
  arr->SetTipResolution(24);
  arr->SetShaftResolution(16);
  auto& a = scene_->actors;
  a[Scene::Guide] = makeActor(cyl, {0.62, 0.64, 0.68});
  a[Scene::Bearing] = makeActor(cyl, {0.30, 0.32, 0.36});
  a[Scene::Crank] = makeActor(cyl, {0.96, 0.60, 0.18});
  a[Scene::Rod] = makeActor(cyl, {0.30, 0.62, 0.95});
  a[Scene::JointA] = makeActor(sph, {0.85, 0.86, 0.88});
  a[Scene::JointB] = makeActor(sph, {0.85, 0.86, 0.88});
  a[Scene::JointC] = makeActor(sph, {0.88, 0.89, 0.92});
  a[Scene::Socket] = makeActor(sph, {1.0, 0.86, 0.35}, 0.35);
  a[Scene::Slider] = makeActor(cube, {0.38, 0.78, 0.46}, 0.55);
  a[Scene::Sensor] = makeActor(cube, {0.92, 0.22, 0.22});
  a[Scene::Arrow] = makeActor(arr, {0.92, 0.22, 0.22});
  const char* names[Scene::LabelCount] = {"A", "B", "C", "crank", "rod", "slider", "sensor", "guide"};
  for (int i = 0; i < Scene::LabelCount; ++i) {
    auto l = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    l->SetInput(names[i]);
    l->GetTextProperty()->SetFontSize(15);
    l->GetTextProperty()->SetColor(1.0, 1.0, 1.0);
    l->GetTextProperty()->ShadowOn();
    l->GetTextProperty()->BoldOn();
    l->GetTextProperty()->SetJustificationToCentered();
    l->GetTextProperty()->SetVerticalJustificationToCentered();
    l->VisibilityOff();
    scene_->labels[i] = l;
  }
  for (auto& actor : a) actor->VisibilityOff();
  view_->edit([scene = scene_](vtkRenderer* r) {
    for (auto& actor : scene->actors) r->AddActor(actor);
    for (auto& l : scene->labels) r->AddActor(l);
  });
  view_->setMessage(tr("No study shown"));
  updateCaption();
}

MechanismView::~MechanismView() = default;

bool MechanismView::setStudy(const nlohmann::json& study) {
  try {
    rssp::MechanismLayout l = study::readMechanismLayout(study);
    framed_ = framed_ && studyLayout_ && studyLayout_->guide_from_x_m == l.guide_from_x_m &&
              studyLayout_->guide_to_x_m == l.guide_to_x_m;
    studyLayout_ = l;
    view_->setMessage(QString());
  } catch (const std::exception& e) {
    studyLayout_.reset();
    view_->setMessage(tr("The study is not an R-S-S-P the view can draw:\n%1").arg(QString::fromStdString(e.what())));
    redraw();
    return false;
  }
  redraw(!framed_);
  return true;
}

void MechanismView::setRun(const nlohmann::json& resolvedStudy, const std::vector<results::Channel>& channels,
                           const QString& label, qint64 simulationId) {
  std::optional<rssp::StoredMotion> m = rssp::lastRevolution(channels);
  try {
    if (!m || m->angle_rad.empty()) throw std::invalid_argument("no crank angle and slider channels");
    runLayout_ = study::readMechanismLayout(resolvedStudy);
    motion_ = std::move(m);
    runLabel_ = label;
    runId_ = simulationId;
    if (!studyLayout_) view_->setMessage(QString());
  } catch (const std::exception&) {
    clearRun();
    return;
  }
  redraw(!framed_);
}

void MechanismView::clearRun() {
  runLayout_.reset();
  motion_.reset();
  runLabel_.clear();
  runId_ = 0;
  redraw();
}

void MechanismView::showLatestRun(const QString& projectPath, const std::vector<qint64>& ids, qint64 studyId) {
  const QString key = QStringLiteral("%1|%2|%3").arg(projectPath).arg(studyId).arg(
      ids.empty() ? QString() : QString::number(ids.back()) + QStringLiteral("/") + QString::number(ids.size()));
  if (key == loadKey_) return;
  loadKey_ = key;
  const int ticket = ++loadTicket_;
  struct Loaded {
    qint64 id = 0;
    QString label;
    nlohmann::json study;
    std::vector<results::Channel> channels;
  };
  auto* watcher = new QFutureWatcher<Loaded>(this);
  connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, ticket] {
    watcher->deleteLater();
    if (ticket != loadTicket_) return;
    const Loaded l = watcher->result();
    if (l.id) setRun(l.study, l.channels, l.label, l.id);
    else clearRun();
    emit runShown();
  });
  watcher->setFuture(QtConcurrent::run([projectPath, ids, studyId]() -> Loaded {
    Loaded l;
    try {
      auto project = db::Project::open(projectPath);
      // The latest selected: the selection lists runs in the order they were added.
      for (auto it = ids.rbegin(); it != ids.rend(); ++it) {
        const db::SimulationInfo info = db::loadSimulation(*project, *it);
        if (info.status != QLatin1String("done") || (studyId && info.study_id != studyId)) continue;
        l.id = info.id;
        l.label = tr("%1 (sim %2)").arg(info.name).arg(info.id);
        l.study = nlohmann::json::parse(info.study_json.toStdString());
        l.channels = db::loadSimulationChannels(*project, info.id);
        break;
      }
    } catch (const std::exception&) {
      l = Loaded();  // shown as no run
    }
    return l;
  }));
}

bool MechanismView::showsRun() const {
  if (!runLayout_ || !motion_) return false;
  if (!studyLayout_) return true;
  // The run is drawn while its dimensions are the study's (not edited since).
  const rssp::RsspGeometry &a = studyLayout_->geometry, &b = runLayout_->geometry;
  const auto same = [](double x, double y) { return std::abs(x - y) <= 1e-12; };
  return same(a.crank_pivot_x_m, b.crank_pivot_x_m) && same(a.crank_pivot_y_m, b.crank_pivot_y_m) &&
         same(a.crank_pivot_z_m, b.crank_pivot_z_m) && same(a.crank_length_m, b.crank_length_m) &&
         same(a.rod_length_m, b.rod_length_m) && same(a.guide_offset_y_m, b.guide_offset_y_m) &&
         same(a.guide_offset_z_m, b.guide_offset_z_m) && same(a.crank_angle_offset_rad, b.crank_angle_offset_rad);
}

const rssp::MechanismLayout* MechanismView::layout() const {
  if (showsRun()) return &*runLayout_;
  return studyLayout_ ? &*studyLayout_ : nullptr;
}

double MechanismView::gapFactor() const { return gap_->value(); }
void MechanismView::setGapFactor(double factor) { gap_->setValue(static_cast<int>(std::lround(factor))); }
bool MechanismView::isPlaying() const { return timer_->isActive(); }

void MechanismView::play() {
  if (!play_->isChecked()) play_->setChecked(true);  // (toggled calls back here once)
  timer_->start();
  play_->setText(tr("Pause"));
}

void MechanismView::pause() {
  timer_->stop();
  if (play_->isChecked()) play_->setChecked(false);
  play_->setText(tr("Play"));
}

void MechanismView::setCrankAngle(double angle_deg) {
  if (angle_deg < 0.0 || !std::isfinite(angle_deg)) return;
  moveTo(angle_deg, false);
}

void MechanismView::moveTo(double angle_deg, bool tell) {
  double a = std::fmod(angle_deg, 360.0);
  if (a < 0.0) a += 360.0;
  angle_deg_ = a;
  {
    const QSignalBlocker block(scrub_);
    scrub_->setValue(static_cast<int>(std::lround(a * 10.0)) % 3600);
  }
  redraw();
  if (tell) emit crankAngleChanged(a);
}

QString MechanismView::readout() const {
  if (!layout()) return QStringLiteral("θ = %1°").arg(angle_deg_, 0, 'f', 1);
  return QStringLiteral("θ = %1°  x = %2 m").arg(angle_deg_, 0, 'f', 1).arg(pose_.slider_x_m, 0, 'f', 4);
}

void MechanismView::updateCaption() {
  QString what;
  if (showsRun()) what = tr("Run %1, last revolution").arg(runLabel_);
  else if (studyLayout_ && runLayout_) what = tr("Geometry edited: ideal joints (the run shown has other dimensions)");
  else if (studyLayout_) what = tr("Ideal joints (no run selected)");
  const rssp::MechanismLayout* l = layout();
  if (l && l->clearance.joint)
    what += tr("\nclearance joint %1: gap shown × %2").arg(QChar(l->clearance.joint)).arg(gap_->value());
  view_->setCaption(what);
}

void MechanismView::redraw(bool reframe) {
  angleLabel_->setText(readout());
  const rssp::MechanismLayout* l = layout();
  Scene::Frame f;
  if (l) {
    const double th = angle_deg_ * std::numbers::pi / 180.0;
    std::optional<rssp::RunSample> sample;
    if (showsRun()) sample = rssp::sampleAtAngle(*motion_, th);
    try {
      pose_ = rssp::mechanismPose(*l, th, sample, gap_->value());
    } catch (const std::domain_error&) {  // a rig that locks short of this angle: keep the last pose
    }
    const rssp::MechanismPose& p = pose_;
    const double L = l->geometry.rod_length_m;
    const double linkR = 0.022 * L, jointR = 0.04 * L;
    const Vec3 slider(0.30 * L, 0.20 * L, 0.14 * L);
    using S = Scene;
    f.m[S::Guide] = cylinder(p.guide_from, p.guide_to, 0.015 * L);
    f.m[S::Bearing] = cylinder(p.pivot_A - Vec3(0.06 * L, 0, 0), p.pivot_A + Vec3(0.06 * L, 0, 0), 0.7 * jointR);
    f.m[S::Crank] = cylinder(p.pivot_A, p.crank_pin_B, 1.3 * linkR);
    f.m[S::Rod] = cylinder(p.rod_B, p.rod_C, 0.8 * linkR);
    f.m[S::JointA] = sphere(p.pivot_A, 0.8 * jointR);
    const bool clearB = p.clearance_joint == 'B', clearC = p.clearance_joint == 'C';
    // At the clearance joint the joint sphere is the ball (true size), the socket round it.
    f.m[S::JointB] = sphere(clearB ? p.ball_centre : p.crank_pin_B, clearB ? p.ball_radius_m : jointR);
    f.m[S::JointC] = sphere(clearC ? p.ball_centre : p.rod_C, clearC ? p.ball_radius_m : jointR);
    f.m[S::Socket] = sphere(p.socket_centre, p.socket_radius_m);
    f.m[S::Slider] = box(p.slider_C, slider);
    f.visible.fill(true);
    f.visible[S::Socket] = p.clearance_joint != 0;
    f.visible[S::Sensor] = f.visible[S::Arrow] = p.has_sensor;
    if (p.has_sensor) {
      // On the slider the sensor sits on its top face at the front end (its centre of mass is
      // inside the block, and the joint on top of the block's middle stays in sight).
      const bool onSlider = l->sensor.body == rssp::LinkBody::Slider;
      const double s = 0.06 * L;
      const Vec3 at = p.sensor_point + (onSlider ? Vec3(0.5 * (slider.x() - s), 0.0, 0.5 * (slider.z() + s))
                                                 : Vec3(0, 0, 1.5 * linkR + 0.5 * s));
      f.m[S::Sensor] = box(at, Vec3(s, s, s));
      f.m[S::Arrow] = arrow(at + 0.5 * s * p.sensor_axis, p.sensor_axis, 0.3 * L);
      f.labelAt[S::LabelSensor] = at + 0.5 * s * p.sensor_axis + Vec3(0.12 * L, 0.0, 0.07 * L);
      f.labelVisible[S::LabelSensor] = true;
    }
    const Vec3 up(0.0, 0.0, 0.09 * L);
    // A and B on the crank's line, beyond its ends: never behind the crank, whichever way it
    // points; A also past the bearing's end on the viewer's side (+x).
    const Vec3 alongCrank = (p.crank_pin_B - p.pivot_A).normalized();
    f.labelAt[S::LabelA] = p.pivot_A + Vec3(0.1 * L, 0.0, 0.0) - 0.08 * L * alongCrank;
    f.labelAt[S::LabelB] = p.crank_pin_B + 0.1 * L * alongCrank;
    const double aboveC = std::max(0.5 * slider.z(), clearC ? p.socket_radius_m : 0.0) + 0.07 * L;
    f.labelAt[S::LabelC] = p.slider_C + Vec3(-0.12 * L, 0.0, aboveC);
    // The crank's label beside its middle, in the crank's plane: clear of the labels A and B.
    const Vec3 crankMid = 0.5 * (p.pivot_A + p.crank_pin_B);
    const Vec3 crankSide = Vec3::UnitX().cross(p.crank_pin_B - p.pivot_A).normalized();  // in the crank's plane
    f.labelAt[S::LabelCrank] = crankMid + 0.12 * L * crankSide;
    f.labelAt[S::LabelRod] = 0.5 * (p.rod_B + p.rod_C) + up;
    f.labelAt[S::LabelSlider] = p.slider_C - Vec3(0.0, 0.0, 0.5 * slider.z() + 0.08 * L);
    f.labelAt[S::LabelGuide] = p.guide_to - Vec3(0.08 * L, 0.0, 0.07 * L);
    for (int i : {S::LabelA, S::LabelB, S::LabelC, S::LabelCrank, S::LabelRod, S::LabelSlider, S::LabelGuide})
      f.labelVisible[i] = true;
    f.text = {QStringLiteral("A"), clearB ? tr("B (clearance)") : QStringLiteral("B"),
              clearC ? tr("C (clearance)") : QStringLiteral("C"), tr("crank"), tr("rod"), tr("slider"), tr("sensor"),
              tr("guide")};
    f.reframe = reframe;
    if (reframe) framed_ = true;
  }
  updateCaption();
  bool queue = false;
  {
    std::lock_guard lock(scene_->mutex);
    const bool reframePending = scene_->latest.reframe;
    scene_->latest = f;
    scene_->latest.reframe = f.reframe || reframePending;
    queue = !scene_->queued;
    scene_->queued = true;
  }
  if (queue) view_->edit([scene = scene_](vtkRenderer* r) { scene->apply(r); });
  else view_->update();  // the queued edit draws the latest; a hidden view keeps one only
}

}  // namespace jw::ui
