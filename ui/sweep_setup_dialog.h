#pragma once
// Sets up a sweep over a stored study: the study's numeric fields (its JSON
// pointers, scheme-resolved) each with a range (from, to, count) or a list of
// values, the design (full factorial or Latin hypercube with samples and seed),
// the outputs, short-run settings and a name. OK builds the same "jointwear-sweep"
// document the CLI reads (study inline) and accepts it only if
// sweep::parseSweep accepts it, so a GUI sweep and a CLI sweep are one thing.
#include <QDialog>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;
class QTableWidget;

namespace jw::ui {

// Every number in a study document (objects only: arrays are profiles, not
// parameters), by JSON pointer, in document order.
std::vector<std::pair<std::string, double>> numericStudyFields(const nlohmann::json& study);

class SweepSetupDialog : public QDialog {
  Q_OBJECT
 public:
  // studyDoc: the stored study as it is (with its schemes).
  explicit SweepSetupDialog(const nlohmann::json& studyDoc, const QString& studyName, QWidget* parent = nullptr);

  // Columns of the parameter table: a row per numeric field; a checked row is varied.
  // Values non-empty ("0.1, 0.2"): that list; else the range From..To with Count points.
  enum Column { UseColumn, PointerColumn, CurrentColumn, FromColumn, ToColumn, CountColumn, ValuesColumn };
  QTableWidget* parameterTable() const { return table_; }
  int rowOf(const QString& pointer) const;  // -1 if the study has no such number
  QLineEdit* nameEdit() const { return name_; }
  QComboBox* schemeCombo() const { return scheme_; }  // data: scheme key (int), -1 the base study
  QComboBox* designCombo() const { return design_; }  // data: "full_factorial" | "latin_hypercube"
  QSpinBox* samplesSpin() const { return samples_; }
  QSpinBox* seedSpin() const { return seed_; }
  QCheckBox* statisticsCheck() const { return statistics_; }
  QCheckBox* seriesCheck() const { return series_; }
  QCheckBox* wearCheck() const { return wear_; }
  QDoubleSpinBox* wearHoursSpin() const { return wearHours_; }
  QSpinBox* cyclesSpin() const { return cycles_; }      // 0: the study's solver.cycles
  QSpinBox* settlingSpin() const { return settling_; }  // -1: the study's solver.settling_cycles

  // The sweep document of the widgets now; `error` set (and {} returned) when
  // sweep::parseSweep refuses it or a cell is not a number.
  nlohmann::json sweepDocument(QString* error = nullptr) const;
  // The document accepted by OK.
  const nlohmann::json& acceptedDocument() const { return accepted_; }

  void accept() override;  // stays open with the reason when the document is refused

 private:
  void fillParameters();  // for the scheme picked now
  void updateDesign();

  nlohmann::json study_;
  QLineEdit* name_ = nullptr;
  QComboBox *scheme_ = nullptr, *design_ = nullptr;
  QTableWidget* table_ = nullptr;
  QSpinBox *samples_ = nullptr, *seed_ = nullptr, *cycles_ = nullptr, *settling_ = nullptr;
  QCheckBox *statistics_ = nullptr, *series_ = nullptr, *wear_ = nullptr;
  QDoubleSpinBox* wearHours_ = nullptr;
  QLabel* error_ = nullptr;
  nlohmann::json accepted_;
};

}  // namespace jw::ui
