#include "tasks/suture/suture_report.h"

namespace nr {

const FieldTable<ThrowReport::Pair>& ThrowReport::Pair::fields() {
  using P = ThrowReport::Pair;
  static const FieldTable<P> t = FieldTable<P>()
                                     .add("driver", &P::driver, HolderRank::fields("drive_margin"))
                                     .add("puller", &P::puller, HolderRank::fields("pull_margin"))
                                     .add("score", &P::score);
  return t;
}

const FieldTable<ThrowReport>& ThrowReport::fields() {
  using T = ThrowReport;
  static const FieldTable<T> t =
      FieldTable<T>()
          .add({{"throw", &T::number}, {"entry", &T::entry}, {"exit", &T::exit}})
          .add("driver", &T::driver, HolderRank::fields("drive_margin"))
          .add("puller", &T::puller, HolderRank::fields("pull_margin"))
          .add({{"psi_out", &T::psi_out}, {"planned", &T::planned}})
          .add({{"handoffs_before", &T::handoffs_before}, {"entry_error_mm", &T::entry_error_mm}})
          .add({{"exit_error_mm", &T::exit_error_mm}, {"max_off_circle_mm", &T::max_off_circle_mm}})
          .add("pull_max_off_circle_mm", &T::pull_max_off_circle_mm)
          .add({{"pulled_height_mm", &T::pulled_height_mm}, {"pulled_out", &T::pulled_out}})
          .add({{"regrips", &T::regrips}, {"tissue_hold_motion_mm", &T::tissue_hold_motion_mm}})
          .add({{"verified", &T::verified}, {"choice_time_s", &T::choice_time_s}})
          .add({{"regrasp_time_s", &T::regrasp_time_s}, {"drive_time_s", &T::drive_time_s}})
          .add("pull_time_s", &T::pull_time_s)
          .add("ranking", &T::ranking, Pair::fields());
  return t;
}

const FieldTable<SutureReport>& SutureReport::fields() {
  using S = SutureReport;
  static const FieldTable<S> t =
      FieldTable<S>()
          .add({{"throws_planned", &S::throws_planned}, {"throws_verified", &S::throws_verified}})
          .add("throws", &S::throws, ThrowReport::fields());
  return t;
}

}  // namespace nr
