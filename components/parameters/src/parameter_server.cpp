#include "cdik/parameters/parameter_server.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "cdik/parameters/ros_names.hpp"
#include "cdik/parameters/wire_conversion.hpp"
#include "cdik/ros_dds/entities.hpp"
#include "cdik/ros_dds/node_graph.hpp"
#include "cdik/ros_dds/service_server.hpp"
#include "cdik/ros_dds/tolerant_type_support.hpp"
#include "cdik_msgs/msg/ParameterUpdateResultPubSubTypes.h"
#include "parameter_messages.hpp"
#include "parameter_queries.hpp"
#include "parameter_services.hpp"
#include "rcl_interfaces/msg/ParameterEventPubSubTypes.h"
#include "rcl_interfaces/msg/ParameterPubSubTypes.h"

namespace cdik::parameters {

using eprosima::fastrtps::rtps::GUID_t;
using namespace detail;
using Clock = std::chrono::steady_clock;

const char* updateSourceName(UpdateSource source) {
  switch (source) {
    case UpdateSource::kSetParameters:
      return "set_parameters";
    case UpdateSource::kSetParametersAtomically:
      return "set_parameters_atomically";
    case UpdateSource::kParameterTopic:
      return "parameter topic";
  }
  return "unknown";
}

namespace {

// Upper bound on how long the worker sleeps with nothing to do: a safety net only, every event wakes it.
constexpr std::chrono::milliseconds kIdleWake{100};

}  // namespace

struct ParameterServer::Impl {
  Impl(eprosima::fastdds::dds::DomainParticipant* participant, ParameterServerOptions options_in,
       std::vector<ParameterDeclaration> declarations, const std::map<std::string, ParameterValue>& initial_values,
       ParameterServerCallbacks callbacks_in)
      : options(std::move(options_in)),
        fqn(fullyQualifiedNodeName(options.node_namespace, options.node_name)),
        store(std::move(declarations), initial_values),
        callbacks(std::move(callbacks_in)),
        dds(participant, "parameter server " + fqn),
        list(
            dds, fqn, &wake, [this](const auto& request) { return answerList(store, request); },
            options.reply_match_timeout),
        get(
            dds, fqn, &wake, [this](const auto& request) { return answerGet(store, request); },
            options.reply_match_timeout),
        set(
            dds, fqn, &wake, [this](const auto& request) { return answerSet(request); }, options.reply_match_timeout),
        set_atomically(
            dds, fqn, &wake, [this](const auto& request) { return answerSetAtomically(request); },
            options.reply_match_timeout),
        describe(
            dds, fqn, &wake, [this](const auto& request) { return answerDescribe(store, request); },
            options.reply_match_timeout),
        get_types(
            dds, fqn, &wake, [this](const auto& request) { return answerGetTypes(store, request); },
            options.reply_match_timeout),
        event_matches(dds.makeWriterListener<ros_dds::WriterWakeListener>(ddsTopicName(kParameterEventsTopic), &wake)),
        update_events(
            dds.makeReaderListener<ros_dds::ReaderWakeListener>(ddsTopicName(parameterUpdatesTopic(fqn)), &wake)) {
    if (!callbacks.apply) throw std::invalid_argument("parameter server " + fqn + ": no apply callback");
    event_writer = dds.createWriter<rcl_interfaces::msg::dds_::ParameterEvent_PubSubType>(
        ddsTopicName(kParameterEventsTopic), "ros2_parameter_events_writer", event_matches);
    if (options.parameter_topic) {
      update_reader = dds.createReader<ros_dds::TolerantPubSubType<rcl_interfaces::msg::dds_::Parameter_PubSubType>>(
          ddsTopicName(parameterUpdatesTopic(fqn)), "cdik_parameter_updates_reader", update_events);
      result_writer = dds.createWriter<cdik_msgs::msg::dds_::ParameterUpdateResult_PubSubType>(
          ddsTopicName(parameterUpdateResultsTopic(fqn)), "cdik_parameter_update_results_writer");
    }
  }

  ~Impl() {
    stop();
    dds.deleteAll();
  }

  std::vector<GUID_t> readerGuids() const {
    std::vector<GUID_t> guids = {list.requestReaderGuid(),     get.requestReaderGuid(),
                                 set.requestReaderGuid(),      set_atomically.requestReaderGuid(),
                                 describe.requestReaderGuid(), get_types.requestReaderGuid()};
    if (update_reader) guids.push_back(update_reader->guid());
    return guids;
  }

  std::vector<GUID_t> writerGuids() const {
    std::vector<GUID_t> guids = {list.replyWriterGuid(),     get.replyWriterGuid(),
                                 set.replyWriterGuid(),      set_atomically.replyWriterGuid(),
                                 describe.replyWriterGuid(), get_types.replyWriterGuid(),
                                 event_writer->guid()};
    if (result_writer) guids.push_back(result_writer->guid());
    return guids;
  }

  void start() {
    if (worker.joinable() || stopping)
      throw std::logic_error("parameter server " + fqn + ": start() after start() or stop()");
    rcl_interfaces::msg::dds_::ParameterEvent_ event = startupEvent(fqn, store.values());
    if (!event_writer->write(&event)) spdlog::error("{}: writing the start-up parameter event failed", fqn);
    spdlog::info("{}: serving {} parameters", fqn, store.declarations().size());
    worker = std::thread([this] {
      pthread_setname_np(pthread_self(), "cdik-params");  // ps -L, top -H, the node's thread-policy test
      run();
    });
  }

  void stop() {
    stopping = true;
    wake.notify();
    if (worker.joinable()) worker.join();
  }

  void run() {
    while (!stopping) {
      try {
        serveOnce(Clock::now());
      } catch (const std::exception& error) {
        // A throwing owner callback must not end parameter service for the rest of the run.
        spdlog::error("{}: handling a parameter request failed: {}", fqn, error.what());
      }
      wake.waitFor(timeUntilNextDeadline(Clock::now()));
    }
  }

  void serveOnce(Clock::time_point now) {
    list.serve(now);
    get.serve(now);
    set.serve(now);
    set_atomically.serve(now);
    describe.serve(now);
    get_types.serve(now);
    if (update_reader) serveParameterTopic();
  }

  Clock::duration timeUntilNextDeadline(Clock::time_point now) const {
    Clock::duration wait = kIdleWake;
    for (const std::optional<Clock::time_point>& deadline :
         {list.nextDeadline(), get.nextDeadline(), set.nextDeadline(), set_atomically.nextDeadline(),
          describe.nextDeadline(), get_types.nextDeadline()}) {
      if (deadline) wait = std::min(wait, std::max<Clock::duration>(*deadline - now, std::chrono::milliseconds(1)));
    }
    return wait;
  }

  // --- setting -------------------------------------------------------------------------------------------

  // The one path every change takes: table checks, the owner's apply, commit, event, callbacks.
  BatchResult setBatch(const std::vector<NamedValue>& batch, UpdateSource source) {
    BatchResult result = store.checkBatch(batch);
    if (result.successful) {
      SetOutcome outcome;
      try {
        outcome = callbacks.apply(batch);
      } catch (const std::exception& error) {
        outcome = SetOutcome::rejected(std::string("the node could not apply it: ") + error.what());
      }
      if (outcome.successful) {
        {
          std::lock_guard<std::mutex> lock(values_mutex);
          store.commit(batch);
        }
        accepted(batch, source);
        return result;
      }
      result = refusedByOwner(batch, outcome);
    }
    for (const Rejection& rejection : result.rejections) rejected({rejection.name, rejection.reason, source});
    return result;
  }

  BatchResult rejectUndecodable(const DecodedParameter& decoded, UpdateSource source) {
    BatchResult result;
    result.successful = false;
    result.reason = decoded.problem;
    result.rejections.push_back({decoded.parameter.name, decoded.problem});
    rejected({decoded.parameter.name, decoded.problem, source});
    return result;
  }

  void accepted(const std::vector<NamedValue>& batch, UpdateSource source) {
    rcl_interfaces::msg::dds_::ParameterEvent_ event = changeEvent(fqn, batch);
    for (const NamedValue& parameter : batch) {
      spdlog::info("{}: {} = {} ({})", fqn, parameter.name, formatValue(parameter.value), updateSourceName(source));
    }
    if (!event_writer->write(&event)) spdlog::error("{}: writing a parameter event failed", fqn);
    if (callbacks.on_changed) callbacks.on_changed(batch, source);
  }

  void rejected(const ParameterRejection& rejection) {
    // An owner that takes rejections reports them itself (the node: status topic and its throttled log), so the
    // log shows each once; without one the server is the only place that says it.
    if (callbacks.on_rejected) {
      callbacks.on_rejected(rejection);
      return;
    }
    spdlog::warn("{}: rejected {} ({}): {}", fqn, rejection.name, updateSourceName(rejection.source), rejection.reason);
  }

  SetParametersService::Response answerSet(const SetParametersService::Request& request) {
    // As in rclcpp: each parameter on its own, so one bad value does not stop the others.
    SetParametersService::Response response;
    for (const rcl_interfaces::msg::dds_::Parameter_& wire : request.parameters()) {
      const DecodedParameter decoded = decodeParameter(wire);
      const BatchResult result = decoded.problem.empty() ? setBatch({decoded.parameter}, UpdateSource::kSetParameters)
                                                         : rejectUndecodable(decoded, UpdateSource::kSetParameters);
      response.results().push_back(toWireResult(result));
    }
    return response;
  }

  SetParametersAtomicallyService::Response answerSetAtomically(const SetParametersAtomicallyService::Request& request) {
    std::vector<NamedValue> batch;
    for (const rcl_interfaces::msg::dds_::Parameter_& wire : request.parameters()) {
      const DecodedParameter decoded = decodeParameter(wire);
      if (!decoded.problem.empty()) {
        SetParametersAtomicallyService::Response response;
        response.result(toWireResult(rejectUndecodable(decoded, UpdateSource::kSetParametersAtomically)));
        return response;
      }
      batch.push_back(decoded.parameter);
    }
    SetParametersAtomicallyService::Response response;
    response.result(toWireResult(setBatch(batch, UpdateSource::kSetParametersAtomically)));
    return response;
  }

  void serveParameterTopic() {
    rcl_interfaces::msg::dds_::Parameter_ update;
    eprosima::fastdds::dds::SampleInfo info;
    while (update_reader->take_next_sample(&update, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const DecodedParameter decoded = decodeParameter(update);
      const BatchResult result = decoded.problem.empty() ? setBatch({decoded.parameter}, UpdateSource::kParameterTopic)
                                                         : rejectUndecodable(decoded, UpdateSource::kParameterTopic);
      cdik_msgs::msg::dds_::ParameterUpdateResult_ outcome =
          updateResult(update, info.sample_identity, result, store.value(update.name()));
      if (!result_writer->write(&outcome)) spdlog::error("{}: writing a parameter update result failed", fqn);
    }
  }

  ParameterServerOptions options;
  std::string fqn;
  ParameterStore store;  // written only by the worker, under values_mutex; read by the worker without it
  mutable std::mutex values_mutex;
  ParameterServerCallbacks callbacks;
  ros_dds::WakeSignal wake;
  ros_dds::DdsEntities dds;
  ros_dds::ServiceServer<ListParametersService> list;
  ros_dds::ServiceServer<GetParametersService> get;
  ros_dds::ServiceServer<SetParametersService> set;
  ros_dds::ServiceServer<SetParametersAtomicallyService> set_atomically;
  ros_dds::ServiceServer<DescribeParametersService> describe;
  ros_dds::ServiceServer<GetParameterTypesService> get_types;
  ros_dds::WriterWakeListener* event_matches;  // listeners are owned by dds, which outlives every entity
  ros_dds::ReaderWakeListener* update_events;
  eprosima::fastdds::dds::DataWriter* event_writer = nullptr;
  eprosima::fastdds::dds::DataReader* update_reader = nullptr;
  eprosima::fastdds::dds::DataWriter* result_writer = nullptr;
  std::atomic<bool> stopping{false};
  std::thread worker;
  ros_dds::NodeGraphAnnouncer* announcer = nullptr;
};

ParameterServer::ParameterServer(eprosima::fastdds::dds::DomainParticipant* participant, ParameterServerOptions options,
                                 std::vector<ParameterDeclaration> declarations,
                                 std::map<std::string, ParameterValue> initial_values,
                                 ParameterServerCallbacks callbacks, ros_dds::NodeGraphAnnouncer* announcer)
    : impl_(std::make_unique<Impl>(participant, std::move(options), std::move(declarations), initial_values,
                                   std::move(callbacks))) {
  if (announcer) {
    impl_->announcer = announcer;
    announcer->addEntities(impl_->readerGuids(), impl_->writerGuids());
  }
}

ParameterServer::~ParameterServer() {
  impl_->stop();
  if (impl_->announcer) impl_->announcer->removeEntities(impl_->readerGuids(), impl_->writerGuids());
}

void ParameterServer::start() {
  impl_->start();
}
void ParameterServer::stop() {
  impl_->stop();
}

const std::string& ParameterServer::nodeFullyQualifiedName() const {
  return impl_->fqn;
}

std::optional<ParameterValue> ParameterServer::value(const std::string& name) const {
  std::lock_guard<std::mutex> lock(impl_->values_mutex);
  const ParameterValue* value = impl_->store.value(name);
  return value ? std::optional<ParameterValue>(*value) : std::nullopt;
}

std::vector<NamedValue> ParameterServer::values() const {
  std::lock_guard<std::mutex> lock(impl_->values_mutex);
  return impl_->store.values();
}

std::vector<GUID_t> ParameterServer::readerGuids() const {
  return impl_->readerGuids();
}
std::vector<GUID_t> ParameterServer::writerGuids() const {
  return impl_->writerGuids();
}

std::size_t ParameterServer::parameterEventReaderCount() const {
  return impl_->event_matches->matched().size();
}

}  // namespace cdik::parameters
