#include "tasks/stitch/stitch_report.h"

namespace nr {

FieldTable<HolderRank> HolderRank::fields(const char* margin_name) {
  return FieldTable<HolderRank>()
      .add({{"arm", &HolderRank::arm}, {"grasp", &HolderRank::grasp}})
      .add(margin_name, &HolderRank::margin)
      .add("manipulability", &HolderRank::manipulability);
}

const FieldTable<StitchReport>& StitchReport::fields() {
  using S = StitchReport;
  static const FieldTable<S> t =
      FieldTable<S>()
          .computed("arm", [](const S& s) { return Value(s.chosen.arm); })
          .computed("grasp", [](const S& s) { return Value(s.chosen.grasp); })
          .computed("drive_margin", [](const S& s) { return Value(s.chosen.margin); })
          .computed("manipulability", [](const S& s) { return Value(s.chosen.manipulability); })
          .add("candidates_feasible", &S::candidates_feasible)
          .add({{"entry_error_mm", &S::entry_error_mm}, {"exit_error_mm", &S::exit_error_mm}})
          .add({{"max_off_circle_mm", &S::max_off_circle_mm}, {"choice_time_s", &S::choice_time_s}})
          .add("drive_time_s", &S::drive_time_s)
          .add("ranking", &S::ranking, HolderRank::fields("drive_margin"));
  return t;
}

}  // namespace nr
