#pragma once
// The edge modality's counts in a model tracker's result (its report, modality.hpp).
#include "homing/tracker/model_tracker.hpp"

namespace homing::tracker::test_report {

inline int SitesOf(const TrackResult& r) {
  const ModalityReport* e = r.ReportOf("edge");
  return e != nullptr ? e->candidates : 0;
}
inline int FoundOf(const TrackResult& r) {
  const ModalityReport* e = r.ReportOf("edge");
  return e != nullptr ? e->used : 0;
}
inline double FoundFractionOf(const TrackResult& r) {
  const ModalityReport* e = r.ReportOf("edge");
  return e != nullptr ? e->found_fraction : 0.0;
}

}  // namespace homing::tracker::test_report
