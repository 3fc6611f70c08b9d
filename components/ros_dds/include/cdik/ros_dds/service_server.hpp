#pragma once
// The server side of one ROS 2 service on a plain Fast DDS participant: a reader on rq/<node>/<service>Request
// and a writer on rr/<node>/<service>Reply, serving the clients of both ROS 2 RMWs, which put services on the
// wire differently (../shared/NOTES-ros2-wire.md, "Parameters and services"):
//  - rmw_fastrtps: plain CDR of the request and response types; the request id travels out of band. The reply
//    is written with WriteParams.related_sample_identity = {the client's reply reader GUID (sent in the
//    request's related_sample_identity), the request's sequence number}.
//  - rmw_cyclonedds: a 16-byte header {client guid, sequence number} in front of every request and reply
//    payload; the client picks its replies by that header, which the reply echoes.
// The two are told apart by the RTPS vendor of the request's writer (discovery.hpp), so both endpoints carry
// raw payloads (raw_payload.hpp) decoded once the writer is known.
//
// A reply is held until the reply writer has matched the client's reply reader (discovery of the two
// directions is independent, and a VOLATILE reply written before that match is lost), or, when only the
// requester's writer GUID is known, any reader of the requester's participant; after `match_timeout` it is
// written anyway.
//
// The first reply to each rmw_cyclonedds client is also held until a heartbeat has gone ahead of it. Cyclone DDS
// takes the FIRST heartbeat it processes from a non-Cyclone writer as "everything up to its last sequence number
// is history" and drops that range for a VOLATILE reader. Fast DDS sends a new reader a heartbeat at match time,
// but when cdik matches the client's reply reader before the client has discovered cdik's reply writer, that
// heartbeat is discarded, and the next one is the one that goes out WITH the reply: the reply falls in the
// "history" and the client waits forever (measured: 1 call in 40 from fresh Humble `ros2 service call`
// processes; the capture showed the reply acknowledged by the client's participant and never delivered). The
// client only sends once it has matched cdik's reply writer, so a heartbeat sent when its first request arrives
// is processed as that first heartbeat and names only older replies. The reply writer's profile must offer
// MANUAL_BY_TOPIC liveliness: DataWriter::assert_liveliness() sends a heartbeat only then.

#include <fastdds/rtps/common/WriteParams.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <deque>
#include <functional>
#include <optional>
#include <set>
#include <string>

#include "cdik/ros_dds/diagnostics.hpp"
#include "cdik/ros_dds/discovery.hpp"
#include "cdik/ros_dds/entities.hpp"
#include "cdik/ros_dds/guid.hpp"
#include "cdik/ros_dds/names.hpp"
#include "cdik/ros_dds/raw_payload.hpp"
#include "cdik/ros_dds/wake_signal.hpp"

namespace cdik::ros_dds {

/// Wakes a worker on new data and on matches (service endpoints log matches at debug level).
class ReaderWakeListener final : public ReaderDiagnostics {
 public:
  ReaderWakeListener(std::string topic, WakeSignal* wake)
      : ReaderDiagnostics(std::move(topic), MatchLogLevel::kDebug), wake_(wake) {}
  void on_data_available(eprosima::fastdds::dds::DataReader*) override {
    if (wake_) wake_->notify();
  }

 protected:
  void onMatchChanged() override {
    if (wake_) wake_->notify();
  }

 private:
  WakeSignal* wake_;
};

class WriterWakeListener final : public WriterDiagnostics {
 public:
  WriterWakeListener(std::string topic, WakeSignal* wake)
      : WriterDiagnostics(std::move(topic), MatchLogLevel::kDebug), wake_(wake) {}

 protected:
  void onMatchChanged() override {
    if (wake_) wake_->notify();
  }

 private:
  WakeSignal* wake_;
};

/// Service: a trait with Request, Response, RequestPubSubType, ResponsePubSubType and kName (the ROS service
/// name under the node, e.g. "set_parameters").
template <typename Service>
class ServiceServer {
 public:
  using Request = typename Service::Request;
  using Response = typename Service::Response;
  using Handler = std::function<Response(const Request&)>;
  using Clock = std::chrono::steady_clock;

  /// How long the first reply to a Cyclone client waits behind the heartbeat sent ahead of it: enough for the
  /// client to process that heartbeat first (it may come in on another socket than the reply).
  static constexpr std::chrono::milliseconds kCycloneHeartbeatLead{20};

  ServiceServer(DdsEntities& dds, const std::string& node_fqn, WakeSignal* wake, Handler handler,
                std::chrono::milliseconds match_timeout, const std::string& reader_profile = "cdik_services_reader",
                const std::string& writer_profile = "cdik_services_writer")
      : discovery_(discoveryOf(dds.participant())),
        request_topic_(serviceRequestTopic(node_fqn, Service::kName)),
        reply_topic_(serviceReplyTopic(node_fqn, Service::kName)),
        request_events_(dds.makeReaderListener<ReaderWakeListener>(request_topic_, wake)),
        reply_matches_(dds.makeWriterListener<WriterWakeListener>(reply_topic_, wake)),
        handler_(std::move(handler)),
        match_timeout_(match_timeout) {
    typename Service::RequestPubSubType request_type;
    typename Service::ResponsePubSubType response_type;
    // Room for the Cyclone header (16 bytes) on top of the generated type's bound.
    request_reader_ = dds.createReaderOfType(request_topic_,
                                             eprosima::fastdds::dds::TypeSupport(new RawPayloadPubSubType(
                                                 request_type.getName(), request_type.m_typeSize + 16)),
                                             dds.readerQos(reader_profile), request_events_);
    reply_writer_ = dds.createWriterOfType(reply_topic_,
                                           eprosima::fastdds::dds::TypeSupport(new RawPayloadPubSubType(
                                               response_type.getName(), response_type.m_typeSize + 16)),
                                           dds.writerQos(writer_profile), reply_matches_);
  }

  /// Answers every request received so far and writes the replies whose reader is ready (or whose wait ran out).
  void serve(Clock::time_point now) {
    RawPayload raw;
    eprosima::fastdds::dds::SampleInfo info;
    while (request_reader_->take_next_sample(&raw, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto& writer = info.sample_identity.writer_guid();
      const Vendor vendor = discovery_.vendorOf(writer.guidPrefix);
      PendingReply reply;
      reply.cyclone = vendor == Vendor::kCyclone;
      Request request;
      if (!decodeCdr(raw, request, reply.cyclone ? &reply.header : nullptr)) {
        spdlog::warn("{}: a request from {} ({}) does not decode as {}; ignored", request_topic_, formatGuid(writer),
                     vendorName(vendor), request_reader_->type().get_type_name());
        continue;
      }
      reply.response = handler_(request);
      reply.exact_reader =
          !reply.cyclone && info.related_sample_identity.writer_guid() != eprosima::fastrtps::rtps::GUID_t::unknown();
      reply.related.writer_guid(reply.exact_reader ? info.related_sample_identity.writer_guid() : writer);
      reply.related.sequence_number(info.sample_identity.sequence_number());
      reply.deadline = now + match_timeout_;
      reply.not_before = now;
      if (reply.cyclone && heartbeat_sent_to_.insert(writer).second) {
        sendHeartbeatAhead();
        reply.not_before = now + kCycloneHeartbeatLead;
      }
      pending_.push_back(std::move(reply));
    }
    flush(now);
  }

  /// When serve() must run again without a wake-up: the end of a heartbeat lead, or when a held reply must be
  /// written even without a match.
  std::optional<Clock::time_point> nextDeadline() const {
    std::optional<Clock::time_point> next;
    for (const PendingReply& reply : pending_) {
      const Clock::time_point due = reply.lead_over ? reply.deadline : std::min(reply.not_before, reply.deadline);
      if (!next || due < *next) next = due;
    }
    return next;
  }

  eprosima::fastrtps::rtps::GUID_t requestReaderGuid() const { return request_reader_->guid(); }
  eprosima::fastrtps::rtps::GUID_t replyWriterGuid() const { return reply_writer_->guid(); }

 private:
  struct PendingReply {
    Response response;
    eprosima::fastrtps::rtps::SampleIdentity related;
    bool exact_reader = false;  // related.writer_guid() is the client's reply reader (else its request writer)
    bool cyclone = false;       // the client is rmw_cyclonedds's: the reply carries `header`
    CycloneRequestHeader header;
    Clock::time_point deadline;
    Clock::time_point not_before;  // the end of the heartbeat lead (Cyclone clients' first reply)
    bool lead_over = false;
  };

  void sendHeartbeatAhead() {
    const ReturnCode_t code = reply_writer_->assert_liveliness();
    if (code != ReturnCode_t::RETCODE_OK) {
      spdlog::warn("{}: no heartbeat ahead of a Cyclone client's first reply ({}); the reply may be lost", reply_topic_,
                   returnCodeText(code));
    }
    // Forget the requesters that left (each `ros2` command is a new one).
    if (heartbeat_sent_to_.size() > kRememberedRequesters) {
      for (auto it = heartbeat_sent_to_.begin(); it != heartbeat_sent_to_.end();) {
        it = request_events_->matched().contains(*it) ? std::next(it) : heartbeat_sent_to_.erase(it);
      }
    }
  }
  static constexpr std::size_t kRememberedRequesters = 64;

  bool readerReady(const PendingReply& reply) const {
    const eprosima::fastrtps::rtps::GUID_t& guid = reply.related.writer_guid();
    const MatchedEndpoints& readers = reply_matches_->matched();
    return reply.exact_reader ? readers.contains(guid) : readers.containsParticipant(guid.guidPrefix);
  }

  void flush(Clock::time_point now) {
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (now < it->not_before) {
        ++it;
        continue;
      }
      it->lead_over = true;
      const bool ready = readerReady(*it);
      if (!ready && now < it->deadline) {
        ++it;
        continue;
      }
      if (!ready) {
        spdlog::warn("{}: no reply reader of {} matched within {} ms; replying anyway (it may be lost)", reply_topic_,
                     formatGuid(it->related.writer_guid()), match_timeout_.count());
      }
      RawPayload raw = encodeCdr(it->response, it->cyclone ? &it->header : nullptr);
      eprosima::fastrtps::rtps::WriteParams params;
      params.related_sample_identity(it->related);
      if (!reply_writer_->write(&raw, params)) {
        spdlog::error("{}: writing the reply to {} failed", reply_topic_, formatGuid(it->related.writer_guid()));
      }
      it = pending_.erase(it);
    }
  }

  ParticipantDiscovery& discovery_;
  std::string request_topic_;
  std::string reply_topic_;
  ReaderWakeListener* request_events_;  // owned by the DdsEntities, which outlive every entity
  WriterWakeListener* reply_matches_;
  Handler handler_;
  std::chrono::milliseconds match_timeout_;
  eprosima::fastdds::dds::DataReader* request_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* reply_writer_ = nullptr;
  std::deque<PendingReply> pending_;
  std::set<eprosima::fastrtps::rtps::GUID_t> heartbeat_sent_to_;  // Cyclone request writers
};

}  // namespace cdik::ros_dds
