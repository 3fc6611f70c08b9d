#pragma once
// The client side of one ROS 2 service, as an rmw_fastrtps client (cdik's servers and rmw_fastrtps's answer it):
// a writer on rq/<node>/<service>Request and a reader on rr/<node>/<service>Reply. The request is written with
// related_sample_identity.writer_guid = the reply reader's GUID (the server echoes it), and the sequence number Fast
// DDS gave the request identifies the reply.

#include <fastdds/rtps/common/WriteParams.h>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <optional>
#include <string>

#include "cdik/ros_dds/entities.hpp"
#include "cdik/ros_dds/names.hpp"
#include "cdik/ros_dds/service_server.hpp"

namespace cdik::ros_dds {

struct RequesterCounters {
  std::uint64_t replies = 0;
  std::uint64_t foreign_replies = 0;
};

template <typename Service>
class ServiceClient {
 public:
  using Request = typename Service::Request;
  using Response = typename Service::Response;
  using Clock = std::chrono::steady_clock;

  ServiceClient(DdsEntities& dds, const std::string& node_fqn)
      : request_topic_(serviceRequestTopic(node_fqn, Service::kName)),
        reply_topic_(serviceReplyTopic(node_fqn, Service::kName)),
        request_matches_(dds.makeWriterListener<WriterWakeListener>(request_topic_, nullptr)),
        reply_events_(dds.makeReaderListener<ReaderWakeListener>(reply_topic_, nullptr)) {
    // The reader first: a server that matches it before our writer can already answer.
    reply_reader_ =
        dds.createReader<typename Service::ResponsePubSubType>(reply_topic_, "cdik_services_reader", reply_events_);
    request_writer_ =
        dds.createWriter<typename Service::RequestPubSubType>(request_topic_, "cdik_services_writer", request_matches_);
  }

  /// A server's request reader and reply writer are both matched.
  bool matched() const { return request_matches_->matched().size() > 0 && reply_events_->matched().size() > 0; }

  std::optional<Response> call(Request& request, std::chrono::milliseconds timeout, RequesterCounters& counters) {
    eprosima::fastrtps::rtps::WriteParams params;
    params.related_sample_identity().writer_guid(reply_reader_->guid());
    if (!request_writer_->write(&request, params)) return std::nullopt;
    // Fast DDS fills in the identity it gave the sample.
    const eprosima::fastrtps::rtps::SequenceNumber_t sequence = params.sample_identity().sequence_number();
    const Clock::time_point deadline = Clock::now() + timeout;
    Response response;
    eprosima::fastdds::dds::SampleInfo info;
    while (true) {
      while (reply_reader_->take_next_sample(&response, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        const bool ours = info.related_sample_identity.writer_guid() == reply_reader_->guid() &&
                          info.related_sample_identity.sequence_number() == sequence;
        if (ours) {
          ++counters.replies;
          return response;
        }
        ++counters.foreign_replies;
      }
      const Clock::time_point now = Clock::now();
      if (now >= deadline) return std::nullopt;
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now);
      eprosima::fastrtps::Duration_t wait(static_cast<int32_t>(left.count() / 1000000000),
                                          static_cast<uint32_t>(left.count() % 1000000000));
      reply_reader_->wait_for_unread_message(wait);
    }
  }

 private:
  std::string request_topic_;
  std::string reply_topic_;
  WriterWakeListener* request_matches_;  // owned by the DdsEntities, which outlive every entity
  ReaderWakeListener* reply_events_;
  eprosima::fastdds::dds::DataReader* reply_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* request_writer_ = nullptr;
};

}  // namespace cdik::ros_dds
