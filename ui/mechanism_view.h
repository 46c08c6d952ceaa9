#pragma once
// The 3D view of the mechanism (issue 18): the R-S-S-P rig's links as tubes,
// joints as spheres, the clearance joint's socket as a translucent sphere round
// the ball with the gap magnified on demand, the slider on its guide, and the
// accelerometer with an arrow along its axis. It plays a stored run over its
// last crank revolution (play, pause, scrub), follows the chart's cursor
// (setCrankAngle) and tells where it is (crankAngleChanged), and redraws when
// the study's geometry is edited: while the run shown has other dimensions
// than the study, the study's ideal kinematics are drawn instead.
// Poses: core/rssp/mechanism_pose.h; the drawing: VtkView (ui/vtk_view.h).
#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/results/simulation_result.h"
#include "core/rssp/mechanism_pose.h"
#include "core/rssp/stored_motion.h"

class QLabel;
class QSlider;
class QSpinBox;
class QTimer;
class QToolButton;

namespace jw::ui {

class VtkView;

class MechanismView : public QWidget {
  Q_OBJECT
 public:
  explicit MechanismView(QWidget* parent = nullptr);
  ~MechanismView() override;

  // The study whose geometry is drawn (a study document or a resolved study).
  // False, with the reason shown in the view, when it is not an R-S-S-P.
  bool setStudy(const nlohmann::json& study);
  // A stored run: the resolved study it ran and its channels (crank_angle_rad,
  // disp_x_m, e_*_m). Without crank angle and slider channels no run is shown.
  void setRun(const nlohmann::json& resolvedStudy, const std::vector<results::Channel>& channels,
              const QString& label, qint64 simulationId = 0);
  void clearRun();
  // Shows the last of `simulationIds` (finished, of study `studyId`; 0: any study) read
  // from the project at `projectPath` on a worker thread; runShown() when done.
  // Nothing is read again when that run is already shown.
  void showLatestRun(const QString& projectPath, const std::vector<qint64>& simulationIds, qint64 studyId);

  double crankAngle_deg() const { return angle_deg_; }
  const rssp::MechanismPose& shownPose() const { return pose_; }
  bool showsRun() const;  // the pose is the stored run's (else ideal kinematics)
  qint64 runSimulationId() const { return runId_; }
  double gapFactor() const;
  void setGapFactor(double factor);
  bool isPlaying() const;

  VtkView* view() const { return view_; }
  QSlider* scrubSlider() const { return scrub_; }
  QToolButton* playButton() const { return play_; }
  QSpinBox* gapSpinBox() const { return gap_; }
  QString readout() const;

 public slots:
  // Follows another view (the chart's cursor): no crankAngleChanged back. Negative: ignored.
  void setCrankAngle(double angle_deg);
  void play();
  void pause();

 signals:
  // The user moved the crank (scrub, play).
  void crankAngleChanged(double angle_deg);
  void runShown();

 private:
  struct Scene;
  void moveTo(double angle_deg, bool tell);
  void redraw(bool reframe = false);
  void updateCaption();
  const rssp::MechanismLayout* layout() const;

  VtkView* view_ = nullptr;
  QToolButton* play_ = nullptr;
  QSlider* scrub_ = nullptr;
  QLabel* angleLabel_ = nullptr;
  QSpinBox* gap_ = nullptr;
  QTimer* timer_ = nullptr;
  std::shared_ptr<Scene> scene_;

  std::optional<rssp::MechanismLayout> studyLayout_, runLayout_;
  std::optional<rssp::StoredMotion> motion_;
  QString runLabel_;
  qint64 runId_ = 0;
  QString loadKey_;  // the run read last or being read (path and id)
  int loadTicket_ = 0;
  double angle_deg_ = 0.0;
  rssp::MechanismPose pose_;
  bool framed_ = false;  // the camera has framed the current layout
};

}  // namespace jw::ui
