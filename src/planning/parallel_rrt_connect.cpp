#include "planning/parallel_rrt_connect.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>

namespace nr {
namespace ob = ompl::base;
namespace og = ompl::geometric;

ParallelRRTConnect::ParallelRRTConnect(std::vector<ob::SpaceInformationPtr> threads, double range,
                                       WorkerPool& pool)
    : ob::Planner(threads.at(0), "ParallelRRTConnect"),
      threads_(std::move(threads)),
      range_(range),
      pool_(pool) {
  if (static_cast<int>(threads_.size()) - 1 > pool_.workers())
    throw std::invalid_argument("ParallelRRTConnect: fewer workers than threads");
  specs_.directed = true;
  specs_.multithreaded = true;
  for (Tree* t : {&start_, &goal_})
    t->nodes.setDistanceFunction(
        [this](const Motion* a, const Motion* b) { return si_->distance(a->state, b->state); });
  extensions_.assign(threads_.size(), {0, 0});
  for (size_t i = 0; i < threads_.size(); ++i)
    for (size_t tree = 0; tree < 2; ++tree)
      addPlannerProgressProperty("thread " + std::to_string(i) + (tree == 0 ? " start" : " goal") +
                                     " tree extensions INTEGER",
                                 [this, i, tree] { return std::to_string(extensions_[i][tree]); });
}

ParallelRRTConnect::~ParallelRRTConnect() { freeMotions(); }

void ParallelRRTConnect::freeMotions() {
  for (Tree* t : {&start_, &goal_}) {
    std::vector<Motion*> all;
    t->nodes.list(all);
    for (Motion* m : all) {
      si_->freeState(m->state);
      delete m;
    }
    t->nodes.clear();
  }
  path_.clear();
  start_root_ = goal_root_ = nullptr;
  solved_ = false;
}

void ParallelRRTConnect::clear() {
  ob::Planner::clear();
  freeMotions();
}

ParallelRRTConnect::Grow ParallelRRTConnect::grow(const ob::SpaceInformation& si, Tree& tree,
                                                  bool from_start, const ob::State* target,
                                                  ob::State* scratch, Motion** added) const {
  Motion probe;
  probe.state = const_cast<ob::State*>(target);  // only read, by the distance
  Motion* near = nullptr;
  {
    std::lock_guard<std::mutex> lock(tree.mutex);
    near = tree.nodes.nearest(&probe);
  }
  const ob::State* to = target;
  bool reach = true;
  const double d = si.distance(near->state, target);
  if (d == 0) {  // already in the tree (the straight first extension, ends within range)
    *added = near;
    return Grow::kReached;
  }
  if (d > range_) {
    si.getStateSpace()->interpolate(near->state, target, range_ / d, scratch);
    if (si.equalStates(near->state, scratch)) return Grow::kTrapped;
    to = scratch;
    reach = false;
  }
  const bool valid = from_start ? si.checkMotion(near->state, to)
                                : si.isValid(to) && si.checkMotion(to, near->state);
  if (!valid) return Grow::kTrapped;
  auto* m = new Motion;
  m->state = si.cloneState(to);
  m->parent = near;
  m->root = near->root;
  {
    std::lock_guard<std::mutex> lock(tree.mutex);
    tree.nodes.add(m);
  }
  *added = m;
  return reach ? Grow::kReached : Grow::kAdvanced;
}

void ParallelRRTConnect::run(size_t thread, const ob::PlannerTerminationCondition& ptc) {
  const ob::SpaceInformation& si = *threads_[thread];
  const ob::StateSamplerPtr sampler = si.allocStateSampler();
  ob::ScopedState<> sample(si.getStateSpace()), scratch(si.getStateSpace());
  // One thread alternates between the trees, as RRT-Connect does. With several, each keeps one
  // tree to extend (even threads the start's, odd ones the goal's) and connects the other to
  // what it adds: the goal's tree refuses most targets at once (the new state does not hold,
  // 1-2 us) where the start's tree checks a motion first (50-300 us), so alternating left both
  // threads mostly on the start's tree; a thread of its own tries the goal's far more often,
  // and its connects reach into the start's tree.
  const bool alternate = threads_.size() == 1;
  bool start_tree = thread % 2 == 0;
  // Each thread writes its own entry only.
  std::array<long, 2>& extended = extensions_[thread];
  // The second thread's first extension aims at the other tree's root (goal bias, once): the
  // straight way between the ends, which one search tries only by chance, is often the way on
  // these problems, and it costs the second thread one iteration beside the first thread's.
  bool straight = thread == 1;
  while (!ptc) {
    Tree& tree = start_tree ? start_ : goal_;
    Tree& other = start_tree ? goal_ : start_;
    const bool from_start = start_tree;
    if (alternate) start_tree = !start_tree;
    ++extended[from_start ? 0 : 1];
    if (straight) {
      si.copyState(sample.get(), from_start ? goal_root_ : start_root_);
      straight = false;
    } else {
      sampler->sampleUniform(sample.get());
    }
    Motion* added = nullptr;
    if (grow(si, tree, from_start, sample.get(), scratch.get(), &added) == Grow::kTrapped) continue;
    // Connect: the other tree grows toward the new node until it is blocked or reaches it.
    Motion* last = nullptr;
    Grow g = Grow::kAdvanced;
    while (g == Grow::kAdvanced && !ptc) {
      Motion* step = nullptr;
      g = grow(si, other, !from_start, added->state, scratch.get(), &step);
      if (g != Grow::kTrapped) last = step;
    }
    if (g == Grow::kReached && connect(from_start, added, last)) break;
  }
}

bool ParallelRRTConnect::connect(bool from_start, Motion* added, Motion* last) {
  // `last` is `added` again, in the other tree: the path takes one of the two.
  std::lock_guard<std::mutex> lock(solution_mutex_);
  if (solved_) return true;
  Motion* in_start = from_start ? added : last;
  Motion* in_goal = from_start ? last->parent : added->parent;
  std::vector<Motion*> path;
  for (Motion* m = in_start; m; m = m->parent) path.push_back(m);
  std::reverse(path.begin(), path.end());
  for (Motion* m = in_goal; m; m = m->parent) path.push_back(m);
  path_ = std::move(path);
  solved_ = true;
  if (on_done_) on_done_();
  return true;
}

void ParallelRRTConnect::addRoots() {
  pis_.restart();  // a second solve starts from the problem's states again
  while (const ob::State* s = pis_.nextStart()) {
    auto* m = new Motion;
    m->state = si_->cloneState(s);
    m->root = m->state;
    start_.nodes.add(m);
    if (!start_root_) start_root_ = m->state;
  }
}

ob::PlannerStatus ParallelRRTConnect::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  freeMotions();
  addRoots();
  if (start_.nodes.size() == 0) return ob::PlannerStatus::INVALID_START;
  if (const ob::State* g = pis_.nextGoal(ptc)) {
    auto* m = new Motion;
    m->state = si_->cloneState(g);
    m->root = m->state;
    goal_.nodes.add(m);
    goal_root_ = m->state;
  }
  if (goal_.nodes.size() == 0) return ob::PlannerStatus::INVALID_GOAL;
  extensions_.assign(threads_.size(), {0, 0});
  finished_ = false;
  // Only the first thread asks `ptc` (a condition is not to be evaluated on two threads at once);
  // the others watch what it decided. When it stops, the others' checks end within a query.
  const ob::PlannerTerminationCondition first = ob::plannerOrTerminationCondition(
      ptc, ob::PlannerTerminationCondition([this] { return solved_.load() || finished_.load(); }));
  const ob::PlannerTerminationCondition others(
      [this] { return solved_.load() || finished_.load(); });
  const auto stopped = [this] {
    finished_ = true;
    if (on_done_) on_done_();
  };
  pool_.run(
      static_cast<int>(threads_.size()),
      [&](int i) {
        if (i > 0) return run(static_cast<size_t>(i), others);
        run(0, first);
        stopped();
      },
      stopped);
  if (!solved_) return ob::PlannerStatus::TIMEOUT;
  auto path = std::make_shared<og::PathGeometric>(si_);
  for (const Motion* m : path_) path->append(m->state);
  pdef_->addSolutionPath(path, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void ParallelRRTConnect::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  for (const auto* t : {&start_, &goal_}) {
    std::vector<Motion*> all;
    t->nodes.list(all);
    const bool is_start = t == &start_;
    for (const Motion* m : all) {
      if (!m->parent) {
        if (is_start)
          data.addStartVertex(ob::PlannerDataVertex(m->state, 1));
        else
          data.addGoalVertex(ob::PlannerDataVertex(m->state, 2));
      } else if (is_start) {
        data.addEdge(ob::PlannerDataVertex(m->parent->state, 1),
                     ob::PlannerDataVertex(m->state, 1));
      } else {
        data.addEdge(ob::PlannerDataVertex(m->state, 2),
                     ob::PlannerDataVertex(m->parent->state, 2));
      }
    }
  }
}

}  // namespace nr
