#include "cdik/ros_dds/fastdds_log.hpp"

#include <spdlog/spdlog.h>
#include <fastdds/dds/log/Log.hpp>

#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <regex>

#include "cdik/ros_dds/guid.hpp"

namespace cdik::ros_dds {

namespace {

using eprosima::fastdds::dds::Log;

std::mutex g_endpoints_mutex;
std::map<std::string, std::string> g_endpoint_topics;  // formatGuid(guid) -> topic

std::string topicOfLocalEndpoint(const std::string& guid_text) {
  std::lock_guard<std::mutex> lock(g_endpoints_mutex);
  const auto found = g_endpoint_topics.find(guid_text);
  return found == g_endpoint_topics.end() ? std::string() : found->second;
}

/// Fast DDS 2.9.1's EDP line for a remote endpoint that its security manager refused to pair with a local one,
/// rewritten to say which topic and which side; empty for any other line.
std::string refusedPairing(const std::string& message) {
  static const std::regex kRefused(R"(Security manager returns an error for (reader|writer) (\S+))");
  std::smatch match;
  if (!std::regex_search(message, match, kRefused)) return {};
  const bool local_reader = match[1] == "reader";
  const std::string topic = topicOfLocalEndpoint(match[2]);
  return std::string("a remote ") + (local_reader ? "writer" : "reader") + " of " +
         (topic.empty() ? std::string("an unnamed topic") : topic) + " (for the local " + match[1].str() + " " +
         match[2].str() + "): the remote participant's permissions do not allow it to " +
         (local_reader ? "publish" : "subscribe") + " there, or its protection differs from this governance";
}

class SpdlogConsumer final : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const Log::Entry& entry) override {
    // A copy of the default logger: the process may be shutting spdlog down while Fast DDS still logs.
    const std::shared_ptr<spdlog::logger> logger = spdlog::default_logger();
    if (!logger) return;
    const char* category = entry.context.category != nullptr ? entry.context.category : "";
    if (std::strcmp(category, "SECURITY") == 0) {
      logger->warn("DDS security refused: {}", entry.message);
      return;
    }
    const std::string refused = refusedPairing(entry.message);
    if (!refused.empty()) {
      logger->warn("DDS security refused: {}", refused);
      return;
    }
    logger->log(entry.kind == Log::Kind::Error ? spdlog::level::err : spdlog::level::warn, "Fast DDS [{}]: {}",
                category, entry.message);
  }
};

}  // namespace

void nameLocalEndpoint(const eprosima::fastrtps::rtps::GUID_t& guid, const std::string& topic) {
  std::lock_guard<std::mutex> lock(g_endpoints_mutex);
  g_endpoint_topics[formatGuid(guid)] = topic;
}

void forgetLocalEndpoint(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::lock_guard<std::mutex> lock(g_endpoints_mutex);
  g_endpoint_topics.erase(formatGuid(guid));
}

void routeFastDdsLogToSpdlog() {
  static std::once_flag routed;
  std::call_once(routed, [] {
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
  });
}

}  // namespace cdik::ros_dds
