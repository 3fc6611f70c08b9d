#pragma once
// The server side of one ROS 2 service as rmw_fastrtps puts it on the wire: a reader on
// rq/<node>/<service>Request and a writer on rr/<node>/<service>Reply, both carrying the plain CDR of the
// request and response types (no request header in the payload).
//
// Correlation: the reply is written with WriteParams.related_sample_identity = {the client's reply reader
// GUID, the request's sequence number}. rmw_fastrtps clients send that GUID in the request's
// related_sample_identity; a peer that cannot set it (Cyclone DDS, or any non-Fast-DDS writer) leaves it
// unknown, and the request's own writer GUID stands in.
//
// A reply is held until the reply writer has matched the client's reply reader (discovery of the two
// directions is independent, and a VOLATILE reply written before that match is lost), or, when only the
// requester's writer GUID is known, any reader of the requester's participant; after `match_timeout` it is
// written anyway.

#include <spdlog/spdlog.h>

#include <chrono>
#include <deque>
#include <functional>
#include <optional>
#include <string>

#include "cdik/parameters/guid_bytes.hpp"
#include "cdik/parameters/qos_profiles.hpp"
#include "cdik/parameters/ros_names.hpp"
#include "dds_entities.hpp"
#include "endpoint_listeners.hpp"

namespace cdik::parameters::detail {

template <typename Service>
class ServiceResponder {
 public:
  using Request = typename Service::Request;
  using Response = typename Service::Response;
  using Handler = std::function<Response(const Request&)>;
  using Clock = std::chrono::steady_clock;

  ServiceResponder(DdsEntities& dds, const std::string& node_fqn, WakeSignal* wake, Handler handler,
                   std::chrono::milliseconds match_timeout)
      : request_topic_(serviceRequestTopic(node_fqn, Service::kName)),
        reply_topic_(serviceReplyTopic(node_fqn, Service::kName)),
        request_events_(dds.makeReaderListener<ReaderEventListener>(request_topic_, wake)),
        reply_matches_(dds.makeWriterListener<WriterMatchListener>(reply_topic_, wake)),
        handler_(std::move(handler)),
        match_timeout_(match_timeout) {
    request_reader_ = dds.createReader<typename Service::RequestPubSubType>(request_topic_, serviceRequestReaderQos(),
                                                                            request_events_);
    reply_writer_ =
        dds.createWriter<typename Service::ResponsePubSubType>(reply_topic_, serviceReplyWriterQos(), reply_matches_);
  }

  /// Answers every request received so far and writes the replies whose reader is ready (or whose wait ran out).
  void serve(Clock::time_point now) {
    Request request;
    eprosima::fastdds::dds::SampleInfo info;
    while (request_reader_->take_next_sample(&request, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      PendingReply reply;
      reply.response = handler_(request);
      reply.exact_reader = info.related_sample_identity.writer_guid() != eprosima::fastrtps::rtps::GUID_t::unknown();
      reply.related.writer_guid(reply.exact_reader ? info.related_sample_identity.writer_guid()
                                                   : info.sample_identity.writer_guid());
      reply.related.sequence_number(info.sample_identity.sequence_number());
      reply.deadline = now + match_timeout_;
      pending_.push_back(std::move(reply));
    }
    flush(now);
  }

  /// When the oldest held reply must be written even without a match.
  std::optional<Clock::time_point> nextDeadline() const {
    if (pending_.empty()) return std::nullopt;
    return pending_.front().deadline;
  }

  eprosima::fastrtps::rtps::GUID_t requestReaderGuid() const { return request_reader_->guid(); }
  eprosima::fastrtps::rtps::GUID_t replyWriterGuid() const { return reply_writer_->guid(); }

 private:
  struct PendingReply {
    Response response;
    eprosima::fastrtps::rtps::SampleIdentity related;
    bool exact_reader = false;  // related.writer_guid() is the client's reply reader (else its request writer)
    Clock::time_point deadline;
  };

  bool readerReady(const PendingReply& reply) const {
    const eprosima::fastrtps::rtps::GUID_t& guid = reply.related.writer_guid();
    const MatchedEndpoints& readers = reply_matches_->matchedReaders();
    return reply.exact_reader ? readers.contains(guid) : readers.containsParticipant(guid.guidPrefix);
  }

  void flush(Clock::time_point now) {
    for (auto it = pending_.begin(); it != pending_.end();) {
      const bool ready = readerReady(*it);
      if (!ready && now < it->deadline) {
        ++it;
        continue;
      }
      if (!ready) {
        spdlog::warn("{}: no reply reader of {} matched within {} ms; replying anyway (it may be lost)", reply_topic_,
                     formatGuid(it->related.writer_guid()), match_timeout_.count());
      }
      eprosima::fastrtps::rtps::WriteParams params;
      params.related_sample_identity(it->related);
      if (!reply_writer_->write(&it->response, params)) {
        spdlog::error("{}: writing the reply to {} failed", reply_topic_, formatGuid(it->related.writer_guid()));
      }
      it = pending_.erase(it);
    }
  }

  std::string request_topic_;
  std::string reply_topic_;
  ReaderEventListener* request_events_;  // owned by the DdsEntities, which outlive every entity
  WriterMatchListener* reply_matches_;
  Handler handler_;
  std::chrono::milliseconds match_timeout_;
  eprosima::fastdds::dds::DataReader* request_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* reply_writer_ = nullptr;
  std::deque<PendingReply> pending_;
};

}  // namespace cdik::parameters::detail
