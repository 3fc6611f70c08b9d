// readOctomapFile (static_octomaps.hpp): octomap's .bt / .ot file header, the payload after it.
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cdik/obstacles/static_octomaps.hpp"

namespace cdik::obstacles {

OctomapMessage readOctomapFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the OctoMap file");
  auto fail = [&](const std::string& what) -> void { throw std::runtime_error(path + ": " + what); };
  OctomapMessage message;
  std::string line;
  std::getline(in, line);
  if (line.rfind("# Octomap OcTree binary file", 0) == 0) {
    message.binary = true;
    message.id = "OcTree";  // legacy binary files have no id line
  } else if (line.rfind("# Octomap OcTree file", 0) == 0) {
    message.binary = false;
  } else {
    fail("not an OctoMap file (first line '" + line.substr(0, 60) + "')");
  }
  bool has_data = false;
  bool has_resolution = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "data") {
      has_data = true;
      break;
    }
    if (key == "id") {
      fields >> message.id;
    } else if (key == "res") {
      if (!(fields >> message.resolution)) fail("unreadable 'res' line '" + line + "'");
      has_resolution = true;
    } else if (key == "size") {
      // The node count: not needed, the payload is validated as it is read.
    } else {
      fail("unknown header line '" + line.substr(0, 60) + "'");
    }
  }
  if (!has_data) fail("the header has no 'data' line");
  if (!has_resolution) fail("the header has no 'res' line");
  std::ostringstream payload;
  payload << in.rdbuf();
  const std::string bytes = payload.str();
  message.data.assign(bytes.begin(), bytes.end());
  return message;
}

}  // namespace cdik::obstacles
