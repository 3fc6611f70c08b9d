// The server side of the multi-process tests: a ParameterServer with cdik's real declaration
// (controllerParameterSpecs()) applying to a ControllerConfig, the read-only values a node reports, and a
// NodeGraphAnnouncer. It reports on stdout, one line each, flushed:
//   ready <participant GUID>
//   changed <name> = <value> (<source>)
//   rejected <name> (<source>): <reason>        <- the rejection hook the node feeds its status topic from
// and runs until SIGTERM/SIGINT or until its stdin closes (so it never outlives a crashed test).
#include <poll.h>
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cdik/parameters/controller_parameters.hpp"
#include "cdik/parameters/parameter_server.hpp"
#include "cdik/ros_dds/guid.hpp"
#include "cdik/ros_dds/node_graph.hpp"
#include "cdik/ros_dds/participant.hpp"
#include "cdik/ros_dds/qos.hpp"

namespace {

namespace fastdds = eprosima::fastdds::dds;
using namespace cdik::parameters;

std::atomic<bool> g_stop{false};
void onSignal(int) {
  g_stop = true;
}

void say(const std::string& line) {
  std::cout << line << std::endl;  // endl: the test reads these as they come
}

bool stdinClosed() {
  pollfd descriptor{STDIN_FILENO, POLLIN, 0};
  if (poll(&descriptor, 1, 0) <= 0) return false;
  char byte;
  return read(STDIN_FILENO, &byte, 1) <= 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdik_param_test_server: a ParameterServer over the real controller declaration, for tests"};
  int domain = 0;
  double await_event_reader_s = 0.0;
  std::string refused_parameter;
  app.add_option("--domain", domain, "DDS domain id")->required();
  app.add_option("--await-event-reader", await_event_reader_s,
                 "wait up to this many seconds for a /parameter_events reader before start()");
  app.add_option("--refuse", refused_parameter,
                 "make the apply callback refuse every batch that contains this parameter");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);

  // The node's own participant profile, so that discovery (the vendor of each client) is seen from the start.
  fastdds::DomainParticipant* participant = nullptr;
  try {
    cdik::ros_dds::loadQosFile(CDIK_QOS_FILE);
    participant = cdik::ros_dds::createParticipant(domain, "cdik_participant", "cdik_param_test_server");
  } catch (const std::exception& error) {
    std::cerr << error.what() << "\n";
    return 1;
  }
  {
    cdik::core::ControllerConfig config;  // what the node's loop would adopt
    std::map<std::string, ParameterValue> initial = controllerParameterValues(config);
    std::vector<ParameterDeclaration> declarations = controllerParameterDeclarations();
    declarations.push_back(readOnlyParameter("robots", std::vector<std::string>{"ur10e"}, "the robots' chain names"));
    declarations.push_back(readOnlyParameter(
        "topics", std::vector<std::string>{"/cdik/target_pose", "/cdik/joint_command"}, "the node's topics"));

    ParameterServerCallbacks callbacks;
    callbacks.apply = [&](const std::vector<NamedValue>& batch) {
      for (const NamedValue& update : batch) {
        if (update.name == refused_parameter) return SetOutcome::rejected("the test server refuses " + update.name);
      }
      return applyToControllerConfig(config, batch);
    };
    callbacks.on_rejected = [](const ParameterRejection& rejection) {
      say("rejected " + rejection.name + " (" + updateSourceName(rejection.source) + "): " + rejection.reason);
    };
    callbacks.on_changed = [](const std::vector<NamedValue>& batch, UpdateSource source) {
      for (const NamedValue& update : batch) {
        say("changed " + update.name + " = " + formatValue(update.value) + " (" + updateSourceName(source) + ")");
      }
    };
    cdik::ros_dds::NodeGraphAnnouncer announcer(participant, "/", "cdik");
    ParameterServer server(participant, ParameterServerOptions{}, declarations, initial, callbacks, &announcer);
    if (await_event_reader_s > 0) {
      const auto deadline =
          std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(await_event_reader_s * 1000));
      while (server.parameterEventReaderCount() == 0 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
    server.start();
    say("ready " + cdik::ros_dds::formatGuid(participant->guid()));
    while (!g_stop && !stdinClosed()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  cdik::ros_dds::deleteParticipant(participant);
  return 0;
}
