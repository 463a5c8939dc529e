#include "perception/needle_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "grasps/grasp_capture.h"
#include "grasps/grasp_set.h"
#include "scene/scene_query.h"

namespace nr {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The wire's colour as the endoscope's light shows it: grey, however bright or dark its shading,
// where the tissue is saturated red (saturation about 0.45, shadows too); and not black.
constexpr double kMaxWireSaturation = 0.25;
constexpr int kMinWireBrightness = 30;
// A point of the arc further than this from the wire's centre counts this much (an outlier:
// another part of the picture, or the wire seen elsewhere), and within kOnWirePx it is on it.
constexpr double kCapPx = 5.0, kOnWirePx = 2.0;
// A point the instruments hide (known from the joints) says nothing, but is not free: a fit
// that hid the arc under an instrument would otherwise cost nothing.
constexpr double kHiddenPx = 1.0;
constexpr double kMinResidualPx = 0.5;
constexpr double kPriorPx = 3.0;
constexpr int kArcPoints = 48, kEndPoints = 6;
// The wire's half width is looked for within this window (pixels): wider than the wire is drawn.
constexpr int kHalfWidthWindow = 11;
constexpr double kEndStepM = 0.0001;
constexpr double kPastEndM[] = {0.0009, 0.0013, 0.0017};
constexpr double kMinClearPx = 1.0;
constexpr int kGaussNewtonSteps = 12;
// A decided axis: the cost over the pictures rises on average by this much (px^2; slide, roll) a
// closure's spread away on either side. Below it, regrasp-bench --tracking's slide errors reach
// 1.1 mm and its roll errors 5 deg; above it, 0.92 mm and 2.9 deg, their p95 half as large.
constexpr double kDecideStepMm = 0.5, kDecideStepDeg = 2.5;
constexpr double kDecidedRisePx2[2] = {20, 20};

double bilinear(const cv::Mat& field, double x, double y) {
  x = std::clamp(x, 0.0, field.cols - 1.001);
  y = std::clamp(y, 0.0, field.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const float* r0 = field.ptr<float>(y0);
  const float* r1 = field.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
         fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

}  // namespace

bool PinholeView::project(const Eigen::Vector3d& world, Eigen::Vector2d& pixel) const {
  const Eigen::Vector3d c = inCamera(world);
  if (c.z() >= -1e-6) return false;
  pixel = imageOf(c);
  return true;
}

PinholeView pinholeOf(const SceneModel& scene, const char* camera, int width, int height) {
  const mjModel* m = scene.model();
  const int cam = mj_name2id(m, mjOBJ_CAMERA, camera);
  if (cam < 0) throw std::invalid_argument(std::string("the scene has no camera named ") + camera);
  // The endoscope is fixed: its cameras' frames are those of any configuration.
  OwnedData d = makeData(m);
  mj_kinematics(m, d.get());
  mj_comPos(m, d.get());
  mj_camlight(m, d.get());
  PinholeView v;
  v.position = Eigen::Map<const Eigen::Vector3d>(d->cam_xpos + 3 * cam);
  v.world_from_camera =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->cam_xmat + 9 * cam);
  v.focal_px = 0.5 * height / std::tan(0.5 * m->cam_fovy[cam] * kDegToRad);
  v.width = width;
  v.height = height;
  return v;
}

// One view as the fit sees it: where the instruments hide the wire, and the distance field to the
// wire's centre line (zero on it).
struct NeedleTracker::View {
  PinholeView camera;
  cv::Mat hidden;   // CV_8U, non-zero where an instrument is
  cv::Mat field;    // CV_32F: distance to the wire's centre line
  cv::Mat outside;  // CV_32F: distance to the wire
};

std::vector<bool> NeedleTracker::wirePixels(const Image& picture) {
  std::vector<bool> wire(static_cast<size_t>(picture.width) * picture.height);
  for (size_t i = 0; i < wire.size(); ++i) {
    const uint8_t* p = picture.rgb.data() + 3 * i;
    const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
    wire[i] = hi >= kMinWireBrightness && hi - lo <= kMaxWireSaturation * hi;
  }
  return wire;
}

namespace {

// The distance to the wire's centre line, from the segmented wire (`outside`: the distance to the
// wire itself, from pixel centres). Inside, the wire's local half width (the largest distance to
// its edge nearby) less the distance to its edge; outside, that half width plus the distance to
// the edge; both measured from the edge, half a pixel from the centres of the pixels beside it,
// so that the field is continuous across it and zero on the centre line however wide the wire
// is drawn there.
cv::Mat centreLineField(const cv::Mat& wire, cv::Mat& outside) {
  cv::Mat inside, not_wire, half_width;
  cv::bitwise_not(wire, not_wire);
  cv::distanceTransform(not_wire, outside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::distanceTransform(wire, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::dilate(inside, half_width, cv::Mat::ones(kHalfWidthWindow, kHalfWidthWindow, CV_8U));
  cv::Mat field = half_width + outside - inside;
  field.setTo(cv::Scalar::all(0), field < 0);
  cv::Mat outer;
  cv::threshold(outside, outer, 0.5, 1.0, cv::THRESH_BINARY);
  return field - outer;
}

}  // namespace

NeedleTracker::NeedleTracker(std::shared_ptr<const SceneModel> scene, int width, int height,
                             TrackerLimits limits)
    : scene_(scene),
      scratch_(makeData(scene->model())),
      left_(pinholeOf(*scene, kLeftCamera, width, height)),
      right_(pinholeOf(*scene, kRightCamera, width, height)),
      limits_(limits) {
  const mjModel* m = scene->model();
  // What is drawn of the instruments (their bounds, group 3, are not).
  for (int arm : {1, 2})
    for (int b : scene->arm(arm).bodies)
      for (int g = 0; g < m->ngeom; ++g)
        if (m->geom_bodyid[g] == b && m->geom_group[g] < 3 && m->geom_rgba[4 * g + 3] > 0)
          instrument_geoms_.push_back(g);
}

std::vector<NeedleTracker::ArcPoint> NeedleTracker::arcPoints() {
  std::vector<ArcPoint> pts;
  auto wire = [](double t) {
    return Eigen::Vector3d(kNeedleRadius * std::cos(t), kNeedleRadius * std::sin(t), 0);
  };
  auto at = [&](double t, double end = -1) {
    pts.push_back({wire(t), end >= 0, end >= 0 ? wire(end) : Eigen::Vector3d::Zero()});
  };
  for (int k = 0; k < kArcPoints; ++k) at(kPi * (k + 0.5) / kArcPoints);
  // Where the needle's two ends are is all that a slide along its own circle changes: more
  // points there, within the last kEndPoints * kEndStepM of each, and points on the circle
  // beyond each end, which must be clear of the wire by as far as the picture puts them past
  // its rounded end.
  for (int j = 0; j < kEndPoints; ++j) {
    const double a = (j + 0.5) * kEndStepM / kNeedleRadius;
    at(a);
    at(kPi - a);
  }
  for (double past : kPastEndM) {
    at(-past / kNeedleRadius, 0);
    at(kPi + past / kNeedleRadius, kPi);
  }
  return pts;
}

namespace {

// A point in a camera's frame, and its pixel (clamped far outside the picture, where it only
// bounds a silhouette); false nearer than the camera's near plane, where MuJoCo draws nothing.
bool toPixel(const PinholeView& cam, const Eigen::Vector3d& c, double near, cv::Point& px) {
  if (c.z() > -near) return false;
  auto at = [](double v) { return static_cast<int>(std::lround(std::clamp(v, -1e5, 1e5))); };
  const Eigen::Vector2d p = cam.imageOf(c);
  px = cv::Point(at(p.x()), at(p.y()));
  return true;
}

// Where segment a-b crosses the near plane (one end on each side of it).
Eigen::Vector3d onNearPlane(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double near) {
  return a + (b - a) * ((-near - a.z()) / (b.z() - a.z()));
}

// A capsule's (or a cylinder's) silhouette: round-ended bands along the segment, each as wide as
// its nearer end shows it (a shaft seen along its length narrows with depth), the segment cut
// at the near plane.
void fillCapsule(const PinholeView& cam, double near, Eigen::Vector3d a, Eigen::Vector3d b,
                 double radius, cv::Mat& mask) {
  if (a.z() > -near && b.z() > -near) return;
  if (a.z() > -near) std::swap(a, b);
  if (b.z() > -near) b = onNearPlane(a, b, near);
  constexpr int kPieces = 16;
  for (int k = 0; k < kPieces; ++k) {
    const Eigen::Vector3d p = a + (b - a) * (double(k) / kPieces);
    const Eigen::Vector3d q = a + (b - a) * (double(k + 1) / kPieces);
    cv::Point pp, pq;
    toPixel(cam, p, near * 0.999, pp);
    toPixel(cam, q, near * 0.999, pq);
    const double r_px = cam.focal_px * radius / std::min(-p.z(), -q.z());
    const int r = static_cast<int>(std::ceil(std::min(r_px, 1e4)));
    if (!cv::clipLine(cv::Rect(-r, -r, cam.width + 2 * r, cam.height + 2 * r), pp, pq)) continue;
    cv::line(mask, pp, pq, cv::Scalar(255), 2 * r + 1);
    cv::circle(mask, pp, r, cv::Scalar(255), cv::FILLED);
    cv::circle(mask, pq, r, cv::Scalar(255), cv::FILLED);
  }
}

// A box's silhouette: the hull of its corners in front of the near plane and of where its edges
// cross it.
void fillBox(const PinholeView& cam, double near, const Eigen::Vector3d& centre,
             const Eigen::Matrix3d& axes, const double* size, cv::Mat& mask) {
  Eigen::Vector3d corner[8];
  for (int k = 0; k < 8; ++k)
    corner[k] =
        centre + axes * Eigen::Vector3d((k & 1 ? 1 : -1) * size[0], (k & 2 ? 1 : -1) * size[1],
                                        (k & 4 ? 1 : -1) * size[2]);
  std::vector<cv::Point> pts;
  cv::Point px;
  for (int k = 0; k < 8; ++k) {
    if (toPixel(cam, corner[k], near, px)) pts.push_back(px);
    for (int bit : {1, 2, 4}) {  // the edges from corner k to its neighbours, each once
      const int j = k | bit;
      if (j == k || (corner[k].z() > -near) == (corner[j].z() > -near)) continue;
      if (toPixel(cam, onNearPlane(corner[k], corner[j], near), near * 0.999, px))
        pts.push_back(px);
    }
  }
  if (pts.size() < 3) return;
  std::vector<cv::Point> hull;
  cv::convexHull(pts, hull);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
}

}  // namespace

void NeedleTracker::instrumentMasks(const ArmsState& arms, View& left, View& right) {
  const mjModel* m = scene_->model();
  WorldSample s;
  static_cast<ArmsState&>(s) = arms;
  writeSample(*scene_, s, scratch_->qpos);
  mj_kinematics(m, scratch_.get());
  const double near = m->vis.map.znear * m->stat.extent;  // MuJoCo's near clipping plane
  for (View* v : {&left, &right}) {
    const PinholeView& cam = v->camera;
    v->hidden = cv::Mat::zeros(cam.height, cam.width, CV_8U);
    const Eigen::Matrix3d to_cam = cam.world_from_camera.transpose();
    for (int g : instrument_geoms_) {
      const Eigen::Vector3d centre =
          cam.inCamera(Eigen::Map<const Eigen::Vector3d>(scratch_->geom_xpos + 3 * g));
      const Eigen::Matrix3d axes =
          to_cam * Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
                       scratch_->geom_xmat + 9 * g);
      const double* size = m->geom_size + 3 * g;
      if (m->geom_type[g] == mjGEOM_BOX)
        fillBox(cam, near, centre, axes, size, v->hidden);
      else if (m->geom_type[g] == mjGEOM_CAPSULE || m->geom_type[g] == mjGEOM_CYLINDER)
        fillCapsule(cam, near, centre - size[1] * axes.col(2), centre + size[1] * axes.col(2),
                    size[0], v->hidden);
    }
    // Edges are blended with what lies behind them: keep the wire two pixels clear of them.
    cv::dilate(v->hidden, v->hidden, cv::Mat::ones(5, 5, CV_8U));
  }
}

std::vector<bool> NeedleTracker::instrumentPixels(const ArmsState& arms, bool left) {
  View views[2]{{left_, {}, {}, {}}, {right_, {}, {}, {}}};
  instrumentMasks(arms, views[0], views[1]);
  const cv::Mat& m = views[left ? 0 : 1].hidden;
  std::vector<bool> out(m.total());
  for (size_t i = 0; i < out.size(); ++i) out[i] = m.data[i] != 0;
  return out;
}

namespace {

// Whether a pixel is inside the picture by a pixel, as the fit counts it.
bool inPicture(const PinholeView& cam, const Eigen::Vector2d& px) {
  return px.x() >= 1 && px.y() >= 1 && px.x() < cam.width - 1 && px.y() < cam.height - 1;
}

}  // namespace

double NeedleTracker::visibleFraction(const ArmsState& arms, int arm, const Pose& grasp) {
  View views[2]{{left_, {}, {}, {}}, {right_, {}, {}, {}}};
  instrumentMasks(arms, views[0], views[1]);
  const Pose needle = scene_->arm(arm).base * PsmKinematics::forward(arms.joints(arm)) * grasp;
  const std::vector<ArcPoint> arc = arcPoints();
  double least = 1;
  for (const View& v : views) {
    int points = 0, visible = 0;
    for (const ArcPoint& a : arc) {
      if (a.past) continue;
      ++points;
      Eigen::Vector2d px;
      visible += v.camera.project(needle * a.p, px) && inPicture(v.camera, px) &&
                 !v.hidden.at<uint8_t>(static_cast<int>(px.y()), static_cast<int>(px.x()));
    }
    least = std::min(least, static_cast<double>(visible) / points);
  }
  return least;
}

namespace {

// One hypothesis's fit in both views: x = (slide mm, roll deg) about the expected grasp.
struct ArcFit {
  const std::vector<NeedleTracker::ArcPoint>& arc;
  Pose tip;  // the holder's tool tip in the world
  Pose expected;
  const PinholeView* camera[2];
  const cv::Mat* hidden[2];
  const cv::Mat* field[2];
  const cv::Mat* outside[2];
  Eigen::Vector2d prior_mm_deg;

  Pose grasp(const Eigen::Vector2d& x) const {
    return offsetGrasp(expected, x[0] / 1000, x[1] * kDegToRad);
  }
  // What the needle's points of a fit came to: those neither hidden nor off the picture, their
  // squared residuals, and those within kOnWirePx of the wire's centre.
  struct Tally {
    int points = 0, visible = 0, on_wire = 0;
    double visible_sq = 0;
  };
  // One residual a point a view (px). A point of the needle: its distance to the wire's centre,
  // capped. A point past an end: how much nearer the wire it is than it should be. kHiddenPx
  // where an instrument hides a point of the needle or it is off the picture (nothing is known
  // there; but hiding is not free), 0 for a point past an end.
  Eigen::VectorXd residuals(const Eigen::Vector2d& x, Tally* tally = nullptr) const {
    const Pose needle = tip * grasp(x);
    Eigen::VectorXd r(2 * static_cast<Eigen::Index>(arc.size()) + 2);
    Eigen::Index i = 0;
    for (int v = 0; v < 2; ++v) {
      for (const NeedleTracker::ArcPoint& a : arc) {
        const bool past = a.past;
        const Eigen::Vector3d w = needle * a.p;
        Eigen::Vector2d px;
        const bool in = camera[v]->project(w, px) && inPicture(*camera[v], px);
        if (tally && !past) ++tally->points;
        if (!in || hidden[v]->at<uint8_t>(static_cast<int>(px.y()), static_cast<int>(px.x()))) {
          r[i++] = past ? 0 : kHiddenPx;
          continue;
        }
        if (past) {
          r[i++] = pastEndResidual(v, needle * a.end, px);
          continue;
        }
        const double d = bilinear(*field[v], px.x() - 0.5, px.y() - 0.5);
        r[i] = std::clamp(d, -kCapPx, kCapPx);
        if (tally) {
          ++tally->visible;
          tally->visible_sq += r[i] * r[i];
          if (std::abs(d) <= kOnWirePx) ++tally->on_wire;
        }
        ++i;
      }
    }
    // The prior, in pixels: a deviation of one standard deviation weighs as kPriorPx.
    r[i++] = kPriorPx * x[0] / prior_mm_deg[0];
    r[i++] = kPriorPx * x[1] / prior_mm_deg[1];
    return r;
  }
  double cost(const Eigen::Vector2d& x) const { return residuals(x).squaredNorm(); }
  // How much nearer the wire's edge a point past an end (at `px`) is than the end's rounded cap
  // (centred at `end`) puts it; 0 when it is not clear of the cap in the picture (the end seen
  // along the wire).
  double pastEndResidual(int v, const Eigen::Vector3d& end, const Eigen::Vector2d& px) const {
    Eigen::Vector2d end_px;
    if (!camera[v]->project(end, end_px)) return 0;
    const double depth = -camera[v]->inCamera(end).z();
    const double clear_px = (px - end_px).norm() - camera[v]->focal_px * kNeedleWireRadius / depth;
    if (clear_px < kMinClearPx) return 0;
    const double to_edge = bilinear(*outside[v], px.x() - 0.5, px.y() - 0.5) - 0.5;
    return std::clamp(clear_px - std::max(0.0, to_edge), 0.0, kCapPx);
  }
};

// The best of a grid over the search range: the field's basin is wide (it grows with the
// distance to the wire), so a step of about a pixel at the needle's distance finds it.
Eigen::Vector2d coarseSearch(const ArcFit& fit, const TrackerLimits& limits) {
  const double slide_mm = limits.slide_range_m * 1000;
  const double roll_deg = limits.roll_range_rad / kDegToRad;
  constexpr int kSteps = 12;  // each side of the expected grasp
  Eigen::Vector2d best(0, 0);
  double best_cost = fit.cost(best);
  for (int i = -kSteps; i <= kSteps; ++i) {
    for (int j = -kSteps; j <= kSteps; ++j) {
      const Eigen::Vector2d x(slide_mm * i / kSteps, roll_deg * j / kSteps);
      const double c = fit.cost(x);
      if (c < best_cost) best_cost = c, best = x;
    }
  }
  return best;
}

// The residuals' derivatives at `x` by central differences (the field is interpolated, not
// analytic), in px per mm and px per deg.
Eigen::MatrixXd jacobian(const ArcFit& fit, const Eigen::Vector2d& x) {
  const Eigen::Vector2d h(0.01, 0.05);  // a tenth of a pixel or less at the needle
  Eigen::MatrixXd J(2 * static_cast<Eigen::Index>(fit.arc.size()) + 2, 2);
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    d[k] = h[k];
    J.col(k) = (fit.residuals(x + d) - fit.residuals(x - d)) / (2 * h[k]);
  }
  return J;
}

// Gauss-Newton on the residuals from `x`, with a Levenberg damping that grows on a step that does
// not lower the cost.
Eigen::Vector2d gaussNewton(const ArcFit& fit, Eigen::Vector2d x) {
  double lambda = 1e-3;
  Eigen::VectorXd r = fit.residuals(x);
  for (int step = 0; step < kGaussNewtonSteps; ++step) {
    const Eigen::MatrixXd J = jacobian(fit, x);
    Eigen::Matrix2d A = J.transpose() * J;
    A.diagonal() *= 1 + lambda;
    const Eigen::Vector2d dx = A.ldlt().solve(-J.transpose() * r);
    const Eigen::VectorXd r_new = fit.residuals(x + dx);
    if (r_new.squaredNorm() < r.squaredNorm()) {
      x += dx;
      r = r_new;
      lambda *= 0.3;
      if (dx.norm() < 1e-4) break;
    } else {
      lambda *= 10;
    }
  }
  return x;
}

// Whether the pictures decide the slide and the roll: the fit's cost over the pictures alone (the
// prior left out) rises on average by at least kDecidedRisePx2 when the estimate is moved by a
// closure's spread either way, along each (the mean of both sides: where the prior has pulled
// the estimate off the pictures' own best, one side falls). Where it does not (an end hidden or
// seen along the line of sight, a needle seen edge-on), the fit's answer on that axis is the
// prior's, however small the residual.
void decide(const ArcFit& fit, const Eigen::Vector2d& x, GraspEstimate& e) {
  auto seen_cost = [&](const Eigen::Vector2d& y) {
    const Eigen::VectorXd r = fit.residuals(y);
    return r.head(r.size() - 2).squaredNorm();  // the prior's are the last two
  };
  const double at = seen_cost(x);
  auto rise = [&](const Eigen::Vector2d& step) {
    return 0.5 * (seen_cost(x + step) + seen_cost(x - step)) - at;
  };
  e.slide_rise_px2 = rise({std::max(kDecideStepMm, fit.prior_mm_deg[0]), 0});
  e.roll_rise_px2 = rise({0, std::max(kDecideStepDeg, fit.prior_mm_deg[1])});
  e.slide_decided = e.slide_rise_px2 >= kDecidedRisePx2[0];
  e.roll_decided = e.roll_rise_px2 >= kDecidedRisePx2[1];
}

// The fit as an answer: seen only when enough of the arc lies on the wire, the fit is close, and
// it is inside the search (at its edge, the grasp may lie beyond).
GraspEstimate judge(const ArcFit& fit, const Eigen::Vector2d& x, const TrackerLimits& limits) {
  ArcFit::Tally n;
  const Eigen::VectorXd r = fit.residuals(x, &n);
  GraspEstimate e;
  e.slide_m = x[0] / 1000;
  e.roll_rad = x[1] * kDegToRad;
  e.grasp = fit.grasp(x);
  e.needle = fit.tip * e.grasp;
  e.residual_px = n.visible > 0 ? std::sqrt(n.visible_sq / n.visible) : kCapPx;
  // The fit's spread: the residuals' variance through the inverse normal matrix, the residual
  // floored at kMinResidualPx (pixels are never better than that, and neighbours err together).
  const Eigen::MatrixXd J = jacobian(fit, x);
  const Eigen::Matrix2d cov =
      std::pow(std::max(e.residual_px, kMinResidualPx), 2) * (J.transpose() * J).inverse();
  e.slide_sigma_m = std::sqrt(std::max(cov(0, 0), 0.0)) / 1000;
  e.roll_sigma_rad = std::sqrt(std::max(cov(1, 1), 0.0)) * kDegToRad;
  decide(fit, x, e);
  e.seen_fraction = n.points > 0 ? static_cast<double>(n.on_wire) / n.points : 0.0;
  if (e.seen_fraction < limits.min_seen_fraction)
    e.why_not = "too little of the wire is seen (" + std::to_string(n.on_wire) + " of " +
                std::to_string(n.points) + " points of the arc)";
  else if (e.residual_px > limits.max_residual_px)
    e.why_not = "the arc does not fit the wire (residual " + std::to_string(e.residual_px) + " px)";
  else if (std::abs(e.slide_m) >= 0.999 * limits.slide_range_m ||
           std::abs(e.roll_rad) >= 0.999 * limits.roll_range_rad)
    e.why_not = "the best fit is at the edge of the search";
  e.seen = e.why_not.empty();
  return e;
}

}  // namespace

GraspEstimate NeedleTracker::estimate(const StereoPair& pictures, const ArmsState& arms, int arm,
                                      const Pose& expected) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const Image* p : {&pictures.left, &pictures.right})
    if (p->width != left_.width || p->height != left_.height)
      throw std::invalid_argument("the tracker sees " + std::to_string(left_.width) + "x" +
                                  std::to_string(left_.height) + " pictures, not " +
                                  std::to_string(p->width) + "x" + std::to_string(p->height));
  View views[2]{{left_, {}, {}, {}}, {right_, {}, {}, {}}};
  instrumentMasks(arms, views[0], views[1]);
  for (int v = 0; v < 2; ++v) {
    const std::vector<bool> px = wirePixels(v == 0 ? pictures.left : pictures.right);
    cv::Mat wire = cv::Mat::zeros(views[v].hidden.size(), CV_8U);
    for (size_t i = 0; i < px.size(); ++i)
      if (px[i] && !views[v].hidden.data[i]) wire.data[i] = 255;
    // Lone pixels of sensor noise are not wire.
    cv::morphologyEx(wire, wire, cv::MORPH_OPEN, cv::Mat::ones(2, 2, CV_8U));
    views[v].field = centreLineField(wire, views[v].outside);
  }
  const std::vector<ArcPoint> arc = arcPoints();
  const ArcFit fit{arc,
                   scene_->arm(arm).base * PsmKinematics::forward(arms.joints(arm)),
                   expected,
                   {&views[0].camera, &views[1].camera},
                   {&views[0].hidden, &views[1].hidden},
                   {&views[0].field, &views[1].field},
                   {&views[0].outside, &views[1].outside},
                   {limits_.prior_slide_m * 1000, limits_.prior_roll_rad * kRadToDeg}};
  const Eigen::Vector2d x = gaussNewton(fit, coarseSearch(fit, limits_));
  GraspEstimate e = judge(fit, x, limits_);
  e.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

}  // namespace nr
