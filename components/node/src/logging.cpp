#include "cdik/node/logging.hpp"

#include <spdlog/async.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <mutex>

namespace cdik::node {
namespace {

std::mutex g_setup_mutex;
bool g_installed = false;

}  // namespace

void setupAsyncLogging(const std::string& name, const std::string& level) {
  std::lock_guard<std::mutex> lock(g_setup_mutex);
  if (!g_installed) {
    spdlog::init_thread_pool(8192, 1);
    auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    auto logger = std::make_shared<spdlog::async_logger>(name, sink, spdlog::thread_pool(),
                                                         spdlog::async_overflow_policy::overrun_oldest);
    logger->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%^%l%$] %v");
    spdlog::set_default_logger(logger);
    g_installed = true;
  }
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::flush_on(spdlog::level::warn);
}

void shutdownLogging() {
  std::lock_guard<std::mutex> lock(g_setup_mutex);
  if (!g_installed) return;
  spdlog::default_logger()->flush();
  spdlog::shutdown();
  g_installed = false;
}

}  // namespace cdik::node
