// cdik-operator: a scripted operator. Publishes geometry_msgs/PoseStamped on /<chain>/target_pose at the
// operator rate (125 Hz) by absolute-time clock_nanosleep, along the paper's circumnavigation of the
// ur10e_box box or from a trajectory CSV (t,chain,x,y,z,qx,qy,qz,qw). For tests it can pause (a missed
// operator deadline) and inject bad poses (NaN, non-unit quaternion, unknown frame, stale or future stamp).
//
// Start: waits until the node's pose reader has matched, then publishes the first sample until the first
// joint command arrives (the node may be searching its start-up IK), then plays the trajectory clock.
#include <time.h>

#include <CLI/CLI.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "app_support.hpp"
#include "cdik/node/clock.hpp"
#include "cdik/tools/circumnavigation.hpp"
#include "cdik/tools/trajectory_csv.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace {

using namespace cdik;
namespace fdds = eprosima::fastdds::dds;

enum class BadKind { kNan, kQuaternion, kFrame, kStale, kFuture };

struct Injection {
  BadKind kind = BadKind::kNan;
  double start = 0.0;     ///< s of trajectory time
  double duration = 0.2;  ///< s
};

Injection parseInjection(const std::string& text) {
  // KIND@START[:DURATION]
  const std::size_t at = text.find('@');
  if (at == std::string::npos) throw std::invalid_argument("--inject '" + text + "': expected KIND@START[:DURATION]");
  const std::string kind = text.substr(0, at);
  Injection injection;
  const std::map<std::string, BadKind> kinds{{"nan", BadKind::kNan},
                                             {"quaternion", BadKind::kQuaternion},
                                             {"frame", BadKind::kFrame},
                                             {"stale", BadKind::kStale},
                                             {"future", BadKind::kFuture}};
  const auto found = kinds.find(kind);
  if (found == kinds.end()) {
    throw std::invalid_argument("--inject '" + text + "': kind '" + kind +
                                "'; allowed: nan, quaternion, frame, stale, future");
  }
  injection.kind = found->second;
  const std::string times = text.substr(at + 1);
  const std::size_t colon = times.find(':');
  injection.start = std::stod(times.substr(0, colon));
  if (colon != std::string::npos) injection.duration = std::stod(times.substr(colon + 1));
  return injection;
}

/// Counts joint commands (to know when the node is running).
class CommandCounter final : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    sensor_msgs::msg::dds_::JointState_ sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) count.fetch_add(1);
    }
  }
  std::atomic<std::uint64_t> count{0};
};

struct ChainStream {
  std::string chain;
  std::vector<tools::PoseSample> samples;  // time order
  std::size_t cursor = 0;
  fdds::DataWriter* writer = nullptr;
  std::uint64_t written = 0;
};

void fillPose(geometry_msgs::msg::dds_::PoseStamped_& message, const Eigen::Isometry3d& X_ST, const std::string& frame,
              std::int64_t stamp_ns) {
  message.header().frame_id(frame);
  message.header().stamp().sec(static_cast<std::int32_t>(stamp_ns / node::kNanosPerSecond));
  message.header().stamp().nanosec(static_cast<std::uint32_t>(stamp_ns % node::kNanosPerSecond));
  const Eigen::Quaterniond q(X_ST.linear());
  message.pose().position().x(X_ST.translation().x());
  message.pose().position().y(X_ST.translation().y());
  message.pose().position().z(X_ST.translation().z());
  message.pose().orientation().x(q.x());
  message.pose().orientation().y(q.y());
  message.pose().orientation().z(q.z());
  message.pose().orientation().w(q.w());
}

void spoil(geometry_msgs::msg::dds_::PoseStamped_& message, BadKind kind, std::int64_t now_ns) {
  switch (kind) {
    case BadKind::kNan:
      message.pose().position().y(std::numeric_limits<double>::quiet_NaN());
      break;
    case BadKind::kQuaternion:
      message.pose().orientation().w(message.pose().orientation().w() + 0.1);
      break;
    case BadKind::kFrame:
      message.header().frame_id("odom");
      break;
    case BadKind::kStale:
    case BadKind::kFuture: {
      const std::int64_t shifted = now_ns + (kind == BadKind::kStale ? -1 : 1) * 10 * node::kNanosPerSecond;
      message.header().stamp().sec(static_cast<std::int32_t>(shifted / node::kNanosPerSecond));
      message.header().stamp().nanosec(static_cast<std::uint32_t>(shifted % node::kNanosPerSecond));
      break;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdik-operator: scripted operator poses at 125 Hz"};
  apps::DdsOptions dds;
  apps::addDdsOptions(app, dds);
  std::string trajectory;
  std::string chain = "arm";
  std::string topic_pattern = "/{chain}/target_pose";
  std::string command_topic = "/cdik/joint_command";
  std::string writer_profile = "cdik_pose_writer";
  std::string frame_id = "world";
  double rate = 125.0;
  double duration = -1.0;
  double wait_match = 30.0;
  double wait_command = 30.0;
  bool no_wait_command = false;
  double pause_at = -1.0;
  double pause_for = 0.0;
  std::vector<std::string> injections_text;
  app.add_option("--trajectory", trajectory,
                 "trajectory CSV t,chain,x,y,z,qx,qy,qz,qw (default: the circumnavigation)");
  app.add_option("--chain", chain, "chain of the circumnavigation");
  app.add_option("--topic-pattern", topic_pattern, "pose topic per chain; {chain} is replaced");
  app.add_option("--command-topic", command_topic, "the node's joint commands (to wait for the node)");
  app.add_option("--writer-profile", writer_profile, "pose writer profile");
  app.add_option("--frame-id", frame_id, "header.frame_id of the poses");
  app.add_option("--rate", rate, "poses per second")->check(CLI::Range(1.0, 2000.0));
  app.add_option("--duration", duration, "s of trajectory to play (default: all of it)");
  app.add_option("--wait-match", wait_match, "s to wait for the node's pose reader");
  app.add_option("--wait-command", wait_command, "s to wait for the node's first joint command");
  app.add_flag("--no-wait-command", no_wait_command, "start the trajectory clock at once");
  app.add_option("--pause-at", pause_at, "stop publishing at this trajectory time, s");
  app.add_option("--pause-for", pause_for, "for this long, s");
  app.add_option("--inject", injections_text,
                 "bad poses KIND@START[:DURATION], KIND in nan, quaternion, frame, stale, future");
  CLI11_PARSE(app, argc, argv);
  const std::atomic<bool>& stop = apps::installStopSignals();

  try {
    std::vector<Injection> injections;
    for (const std::string& text : injections_text) injections.push_back(parseInjection(text));

    std::vector<tools::PoseSample> samples;
    if (trajectory.empty()) {
      tools::CircumnavigationOptions options;
      options.chain = chain;
      options.sample_rate = rate;
      samples = tools::makeCircumnavigation(options);
    } else {
      samples = tools::readTrajectoryCsv(trajectory, {});
    }
    if (samples.empty()) throw std::runtime_error("the trajectory has no samples");
    std::map<std::string, ChainStream> streams;
    for (const tools::PoseSample& sample : samples) {
      ChainStream& stream = streams[sample.chain];
      stream.chain = sample.chain;
      stream.samples.push_back(sample);
    }
    const double end_time = duration >= 0.0 ? duration : samples.back().t;

    CommandCounter commands;  // listeners outlive the participant (declared first, destroyed last)
    apps::AppParticipant participant(dds, "cdik_operator");
    fdds::TypeSupport pose_type(new geometry_msgs::msg::dds_::PoseStamped_PubSubType());
    fdds::TypeSupport joint_type(new sensor_msgs::msg::dds_::JointState_PubSubType());
    const auto writer_qos = node::dds::writerQos(participant.publisher, writer_profile, dds.deadline());
    for (auto& [name, stream] : streams) {
      std::string topic = topic_pattern;
      const std::size_t at = topic.find("{chain}");
      if (at != std::string::npos) topic.replace(at, 7, name);
      stream.writer = node::dds::createWriter(participant.publisher,
                                              node::dds::createRosTopic(participant.participant, topic, pose_type),
                                              writer_qos, writer_profile);
    }
    if (!no_wait_command) {
      node::dds::createReader(participant.subscriber,
                              node::dds::createRosTopic(participant.participant, command_topic, joint_type),
                              node::dds::readerQos(participant.subscriber, "cdik_command_reader", dds.deadline()),
                              "cdik_command_reader", &commands, fdds::StatusMask::data_available());
    }

    const bool matched = apps::waitUntil(
        [&] {
          for (auto& entry : streams) {
            fdds::PublicationMatchedStatus status;
            entry.second.writer->get_publication_matched_status(status);
            if (status.current_count == 0) return false;
          }
          return true;
        },
        wait_match);
    if (!matched) {
      std::fprintf(stderr, "cdik-operator: no pose reader matched within %g s (domain %d)\n", wait_match,
                   dds.domain_id);
      return 1;
    }

    geometry_msgs::msg::dds_::PoseStamped_ message;
    const std::int64_t period = node::secondsToNs(1.0 / rate);
    std::int64_t next = node::monotonicNs();
    auto sleepUntilNext = [&] {
      const timespec at = node::toTimespec(next);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {
      }
      next += period;
      // Woken more than a period late (a host stall): the ticks missed are skipped, not written in a burst. A
      // device samples now; it does not replay the poses it could not send, which a pose-triggered node would
      // each follow (measured: 182-234 Hz of commands on a loaded host).
      const std::int64_t now = node::monotonicNs();
      if (now > next) next += ((now - next) / period + 1) * period;
    };

    // Hold the first pose until the node answers (its start-up may search a collision-free IK of it).
    if (!no_wait_command) {
      const std::int64_t give_up = node::monotonicNs() + node::secondsToNs(wait_command);
      while (commands.count.load() == 0 && !stop.load()) {
        if (node::monotonicNs() > give_up) {
          std::fprintf(stderr, "cdik-operator: no joint command on %s within %g s\n", command_topic.c_str(),
                       wait_command);
          return 1;
        }
        sleepUntilNext();
        for (auto& [name, stream] : streams) {
          fillPose(message, stream.samples.front().X_ST, frame_id, node::realtimeNs());
          stream.writer->write(&message);
        }
      }
    }

    std::uint64_t bad_written = 0;
    std::uint64_t total_written = 0;
    const std::int64_t start = next;
    while (!stop.load()) {
      const double t = node::nsToSeconds(next - start);
      if (t > end_time + 1e-9) break;
      sleepUntilNext();
      if (pause_at >= 0.0 && t >= pause_at && t < pause_at + pause_for) continue;
      const Injection* injection = nullptr;
      for (const Injection& candidate : injections) {
        if (t >= candidate.start && t < candidate.start + candidate.duration) injection = &candidate;
      }
      const std::int64_t now = node::realtimeNs();
      for (auto& [name, stream] : streams) {
        while (stream.cursor + 1 < stream.samples.size() && stream.samples[stream.cursor + 1].t <= t + 1e-9) {
          ++stream.cursor;
        }
        fillPose(message, stream.samples[stream.cursor].X_ST, frame_id, now);
        if (injection != nullptr) {
          spoil(message, injection->kind, now);
          ++bad_written;
        }
        if (stream.writer->write(&message)) {
          ++stream.written;
          ++total_written;
        }
      }
    }
    std::printf("cdik-operator: %llu poses written (%llu deliberately bad) over %.2f s on %zu chain(s)\n",
                static_cast<unsigned long long>(total_written), static_cast<unsigned long long>(bad_written),
                node::nsToSeconds(next - start), streams.size());
    std::fflush(stdout);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "cdik-operator: %s\n", error.what());
    return 1;
  }
  return 0;
}
