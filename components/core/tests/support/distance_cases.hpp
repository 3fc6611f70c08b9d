#pragma once
// Random and adversarial shape pairs for the distance kernel, each measured by the kernel (core/distance) and
// by the reference (reference_distance.hpp). Shared by tests/test_distance_kernel.cpp (thousands of pairs) and
// the distance benchmark (millions). The pairs a robot body (a convex hull: the embedded UR10e's link hulls,
// random qhull hulls, box-shaped hulls) against a hull, a box, a sphere, a cylinder or a non-convex mesh (an
// L-shaped block; the real UR10e upper-arm mesh from ../shared when present), in three placements: random
// (distances 0-0.2 m), nearly parallel faces (a box-shaped hull against a box turned by 1e-8..1e-2 rad, gaps
// 1e-6..1e-2 m), and axis-aligned faces (no rotation at all, FCL #508).

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/math/bv/OBBRSS.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "cdik/reference/reference_distance.hpp"

namespace cdik::core::testing {

enum class DistancePairKind { kHullHull, kHullBox, kHullSphere, kHullCylinder, kHullMesh };
inline constexpr DistancePairKind kDistancePairKinds[] = {DistancePairKind::kHullHull, DistancePairKind::kHullBox,
                                                          DistancePairKind::kHullSphere,
                                                          DistancePairKind::kHullCylinder, DistancePairKind::kHullMesh};
const char* distancePairKindName(DistancePairKind kind);

struct DistanceCaseStats {
  long pairs = 0;
  long separated = 0;             ///< certified by the reference
  long overlapping_agreed = 0;    ///< uncertified, the kernel reports overlap (or under 1e-6 m)
  long uncertified_disputed = 0;  ///< uncertified, the kernel reports a distance: a failure of one of them
  double max_overestimate = 0.0;  ///< kernel - the reference's lower bound, m
  double max_error = 0.0;         ///< the kernel's largest excursion outside the reference's interval, m
  std::string worst;              ///< the pair of the largest error, described
  void add(const DistanceCaseStats& other);
};

class DistanceCases {
 public:
  /// `shared_dir`: ../shared (the real mesh is used when it holds it); empty for none.
  DistanceCases(unsigned seed, const std::string& shared_dir);
  /// Draws `count` pairs of `kind` and adds what they measured to `stats`.
  void run(DistancePairKind kind, long count, DistanceCaseStats& stats);
  bool hasRealMesh() const { return real_mesh_ != nullptr; }

 private:
  struct Mesh {
    std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> model;
    cdik::reference::Polytope triangles;  // in the mesh frame
    double radius = 0.0;
  };
  std::mt19937_64 random_;
  std::vector<std::shared_ptr<fcl::Convexd>> hulls_;  ///< robot-body shapes
  std::vector<double> hull_radius_;
  std::vector<bool> hull_is_box_;
  std::vector<Eigen::Vector3d> hull_half_;  ///< for the box-shaped ones
  Mesh l_block_;
  std::unique_ptr<Mesh> real_mesh_;
};

}  // namespace cdik::core::testing
