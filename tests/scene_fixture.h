// A GoogleTest fixture with the shipped scene and the paper's grasps loaded once per suite.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "io/paths.h"
#include "planning/regrasp_context.h"

namespace nr {

class SceneFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = SceneModel::load(defaultScenePath());
    ctx_ = std::make_unique<RegraspContext>(scene_, GraspSet::paper());
  }
  static void TearDownTestSuite() {
    ctx_.reset();
    scene_.reset();
  }
  const RegraspContext& ctx() const { return *ctx_; }

  static inline std::shared_ptr<const SceneModel> scene_;
  static inline std::unique_ptr<RegraspContext> ctx_;
};

}  // namespace nr
