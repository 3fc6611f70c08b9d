#include "app_support.hpp"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace cdik::apps {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void onStop(int) {
  g_stop.store(true);
}

std::string quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace

void addDdsOptions(CLI::App& app, DdsOptions& options) {
  app.add_option("--domain", options.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--qos-file", options.qos_file, "Fast DDS XML profiles (default: the project's qos/cdik_qos.xml)");
  app.add_option("--participant-profile", options.participant_profile, "participant profile (transports)");
  app.add_option("--loop-rate", options.loop_rate, "the node's loop rate, Hz (deadlines derive from it)")
      ->check(CLI::Range(1.0, 2000.0));
  app.add_option("--deadline-allowance", options.deadline_allowance, "deadline jitter allowance, s")
      ->check(CLI::Range(0.0, 0.1));
  app.add_option("--keystore", options.security.keystore, "SROS2 keystore: DDS Security on (ROS_SECURITY_KEYSTORE)");
  app.add_option("--enclave", options.security.enclave, "the enclave in the keystore, e.g. /operator")
      ->check([](const std::string& enclave) {
        return enclave.empty() || enclave.front() != '/' ? "an absolute enclave name such as /operator" : "";
      });
  app.add_option_function<std::string>(
         "--security-strategy",
         [&options](const std::string& strategy) { options.security.enforce = strategy == "Enforce"; },
         "Enforce (default: a missing file stops the tool) or Permissive")
      ->check(CLI::IsMember({"Enforce", "Permissive"}));
}

AppParticipant::AppParticipant(const DdsOptions& options, const std::string& name) {
  node::dds::loadQosFile(node::dds::resolveQosFile(options.qos_file));
  ros_dds::SecurityConfig security = options.security;
  security.enabled = !security.keystore.empty();
  security = ros_dds::applyRosSecurityEnvironment(security, [](const char* variable) { return std::getenv(variable); });
  participant = node::dds::createParticipant(options.domain_id, options.participant_profile, name, security);
  try {
    publisher = node::dds::createPublisher(participant);
    subscriber = node::dds::createSubscriber(participant);
  } catch (...) {
    node::dds::deleteParticipant(participant);
    throw;
  }
}

AppParticipant::~AppParticipant() {
  node::dds::deleteParticipant(participant);
}

const std::atomic<bool>& installStopSignals() {
  struct sigaction action {};
  action.sa_handler = onStop;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return g_stop;
}

bool waitUntil(const std::function<bool()>& condition, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!condition()) {
    if (g_stop.load() || std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

double percentile(std::vector<double>& values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = p * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] * (1.0 - fraction) + values[above] * fraction;
}

void JsonObject::number(const std::string& key, double value) {
  std::ostringstream out;
  out.precision(10);
  if (std::isfinite(value)) {
    out << value;
  } else {
    out << "null";
  }
  entries_.push_back(quote(key) + ": " + out.str());
}

void JsonObject::integer(const std::string& key, long long value) {
  entries_.push_back(quote(key) + ": " + std::to_string(value));
}

void JsonObject::boolean(const std::string& key, bool value) {
  entries_.push_back(quote(key) + ": " + (value ? "true" : "false"));
}

void JsonObject::text(const std::string& key, const std::string& value) {
  entries_.push_back(quote(key) + ": " + quote(value));
}

void JsonObject::texts(const std::string& key, const std::vector<std::string>& values) {
  std::string list = "[";
  for (std::size_t i = 0; i < values.size(); ++i) list += (i ? ", " : "") + quote(values[i]);
  entries_.push_back(quote(key) + ": " + list + "]");
}

void JsonObject::object(const std::string& key, const JsonObject& value) {
  entries_.push_back(quote(key) + ": " + value.str());
}

std::string JsonObject::str() const {
  std::string out = "{";
  for (std::size_t i = 0; i < entries_.size(); ++i) out += (i ? ", " : "") + entries_[i];
  return out + "}";
}

void JsonObject::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << str() << "\n";
}

}  // namespace cdik::apps
