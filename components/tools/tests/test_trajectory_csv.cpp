// The trajectory reader's rejections, the circumnavigation reference's geometry, and the metrics.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>

#include <fstream>

#include "cdik/tools/circumnavigation.hpp"
#include "cdik/tools/tracking_metrics.hpp"
#include "cdik/tools/trajectory_csv.hpp"

namespace cdik::tools {
namespace {

std::string writeTemp(const std::string& text) {
  char name[] = "/tmp/cdik_csv_XXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  close(fd);
  std::ofstream(name) << text;
  return name;
}

std::string errorOf(const std::string& text) {
  const std::string path = writeTemp(text);
  try {
    readTrajectoryCsv(path, {"arm"});
  } catch (const std::runtime_error& error) {
    std::remove(path.c_str());
    return error.what();
  }
  std::remove(path.c_str());
  return "";
}

TEST(TrajectoryCsv, ReadsValidFilesAndRoundTrips) {
  const std::string path = writeTemp(
      "t,chain,x,y,z,qx,qy,qz,qw\n0,arm,0.1,0.2,0.3,0,0,0,1\n0.008,arm,0.1,0.2,0.31,0,0,0.7071068,0.7071068\n");
  const auto samples = readTrajectoryCsv(path, {"arm"});
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples[1].X_ST.translation().z(), 0.31);
  writeTrajectoryCsv(path, samples);
  const auto again = readTrajectoryCsv(path, {"arm"});
  EXPECT_LT((again[1].X_ST.matrix() - samples[1].X_ST.matrix()).norm(), 1e-9);
  std::remove(path.c_str());
}

TEST(TrajectoryCsv, RejectsBadInputWithTheLineAndTheReason) {
  EXPECT_NE(errorOf("t,chain,x,y,z,qx,qy,qz\n").find("missing column 'qw'"), std::string::npos);
  EXPECT_NE(errorOf("t,chain,x,y,z,qx,qy,qz,qw\n0,arm,nan,0,0,0,0,0,1\n").find("line 2: 'x' = nan is not finite"),
            std::string::npos);
  EXPECT_NE(errorOf("t,chain,x,y,z,qx,qy,qz,qw\n1,arm,0,0,0,0,0,0,1\n0.5,arm,0,0,0,0,0,0,1\n").find("goes backwards"),
            std::string::npos);
  EXPECT_NE(errorOf("t,chain,x,y,z,qx,qy,qz,qw\n0,leg,0,0,0,0,0,0,1\n").find("unknown chain 'leg'"), std::string::npos);
  EXPECT_NE(errorOf("t,chain,x,y,z,qx,qy,qz,qw\n0,arm,0,0,0,0,0,0,2\n").find("quaternion norm"), std::string::npos);
  EXPECT_NE(errorOf("t,chain,x,y,z,qx,qy,qz,qw\n0,arm,0,zero,0,0,0,0,1\n").find("'y' = 'zero' is not a number"),
            std::string::npos);
  EXPECT_NE(errorOf("t,chain,x,y,z,qx,qy,qz,qw\n0,arm,0,0\n").find("missing value"), std::string::npos);
}

TEST(Circumnavigation, StaysOnTheBoxSurfaceWithTheToolIntoTheFace) {
  const CircumnavigationOptions options;
  const auto samples = makeCircumnavigation(options);
  ASSERT_GT(samples.size(), 1000u);
  const Eigen::Vector3d half = 0.5 * options.box_size;
  for (const PoseSample& sample : samples) {
    const Eigen::Vector3d p = sample.X_ST.translation() - options.box_center_S;
    // On the surface: inside the box's closure with at least one coordinate on a face.
    EXPECT_LE((p.cwiseAbs() - half).maxCoeff(), 1e-9);
    EXPECT_GE((p.cwiseAbs() - half).maxCoeff(), -1e-9);
    // The tool's z axis points into the box (tangent flange).
    const Eigen::Vector3d z = sample.X_ST.linear().col(2);
    EXPECT_LT(z.dot(p), 1e-9);
  }
  // Starts and ends at lower corners.
  for (const PoseSample* s : {&samples.front(), &samples.back()}) {
    const Eigen::Vector3d p = s->X_ST.translation() - options.box_center_S;
    EXPECT_NEAR(p.cwiseAbs().x(), half.x(), 1e-12);
    EXPECT_NEAR(p.y(), half.y(), 1e-12);
    EXPECT_NEAR(p.z(), -half.z(), 1e-12);
  }
}

TEST(TrackingMetrics, MedianAndIqrOfAConstantOffset) {
  std::vector<TrackingPoint> points;
  for (int i = 0; i < 101; ++i) {
    TrackingPoint p;
    p.t = 0.008 * i;
    p.X_ST_reference = Eigen::Isometry3d::Identity();
    p.X_ST_reference.translation() = Eigen::Vector3d(0.01 * p.t, 0, 0);
    p.X_ST_achieved = p.X_ST_reference;
    p.X_ST_achieved.translation().y() += 0.005;
    p.min_distance = 0.005 + 0.001 * i;
    points.push_back(p);
  }
  const TrackingMetrics metrics = computeTrackingMetrics(points);
  EXPECT_NEAR(metrics.position_error_mm.median, 5.0, 1e-9);
  EXPECT_NEAR(metrics.position_error_mm.iqr, 0.0, 1e-9);
  EXPECT_NEAR(metrics.velocity_error_mm_s.median, 0.0, 1e-6);
  EXPECT_NEAR(metrics.min_distance_mm, 5.0, 1e-9);
  EXPECT_NEAR(spreadOf({1, 2, 3, 4, 5}).iqr, 2.0, 1e-12);
}

}  // namespace
}  // namespace cdik::tools
