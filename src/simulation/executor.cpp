#include "simulation/executor.h"

#include <set>

#include "simulation/scene_query.h"

namespace nr {

Executor::Executor(std::shared_ptr<const SceneModel> scene) : scene_(std::move(scene)) {
  model_ = mj_copyModel(nullptr, scene_->model());
  data_ = mj_makeData(model_);
}

Executor::~Executor() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

namespace {

struct Timeline {
  std::vector<TrajectorySample> samples;
  std::vector<std::pair<double, std::string>> motion_ends;  // time, label
};

Timeline flatten(const Plan& plan) {
  Timeline tl;
  for (size_t i = 0; i < plan.motions.size(); ++i) {
    const Motion& m = plan.motions[i];
    for (const TrajectorySample& s : m.trajectory) {
      // Motions share their joining sample; keep one.
      if (!tl.samples.empty() && s.t <= tl.samples.back().t) {
        tl.samples.back() = s;
        continue;
      }
      tl.samples.push_back(s);
    }
    char label[64];
    std::snprintf(label, sizeof(label), "%03zu_%s", i + 1,
                  m.type == Motion::Type::kTransfer ? "transfer" : "handoff");
    tl.motion_ends.emplace_back(m.trajectory.back().t, label);
  }
  return tl;
}

// Switches arm's grasp weld on, holding the needle where it is relative to the wrist now.
bool switchWeldOn(const mjModel* m, mjData* d, int weld, int wrist_body, int needle_body) {
  mjtNum dif[3], pos[3], negq[4], quat[4];
  mju_sub3(dif, d->xpos + 3 * needle_body, d->xpos + 3 * wrist_body);
  mju_rotVecMatT(pos, dif, d->xmat + 9 * wrist_body);
  mju_negQuat(negq, d->xquat + 4 * wrist_body);
  mju_mulQuat(quat, negq, d->xquat + 4 * needle_body);
  mjtNum* data = m->eq_data + mjNEQDATA * weld;
  mju_zero3(data);  // anchor at the needle origin
  mju_copy3(data + 3, pos);
  mju_copy4(data + 6, quat);
  m->eq_active[weld] = 1;
  return m->eq_active[weld] == 1;
}

}  // namespace

ExecutionTrace Executor::run(const Plan& plan, const GraspSet& grasps, const FrameHook& frames,
                             const ExecutionFaults& faults) {
  ExecutionTrace tr;
  const Timeline tl = flatten(plan);
  if (tl.samples.empty()) return tr;
  const mjModel* m = model_;
  mjData* d = data_;
  mj_resetData(m, d);
  const SceneModel& sc = *scene_;
  // The copy is reused across runs: restore what a fault may have changed.
  mju_copy(model_->actuator_forcerange, scene_->model()->actuator_forcerange, 2 * m->nu);
  if (faults.weaken_servos_of_arm != 0) {
    const ArmIndex& arm = sc.arm(faults.weaken_servos_of_arm);
    for (int j = 0; j < 6; ++j)
      for (int act :
           {arm.pos_actuator[static_cast<size_t>(j)], arm.vel_actuator[static_cast<size_t>(j)]})
        for (int k = 0; k < 2; ++k) model_->actuator_forcerange[2 * act + k] *= 1e-3;
  }
  const int needle = sc.needleBody();

  auto plannedNeedle = [&](const TrajectorySample& s, const Joints q[2], Pose* out) {
    for (int a = 0; a < 2; ++a) {
      if (s.grasp[a] >= 0) {
        *out = sc.arm(a + 1).base * PsmKinematics::forward(q[a]) * grasps[s.grasp[a]].needle_in_tip;
        return true;
      }
    }
    return false;
  };

  // Start exactly on the plan: arms at the first sample, needle where the start grasp puts it.
  const TrajectorySample& first = tl.samples.front();
  SceneConfig start;
  for (int a = 0; a < 2; ++a) {
    start.q[a] = first.q[a];
    start.jaw[a] = first.jaw[a];
  }
  plannedNeedle(first, first.q, &start.needle);
  writeConfig(sc, start, d->qpos);
  mju_zero(d->qvel, m->nv);
  for (int a = 1; a <= 2; ++a) m->eq_active[sc.arm(a).grasp_weld] = 0;
  mj_forward(m, d);
  int welded[2] = {-1, -1};
  auto applyGraspFlags = [&](const TrajectorySample& s) {
    for (int a = 0; a < 2; ++a) {
      if (s.grasp[a] == welded[a]) continue;
      const ArmIndex& arm = sc.arm(a + 1);
      if (s.grasp[a] >= 0) {
        if (faults.disable_weld_of_arm == a + 1 ||
            !switchWeldOn(m, d, arm.grasp_weld, arm.wrist_yaw_body, needle)) {
          tr.failed_grasps.push_back("PSM" + std::to_string(a + 1) +
                                     " at t = " + std::to_string(d->time) + " s");
          m->eq_active[arm.grasp_weld] = 0;
        }
      } else {
        m->eq_active[arm.grasp_weld] = 0;
      }
      welded[a] = s.grasp[a];
    }
  };
  applyGraspFlags(first);
  if (frames) frames("000_start", d);

  const double dt = m->opt.timestep;
  const double t_end = tl.samples.back().t + settle_s_;
  size_t k = 0, next_frame = 0;
  std::set<std::pair<std::string, std::string>> seen_pairs;
  while (d->time < t_end) {
    const double t = d->time;
    while (k + 1 < tl.samples.size() && tl.samples[k + 1].t <= t) {
      ++k;
      applyGraspFlags(tl.samples[k]);
    }
    const TrajectorySample& s0 = tl.samples[k];
    const bool last = k + 1 >= tl.samples.size();
    const TrajectorySample& s1 = last ? s0 : tl.samples[k + 1];
    const double span = s1.t - s0.t;
    const double alpha = last || span <= 0 ? 0.0 : std::min(1.0, (t - s0.t) / span);
    Joints q_des[2], v_des[2];
    double jaw_des[2];
    for (int a = 0; a < 2; ++a) {
      q_des[a] = s0.q[a] + alpha * (s1.q[a] - s0.q[a]);
      v_des[a] = last || span <= 0 ? Joints::Zero() : Joints((s1.q[a] - s0.q[a]) / span);
      jaw_des[a] = s0.jaw[a] + alpha * (s1.jaw[a] - s0.jaw[a]);
      if (faults.knock_with_resting_arm && t >= faults.knock_at_s && s0.grasp[a] < 0 &&
          s0.grasp[1 - a] >= 0) {
        // Aim the shaft through the needle's centre and push 20 mm past it.
        const Eigen::Vector3d c = sc.arm(a + 1).base.inverse() * bodyPose(d, needle).translation();
        Joints knock = PsmKinematics::home();
        knock[0] = std::atan2(c.x(), -c.z());
        knock[1] = -std::atan2(c.y(), std::hypot(c.x(), c.z()));
        knock[2] = std::min(PsmKinematics::upperLimits()[2], c.norm() + 0.02);
        const double f = std::min(1.0, t - faults.knock_at_s);
        q_des[a] = q_des[a] + f * (knock - q_des[a]);
        v_des[a] = Joints::Zero();
      }
      const ArmIndex& arm = sc.arm(a + 1);
      for (int j = 0; j < 6; ++j) {
        d->ctrl[arm.pos_actuator[static_cast<size_t>(j)]] = q_des[a][j];
        d->ctrl[arm.vel_actuator[static_cast<size_t>(j)]] = v_des[a][j];
      }
      d->ctrl[arm.jaw_actuator[0]] = 0.5 * jaw_des[a];
      d->ctrl[arm.jaw_actuator[1]] = -0.5 * jaw_des[a];
    }
    // Gravity and velocity-product forces fed forward, as a real arm controller does; the
    // servos then only correct tracking error. The needle gets none.
    mju_zero(d->qfrc_applied, m->nv);
    for (int a = 1; a <= 2; ++a) {
      const ArmIndex& arm = sc.arm(a);
      for (int dof : arm.dof) d->qfrc_applied[dof] = d->qfrc_bias[dof];
      for (int dof : arm.jaw_dof) d->qfrc_applied[dof] = d->qfrc_bias[dof];
    }

    mj_step(m, d);

    // Measure against the plan at the new time.
    bool any_weld = false;
    for (int a = 1; a <= 2; ++a) any_weld = any_weld || m->eq_active[sc.arm(a).grasp_weld];
    if (!any_weld) {
      if (tr.first_time_without_grasp_s < 0) tr.first_time_without_grasp_s = d->time;
      tr.time_without_grasp_s += dt;
    }
    Pose planned;
    if (plannedNeedle(s0, q_des, &planned)) {
      const Pose actual = bodyPose(d, needle);
      const double e = translationDistance(planned, actual);
      tr.max_needle_error_rad =
          std::max(tr.max_needle_error_rad, rotationDistance(planned, actual));
      if (e > tr.max_needle_error_m) {
        tr.max_needle_error_m = e;
        tr.worst_needle_time_s = d->time;
      }
    }
    for (int a = 1; a <= 2; ++a) {
      const Eigen::Vector3d cmd =
          sc.arm(a).base * PsmKinematics::forward(q_des[a - 1]).translation();
      const Eigen::Vector3d got =
          Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * sc.arm(a).tip_site);
      tr.max_tracking_error_m = std::max(tr.max_tracking_error_m, (cmd - got).norm());
    }
    bool bad_contact = false;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      const int jaw_arm = sc.jawArmOfGeom(c.geom1) | sc.jawArmOfGeom(c.geom2);
      const bool with_needle = sc.isNeedleGeom(c.geom1) || sc.isNeedleGeom(c.geom2);
      if (with_needle && jaw_arm != 0 && (welded[jaw_arm - 1] >= 0 || s0.at_needle[jaw_arm - 1]))
        continue;
      bad_contact = true;
      std::string b1 = sc.bodyName(m->geom_bodyid[c.geom1]),
                  b2 = sc.bodyName(m->geom_bodyid[c.geom2]);
      if (b2 < b1) std::swap(b1, b2);
      const std::pair<std::string, std::string> pair(b1, b2);
      if (seen_pairs.insert(pair).second)
        tr.unexpected_contacts.push_back(ContactEvent{d->time, pair.first, pair.second});
    }
    if (bad_contact) ++tr.unexpected_contact_steps;
    for (int i = 0; i < m->nu; ++i) {
      if (!m->actuator_forcelimited[i]) continue;
      if (std::abs(d->actuator_force[i]) >= m->actuator_forcerange[2 * i + 1] - 1e-9) {
        if (tr.saturated_steps++ == 0) {
          const char* n = mj_id2name(m, mjOBJ_ACTUATOR, i);
          tr.first_saturated_actuator = n ? n : "actuator";
        }
      }
    }
    while (frames && next_frame < tl.motion_ends.size() &&
           d->time >= tl.motion_ends[next_frame].first) {
      frames(tl.motion_ends[next_frame].second, d);
      ++next_frame;
    }
  }
  tr.sim_time_s = d->time;
  for (int a = 1; a <= 2; ++a) {
    tr.holding_at_end[a - 1] = m->eq_active[sc.arm(a).grasp_weld];
    tr.needle_in_tip_at_end[a - 1] =
        sitePose(d, sc.arm(a).tip_site).inverse() * bodyPose(d, needle);
  }
  if (frames) {
    char label[32];
    std::snprintf(label, sizeof(label), "%03zu_end", tl.motion_ends.size() + 1);
    frames(label, d);
  }
  return tr;
}

}  // namespace nr
