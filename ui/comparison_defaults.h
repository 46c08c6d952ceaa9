#pragma once
// What a project shows when it is opened without a view of its own (no saved view
// settings, no stored comparison opened): the one rule deciding which simulations and
// which experiment start checked in the project tree, and so are drawn.
//
// With an experiment (the newest): it, the latest finished simulation of its scheme,
// and the ideal-joint reference (core's closed form: the Scheme 0 run stays unchecked).
// Without one: the reference study's Scheme 2 and Scheme 3 runs (the paper's pair: the
// coating's effect) and the closed form; if the study has not both, every scheme's
// latest run. Everything else stays one checkbox away in the tree.
#include <QString>

#include <vector>

#include "db/project.h"
#include "ui/comparison_data.h"

namespace jw::ui {

// A simulation or an experiment as the project tree lists it, with what the rule reads.
struct DefaultCandidate {
  qint64 id = 0;
  QString schemeKey;   // "0".."3"; "" if unknown
  qint64 studyId = 0;  // simulations: the study it ran; experiments: unused
  bool done = true;    // simulations: finished and stored (only those are shown)
};

struct DefaultCandidates {
  qint64 referenceStudyId = 0;                // the project's first study; 0: any study
  std::vector<DefaultCandidate> simulations;  // oldest first, as in the tree
  std::vector<DefaultCandidate> experiments;  // oldest first
};

// The ids to check (pure: no database, no widgets). Simulations in scheme order.
ComparisonSelection defaultComparisonSelection(const DefaultCandidates& items);

// The candidates of an open project (its studies, simulations and experiments).
DefaultCandidates readDefaultCandidates(db::Project& project);

// defaultComparisonSelection(readDefaultCandidates(project)).
ComparisonSelection defaultSelection(db::Project& project);

}  // namespace jw::ui
