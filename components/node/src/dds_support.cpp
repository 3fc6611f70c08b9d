#include "cdik/node/dds_support.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace cdik::node::dds {

namespace {

bool readable(const std::string& path) {
  return !path.empty() && std::ifstream(path).good();
}

/// The installed QoS file relative to the running executable (<prefix>/bin/../share/cdik/qos), whatever the prefix
/// the package was installed to; empty when /proc/self/exe cannot be read.
std::string qosFileBesideExecutable() {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return "";
  return (executable.parent_path() / CDIK_BIN_TO_QOS_FILE).lexically_normal().string();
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
  // An install first: an installed node must not pick up a source tree that happens to exist on the machine.
  for (const std::string& candidate :
       {qosFileBesideExecutable(), std::string(CDIK_SOURCE_QOS_FILE), std::string(CDIK_INSTALL_QOS_FILE)}) {
    if (readable(candidate)) return candidate;
    if (!candidate.empty()) tried.push_back(candidate);
  }
  std::string list;
  for (const std::string& path : tried) list += (list.empty() ? "" : ", ") + path;
  throw std::runtime_error("no QoS profiles file found (tried " + list + "); set dds.qos_file or $CDIK_QOS_FILE");
}

}  // namespace cdik::node::dds
