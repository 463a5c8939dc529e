// The plain data and statistics of core: quantiles checked against numbers worked out by hand,
// hybrid paths, and the field tables that write every result (and read it back).
#include <gtest/gtest.h>

#include <cmath>

#include "core/field_table.h"
#include "core/plan.h"
#include "core/stats.h"

namespace nr {
namespace {

TEST(Quantile, InterpolatesBetweenClosestRanks) {
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
  EXPECT_DOUBLE_EQ(quantile({3.0}, 0.95), 3.0);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.5), 2.5);  // unsorted input
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 1.0), 4.0);
  // Position 0.95 * 4 = 3.8 between 4 and 5.
  EXPECT_NEAR(quantile({1, 2, 3, 4, 5}, 0.95), 4.8, 1e-12);
}

TEST(HybridPath, CountsAHandoffAtEachChangeOfHolder) {
  std::vector<HybridState> path(4);
  path[0].held = {1, 0};
  path[1].held = {1, 0};  // a transfer
  path[2].held = {2, 3};
  path[3].held = {1, 100};
  EXPECT_EQ(countHandoffs(path), 2);
  EXPECT_EQ(countHandoffs({}), 0);
}

struct Sub {
  int a = 0;
  double x = 0;
};
struct Result {
  bool flag = false;
  int count = 0;
  long big = 0;
  unsigned seed = 0;
  double value = 0;
  std::string text;
  std::vector<double> list;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double pair[2] = {0, 0};
  std::optional<double> maybe;
  Sub sub;
  std::vector<Sub> subs;
};

FieldTable<Sub> subFields() { return FieldTable<Sub>().add("a", &Sub::a).add("x", &Sub::x); }

FieldTable<Result> resultFields() {
  return FieldTable<Result>()
      .add("flag", &Result::flag)
      .add("count", &Result::count)
      .when([](const Result& r) { return r.count > 0; })
      .add("big", &Result::big)
      .add("seed", &Result::seed)
      .add("value", &Result::value)
      .add("text", &Result::text)
      .add("list", &Result::list)
      .add("point", &Result::point)
      .add("pair", &Result::pair)
      .add("maybe", &Result::maybe)
      .add("sub", &Result::sub, subFields())
      .add("subs", &Result::subs, subFields())
      .computed("twice", [](const Result& r) { return Value(2 * r.count); });
}

// A struct through its table and back is the same struct, field for field; a field whose
// condition fails is left out of what is written but kept in every() (a Python dict).
TEST(FieldTable, WritesEveryFieldByNameAndReadsItBack) {
  Result r;
  r.flag = true;
  r.count = 0;
  r.big = 1L << 40;
  r.seed = 4000000000u;
  r.value = std::nan("");
  r.text = "x";
  r.list = {1.5, 2.5};
  r.point = Eigen::Vector3d(1, 2, 3);
  r.pair[1] = 7;
  r.sub = {3, 0.25};
  r.subs = {{1, 1.0}, {2, 2.0}};
  const FieldTable<Result> t = resultFields();
  const Record written = t.write(r);
  EXPECT_TRUE(fieldOf(written, "count").isNull()) << "its condition fails: not written";
  EXPECT_EQ(fieldOf(written, "twice").whole(), 0);
  const Record all = t.every(r);
  EXPECT_EQ(fieldOf(all, "count").whole(), 0);
  EXPECT_TRUE(fieldOf(all, "maybe").isNull());
  EXPECT_EQ(fieldOf(fieldOf(all, "sub").record(), "a").whole(), 3);
  ASSERT_EQ(fieldOf(all, "subs").list().size(), 2u);
  const Result back = t.read(all);
  EXPECT_TRUE(back.flag);
  EXPECT_EQ(back.big, 1L << 40);
  EXPECT_EQ(back.seed, 4000000000u);
  EXPECT_TRUE(std::isnan(back.value));
  EXPECT_EQ(back.text, "x");
  EXPECT_EQ(back.list, r.list);
  EXPECT_EQ(back.point, r.point);
  EXPECT_EQ(back.pair[1], 7);
  EXPECT_FALSE(back.maybe);
  EXPECT_EQ(back.sub.a, 3);
  ASSERT_EQ(back.subs.size(), 2u);
  EXPECT_EQ(back.subs[1].x, 2.0);
  EXPECT_EQ(t.get(r, "twice").whole(), 0);
  EXPECT_TRUE(t.get(r, "no such field").isNull());
  // A record missing a field leaves it at its default.
  EXPECT_EQ(t.read(Record{{"count", 5}}).count, 5);
  EXPECT_EQ(t.read(Record{{"count", 5}}).text, "");
}

}  // namespace
}  // namespace nr
