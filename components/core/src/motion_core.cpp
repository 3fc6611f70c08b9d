#include "cdik/core/motion_core.hpp"

#include <Eigen/Eigenvalues>

#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "cdik/core/distance/pair_distance.hpp"
#include "cdik/core/distance/support_shape.hpp"
#include "cdik/core/dynamic_obstacles.hpp"
#include "cdik/core/target_motion.hpp"

namespace cdik::core {
namespace {

using Clock = std::chrono::steady_clock;
using PointJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJointsPerChain>;

constexpr double kDelassusRegularisation = 1e-3;
// Travel added to a body whose shape changed or whose displacement is not finite: larger than any scene, so
// every distance remembered for it is void.
constexpr double kTravelVoid = 1e3;
// Slack of a remembered distance, m: GJK's own tolerance is 1e-9; this keeps the bound on the safe side.
constexpr double kTravelSlack = 1e-6;

std::size_t warmStartSlot(const Contact& contact) {
  return static_cast<std::size_t>(contact.pair) * kManifoldSlots + static_cast<std::size_t>(contact.feature);
}

double microsecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

bool allFinite(const SceneVector& v) {
  return v.allFinite();
}

bool isFinitePose(const Eigen::Isometry3d& X) {
  return X.matrix().allFinite();
}

/// Poses of every robot body (and bounding-sphere centre) from the chains' forward kinematics at q.
void placeRobotBodies(const SceneModel& model, Workspace& ws, const SceneVector& q) {
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    const ChainModel& chain = model.chains[c];
    forwardKinematics(chain, q.data() + chain.dof_offset, ws.kinematics[c]);
  }
  for (std::size_t b = 0; b < ws.robot_bodies.size(); ++b) {
    const CollisionBody& body = ws.robot_bodies[b];
    const Eigen::Isometry3d X_SG =
        ws.kinematics[static_cast<std::size_t>(body.chain)].X_SL[static_cast<std::size_t>(body.link)] * body.X_LG;
    // How far any point of the body moved since its previous placement: the centre's displacement plus the
    // chord of the rotation, 2 sin(theta / 2) = sqrt(3 - trace(R_new R_old^T)), times the bounding radius.
    const Eigen::Vector3d p_SoC_S = X_SG * body.p_GoCenter_G;
    const double trace = (X_SG.linear() * ws.X_S_robot_geometry[b].linear().transpose()).trace();
    double moved =
        (p_SoC_S - ws.p_S_robot_center[b]).norm() + std::sqrt(std::max(0.0, 3.0 - trace)) * body.bounding_radius;
    if (!(moved < kTravelVoid)) moved = kTravelVoid;
    ws.body_travel[b] += moved;
    ws.X_S_robot_geometry[b] = X_SG;
    ws.p_S_robot_center[b] = p_SoC_S;
  }
}

/// An upper bound of the speed of any point of each robot body, m/s, at the joint velocities qd and at qd_d
/// (the larger of the two): a point p of the body moves at v_c + w x (p - c), with v_c the velocity of the
/// bounding-sphere centre and w the body's angular velocity, so |v_c| + |w| r bounds it (r the bounding
/// radius). Both come from the actual joint velocity vector, so joints that cancel (shoulder and elbow
/// moving the tool straight) do not add up: a bound by the sum of |qd_j| times each joint's reach is several
/// times larger there and makes far, inactive pairs contacts of every cycle.
void boundBodySpeeds(const SceneModel& model, Workspace& ws, const SceneVector& qd, const SceneVector& qd_desired) {
  for (std::size_t b = 0; b < ws.robot_bodies.size(); ++b) {
    const CollisionBody& body = ws.robot_bodies[b];
    const ChainModel& chain = model.chains[static_cast<std::size_t>(body.chain)];
    const ChainKinematics& kinematics = ws.kinematics[static_cast<std::size_t>(body.chain)];
    const Eigen::Vector3d& p_SoC_S = ws.p_S_robot_center[b];
    double bound = 0.0;
    for (const SceneVector* velocity : {&qd, &qd_desired}) {
      Eigen::Vector3d v_center = Eigen::Vector3d::Zero();
      Eigen::Vector3d omega = Eigen::Vector3d::Zero();
      for (int j = 0; j < body.link && j < chain.dof(); ++j) {
        const std::size_t k = static_cast<std::size_t>(j);
        const double rate = (*velocity)[chain.dof_offset + j];
        if (chain.joints[k].type == JointType::kRevolute) {
          omega += rate * kinematics.axis_S[k];
          v_center += rate * kinematics.axis_S[k].cross(p_SoC_S - kinematics.p_SoJo_S[k]);
        } else {
          v_center += rate * kinematics.axis_S[k];
        }
      }
      bound = std::max(bound, v_center.norm() + omega.norm() * body.bounding_radius);
    }
    ws.body_speed_bound[b] = bound;
  }
}

/// Keeps the contacts closest to violation when there are more than the buffer holds.
bool insertContact(Workspace& ws, const Contact& contact) {
  if (ws.contact_count < kMaxContacts) {
    ws.contacts[static_cast<std::size_t>(ws.contact_count++)] = contact;
    return true;
  }
  int worst = 0;
  for (int i = 1; i < kMaxContacts; ++i) {
    const Contact& c = ws.contacts[static_cast<std::size_t>(i)];
    const Contact& w = ws.contacts[static_cast<std::size_t>(worst)];
    if (c.distance - c.clearance > w.distance - w.clearance) worst = i;
  }
  Contact& replaced = ws.contacts[static_cast<std::size_t>(worst)];
  if (contact.distance - contact.clearance < replaced.distance - replaced.clearance) replaced = contact;
  return false;
}

/// Unit vector from b to a; falls back to `fallback` when the points coincide.
Eigen::Vector3d separatingNormal(const Eigen::Vector3d& from_b, const Eigen::Vector3d& to_a,
                                 const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d d = to_a - from_b;
  const double length = d.norm();
  if (length > 1e-9) return d / length;
  const double fallback_length = fallback.norm();
  if (fallback_length > 1e-12) return fallback / fallback_length;
  return Eigen::Vector3d::UnitZ();
}

struct PairDistance {
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d p_SoA_S = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_SoB_S = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_S = Eigen::Vector3d::UnitZ();
  bool penetrating = false;
};

/// Distance of two placed geometries by the core's kernel (core/distance: never above the true distance by more
/// than 1e-9 m, allocation-free). Only an overlapping pair asks FCL for a depth and normal.
PairDistance geometryDistance(Workspace& ws, const fcl::CollisionGeometryd& a, const fcl::Transform3d& X_SA,
                              const fcl::CollisionGeometryd& b, const fcl::Transform3d& X_SB,
                              const Eigen::Vector3d& center_a, double radius_a, const Eigen::Vector3d& center_b,
                              double cutoff) {
  PairDistance out;
  const distance::PairDistanceResult exact = distance::pairDistance(a, X_SA, center_a, radius_a, b, X_SB, cutoff);
  if (!exact.overlapping) {
    out.distance = exact.distance;
    out.p_SoA_S = exact.p_A_S;
    out.p_SoB_S = exact.p_B_S;
    out.normal_S = separatingNormal(out.p_SoB_S, out.p_SoA_S, center_a - center_b);
    return out;
  }
  // Overlapping. libccd's signed distance (EPA) asserts on degenerate polytopes in FCL 0.7, so the depth comes
  // from FCL's own GJK/EPA through collide() with one contact. Its normal points from a to b.
  ws.collision_result.clear();
  fcl::collide(&a, X_SA, &b, X_SB, ws.collision_request, ws.collision_result);
  out.penetrating = true;
  if (ws.collision_result.numContacts() > 0) {
    const fcl::Contactd& contact = ws.collision_result.getContact(0);
    out.distance = -std::abs(contact.penetration_depth);
    out.normal_S = separatingNormal(contact.normal, Eigen::Vector3d::Zero(), center_a - center_b);
    out.p_SoA_S = contact.pos;
    out.p_SoB_S = contact.pos - out.distance * out.normal_S;
  } else {
    // Touching within round-off: zero distance along the centre line.
    out.distance = 0.0;
    out.normal_S = separatingNormal(center_b, center_a, Eigen::Vector3d::UnitZ());
    out.p_SoA_S = exact.p_A_S;
    out.p_SoB_S = exact.p_B_S;
  }
  return out;
}

struct CollisionScan {
  bool penetration = false;
  bool overflow = false;
  int distance_queries = 0;  ///< exact narrow-phase queries, probes included
  int manifold_queries = 0;  ///< of which manifold probes
};

/// Flat-on-flat and edge-on-flat contacts have no unique nearest point: GJK returns any point of the touching
/// feature, and a single contact there lets the body pivot about it and creep into the clearance. So the
/// feature's extent is probed by tilting body a by +-kTilt about the two axes normal to n (pivot: the nearest
/// point) and querying again; of the nearest points found, tilted back, the two that span the feature best
/// become contacts of the pair too, at their distance along n. Four GJK queries, only for pairs
/// within clearance + detection margin. Each probe direction has its own warm-start slot (Contact::feature).
void addManifoldPoints(Workspace& ws, const CollisionBody& a, const fcl::Transform3d& X_SA, const CollisionBody& b,
                       const fcl::Transform3d& X_SB, const Contact& primary, double cutoff, CollisionScan& scan) {
  constexpr double kTilt = 0.02;         // rad: large enough to pick a feature's extreme, small enough to stay local
  constexpr double kMinSpacing = 0.004;  // m
  const Eigen::Vector3d& n = primary.normal_S;
  const Eigen::Vector3d t1 = n.unitOrthogonal();
  const Eigen::Vector3d t2 = n.cross(t1);
  struct Candidate {
    int probe;
    Eigen::Vector3d p_SoA_S;
  };
  std::array<Candidate, kManifoldSlots - 1> candidates;
  int count = 0;
  int probe = 0;
  for (const Eigen::Vector3d* axis : {&t1, &t2}) {
    for (const double sign : {1.0, -1.0}) {
      ++probe;
      // X_SA' = T(pivot) R T(-pivot) X_SA: body a tilted about the nearest point.
      fcl::Transform3d tilt = fcl::Transform3d::Identity();
      tilt.linear() = Eigen::AngleAxisd(sign * kTilt, *axis).toRotationMatrix();
      tilt.translation() = primary.p_SoA_S - tilt.linear() * primary.p_SoA_S;
      ++scan.distance_queries;
      ++scan.manifold_queries;
      const fcl::Transform3d X_SA_tilted = tilt * X_SA;
      const distance::PairDistanceResult probed = distance::pairDistance(
          *a.geometry, X_SA_tilted, X_SA_tilted * a.p_GoCenter_G, a.bounding_radius, *b.geometry, X_SB, cutoff);
      if (probed.overlapping || !(probed.distance > 0.0) || !(probed.distance <= cutoff)) continue;
      candidates[static_cast<std::size_t>(count++)] = {probe, tilt.inverse() * probed.p_A_S};
    }
  }
  // Three points (the nearest one and two probes spanning the most area) support a face without making the
  // Delassus matrix rank-deficient, which would slow PGS down; more would add nothing the solve can use.
  auto emit = [&](const Candidate& candidate) {
    Contact extra = primary;
    extra.feature = candidate.probe;
    extra.distance = primary.distance + n.dot(candidate.p_SoA_S - primary.p_SoA_S);
    extra.p_SoA_S = candidate.p_SoA_S;
    extra.p_SoB_S = candidate.p_SoA_S - extra.distance * n;
    scan.overflow = !insertContact(ws, extra) || scan.overflow;
  };
  int first = -1;
  double first_spacing = kMinSpacing;
  for (int i = 0; i < count; ++i) {
    const double spacing = (candidates[static_cast<std::size_t>(i)].p_SoA_S - primary.p_SoA_S).norm();
    if (spacing > first_spacing) {
      first = i;
      first_spacing = spacing;
    }
  }
  if (first < 0) return;
  emit(candidates[static_cast<std::size_t>(first)]);
  const Eigen::Vector3d line = (candidates[static_cast<std::size_t>(first)].p_SoA_S - primary.p_SoA_S) / first_spacing;
  int second = -1;
  double second_offset = kMinSpacing;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d r = candidates[static_cast<std::size_t>(i)].p_SoA_S - primary.p_SoA_S;
    const double offset = (r - r.dot(line) * line).norm();
    if (offset > second_offset) {
      second = i;
      second_offset = offset;
    }
  }
  if (second >= 0) emit(candidates[static_cast<std::size_t>(second)]);
}

/// The nearest points of up to kMeshFeatures further features of a mesh obstacle within the pair's detection
/// range (distance.hpp: furtherMeshFeatures), each a contact of the pair: a link in a concave corner keeps its
/// clearance to both walls, where the nearest point alone flips between them and lets the link into the other.
void addMeshFeatures(Workspace& ws, const CollisionBody& a, const fcl::Transform3d& X_SA,
                     const Eigen::Vector3d& center_a, const CollisionBody& b, const fcl::Transform3d& X_SB,
                     const Contact& primary, double detection, CollisionScan& scan) {
  const double kMaxCos = std::cos(25.0 * M_PI / 180.0);  // features whose normals differ by more than 25 degrees
  std::array<distance::PairDistanceResult, kMeshFeatures> features;
  scan.distance_queries += kMeshFeatures;
  const int count = distance::furtherMeshFeatures(*a.geometry, X_SA, center_a, a.bounding_radius, *b.geometry, X_SB,
                                                  detection, primary.normal_S, kMaxCos, features.data(), kMeshFeatures);
  for (int k = 0; k < count; ++k) {
    const distance::PairDistanceResult& feature = features[static_cast<std::size_t>(k)];
    Contact extra = primary;
    extra.feature = 1 + kManifoldProbes + k;
    extra.distance = feature.distance;
    extra.p_SoA_S = feature.p_A_S;
    extra.p_SoB_S = feature.p_B_S;
    extra.normal_S = (feature.p_A_S - feature.p_B_S) / feature.distance;
    scan.overflow = !insertContact(ws, extra) || scan.overflow;
  }
}

void noteChainDistance(StepOutput& output, int chain, bool self, double distance, int pair, int body_a) {
  ChainReport& report = output.chains[static_cast<std::size_t>(chain)];
  if (self) {
    if (distance < report.min_self_distance) {
      report.min_self_distance = distance;
      report.closest_self_pair = pair;
    }
  } else if (distance < report.min_distance) {
    report.min_distance = distance;
    report.closest_pair = pair;
    report.closest_body_a = body_a;
  }
}

/// Finds every pair within its clearance + margin at the placed state (eq. 2's set N, measured now).
/// Pairs farther than `report_range` are culled by bounding spheres and reported by that lower bound.
CollisionScan scanContacts(const SceneModel& model, const ControllerConfig& config, Workspace& ws,
                           const DynamicObstacleSource* dynamic_obstacles, double report_range, StepOutput& output) {
  CollisionScan scan;
  ws.contact_count = 0;
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    output.chains[c].min_distance = std::numeric_limits<double>::infinity();
    output.chains[c].closest_pair = -1;
    output.chains[c].closest_body_a = -1;
    output.chains[c].min_self_distance = std::numeric_limits<double>::infinity();
    output.chains[c].closest_self_pair = -1;
    output.chains[c].contact_count = 0;
  }
  for (std::size_t p = 0; p < model.pairs.size(); ++p) {
    const CollisionPair& pair = model.pairs[p];
    const CollisionBody& a = ws.robot_bodies[static_cast<std::size_t>(pair.body_a)];
    const bool self = pair.kind == PairKind::kSelf;
    const CollisionBody& b = self ? ws.robot_bodies[static_cast<std::size_t>(pair.body_b)]
                                  : model.obstacles[static_cast<std::size_t>(pair.body_b)];
    if (!a.geometry || !b.geometry) continue;                                    // an empty attachment slot
    if (self && a.chain == b.chain && std::abs(a.link - b.link) <= 1) continue;  // adjacent (attachments move)
    const Eigen::Vector3d& center_a = ws.p_S_robot_center[static_cast<std::size_t>(pair.body_a)];
    const Eigen::Vector3d center_b =
        self ? ws.p_S_robot_center[static_cast<std::size_t>(pair.body_b)]
             : Eigen::Vector3d(ws.X_S_obstacle_geometry[static_cast<std::size_t>(pair.body_b)] * b.p_GoCenter_G);
    const bool between_chains = self && a.chain != b.chain;
    const double clearance =
        self ? (between_chains ? config.chain_clearance : config.self_clearance) : config.clearance;
    const fcl::Transform3d& X_SGa = ws.X_S_robot_geometry[static_cast<std::size_t>(pair.body_a)];
    const fcl::Transform3d& X_SGb = self ? ws.X_S_robot_geometry[static_cast<std::size_t>(pair.body_b)]
                                         : ws.X_S_obstacle_geometry[static_cast<std::size_t>(pair.body_b)];
    // Lower bound of the distance: the larger of the sphere and the capsule bounds (both enclose the shapes).
    const double sphere_bound = (center_a - center_b).norm() - a.bounding_radius - b.bounding_radius;
    const double capsule_bound = segmentDistance(X_SGa * a.capsule.p_GoA_G, X_SGa * a.capsule.p_GoB_G,
                                                 X_SGb * b.capsule.p_GoA_G, X_SGb * b.capsule.p_GoB_G) -
                                 a.capsule.radius - b.capsule.radius;
    // The pair's last exact distance less how far its bodies can have moved since (obstacles are static).
    const double travel = ws.body_travel[static_cast<std::size_t>(pair.body_a)] +
                          (self ? ws.body_travel[static_cast<std::size_t>(pair.body_b)] : 0.0);
    const double remembered_bound =
        ws.pair_distance_reference[p] - (travel - ws.pair_travel_reference[p]) - kTravelSlack;
    const double lower_bound = std::max({sphere_bound, capsule_bound, remembered_bound});
    // A pair becomes a contact early enough for the bodies to be slowed before they reach the clearance: the
    // detection range grows by how far they can close in one horizon at their current speed bound.
    const double approach = ws.body_speed_bound[static_cast<std::size_t>(pair.body_a)] +
                            (self ? ws.body_speed_bound[static_cast<std::size_t>(pair.body_b)] : 0.0);
    const double detection = clearance + config.detection_margin + approach * config.horizon;
    const double cutoff = std::max(detection, report_range);
    if (lower_bound > cutoff) {
      noteChainDistance(output, a.chain, self, lower_bound, -1, -1);
      if (self) noteChainDistance(output, b.chain, self, lower_bound, -1, -1);
      continue;
    }
    const fcl::Transform3d& X_SB = self ? ws.X_S_robot_geometry[static_cast<std::size_t>(pair.body_b)]
                                        : ws.X_S_obstacle_geometry[static_cast<std::size_t>(pair.body_b)];
    ++scan.distance_queries;
    const PairDistance d =
        geometryDistance(ws, *a.geometry, ws.X_S_robot_geometry[static_cast<std::size_t>(pair.body_a)], *b.geometry,
                         X_SB, center_a, a.bounding_radius, center_b, cutoff);
    ws.pair_distance_reference[p] = d.distance;
    ws.pair_travel_reference[p] = travel;
    scan.penetration = scan.penetration || d.penetrating;
    noteChainDistance(output, a.chain, self, d.distance, static_cast<int>(p), pair.body_a);
    if (self) noteChainDistance(output, b.chain, self, d.distance, static_cast<int>(p), pair.body_a);
    if (d.distance > detection) continue;
    Contact contact;
    contact.pair = static_cast<int>(p);
    contact.body_a = pair.body_a;
    contact.body_b = self ? pair.body_b : -1;
    contact.distance = d.distance;
    contact.clearance = clearance;
    contact.normal_S = d.normal_S;
    contact.p_SoA_S = d.p_SoA_S;
    contact.p_SoB_S = d.p_SoB_S;
    scan.overflow = !insertContact(ws, contact) || scan.overflow;
    if (d.penetrating || d.distance > clearance + config.detection_margin) continue;
    // Manifolds for every pair that can meet flat on flat: obstacles, pairs between chains (hand-overs,
    // gripper on gripper) and attached shapes (grippers, grasped parts). Not between the links of one chain:
    // their housings are rounded, the nearest point unique, and probing them would double a cycle's cost.
    if (!self || between_chains || a.attached || b.attached) {
      addManifoldPoints(ws, a, X_SGa, b, X_SB, contact, cutoff, scan);
    }
    // A non-convex mesh obstacle: in a concave corner each wall is a nearest feature of its own.
    if (!self && distance::isTriangleMesh(*b.geometry))
      addMeshFeatures(ws, a, X_SGa, center_a, b, X_SB, contact, detection, scan);
  }
  if (dynamic_obstacles != nullptr) {
    constexpr int kMaxHitsPerBody = 4;
    std::array<ObstacleHit, kMaxHitsPerBody> hits;
    for (std::size_t b = 0; b < ws.robot_bodies.size(); ++b) {
      const CollisionBody& body = ws.robot_bodies[b];
      if (!body.geometry) continue;  // an empty attachment slot
      double nearest = std::numeric_limits<double>::infinity();
      const int count = dynamic_obstacles->closestObstacles(
          *body.geometry, ws.X_S_robot_geometry[b], ws.p_S_robot_center[b], body.bounding_radius,
          config.clearance + config.detection_margin + ws.body_speed_bound[b] * config.horizon, hits.data(),
          kMaxHitsPerBody, nearest);
      noteChainDistance(output, body.chain, false, nearest, -1, static_cast<int>(b));
      for (int h = 0; h < count; ++h) {
        const ObstacleHit& hit = hits[static_cast<std::size_t>(h)];
        scan.penetration = scan.penetration || hit.distance <= 0.0;
        Contact contact;
        contact.pair = -1;
        contact.body_a = static_cast<int>(b);
        contact.distance = hit.distance;
        contact.clearance = config.clearance;
        contact.normal_S = hit.normal_S;
        contact.p_SoA_S = hit.p_SoA_S;
        contact.p_SoB_S = hit.p_SoB_S;
        scan.overflow = !insertContact(ws, contact) || scan.overflow;
      }
    }
  }
  for (int i = 0; i < ws.contact_count; ++i) {
    const Contact& contact = ws.contacts[static_cast<std::size_t>(i)];
    output.chains[static_cast<std::size_t>(model.robot_bodies[static_cast<std::size_t>(contact.body_a)].chain)]
        .contact_count++;
    if (contact.body_b >= 0) {
      output.chains[static_cast<std::size_t>(model.robot_bodies[static_cast<std::size_t>(contact.body_b)].chain)]
          .contact_count++;
    }
  }
  return scan;
}

/// Scales v (one chain's joint velocities) uniformly so that no joint exceeds its scaled velocity limit.
void limitChainVelocity(const ChainModel& chain, double scaling, double* v) {
  double factor = 1.0;
  for (int i = 0; i < chain.dof(); ++i) {
    const double limit = chain.joints[static_cast<std::size_t>(i)].velocity_max * scaling;
    if (std::abs(v[i]) * factor > limit) factor = limit / std::abs(v[i]);
  }
  if (factor < 1.0) {
    for (int i = 0; i < chain.dof(); ++i) v[i] *= factor;
  }
}

/// Smallest singular value of the tool Jacobian (linear rows in m/rad, angular in rad/rad).
double smallestSingularValue(const ChainJacobian& J) {
  const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> spectrum(JJt, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, spectrum.eigenvalues()(0)));
}

/// Near a singular posture (the arm stretched out, wrist axes aligned) damped least squares keeps joint speeds
/// finite but large: a target beyond reach made the UR10e's elbow run at its 3.14 rad/s limit into the stretched
/// posture and through it. Motion that brings the chain closer to the singularity (sigma_min of J shrinks along
/// it) is limited to the joint speed from which kSingularBraking of the acceleration limits stops it before
/// sigma_min reaches kSingularStop (distance estimated from sigma_min's rate of change along the motion; the
/// fraction leaves room for the optimal controller, which follows the prediction over the horizon, not at once);
/// motion away from it is left alone. Checked only under kSingularWatch, where that distance can matter.
constexpr double kSingularWatch = 0.25;
constexpr double kSingularStop = 0.04;
constexpr double kSingularBraking = 0.25;

void slowTowardsSingularity(const ChainModel& chain, const ControllerConfig& config, const ChainJacobian& J,
                            const double* q, double* qd_desired) {
  const double sigma = smallestSingularValue(J);
  if (!(sigma < kSingularWatch)) return;
  const int n = chain.dof();
  double speed = 0.0;
  double deceleration = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    speed += qd_desired[i] * qd_desired[i];
    deceleration = std::min(deceleration, chain.joints[static_cast<std::size_t>(i)].acceleration_max);
  }
  speed = std::sqrt(speed);
  deceleration *= kSingularBraking * config.acceleration_scaling;
  if (!(speed > 0.0) || !(deceleration > 0.0)) return;
  // sigma_min a small step (1 mrad of joint motion) along the desired velocity.
  constexpr double kProbe = 1e-3;
  std::array<double, kMaxJointsPerChain> q_probe{};
  for (int i = 0; i < n; ++i) q_probe[static_cast<std::size_t>(i)] = q[i] + kProbe * qd_desired[i] / speed;
  ChainKinematics probe;
  forwardKinematics(chain, q_probe.data(), probe);
  ChainJacobian J_probe;
  toolJacobian(chain, probe, J_probe);
  const double shrink_rate = (sigma - smallestSingularValue(J_probe)) / kProbe;  // per rad of joint motion
  if (!(shrink_rate > 0.0)) return;
  const double distance = std::max(0.0, sigma - kSingularStop) / shrink_rate;  // rad of joint motion left
  const double allowed = std::sqrt(2.0 * deceleration * distance);
  if (speed <= allowed) return;
  for (int i = 0; i < n; ++i) qd_desired[i] *= allowed / speed;
}

/// CLIK, eq. (7): qd_d = K J^dagger phi + (I - J^dagger J) k_n (q~ - q), with damped least squares.
void clikVelocity(const ChainModel& chain, const ControllerConfig& config, const ChainKinematics& kinematics,
                  const ChainTarget& target, const double* q, ChainJacobian& J, double* qd_desired) {
  const int n = chain.dof();
  toolJacobian(chain, kinematics, J);
  Eigen::Matrix<double, 6, 1> phi;
  phi.head<3>() = config.position_gain * (target.X_ST.translation() - kinematics.X_ST.translation());
  phi.tail<3>() = config.orientation_gain * rotationLog(target.X_ST.linear() * kinematics.X_ST.linear().transpose());
  // Saturation: a far target must not turn into a prediction far outside the range where the contact
  // linearisation of the CDS holds; direction is kept.
  const double linear = phi.head<3>().norm();
  if (linear > config.max_tool_speed) phi.head<3>() *= config.max_tool_speed / linear;
  const double angular = phi.tail<3>().norm();
  if (angular > config.max_tool_angular_speed) phi.tail<3>() *= config.max_tool_angular_speed / angular;
  Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
  JJt.diagonal().array() += config.damping * config.damping;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> factor(JJt);
  ChainVector task(n);
  task.noalias() = J.transpose() * factor.solve(phi);
  // Null-space posture term: (I - J^+ J) applied to the attractor.
  ChainVector posture(n);
  for (int i = 0; i < n; ++i) posture[i] = config.nullspace_gain * (chain.default_posture[i] - q[i]);
  Eigen::Matrix<double, 6, 1> J_posture = J * posture;
  ChainVector projected(n);
  projected.noalias() = posture - J.transpose() * factor.solve(J_posture);
  for (int i = 0; i < n; ++i) qd_desired[i] = task[i] + projected[i];
  slowTowardsSingularity(chain, config, J, q, qd_desired);
}

/// W = J_T^T D J_T + epsilon M of one chain, factorised. Returns false if not positive definite.
bool factorMetric(const ChainModel& chain, const ControllerConfig& config, Workspace& ws, std::size_t c) {
  const int n = chain.dof();
  ChainJacobian& J = ws.J_tool[c];
  toolJacobian(chain, ws.kinematics[c], J);
  massMatrix(chain, ws.kinematics[c], ws.M);
  const double L2 = config.metric_orientation_length * config.metric_orientation_length;
  ChainMatrix& W = ws.metric[c];
  W.resize(n, n);
  W.noalias() = J.topRows<3>().transpose() * J.topRows<3>();
  W.noalias() += L2 * (J.bottomRows<3>().transpose() * J.bottomRows<3>());
  W += config.metric_inertia_weight * ws.M;
  W.diagonal().array() += 1e-9;  // keeps W definite for massless, singular chains
  ws.metric_factor[c].compute(W);
  return ws.metric_factor[c].info() == Eigen::Success;
}

/// Adds sign * n^T J_p(point) of a contact to row `row` of J_N.
void addContactRow(const SceneModel& model, Workspace& ws, int row, int body, const Eigen::Vector3d& point,
                   const Eigen::Vector3d& normal, double sign, PointJacobian& Jv) {
  const CollisionBody& b = ws.robot_bodies[static_cast<std::size_t>(body)];
  const ChainModel& chain = model.chains[static_cast<std::size_t>(b.chain)];
  pointJacobian(chain, ws.kinematics[static_cast<std::size_t>(b.chain)], b.link, point, Jv);
  for (int i = 0; i < chain.dof(); ++i) ws.J_N(row, chain.dof_offset + i) += sign * normal.dot(Jv.col(i));
}

/// The chain of a scene joint, and its model.
std::size_t chainOf(const SceneModel& model, int scene_joint) {
  std::size_t c = 0;
  while (c + 1 < model.chains.size() && scene_joint >= model.chains[c].dof_offset + model.chains[c].dof()) ++c;
  return c;
}
const JointModel& jointOf(const SceneModel& model, int scene_joint) {
  const ChainModel& chain = model.chains[chainOf(model, scene_joint)];
  return chain.joints[static_cast<std::size_t>(scene_joint - chain.dof_offset)];
}

/// Proximal passes of the constrained dynamics when a limit row pushes back (solveConstrainedDynamics).
constexpr int kLimitProximalPasses = 4;
/// The relative regularisation of a row on one joint (a limit row of the constrained dynamics, a box row of the
/// command's projection): small, since its bias (this times W^-1_jj times its multiplier) lands on the joint's
/// limit and the wrist joints' W^-1_jj is large; enough to keep PGS's direct solve definite. (The contacts' is
/// kDelassusRegularisation.)
constexpr double kJointRowRegularisation = 1e-9;

/// rad (m): a joint this close to a limit gets its row whatever its velocity.
constexpr double kLimitBand = 0.01;

/// The joint-limit rows of the constrained dynamics: a joint that could reach a position limit within one
/// horizon (at the larger of its velocity and the CLIK's, plus kLimitBand) gets a unilateral row on its nearer
/// limit, C = the gap to it, with the contacts' Baumgarte law (J qd >= -beta C / T). Solved with the contacts,
/// a limit never undoes a collision correction: the LCP finds the correction that respects both.
void collectLimitRows(const SceneModel& model, const ControllerConfig& config, Workspace& ws, const SceneVector& q,
                      const SceneVector& qd, const SceneVector& qd_desired) {
  ws.limit_row_count = 0;
  for (const ChainModel& chain : model.chains) {
    for (int i = 0; i < chain.dof(); ++i) {
      const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      if (!std::isfinite(joint.position_min) || !std::isfinite(joint.position_max)) continue;  // continuous
      const int j = chain.dof_offset + i;
      const double travel = config.horizon * std::max(std::abs(qd[j]), std::abs(qd_desired[j])) + kLimitBand;
      const double below = q[j] - joint.position_min;
      const double above = joint.position_max - q[j];
      if (std::min(below, above) > travel || ws.contact_count + ws.limit_row_count >= kMaxConstraintRows) continue;
      const auto row = static_cast<std::size_t>(ws.limit_row_count++);
      ws.limit_joint[row] = j;
      ws.limit_side[row] = below <= above ? 1.0 : -1.0;
    }
  }
}

/// The constrained dynamics solve, eqs. (2)-(6), in joint coordinates, over the contacts and the joint-limit
/// rows. Writes q(X+) into q_predicted.
PgsResult solveConstrainedDynamics(const SceneModel& model, const ControllerConfig& config, Workspace& ws,
                                   const SceneVector& q, const SceneVector& qd_desired, StepOutput& output) {
  const int contacts = ws.contact_count;
  const int s = contacts + ws.limit_row_count;
  const int N = model.total_dof;
  const double T = config.horizon;
  output.q_predicted = q + T * qd_desired;
  PgsResult pgs;
  pgs.converged = true;
  if (s == 0) {
    std::fill(ws.lambda_by_pair.begin(), ws.lambda_by_pair.end(), 0.0);
    return pgs;
  }
  PointJacobian Jv(3, kMaxJointsPerChain);
  ws.J_N.setZero(s, N);
  ws.row_violation.resize(s);
  for (int k = 0; k < contacts; ++k) {
    const Contact& contact = ws.contacts[static_cast<std::size_t>(k)];
    addContactRow(model, ws, k, contact.body_a, contact.p_SoA_S, contact.normal_S, 1.0, Jv);
    if (contact.body_b >= 0) addContactRow(model, ws, k, contact.body_b, contact.p_SoB_S, contact.normal_S, -1.0, Jv);
    ws.row_violation[k] = contact.distance - contact.clearance;
  }
  for (int r = 0; r < ws.limit_row_count; ++r) {
    const int j = ws.limit_joint[static_cast<std::size_t>(r)];
    const double side = ws.limit_side[static_cast<std::size_t>(r)];
    const JointModel& joint = jointOf(model, j);
    ws.J_N(contacts + r, j) = side;  // d/dt (q - q_min) = qd; d/dt (q_max - q) = -qd
    ws.row_violation[contacts + r] = side > 0.0 ? q[j] - joint.position_min : joint.position_max - q[j];
  }
  // W^-1 J_N^T, chain block by chain block (W is block diagonal).
  ws.Winv_JNt.resize(N, s);
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    const ChainModel& chain = model.chains[c];
    const int n = chain.dof();
    for (int k = 0; k < s; ++k) {
      ChainVector column = ws.J_N.row(k).segment(chain.dof_offset, n).transpose();
      // A contact of another chain has a zero row here, and so a zero column: no solve needed.
      if (!column.isZero(0.0)) ws.metric_factor[c].solveInPlace(column);
      ws.Winv_JNt.col(k).segment(chain.dof_offset, n) = column;
    }
  }
  ws.G.resize(s, s);
  ws.G.noalias() = ws.J_N * ws.Winv_JNt;
  // Contacts of one manifold are redundant (G is singular there) and PGS then crawls; a relative diagonal
  // regularisation (constraint force mixing) makes the solution unique at a cost of 1e-3 of each multiplier's
  // own effect.
  // A limit row is never redundant with another; its bias would land on the limit: it gets almost none.
  for (int k = 0; k < s; ++k) ws.G(k, k) *= 1.0 + (k < contacts ? kDelassusRegularisation : kJointRowRegularisation);
  // eta of eq. (4): (-beta C / T - J_N V) / T, with C = d - rho_0 measured now and V the CLIK velocity.
  ws.eta.resize(s);
  ws.lambda.resize(s);
  const ContactVector JN_V = ws.J_N * qd_desired;
  for (int k = 0; k < s; ++k) {
    ws.eta[k] = (-config.baumgarte_beta * ws.row_violation[k] / T - JN_V[k]) / T;
    ws.lambda[k] = 0.0;  // a contact of a pair starts from its pair's last multiplier, a limit row cold
    if (k < contacts && ws.contacts[static_cast<std::size_t>(k)].pair >= 0) {
      ws.lambda[k] = ws.lambda_by_pair[warmStartSlot(ws.contacts[static_cast<std::size_t>(k)])];
    }
  }
  pgs = solveLcpPgs(ws.G, ws.eta, config.pgs_max_iterations, config.pgs_tolerance, ws.lambda, &ws.pgs_scratch);
  // A limit row that pushes back makes the contacts' multipliers large, and their regularisation's bias
  // (kDelassusRegularisation G_kk lambda_k) millimetres. A few proximal passes take it out: the solve again with
  // eta + that bias, warm started, whose fixed point solves the unregularised LCP. Only then, and at most
  // kLimitProximalPasses: a bounded cost, near a limit only.
  bool limit_active = false;
  for (int r = 0; r < ws.limit_row_count; ++r) limit_active = limit_active || ws.lambda[contacts + r] > 0.0;
  if (limit_active) {
    ws.eta_command = ws.eta;  // the eta of eq. (4), kept while the passes shift ws.eta (fixed capacity)
    for (int pass = 0; pass < kLimitProximalPasses; ++pass) {
      double moved = 0.0;
      for (int k = 0; k < contacts; ++k) {
        const double bias = kDelassusRegularisation / (1.0 + kDelassusRegularisation) * ws.G(k, k) * ws.lambda[k];
        moved = std::max(moved, std::abs(ws.eta_command[k] + bias - ws.eta[k]));
        ws.eta[k] = ws.eta_command[k] + bias;
      }
      if (!(moved > 0.1 * config.pgs_tolerance)) break;
      const PgsResult again =
          solveLcpPgs(ws.G, ws.eta, config.pgs_max_iterations, config.pgs_tolerance, ws.lambda, &ws.pgs_scratch);
      pgs.iterations += again.iterations;
      pgs.converged = again.converged;
      pgs.residual = again.residual;
    }
    ws.eta = ws.eta_command;
  }
  std::fill(ws.lambda_by_pair.begin(), ws.lambda_by_pair.end(), 0.0);
  for (int r = 0; r < ws.limit_row_count; ++r) {
    if (ws.lambda[contacts + r] > 0.0) {
      output.chains[chainOf(model, ws.limit_joint[static_cast<std::size_t>(r)])].constraints_active = true;
    }
  }
  for (int k = 0; k < contacts; ++k) {
    const Contact& contact = ws.contacts[static_cast<std::size_t>(k)];
    if (contact.pair >= 0) ws.lambda_by_pair[warmStartSlot(contact)] = ws.lambda[k];
    if (ws.lambda[k] > 0.0) {
      output.chains[static_cast<std::size_t>(model.robot_bodies[static_cast<std::size_t>(contact.body_a)].chain)]
          .constraints_active = true;
      if (contact.body_b >= 0) {
        output.chains[static_cast<std::size_t>(model.robot_bodies[static_cast<std::size_t>(contact.body_b)].chain)]
            .constraints_active = true;
      }
    }
  }
  // Eq. (6) in joint coordinates: q(X+) = q + T V + T^2 W^-1 J_N^T lambda.
  output.q_predicted.noalias() += (T * T) * (ws.Winv_JNt * ws.lambda);
  return pgs;
}

/// Minimum-acceleration optimal control from {q, qd} to {q(X+), 0} over T; then symplectic Euler over dt,
/// within the acceleration, velocity and position limits of each chain.
void optimalControl(const SceneModel& model, const ControllerConfig& config, double dt, const SceneVector& q,
                    const SceneVector& qd, StepOutput& output) {
  const double T = config.horizon;
  for (const ChainModel& chain : model.chains) {
    const int o = chain.dof_offset;
    const int n = chain.dof();
    for (int i = 0; i < n; ++i) {
      const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      output.q_predicted[o + i] = std::clamp(output.q_predicted[o + i], joint.position_min, joint.position_max);
      output.qdd_command[o + i] =
          -(2.0 / (T * T)) * (3.0 * q[o + i] - 3.0 * output.q_predicted[o + i] + 2.0 * T * qd[o + i]);
    }
    // One factor for the whole chain keeps the joint-space direction (and so the tool path) of the action.
    double factor = 1.0;
    for (int i = 0; i < n; ++i) {
      const double limit = chain.joints[static_cast<std::size_t>(i)].acceleration_max * config.acceleration_scaling;
      if (std::abs(output.qdd_command[o + i]) * factor > limit) factor = limit / std::abs(output.qdd_command[o + i]);
    }
    for (int i = 0; i < n; ++i) {
      output.qdd_command[o + i] *= factor;
      output.qd_command[o + i] = qd[o + i] + dt * output.qdd_command[o + i];
    }
    limitChainVelocity(chain, config.velocity_scaling, output.qd_command.data() + o);
    for (int i = 0; i < n; ++i) {
      const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      double next = q[o + i] + dt * output.qd_command[o + i];
      if (next <= joint.position_min || next >= joint.position_max) {
        next = std::clamp(next, joint.position_min, joint.position_max);
        output.qd_command[o + i] = 0.0;
      }
      output.q_command[o + i] = next;
    }
  }
}

/// The joint velocities a command may have this cycle, from the state (q, qd): within one cycle's change at the
/// acceleration limits, the velocity limits and what keeps q + dt qd_command within the position limits (all
/// with the scalings). Where they exclude each other the position limits win, then the acceleration limits
/// (a state faster than a lowered velocity limit slows down at the acceleration limit, it does not jump).
void commandVelocityBox(const SceneModel& model, const ControllerConfig& config, double dt, const SceneVector& q,
                        const SceneVector& qd, bool with_acceleration, SceneVector& lo, SceneVector& hi) {
  for (const ChainModel& chain : model.chains) {
    for (int i = 0; i < chain.dof(); ++i) {
      const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      const int j = chain.dof_offset + i;
      const double change = with_acceleration ? joint.acceleration_max * config.acceleration_scaling * dt
                                              : std::numeric_limits<double>::infinity();
      const double speed = joint.velocity_max * config.velocity_scaling;
      double low = std::max(qd[j] - change, -speed);
      double high = std::min(qd[j] + change, speed);
      if (low > high) low = high = qd[j] > speed ? qd[j] - change : qd[j] + change;
      const double position_low = (joint.position_min - q[j]) / dt;
      const double position_high = (joint.position_max - q[j]) / dt;
      if (low > position_high) {
        low = high = position_high;
      } else if (high < position_low) {
        low = high = position_low;
      } else {
        low = std::max(low, position_low);
        high = std::min(high, position_high);
      }
      lo[j] = low;
      hi[j] = high;
    }
  }
}

/// rad/s: a joint this far outside its box gets a row of its own in the next round of the projection.
constexpr double kBoxRowTolerance = 1e-12;
/// Rounds of the projection: each adds the rows of the joints the previous one left outside their box.
constexpr int kBoxRounds = 8;

/// The projection's LCP: the s contact rows (the CDS's regularised Delassus block) and the joint rows of
/// ws.box_row_*: row r is sign e_j, so its column of W^-1 J^T is sign W^-1 e_j (its chain's block), its entry
/// against contact k sign (W^-1 J_N^T)(j, k), against joint row r' sign sign' W^-1(j, j').
void buildProjectionRows(const SceneModel& model, const ControllerConfig& config, Workspace& ws, int s,
                         const SceneVector& x_free) {
  const int N = model.total_dof;
  const int m = s + ws.box_rows;
  ws.G_command.resize(m, m);
  ws.Winv_Jt_command.resize(N, m);
  ws.eta_command.resize(m);
  ws.G_command.topLeftCorner(s, s) = ws.G;
  // The command's contact rows are kept to the PGS tolerance by the gate: the CDS's regularisation (a bias of
  // kDelassusRegularisation G_kk mu_k, large where joint rows push back) is taken down to kJointRowRegularisation.
  for (int k = 0; k < std::min(s, ws.contact_count); ++k) {
    ws.G_command(k, k) *= (1.0 + kJointRowRegularisation) / (1.0 + kDelassusRegularisation);
  }
  ws.Winv_Jt_command.leftCols(s) = ws.Winv_JNt;
  for (int k = 0; k < s; ++k) {
    ws.eta_command[k] = -config.baumgarte_beta * ws.row_violation[k] / config.horizon - ws.J_N.row(k).dot(x_free);
  }
  for (int r = 0; r < ws.box_rows; ++r) {
    const int j = ws.box_row_joint[static_cast<std::size_t>(r)];
    const double sign = ws.box_row_sign[static_cast<std::size_t>(r)];
    const std::size_t c = chainOf(model, j);
    const int o = model.chains[c].dof_offset;
    const int n = model.chains[c].dof();
    const int row = s + r;
    ws.Winv_Jt_command.col(row).setZero();
    ws.Winv_Jt_command.col(row).segment(o, n) = sign * ws.metric_inverse[c].col(j - o);
    for (int k = 0; k < s; ++k) ws.G_command(row, k) = ws.G_command(k, row) = sign * ws.Winv_JNt(j, k);
    for (int r2 = 0; r2 < ws.box_rows; ++r2) {
      const int j2 = ws.box_row_joint[static_cast<std::size_t>(r2)];
      const bool same_chain = j2 >= o && j2 < o + n;
      ws.G_command(row, s + r2) =
          same_chain ? sign * ws.box_row_sign[static_cast<std::size_t>(r2)] * ws.metric_inverse[c](j - o, j2 - o) : 0.0;
    }
    ws.G_command(row, row) *= 1.0 + kJointRowRegularisation;
    const double bound = sign > 0.0 ? ws.qd_box_lo[j] : ws.qd_box_hi[j];
    ws.eta_command[row] = sign * (bound - x_free[j]);
  }
}

/// Whether qd_command keeps every collected contact's bound, J_N qd >= -beta C / T, to the PGS tolerance (the
/// command gate's own test, contactBoundProblem).
bool keepsContactBounds(const ControllerConfig& config, const Workspace& ws, int s, const SceneVector& qd_command) {
  for (int k = 0; k < s; ++k) {
    const double bound = -config.baumgarte_beta * ws.row_violation[k] / config.horizon;
    if (!(ws.J_N.row(k).dot(qd_command) >= bound - config.pgs_tolerance)) return false;
  }
  return true;
}

/// The projection's LCP over the s contacts and, round by round, the joints x leaves outside ws.qd_box_*;
/// x = x_free + W^-1 J^T mu on return, the box not yet imposed.
PgsResult solveProjection(const SceneModel& model, const ControllerConfig& config, Workspace& ws, int s,
                          const SceneVector& x_free, SceneVector& x) {
  const int N = model.total_dof;
  PgsResult pgs;
  ws.box_rows = 0;
  ws.mu.setZero(s);
  for (int round = 0; round < kBoxRounds; ++round) {
    buildProjectionRows(model, config, ws, s, x_free);
    pgs = solveLcpPgs(ws.G_command, ws.eta_command, config.pgs_max_iterations, config.pgs_tolerance, ws.mu,
                      &ws.pgs_scratch);
    x.noalias() = x_free + ws.Winv_Jt_command * ws.mu;
    // The joints this left outside their box become rows (sign qd_j >= sign bound) of the next round.
    const int rows_before = ws.box_rows;
    for (int j = 0; j < N && s + ws.box_rows < kMaxConstraintRows; ++j) {
      const bool below = x[j] < ws.qd_box_lo[j] - kBoxRowTolerance;
      const bool above = x[j] > ws.qd_box_hi[j] + kBoxRowTolerance;
      if (!below && !above) continue;
      const double sign = below ? 1.0 : -1.0;
      bool has_row = false;  // a joint may have a row for each side of its box
      for (int r = 0; r < ws.box_rows; ++r) {
        has_row = has_row || (ws.box_row_joint[static_cast<std::size_t>(r)] == j &&
                              ws.box_row_sign[static_cast<std::size_t>(r)] == sign);
      }
      if (has_row) continue;
      ws.box_row_joint[static_cast<std::size_t>(ws.box_rows)] = j;
      ws.box_row_sign[static_cast<std::size_t>(ws.box_rows)] = sign;
      ++ws.box_rows;
    }
    if (ws.box_rows == rows_before) break;
    ws.mu.conservativeResize(s + ws.box_rows);  // the rows so far keep their multipliers as the warm start
    ws.mu.tail(ws.box_rows - rows_before).setZero();
  }
  return pgs;
}

/// Safety projection of the command (issue 12, point 3): the optimal controller lags the CDS prediction, so the
/// velocity it commands may still close a contact faster than eq. (2) allows, and its velocity limiting may
/// change a joint by more than the acceleration limits allow in a cycle. The command becomes the nearest, in the
/// CDS metric W, to the optimal controller's that satisfies both: J_N qd_cmd >= -beta C / T on every collected
/// contact and qd_cmd within this cycle's box (commandVelocityBox), qd_cmd = qd_oc + W^-1 J^T mu over the
/// contact rows and the rows of the joints whose box binds, by PGS on the same Delassus rows (no new distance
/// query). Inactive (mu = 0) whenever the command already complies.
///
/// When no command within the acceleration limits keeps the contacts (a link that closes too fast to be
/// stopped in one cycle at them: the Baumgarte bound asks beta / T of the closing speed as deceleration), the
/// clearance comes first: the projection is solved again within the velocity and position limits alone and
/// `acceleration_exceeded` is set (StepStatus::kAccelerationExceeded). The velocity and position box is always
/// hard.
PgsResult projectCommand(const SceneModel& model, const ControllerConfig& config, Workspace& ws, double dt,
                         const SceneVector& q, const SceneVector& qd, bool with_contacts, StepOutput& output,
                         bool& acceleration_exceeded) {
  PgsResult pgs;
  pgs.converged = true;
  acceleration_exceeded = false;
  const int N = model.total_dof;
  const int s = with_contacts ? ws.contact_count + ws.limit_row_count : 0;  // the CDS's rows
  SceneVector& x = output.qd_command;
  commandVelocityBox(model, config, dt, q, qd, true, ws.qd_box_lo, ws.qd_box_hi);
  bool needed = !keepsContactBounds(config, ws, s, x);
  for (int j = 0; j < N && !needed; ++j) needed = x[j] < ws.qd_box_lo[j] || x[j] > ws.qd_box_hi[j];
  if (needed && s > 0) {
    const SceneVector x_free = x;
    for (std::size_t c = 0; c < model.chains.size(); ++c) {
      const int n = model.chains[c].dof();
      ws.metric_inverse[c] = ws.metric_factor[c].solve(ChainMatrix::Identity(n, n));
    }
    pgs = solveProjection(model, config, ws, s, x_free, x);
    for (int j = 0; j < N; ++j) x[j] = std::clamp(x[j], ws.qd_box_lo[j], ws.qd_box_hi[j]);
    if (!keepsContactBounds(config, ws, s, x)) {
      commandVelocityBox(model, config, dt, q, qd, false, ws.qd_box_lo, ws.qd_box_hi);
      pgs = solveProjection(model, config, ws, s, x_free, x);
      acceleration_exceeded = true;
    }
  }
  // The box is hard; positions follow from the velocities (within the position limits by the box).
  for (const ChainModel& chain : model.chains) {
    for (int i = 0; i < chain.dof(); ++i) {
      const int j = chain.dof_offset + i;
      const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      x[j] = std::clamp(x[j], ws.qd_box_lo[j], ws.qd_box_hi[j]);
      output.q_command[j] = std::clamp(q[j] + dt * x[j], joint.position_min, joint.position_max);
    }
  }
  output.qdd_command = (x - qd) / dt;
  return pgs;
}

/// m: a tool this far short of its aim, with no progress towards it, has stalled there.
constexpr double kAimStallDistance = 0.005;

/// Step 5: whether each targeted chain follows, is blocked by a non-tool contact or was given an unreachable
/// target (tracking_monitor.hpp). At the cycle's state: ws.kinematics and ws.J_tool are still those of q.
void assessTracking(const SceneModel& model, const ControllerConfig& config, double dt, const StepInput& input,
                    Workspace& ws, StepOutput& output) {
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    const ChainModel& chain = model.chains[c];
    ChainReport& report = output.chains[c];
    ChainTrackingState& state = ws.tracking[c];
    if (!report.target_valid || input.hold) {
      // Nothing to follow: no new evidence of a stall, so a condition ends after its leave time (a pose that
      // comes a cycle late must not end an episode and start another).
      report.condition = updateTracking(ChainTrackingEvidence{}, dt, state);
      report.condition_episodes = state.episodes;
      if (report.condition == TrackingCondition::kTracking) {
        ws.stall_radius[c] = std::numeric_limits<double>::infinity();
        ws.aim_progress_ratio[c] = 1.0;
      }
      continue;
    }
    const Eigen::Vector3d p_ST_target = input.targets[c].X_ST.translation();
    const Eigen::Vector3d p_S_tool = ws.kinematics[c].X_ST.translation();
    ChainTrackingEvidence evidence;
    evidence.tool_error = (p_ST_target - p_S_tool).norm();
    evidence.beyond_reach = std::max(0.0, (p_ST_target - ws.reach[c].p_SoJ0_S).norm() - ws.reach[c].bound);
    // Tool speed the command makes towards a point, and the speed CLIK asks for towards it.
    const auto progressTowards = [&](const Eigen::Vector3d& p_S_point, double& asked) {
      const Eigen::Vector3d error = p_S_point - p_S_tool;
      const double distance = error.norm();
      asked = std::min(config.position_gain * distance, config.max_tool_speed);
      if (!(distance > 0.0)) return 0.0;
      const auto J_v = ws.J_tool[c].topRows<3>();
      double progress = 0.0;
      for (int i = 0; i < chain.dof(); ++i) {
        progress += (error / distance).dot(J_v.col(i)) * output.qd_command[chain.dof_offset + i];
      }
      return progress;
    };
    evidence.command_progress = progressTowards(p_ST_target, evidence.asked_progress);
    double asked_to_aim = 0.0;
    const double progress_to_aim = progressTowards(ws.p_S_aim[c], asked_to_aim);
    double holding_lambda = 0.0;
    int holding_body = -1;
    for (int k = 0; k < ws.contact_count; ++k) {
      if (!(ws.lambda[k] > 0.0)) continue;
      const Contact& contact = ws.contacts[static_cast<std::size_t>(k)];
      for (const int body : {contact.body_a, contact.body_b}) {
        if (body < 0) continue;
        const CollisionBody& robot_body = ws.robot_bodies[static_cast<std::size_t>(body)];
        if (robot_body.chain != static_cast<int>(c)) continue;
        if (robot_body.link >= chain.dof()) {
          evidence.tool_contact = true;
        } else if (ws.lambda[k] > holding_lambda) {
          holding_lambda = ws.lambda[k];
          evidence.holding_contact = k;
          holding_body = body;
        }
      }
    }
    report.condition = updateTracking(evidence, dt, state);
    // Short of the aim with nothing holding the chain: as far as it goes that way (a stretched, singular or
    // joint-limited posture, where it would otherwise oscillate); aim no farther until it tracks again.
    const double ratio = asked_to_aim > 1e-9 ? progress_to_aim / asked_to_aim : 1.0;
    const double smoothing = std::min(1.0, dt / TrackingThresholds::kEnterTime);
    ws.aim_progress_ratio[c] += smoothing * (ratio - ws.aim_progress_ratio[c]);
    const bool held = evidence.holding_contact >= 0 || evidence.tool_contact;
    if (report.condition == TrackingCondition::kTracking) {
      ws.stall_radius[c] = std::numeric_limits<double>::infinity();
    } else if (!held && (ws.p_S_aim[c] - p_S_tool).norm() > kAimStallDistance &&
               ws.aim_progress_ratio[c] < TrackingThresholds::kProgressFraction) {
      ws.stall_radius[c] = std::min(ws.stall_radius[c], (p_S_tool - ws.reach[c].p_SoJ0_S).norm());
    }
    report.tool_error = evidence.tool_error;
    report.beyond_reach = evidence.beyond_reach;
    report.condition_episodes = state.episodes;
    if (report.condition == TrackingCondition::kBlocked && evidence.holding_contact >= 0) {
      report.blocking_pair = ws.contacts[static_cast<std::size_t>(evidence.holding_contact)].pair;
      report.blocking_body = holding_body;
    }
  }
}

StepStatus commandStatus(CommandProblem problem) {
  switch (problem) {
    case CommandProblem::kNotFinite:
      return StepStatus::kCommandNotFinite;
    case CommandProblem::kClosesAContact:
      return StepStatus::kCommandClosesContact;
    default:
      return StepStatus::kCommandOutsideLimits;
  }
}

StepStatus worse(StepStatus a, StepStatus b) {
  // Order of severity: a refused command > invalid input > penetration > acceleration exceeded > overflow > not
  // converged > ok.
  auto rank = [](StepStatus s) {
    switch (s) {
      case StepStatus::kCommandNotFinite:
        return 9;
      case StepStatus::kCommandClosesContact:
        return 8;
      case StepStatus::kCommandOutsideLimits:
        return 7;
      case StepStatus::kInvalidInput:
        return 5;
      case StepStatus::kPenetration:
        return 4;
      case StepStatus::kAccelerationExceeded:
        return 3;
      case StepStatus::kContactOverflow:
        return 2;
      case StepStatus::kSolverNotConverged:
        return 1;
      case StepStatus::kOk:
        return 0;
    }
    return 0;
  };
  return rank(a) >= rank(b) ? a : b;
}

}  // namespace

const char* toString(StepStatus status) {
  switch (status) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kInvalidInput:
      return "invalid input";
    case StepStatus::kPenetration:
      return "penetration";
    case StepStatus::kContactOverflow:
      return "contact overflow";
    case StepStatus::kSolverNotConverged:
      return "solver not converged";
    case StepStatus::kAccelerationExceeded:
      return "acceleration limits exceeded to keep the clearance or a joint limit (closing faster than they can stop)";
    case StepStatus::kCommandNotFinite:
      return "command not finite: decelerating from the last good command";
    case StepStatus::kCommandOutsideLimits:
      return "command outside the joint limits: decelerating from the last good command";
    case StepStatus::kCommandClosesContact:
      return "command closes a contact faster than its Baumgarte bound: decelerating from the last good command";
  }
  return "unknown";
}

Workspace::Workspace(const SceneModel& model)
    : robot_bodies(model.robot_bodies),
      X_S_robot_geometry(model.robot_bodies.size()),
      X_S_obstacle_geometry(model.obstacles.size()),
      p_S_robot_center(model.robot_bodies.size()),
      body_speed_bound(model.robot_bodies.size(), 0.0),
      body_travel(model.robot_bodies.size(), 0.0),
      pair_distance_reference(model.pairs.size(), -std::numeric_limits<double>::infinity()),
      pair_travel_reference(model.pairs.size(), 0.0),
      lambda_by_pair(model.pairs.size() * kManifoldSlots, 0.0),
      collision_request(1, true, 1, false, true, fcl::GST_INDEP) {
  for (std::size_t o = 0; o < model.obstacles.size(); ++o) X_S_obstacle_geometry[o] = model.obstacles[o].X_LG;
  // Placements start at the identity; no distance is remembered yet, so the first displacement is moot.
  for (std::size_t b = 0; b < model.robot_bodies.size(); ++b) {
    X_S_robot_geometry[b].setIdentity();
    p_S_robot_center[b] = model.robot_bodies[b].p_GoCenter_G;
  }
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    const int n = model.chains[c].dof();
    metric[c].setZero(n, n);
    metric_factor[c].compute(ChainMatrix::Identity(n, n));
    J_tool[c].setZero(6, n);
    reach[c] = chainReach(model.chains[c]);
    stall_radius[c] = std::numeric_limits<double>::infinity();
    p_S_aim[c].setZero();
    aim_progress_ratio[c] = 1.0;
  }
  M.setZero(kMaxJointsPerChain, kMaxJointsPerChain);
  qd_desired.setZero(model.total_dof);
  J_N.setZero(kMaxConstraintRows, model.total_dof);
  Winv_JNt.setZero(model.total_dof, kMaxConstraintRows);
  G.setZero(kMaxConstraintRows, kMaxConstraintRows);
  eta.setZero(kMaxConstraintRows);
  lambda.setZero(kMaxConstraintRows);
  mu.setZero(kMaxConstraintRows);
  qd_box_lo.setZero(model.total_dof);
  qd_box_hi.setZero(model.total_dof);
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    metric_inverse[c].setZero(model.chains[c].dof(), model.chains[c].dof());
  }
  Winv_Jt_command.setZero(model.total_dof, kMaxConstraintRows);
  G_command.setZero(kMaxConstraintRows, kMaxConstraintRows);
  eta_command.setZero(kMaxConstraintRows);
  row_violation.setZero(kMaxConstraintRows);
  last_good_q_command.setZero(model.total_dof);
  last_good_qd_command.setZero(model.total_dof);
}

bool attachShape(const SceneModel& model, Workspace& workspace, const std::string& chain_name, int slot, int link,
                 const Eigen::Isometry3d& X_LG, std::shared_ptr<const fcl::CollisionGeometryd> geometry) {
  const ChainModel* chain = model.findChain(chain_name);
  if (chain == nullptr || link < 0 || link > chain->dof() || slot < 0) return false;
  const std::string slot_name = chain_name + "/slot" + std::to_string(slot);
  for (std::size_t b = 0; b < model.robot_bodies.size(); ++b) {
    if (model.robot_bodies[b].name != slot_name) continue;
    // The kernel measures robot bodies by their support mapping: a mesh attachment would have no distance.
    if (geometry && !distance::hasSupportShape(*geometry)) return false;
    CollisionBody& body = workspace.robot_bodies[b];
    body.link = link;
    body.X_LG = X_LG;
    if (geometry) {
      body.capsule = enclosingCapsule(*geometry);
      body.p_GoCenter_G = 0.5 * (body.capsule.p_GoA_G + body.capsule.p_GoB_G);
      body.bounding_radius = 0.5 * (body.capsule.p_GoB_G - body.capsule.p_GoA_G).norm() + body.capsule.radius;
    }
    body.geometry = std::move(geometry);
    workspace.body_travel[b] += kTravelVoid;  // its shape or place changed: void every distance remembered for it
    return true;
  }
  return false;
}

double sceneMinimumDistance(const SceneModel& model, Workspace& workspace, const SceneVector& q, double range,
                            const DynamicObstacleSource* dynamic_obstacles) noexcept {
  ControllerConfig config;
  config.clearance = range;
  config.self_clearance = range;
  config.chain_clearance = range;
  config.detection_margin = 0.0;
  StepOutput scratch;
  placeRobotBodies(model, workspace, q);
  std::fill(workspace.body_speed_bound.begin(), workspace.body_speed_bound.end(), 0.0);
  scanContacts(model, config, workspace, dynamic_obstacles, range, scratch);
  double minimum = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    minimum = std::min({minimum, scratch.chains[c].min_distance, scratch.chains[c].min_self_distance});
  }
  return minimum;
}

StepStatus step(const SceneModel& model, const ControllerConfig& config, Workspace& ws, const StepInput& input,
                StepOutput& output) noexcept {
  const Clock::time_point start = Clock::now();
  const double dt = config.loopPeriod();
  StepStatus status = StepStatus::kOk;
  const int N = model.total_dof;
  output.q_command.resize(N);
  output.qd_command.resize(N);
  output.qdd_command.resize(N);
  output.q_clik.resize(N);
  output.q_predicted.resize(N);
  output.contact_count = 0;
  output.pgs = PgsResult{};
  output.safety_pgs = PgsResult{};
  output.safety_pgs.converged = true;
  output.distance_queries = 0;
  output.manifold_queries = 0;
  for (auto& report : output.chains) report = ChainReport{};

  SceneVector q = input.q;
  SceneVector qd = input.qd;
  if (q.size() != N || qd.size() != N || !allFinite(q) || !allFinite(qd)) {
    if (ws.has_good_command) {
      // No trustworthy state: decelerate from the last command, which the robot is following.
      decelerationCommand(model, config, dt, ws.last_good_q_command, ws.last_good_qd_command, output.q_command,
                          output.qd_command, output.qdd_command);
      ws.last_good_q_command = output.q_command;
      ws.last_good_qd_command = output.qd_command;
    } else {
      // Nothing commanded yet and no trustworthy state: what we were given where finite, at rest. The node never
      // steps without a finite start state; a joint unknown here has nothing better to command than 0.
      output.q_command = q.size() == N ? q : SceneVector::Zero(N);
      for (int i = 0; i < N; ++i) {
        if (!std::isfinite(output.q_command[i])) output.q_command[i] = 0.0;
      }
      output.qd_command.setZero(N);
      output.qdd_command.setZero(N);
    }
    output.q_clik = output.q_command;
    output.q_predicted = output.q_command;
    output.status = StepStatus::kInvalidInput;
    output.total_time_us = microsecondsSince(start);
    return output.status;
  }

  // 1. CLIK (eq. 7) at the current state.
  placeRobotBodies(model, ws, q);
  ws.qd_desired.setZero(N);
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    const ChainModel& chain = model.chains[c];
    const ChainTarget& target = input.targets[c];
    const bool usable = target.valid && isFinitePose(target.X_ST) && target.v_S.allFinite() && target.w_S.allFinite();
    if (target.valid && !usable) status = worse(status, StepStatus::kInvalidInput);
    output.chains[c].target_valid = usable;
    if (!usable || input.hold) continue;  // holding: the CLIK velocity is zero, the OC brings the chain to rest
    // A target beyond the reach CLIK may aim at is followed to that sphere, not into the stretched posture.
    // The aim is the target moved on by the lead: the command reaches the robot one period after the pose
    // was sampled (target_motion.hpp).
    ChainTarget aim = target;
    if (config.target_lead > 0.0) aim.X_ST = leadPose(target.X_ST, target.v_S, target.w_S, config.target_lead);
    const Eigen::Vector3d p_J0Target_S = aim.X_ST.translation() - ws.reach[c].p_SoJ0_S;
    const double aim_limit = std::min(ws.reach[c].safe, ws.stall_radius[c]);
    if (p_J0Target_S.norm() > aim_limit) {
      aim.X_ST.translation() = ws.reach[c].p_SoJ0_S + p_J0Target_S * (aim_limit / p_J0Target_S.norm());
    }
    ws.p_S_aim[c] = aim.X_ST.translation();
    clikVelocity(chain, config, ws.kinematics[c], aim, q.data() + chain.dof_offset, ws.J_tool[c],
                 ws.qd_desired.data() + chain.dof_offset);
    limitChainVelocity(chain, config.velocity_scaling, ws.qd_desired.data() + chain.dof_offset);
  }
  output.q_clik = q + config.horizon * ws.qd_desired;
  output.ik_time_us = microsecondsSince(start);

  // 2. CDS: contacts measured now, Delassus LCP by PGS, prediction q(X+) (eqs. 2-6).
  const Clock::time_point cds_start = Clock::now();
  boundBodySpeeds(model, ws, qd, ws.qd_desired);
  const CollisionScan scan = scanContacts(model, config, ws, input.dynamic_obstacles, 0.0, output);
  if (scan.penetration) status = worse(status, StepStatus::kPenetration);
  if (scan.overflow) status = worse(status, StepStatus::kContactOverflow);
  collectLimitRows(model, config, ws, q, qd, ws.qd_desired);
  const bool constrained = ws.contact_count + ws.limit_row_count > 0;
  bool metric_ok = true;
  if (constrained) {
    for (std::size_t c = 0; c < model.chains.size(); ++c)
      metric_ok = factorMetric(model.chains[c], config, ws, c) && metric_ok;
  }
  output.pgs = solveConstrainedDynamics(model, config, ws, q, ws.qd_desired, output);
  if (!metric_ok || !output.q_predicted.allFinite()) {
    // A numerically broken solve must never move the robot: predict rest at the current state.
    output.q_predicted = q;
    status = worse(status, StepStatus::kSolverNotConverged);
  }
  if (!output.pgs.converged) status = worse(status, StepStatus::kSolverNotConverged);
  output.contact_count = ws.contact_count;
  output.distance_queries = scan.distance_queries;
  output.manifold_queries = scan.manifold_queries;
  output.cds_time_us = microsecondsSince(cds_start);

  // 3. Optimal controller towards {q(X+), 0}, then symplectic Euler.
  optimalControl(model, config, dt, q, qd, output);
  bool acceleration_exceeded = false;
  output.safety_pgs =
      projectCommand(model, config, ws, dt, q, qd, metric_ok && constrained, output, acceleration_exceeded);
  if (!output.safety_pgs.converged) status = worse(status, StepStatus::kSolverNotConverged);
  if (acceleration_exceeded) status = worse(status, StepStatus::kAccelerationExceeded);
  // 4. The command gate: a command that is not finite or breaks a limit is never returned (the acceleration
  // limits not where the projection had to exceed them to keep the clearance).
  CommandProblem problem = commandProblem(model, config, dt, q, qd, output.q_command, output.qd_command,
                                          output.qdd_command, !acceleration_exceeded);
  if (problem == CommandProblem::kNone && constrained && metric_ok) {
    problem =
        contactBoundProblem(config, ws.J_N, ws.row_violation, ws.contact_count + ws.limit_row_count, output.qd_command);
  }
  if (problem != CommandProblem::kNone) {
    status = worse(status, commandStatus(problem));
    // From the last command the robot was sent, or (none yet) from the state, which is finite here.
    decelerationCommand(model, config, dt, ws.has_good_command ? ws.last_good_q_command : q,
                        ws.has_good_command ? ws.last_good_qd_command : qd, output.q_command, output.qd_command,
                        output.qdd_command);
    if (!output.q_predicted.allFinite()) output.q_predicted = output.q_command;
    if (!output.q_clik.allFinite()) output.q_clik = output.q_command;
  }
  ws.last_good_q_command = output.q_command;
  ws.last_good_qd_command = output.qd_command;
  ws.has_good_command = true;
  // 5. Honest edges: blocked by a link other than the tool, or a target out of reach.
  assessTracking(model, config, dt, input, ws, output);
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    ChainKinematics& kinematics = ws.kinematics[c];
    forwardKinematics(model.chains[c], output.q_command.data() + model.chains[c].dof_offset, kinematics);
    output.X_ST_command[c] = kinematics.X_ST;
  }
  output.status = status;
  output.total_time_us = microsecondsSince(start);
  return status;
}

}  // namespace cdik::core
