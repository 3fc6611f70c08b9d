// cdik_node: the cdik DDS node. `cdik_node --config deploy/cdik.yaml`; without --config it runs the embedded
// ur10e_box scene on the default topics. SIGINT / SIGTERM: final zero-velocity command, final status, clean
// DDS teardown, exit 0. Exit codes: 0 ok, 1 runtime failure (DDS, real-time set-up), 2 configuration error.
#include <semaphore.h>
#include <signal.h>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cdik/node/logging.hpp"
#include "cdik/node/node.hpp"
#include "cdik/node/node_config.hpp"
#include "cdik/node/node_parameters.hpp"
#include "cdik/node/octomap_pipeline.hpp"
#include "cdik/node/service_notify.hpp"
#include "cdik/node/visual_publisher.hpp"

namespace {

std::atomic<bool> g_stop_requested{false};
sem_t g_stop_semaphore;

extern "C" void onStopSignal(int) {
  // Only async-signal-safe calls here: an atomic store and sem_post.
  g_stop_requested.store(true);
  sem_post(&g_stop_semaphore);
}

void installSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdik node: operator poses in, collision-safe joint commands out, over Fast DDS"};
  std::string config_path;
  int domain_override = -1;
  std::string log_level;
  bool check_only = false;
  app.add_option("--config", config_path, "node configuration YAML (deploy/cdik.yaml documents every field)");
  app.add_option("--domain", domain_override, "DDS domain id, overriding dds.domain_id")->check(CLI::Range(0, 232));
  app.add_option("--log-level", log_level, "overrides logging.level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_flag("--check-config", check_only, "validate the config (and the scene) and exit");
  double await_event_reader_s = 0.0;
  app.add_option("--await-parameter-event-reader", await_event_reader_s,
                 "wait up to this many s for a /parameter_events reader before the start-up parameter event")
      ->check(CLI::Range(0.0, 60.0));
  CLI11_PARSE(app, argc, argv);
  cdik::node::NodeParametersOptions parameter_options;
  parameter_options.await_event_reader = std::chrono::milliseconds(static_cast<long>(await_event_reader_s * 1e3));

  cdik::node::NodeConfig config;
  try {
    config = config_path.empty() ? cdik::node::defaultNodeConfig() : cdik::node::loadNodeConfig(config_path);
  } catch (const cdik::node::NodeConfigError& error) {
    std::fprintf(stderr, "cdik_node: configuration error: %s\n", error.what());
    return 2;
  }
  if (domain_override >= 0) config.dds.domain_id = domain_override;
  if (!log_level.empty()) config.logging.level = log_level;

  cdik::node::setupAsyncLogging(config.node.name, config.logging.level);
  sem_init(&g_stop_semaphore, 0, 0);
  installSignalHandlers();

  int exit_code = 0;
  try {
    cdik::node::NodeOptions options;
    options.config = config;
    // OctoMaps (the scene's static ones and /octomap_binary, /octomap_full) through components/obstacles.
    options.obstacle_pipeline = cdik::node::octomapPipelineFactory();
    options.visual_output = cdik::node::visualOutputFactory();
    // Under systemd (deploy/systemd/cdik.service): READY once the loop runs, the watchdog fed by the loop's cycles.
    cdik::node::ServiceNotifier service;
    if (!check_only) options.loop_alive = [&service] { service.loopAlive(); };
    cdik::node::CdikNode node(std::move(options));
    if (check_only) {
      spdlog::info("configuration ok");
    } else {
      // Runtime parameters (ROS 2 services, parameter topic, /parameter_events, ros_discovery_info) on the
      // node's participant: served from before start-up, which may wait for the first poses, and gone before
      // node.stop() deletes the participant.
      cdik::node::NodeParameters parameters(node, parameter_options);
      parameters.start();
      if (node.start(g_stop_requested)) {
        service.ready();
        spdlog::info("running; SIGINT or SIGTERM stops");
        while (!g_stop_requested.load()) {
          if (sem_wait(&g_stop_semaphore) != 0 && errno != EINTR) break;
        }
        spdlog::info("stop requested");
      } else {
        spdlog::info("stop requested during start-up");
      }
      service.stopping();
    }
    node.stop();
  } catch (const cdik::node::NodeConfigError& error) {
    spdlog::critical("configuration error: {}", error.what());
    std::fprintf(stderr, "cdik_node: configuration error: %s\n", error.what());
    exit_code = 2;
  } catch (const std::exception& error) {
    spdlog::critical("{}", error.what());
    std::fprintf(stderr, "cdik_node: %s\n", error.what());
    exit_code = 1;
  }
  cdik::node::shutdownLogging();
  return exit_code;
}
