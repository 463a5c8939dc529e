// A GoogleTest fixture with a shipped scene (the default one unless named) and the paper's
// grasps loaded once per suite, with a scene query for its checks.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "io/paths.h"
#include "world/world.h"

namespace nr {

template <std::string (*ScenePath)()>
class SceneFixtureOf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = SceneModel::load(ScenePath());
    ctx_ = std::make_unique<World>(scene_, GraspSet::paper());
    query_ = std::make_unique<SceneQuery>(scene_);
  }
  static void TearDownTestSuite() {
    query_.reset();
    ctx_.reset();
    scene_.reset();
  }
  const World& ctx() const { return *ctx_; }
  // The suite's scratch for checks (tests run on one thread).
  SceneQuery& query() const { return *query_; }

  static inline std::shared_ptr<const SceneModel> scene_;
  static inline std::unique_ptr<World> ctx_;
  static inline std::unique_ptr<SceneQuery> query_;
};

using SceneFixture = SceneFixtureOf<defaultScenePath>;

}  // namespace nr
