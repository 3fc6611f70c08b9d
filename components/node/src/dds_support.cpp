#include "cdik/node/dds_support.hpp"

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace cdik::node::dds {

namespace {

bool readable(const std::string& path) {
  return !path.empty() && std::ifstream(path).good();
}

}  // namespace

std::string resolveQosFile(const std::string& configured) {
  if (!configured.empty()) {
    if (!readable(configured)) throw std::runtime_error("QoS file '" + configured + "' is not readable");
    return configured;
  }
  std::vector<std::string> tried;
  if (const char* env = std::getenv("CDIK_QOS_FILE"); env != nullptr && *env != '\0') {
    if (readable(env)) return env;
    tried.emplace_back(std::string(env) + " ($CDIK_QOS_FILE)");
  }
  for (const char* candidate : {CDIK_SOURCE_QOS_FILE, CDIK_INSTALL_QOS_FILE}) {
    if (readable(candidate)) return candidate;
    tried.emplace_back(candidate);
  }
  std::string list;
  for (const std::string& path : tried) list += (list.empty() ? "" : ", ") + path;
  throw std::runtime_error("no QoS profiles file found (tried " + list + "); set dds.qos_file or $CDIK_QOS_FILE");
}

}  // namespace cdik::node::dds
