#include "cdik/tools/track_output.hpp"

#include <cmath>
#include <iomanip>

namespace cdik::tools {
namespace {

/// Joint column names: the joints' own names when every chain has the same ones, else j0, j1, ...
std::vector<std::string> jointColumns(const core::SceneModel& model) {
  std::vector<std::string> names;
  const core::ChainModel& first = model.chains.front();
  bool same = true;
  for (const core::ChainModel& chain : model.chains) {
    if (chain.dof() != first.dof()) same = false;
    for (int i = 0; same && i < chain.dof(); ++i) {
      same = chain.joints[static_cast<std::size_t>(i)].name == first.joints[static_cast<std::size_t>(i)].name;
    }
  }
  int widest = 0;
  for (const core::ChainModel& chain : model.chains) widest = std::max(widest, chain.dof());
  for (int i = 0; i < widest; ++i) {
    names.push_back(same ? first.joints[static_cast<std::size_t>(i)].name : "j" + std::to_string(i));
  }
  return names;
}

}  // namespace

std::string closestPairName(const core::SceneModel& model, const core::ChainReport& report) {
  if (report.closest_pair < 0) {
    return report.closest_body_a < 0
               ? std::string("-")
               : model.robot_bodies[static_cast<std::size_t>(report.closest_body_a)].name + "~map";
  }
  const core::CollisionPair& pair = model.pairs[static_cast<std::size_t>(report.closest_pair)];
  const std::string& b = pair.kind == core::PairKind::kSelf
                             ? model.robot_bodies[static_cast<std::size_t>(pair.body_b)].name
                             : model.obstacles[static_cast<std::size_t>(pair.body_b)].name;
  return model.robot_bodies[static_cast<std::size_t>(pair.body_a)].name + "~" + b;
}

void writeTrackHeader(std::ostream& out, const core::SceneModel& model) {
  const std::vector<std::string> joints = jointColumns(model);
  out << "t,chain";
  for (const std::string& joint : joints) out << ",q_" << joint;
  for (const std::string& joint : joints) out << ",qd_" << joint;
  out << ",x,y,z,qx,qy,qz,qw,min_distance,independent_min_distance,active,cycle_us,ik_us,cds_us,closest,"
         "independent_min_chain_distance\n";
}

void writeTrackRow(std::ostream& out, const core::SceneModel& model, const TrackedRow& row,
                   double independent_min_distance, double independent_min_chain_distance) {
  const core::ChainModel& chain = model.chains[static_cast<std::size_t>(row.chain)];
  const core::StepOutput& output = *row.output;
  const std::size_t widest = jointColumns(model).size();
  out << std::setprecision(9) << row.t << ',' << chain.name;
  for (std::size_t i = 0; i < widest; ++i) {
    out << ',';
    if (static_cast<int>(i) < chain.dof()) out << output.q_command[chain.dof_offset + static_cast<int>(i)];
  }
  for (std::size_t i = 0; i < widest; ++i) {
    out << ',';
    if (static_cast<int>(i) < chain.dof()) out << output.qd_command[chain.dof_offset + static_cast<int>(i)];
  }
  const Eigen::Isometry3d& X = output.X_ST_command[static_cast<std::size_t>(row.chain)];
  const Eigen::Quaterniond q(X.linear());
  const core::ChainReport& report = output.chains[static_cast<std::size_t>(row.chain)];
  out << ',' << X.translation().x() << ',' << X.translation().y() << ',' << X.translation().z() << ',' << q.x() << ','
      << q.y() << ',' << q.z() << ',' << q.w() << ',' << report.min_distance << ',';
  if (std::isfinite(independent_min_distance)) out << independent_min_distance;
  out << ',' << (report.constraints_active ? 1 : 0) << ',' << std::setprecision(4) << output.total_time_us << ','
      << output.ik_time_us << ',' << output.cds_time_us << ',' << closestPairName(model, report) << ',';
  if (std::isfinite(independent_min_chain_distance)) out << std::setprecision(9) << independent_min_chain_distance;
  out << '\n';
}

}  // namespace cdik::tools
