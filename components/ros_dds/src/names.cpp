#include "cdik/ros_dds/names.hpp"

#include <cctype>
#include <stdexcept>

namespace cdik::ros_dds {

namespace {

bool isNameCharacter(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

}  // namespace

std::string whyNotAbsoluteName(const std::string& name) {
  if (name.empty()) return "is empty; expected an absolute ROS name such as /cdik/status";
  if (name.front() != '/') return "is not absolute; expected a name starting with '/'";
  if (name == "/") return "";
  if (name.back() == '/') return "ends with '/'";
  bool token_start = true;
  for (char c : name.substr(1)) {
    if (c == '/') {
      if (token_start) return "has an empty token ('//')";
      token_start = true;
      continue;
    }
    if (!isNameCharacter(c)) {
      return "has the character '" + std::string(1, c) + "'; allowed: letters, digits, '_' and '/'";
    }
    if (token_start && std::isdigit(static_cast<unsigned char>(c)) != 0) return "has a token starting with a digit";
    token_start = false;
  }
  return "";
}

void requireAbsoluteName(const std::string& name) {
  const std::string problem = whyNotAbsoluteName(name);
  if (!problem.empty()) throw std::invalid_argument("ROS name '" + name + "' " + problem);
}

std::string fullyQualifiedNodeName(const std::string& node_namespace, const std::string& node_name) {
  std::string ns = node_namespace;
  while (ns.size() > 1 && ns.back() == '/') ns.pop_back();
  if (ns.empty() || ns.front() != '/') {
    throw std::invalid_argument("node namespace '" + node_namespace + "' must start with '/'");
  }
  requireAbsoluteName(ns);
  if (node_name.empty()) throw std::invalid_argument("the node name must not be empty");
  for (char c : node_name) {
    if (!isNameCharacter(c)) {
      throw std::invalid_argument("node name '" + node_name + "' has '" + std::string(1, c) +
                                  "', allowed are [A-Za-z0-9_]");
    }
  }
  if (std::isdigit(static_cast<unsigned char>(node_name.front())) != 0) {
    throw std::invalid_argument("node name '" + node_name + "' must not start with a digit");
  }
  return (ns == "/" ? "" : ns) + "/" + node_name;
}

std::string resolveName(const std::string& name, const std::string& node_fqn) {
  requireAbsoluteName(node_fqn);
  std::string resolved;
  if (!name.empty() && name.front() == '/') {
    resolved = name;
  } else if (name == "~" || name.rfind("~/", 0) == 0) {
    resolved = node_fqn + name.substr(1);
  } else {
    const std::string ns = node_fqn.substr(0, node_fqn.rfind('/'));
    resolved = ns + "/" + name;
  }
  requireAbsoluteName(resolved);
  return resolved;
}

std::string ddsTopicName(const std::string& absolute_topic) {
  requireAbsoluteName(absolute_topic);
  return "rt" + absolute_topic;
}

std::string serviceRequestTopic(const std::string& node_fqn, const std::string& service) {
  return "rq" + node_fqn + "/" + service + "Request";
}

std::string serviceReplyTopic(const std::string& node_fqn, const std::string& service) {
  return "rr" + node_fqn + "/" + service + "Reply";
}

}  // namespace cdik::ros_dds
