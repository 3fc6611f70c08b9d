// One of several concurrent clients in the correlation test. It waits for the services, prints "matched",
// waits for "go" on stdin (so that all clients run at once), then sets its own parameter to a new value and
// reads it back `rounds` times. Every reply must be the one to its own request: a get must return the value
// this client just set (no other client touches that parameter). It prints
//   done replies=<correlated replies> foreign=<replies to other clients it saw and ignored>
// and exits 0 when every round checked out.
#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <iostream>
#include <string>

#include "cdik/parameters/parameter_client.hpp"
#include "cdik/parameters/wire_conversion.hpp"

namespace {
namespace fastdds = eprosima::fastdds::dds;
using namespace cdik::parameters;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdik_param_test_client: one of several concurrent parameter clients"};
  int domain = 0;
  std::string parameter;
  double step = 0.001;
  int rounds = 20;
  app.add_option("--domain", domain)->required();
  app.add_option("--parameter", parameter)->required();
  app.add_option("--step", step, "round i sets (i + 1) * step");
  app.add_option("--rounds", rounds);
  CLI11_PARSE(app, argc, argv);

  fastdds::DomainParticipant* participant =
      fastdds::DomainParticipantFactory::get_instance()->create_participant(domain, fastdds::PARTICIPANT_QOS_DEFAULT);
  if (!participant) return 10;
  int code = 0;
  {
    ParameterClient client(participant, "/cdik");
    const std::chrono::milliseconds timeout(15000);
    if (!client.waitForServices(timeout, {"set_parameters", "get_parameters"})) {
      std::cout << "no server" << std::endl;
      code = 11;
    } else {
      std::cout << "matched" << std::endl;
      std::string go;
      std::getline(std::cin, go);
      for (int i = 0; i < rounds && code == 0; ++i) {
        const double value = (i + 1) * step;
        const auto set = client.setParameters({toWire(NamedValue{parameter, value})}, timeout);
        if (!set || set->size() != 1 || !(*set)[0].successful()) {
          std::cout << "round " << i << ": set failed" << (set && !set->empty() ? ": " + (*set)[0].reason() : "")
                    << std::endl;
          code = 12;
          break;
        }
        const auto got = client.getParameters({parameter}, timeout);
        if (!got || got->size() != 1 || (*got)[0].double_value() != value) {
          std::cout << "round " << i << ": read back " << (got && !got->empty() ? (*got)[0].double_value() : -1.0)
                    << " instead of " << value << std::endl;
          code = 13;
        }
      }
    }
    const ParameterClientCounters counters = client.counters();
    std::cout << "done replies=" << counters.replies << " foreign=" << counters.foreign_replies << std::endl;
  }
  participant->delete_contained_entities();
  fastdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  return code;
}
