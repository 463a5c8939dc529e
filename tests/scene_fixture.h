// A GoogleTest fixture with a shipped scene (the default one unless named) and the paper's
// grasps loaded once per suite.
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
  }
  static void TearDownTestSuite() {
    ctx_.reset();
    scene_.reset();
  }
  const World& ctx() const { return *ctx_; }

  static inline std::shared_ptr<const SceneModel> scene_;
  static inline std::unique_ptr<World> ctx_;
};

using SceneFixture = SceneFixtureOf<defaultScenePath>;

}  // namespace nr
