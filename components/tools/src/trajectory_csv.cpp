#include "cdik/tools/trajectory_csv.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

namespace cdik::tools {
namespace {

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) {
    cell.erase(0, cell.find_first_not_of(" \t\r"));
    cell.erase(cell.find_last_not_of(" \t\r") + 1);
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

std::vector<PoseSample> readTrajectoryCsv(const std::string& path, const std::vector<std::string>& known_chains) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the trajectory file");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file (expected a header)");
  const std::vector<std::string> header = splitCsvLine(line);
  const std::vector<std::string> required = {"t", "chain", "x", "y", "z", "qx", "qy", "qz", "qw"};
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  for (const std::string& name : required) {
    if (!column.count(name)) throw std::runtime_error(path + ": line 1: missing column '" + name + "'");
  }
  std::vector<PoseSample> samples;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = splitCsvLine(line);
    const std::string where = path + ": line " + std::to_string(line_number) + ": ";
    auto cell = [&](const std::string& name) -> const std::string& {
      const std::size_t index = column.at(name);
      if (index >= cells.size()) throw std::runtime_error(where + "missing value for '" + name + "'");
      return cells[index];
    };
    auto number = [&](const std::string& name) {
      const std::string& text = cell(name);
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size()) {
        throw std::runtime_error(where + "'" + name + "' = '" + text + "' is not a number");
      }
      if (!std::isfinite(value)) throw std::runtime_error(where + "'" + name + "' = " + text + " is not finite");
      return value;
    };
    PoseSample sample;
    sample.t = number("t");
    sample.chain = cell("chain");
    if (!known_chains.empty() &&
        std::find(known_chains.begin(), known_chains.end(), sample.chain) == known_chains.end()) {
      throw std::runtime_error(where + "unknown chain '" + sample.chain + "'");
    }
    if (!samples.empty() && sample.t < samples.back().t) {
      throw std::runtime_error(where + "time " + cell("t") + " s goes backwards (previous " +
                               std::to_string(samples.back().t) + " s)");
    }
    const Eigen::Quaterniond q(number("qw"), number("qx"), number("qy"), number("qz"));
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      throw std::runtime_error(where + "quaternion norm " + std::to_string(q.norm()) + " is not 1");
    }
    sample.X_ST.linear() = q.normalized().toRotationMatrix();
    sample.X_ST.translation() = Eigen::Vector3d(number("x"), number("y"), number("z"));
    samples.push_back(sample);
  }
  if (samples.empty()) throw std::runtime_error(path + ": no samples");
  return samples;
}

void writeTrajectoryCsv(const std::string& path, const std::vector<PoseSample>& samples) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "t,chain,x,y,z,qx,qy,qz,qw\n" << std::setprecision(12);
  for (const PoseSample& s : samples) {
    const Eigen::Quaterniond q(s.X_ST.linear());
    const Eigen::Vector3d p = s.X_ST.translation();
    out << s.t << ',' << s.chain << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << q.x() << ',' << q.y() << ','
        << q.z() << ',' << q.w() << '\n';
  }
}

}  // namespace cdik::tools
