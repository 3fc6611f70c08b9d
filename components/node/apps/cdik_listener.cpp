// cdik-listener: watches the node from outside, as a robot driver would. Subscribes /cdik/joint_command (with
// the command deadline: period + allowance) and /cdik/status, and reports: the command rate, inter-arrival
// gaps, deadline misses (Fast DDS's requested-deadline-missed count and its own gap count), the final
// command's velocities, and from the status: states seen, cycles, overruns, the node's deadline misses, the
// minimum distance, the tracking error and every rejection reason seen. Prints a summary; --csv writes one
// row per command, --summary-json a machine-readable summary (the tests read it), --status-jsonl one JSON
// line per status as it arrives.
//
// With --scene (the node's scene file or embedded scene), every command received is measured again after the run
// by cdik_reference, which shares no code with the controller's distance kernel: the summary's
// independent_min_distance_m (static obstacles; the OctoMap is not in the scene) and independent_min_self_distance_m
// check the node's own min_distance from outside.
//
// Measures from the first command for --duration s (0: until the node reports STOPPED or its command writer
// leaves), waiting up to --wait-first s for that first command.
#include <CLI/CLI.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <set>

#include "app_support.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/node/clock.hpp"
#include "cdik/node/joint_naming.hpp"
#include "cdik/reference/independent_distance.hpp"
#include "cdik_msgs/msg/StatusPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace {

using namespace cdik;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

const char* stateName(int state) {
  static const char* const kNames[] = {"STARTING", "TRACKING", "HOLDING", "FAULT", "STOPPED"};
  return state >= 0 && state <= 4 ? kNames[state] : "UNKNOWN";
}

struct CommandRecord {
  std::int64_t received_ns = 0;
  std::int64_t stamp_ns = 0;
  std::vector<double> position;
  std::vector<double> velocity;
};

class CommandListener final : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    sensor_msgs::msg::dds_::JointState_ sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t now = node::monotonicNs();
      std::lock_guard<std::mutex> lock(mutex);
      if (!measuring) continue;
      if (names.empty()) names = sample.name();
      CommandRecord record;
      record.received_ns = now;
      record.stamp_ns = node::rosTimeToNs(sample.header().stamp().sec(), sample.header().stamp().nanosec());
      record.position = sample.position();
      record.velocity = sample.velocity();
      records.push_back(std::move(record));
      count.store(records.size());
    }
  }
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& status) override {
    if (count.load() > 0) deadline_misses.fetch_add(status.total_count_change);
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    writers.store(status.current_count);
    if (status.current_count_change < 0) writer_left.store(true);
  }

  std::mutex mutex;
  bool measuring = true;
  std::vector<std::string> names;
  std::vector<CommandRecord> records;
  std::atomic<std::size_t> count{0};
  std::atomic<std::uint64_t> deadline_misses{0};
  std::atomic<int> writers{0};
  std::atomic<bool> writer_left{false};
};

class StatusListener final : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    cdik_msgs::msg::dds_::Status_ sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex);
      ++count;
      if (states.empty() || states.back() != stateName(sample.state())) states.push_back(stateName(sample.state()));
      if (sample.state() == 4) stopped.store(true);
      if (!sample.last_rejected_input().empty()) {
        rejections.insert(sample.last_rejected_input() + ": " + sample.last_rejection_reason());
      }
      for (const auto& chain : sample.chains()) {
        // Distances of cycles that ran (STARTING may report the start posture before any motion).
        if (sample.cycle_count() > 0 && chain.min_distance() < min_distance) {
          min_distance = chain.min_distance();
          closest_pair = chain.closest_pair();
        }
        if (sample.cycle_count() > 0) min_self_distance = std::min(min_self_distance, chain.min_self_distance());
        if (!chain.condition().empty() && chain.condition() != "tracking") {
          conditions.insert(chain.chain() + ": " + chain.condition() +
                            (chain.blocking_pair().empty() ? "" : " (" + chain.blocking_pair() + ")"));
        }
        beyond_reach_max = std::max(beyond_reach_max, chain.beyond_reach_m());
        condition_episodes_max = std::max<std::uint64_t>(condition_episodes_max, chain.condition_episodes());
        if (chain.target_valid()) {
          position_error_mm.push_back(chain.position_error_m() * 1e3);
          orientation_error_deg.push_back(chain.orientation_error_rad() * 180.0 / M_PI);
        }
      }
      if (sample.cycle_count() > 0) cycle_time_us.push_back(sample.cycle_time_us());
      noteMap(sample);
      if (status_lines != nullptr) writeLine(sample);
      last = sample;
    }
  }

  /// One JSON object per status, flushed at once (tests follow the file while the node runs).
  void writeLine(const cdik_msgs::msg::dds_::Status_& sample) {
    apps::JsonObject line;
    line.number("t_s", node::nsToSeconds(node::monotonicNs()));
    line.integer("cycle", static_cast<long long>(sample.cycle_count()));
    line.text("state", stateName(sample.state()));
    double distance = INFINITY;
    std::string pair;
    for (const auto& chain : sample.chains()) {
      if (chain.min_distance() < distance) {
        distance = chain.min_distance();
        pair = chain.closest_pair();
      }
    }
    line.number("min_distance_m", std::isfinite(distance) ? distance : -1.0);
    line.text("closest_pair", pair);
    std::string condition;
    for (const auto& chain : sample.chains()) {
      if (!condition.empty()) condition += "; ";
      condition += chain.chain() + ": " + chain.condition();
    }
    line.text("conditions", condition);
    line.integer("parameter_change", static_cast<long long>(sample.parameter_change()));
    line.integer("parameter_received_cycle", static_cast<long long>(sample.parameter_received_cycle()));
    line.integer("parameter_adopted_cycle", static_cast<long long>(sample.parameter_adopted_cycle()));
    line.number("parameter_adoption_delay_us", sample.parameter_adoption_delay_us());
    line.integer("rejected_input_count", static_cast<long long>(sample.rejected_input_count()));
    line.text("last_rejected_input", sample.last_rejected_input());
    line.text("last_rejection_reason", sample.last_rejection_reason());
    std::fprintf(status_lines, "%s\n", line.str().c_str());
    std::fflush(status_lines);
  }

  /// The obstacle map as the status shows it: versions in use, staleness, distances to map voxels.
  void noteMap(const cdik_msgs::msg::dds_::Status_& sample) {
    if (sample.cycle_count() == 0) return;
    if (sample.map_version() > map_version_max) {
      map_version_max = sample.map_version();
      if (sample.map_write_to_use_ms() >= 0.0) map_write_to_use_ms.push_back(sample.map_write_to_use_ms());
    }
    map_stale_seen = map_stale_seen || sample.map_stale();
    if (!sample.hold_reason().empty()) hold_reasons.insert(sample.hold_reason());
    for (const auto& chain : sample.chains()) {
      const std::string& pair = chain.closest_pair();
      const std::string suffix = " - octomap";
      if (pair.size() > suffix.size() && pair.compare(pair.size() - suffix.size(), suffix.size(), suffix) == 0) {
        map_min_distance = std::min(map_min_distance, chain.min_distance());
        ++map_nearest_count;
      }
    }
  }
  std::uint64_t map_version_max = 0;
  bool map_stale_seen = false;
  std::vector<double> map_write_to_use_ms;  ///< per new map version seen (the status may skip versions)
  std::set<std::string> hold_reasons;
  std::set<std::string> conditions;  ///< "<chain>: <condition>[ (<blocking pair>)]" other than tracking
  double beyond_reach_max = 0.0;
  std::uint64_t condition_episodes_max = 0;
  double map_min_distance = INFINITY;  ///< smallest distance whose closest pair is a map voxel
  std::size_t map_nearest_count = 0;   ///< statuses whose nearest obstacle was a map voxel

  std::FILE* status_lines = nullptr;  ///< --status-jsonl
  std::mutex mutex;
  std::size_t count = 0;
  std::vector<std::string> states;
  std::set<std::string> rejections;
  double min_distance = INFINITY;
  std::string closest_pair;
  double min_self_distance = INFINITY;
  std::vector<double> position_error_mm;
  std::vector<double> orientation_error_deg;
  std::vector<double> cycle_time_us;
  cdik_msgs::msg::dds_::Status_ last;
  std::atomic<bool> stopped{false};
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdik-listener: command rate, deadline misses and the node's status, seen from outside"};
  apps::DdsOptions dds;
  apps::addDdsOptions(app, dds);
  std::string command_topic = "/cdik/joint_command";
  std::string status_topic = "/cdik/status";
  std::string reader_profile = "cdik_command_reader";
  double duration = 0.0;
  double wait_first = 30.0;
  double max_run = 600.0;
  std::string csv_path;
  std::string json_path;
  app.add_option("--command-topic", command_topic, "joint command topic");
  app.add_option("--status-topic", status_topic, "status topic");
  app.add_option("--reader-profile", reader_profile, "command reader profile");
  app.add_option("--duration", duration, "s to measure from the first command (0: until the node stops)");
  app.add_option("--wait-first", wait_first, "s to wait for the first command");
  app.add_option("--max-run", max_run, "s at most, whatever happens");
  app.add_option("--csv", csv_path, "one row per command: receive time, stamp, positions, velocities");
  app.add_option("--summary-json", json_path, "machine-readable summary");
  std::string scene_path;
  app.add_option("--scene", scene_path,
                 "the node's scene (file or embedded name): measure every command by cdik_reference after the run");
  std::string status_lines_path;
  app.add_option("--status-jsonl", status_lines_path,
                 "one JSON line per status as it arrives (cycle, state, minimum distance, parameter adoption, "
                 "last rejection)");
  CLI11_PARSE(app, argc, argv);
  apps::installStopSignals();

  try {
    CommandListener commands;  // listeners outlive the participant (declared first, destroyed last)
    StatusListener status;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> status_lines(nullptr, &std::fclose);
    if (!status_lines_path.empty()) {
      status_lines.reset(std::fopen(status_lines_path.c_str(), "w"));
      if (!status_lines) throw std::runtime_error("cannot write " + status_lines_path);
      status.status_lines = status_lines.get();
    }
    apps::AppParticipant participant(dds, "cdik_listener");
    fdds::TypeSupport joint_type(new sensor_msgs::msg::dds_::JointState_PubSubType());
    fdds::TypeSupport status_type(new cdik_msgs::msg::dds_::Status_PubSubType());
    const fdds::StatusMask command_mask = fdds::StatusMask::data_available()
                                          << fdds::StatusMask::requested_deadline_missed()
                                          << fdds::StatusMask::subscription_matched();
    auto command_qos = node::dds::readerQos(participant.subscriber, reader_profile, dds.deadline());
    node::dds::createReader(participant.subscriber,
                            node::dds::createRosTopic(participant.participant, command_topic, joint_type), command_qos,
                            reader_profile, &commands, command_mask);
    node::dds::createReader(participant.subscriber,
                            node::dds::createRosTopic(participant.participant, status_topic, status_type),
                            node::dds::readerQos(participant.subscriber, "cdik_status_reader"), "cdik_status_reader",
                            &status, fdds::StatusMask::data_available());

    const std::int64_t started = node::monotonicNs();
    if (!apps::waitUntil([&] { return commands.count.load() > 0; }, wait_first)) {
      std::fprintf(stderr, "cdik-listener: no joint command on %s within %g s (domain %d)\n", command_topic.c_str(),
                   wait_first, dds.domain_id);
      return 1;
    }
    std::printf("cdik-listener: first command received\n");
    std::fflush(stdout);
    const double remaining = max_run - node::nsToSeconds(node::monotonicNs() - started);
    if (duration > 0.0) {
      std::int64_t first = 0;
      {
        std::lock_guard<std::mutex> lock(commands.mutex);
        first = commands.records.front().received_ns;
      }
      apps::waitUntil([&] { return node::monotonicNs() - first >= node::secondsToNs(duration); },
                      std::min(duration + 1.0, remaining));
    } else {
      apps::waitUntil([&] { return status.stopped.load() || commands.writer_left.load(); }, remaining);
      // The final command precedes the STOPPED status; give a straggler a moment.
      apps::waitUntil([&] { return commands.writer_left.load(); }, 0.5);
    }
    std::vector<CommandRecord> records;
    std::vector<std::string> names;
    {
      std::lock_guard<std::mutex> lock(commands.mutex);
      commands.measuring = false;
      records = commands.records;
      names = commands.names;
    }
    if (duration > 0.0) {
      const std::int64_t end = records.front().received_ns + node::secondsToNs(duration);
      while (!records.empty() && records.back().received_ns > end) records.pop_back();
    }

    // Command stream figures.
    const double deadline_ms = dds.deadline() * 1e3;
    std::vector<double> gaps_ms;
    std::size_t over_deadline = 0;
    for (std::size_t i = 1; i < records.size(); ++i) {
      const double gap = node::nsToSeconds(records[i].received_ns - records[i - 1].received_ns) * 1e3;
      gaps_ms.push_back(gap);
      if (gap > deadline_ms) ++over_deadline;
    }
    const double span_s =
        records.size() > 1 ? node::nsToSeconds(records.back().received_ns - records.front().received_ns) : 0.0;
    const double rate = span_s > 0.0 ? static_cast<double>(records.size() - 1) / span_s : 0.0;
    std::vector<double> gaps_sorted = gaps_ms;
    const double gap_p50 = apps::percentile(gaps_sorted, 0.5);
    const double gap_p99 = apps::percentile(gaps_sorted, 0.99);
    const double gap_max = gaps_sorted.empty() ? 0.0 : gaps_sorted.back();
    double final_velocity = 0.0;
    double max_velocity = 0.0;
    for (const CommandRecord& record : records) {
      for (double v : record.velocity) max_velocity = std::max(max_velocity, std::abs(v));
    }
    if (!records.empty()) {
      for (double v : records.back().velocity) final_velocity = std::max(final_velocity, std::abs(v));
    }

    if (!csv_path.empty()) {
      std::ofstream csv(csv_path);
      if (!csv) throw std::runtime_error("cannot write " + csv_path);
      csv << "t_receive_s,stamp_s";
      for (const std::string& name : names) csv << ",q_" << name;
      for (const std::string& name : names) csv << ",qd_" << name;
      csv << "\n";
      csv.precision(9);
      csv << std::fixed;  // stamps are ~1.7e9 s: 9 decimals, not 9 digits (the soak matches them to the node's log)
      for (const CommandRecord& record : records) {
        csv << node::nsToSeconds(record.received_ns - records.front().received_ns) << ","
            << node::nsToSeconds(record.stamp_ns);
        for (double q : record.position) csv << "," << q;
        for (double qd : record.velocity) csv << "," << qd;
        csv << "\n";
      }
    }

    // The commands measured again, independently of the node (see the top of this file).
    double independent_min_distance = std::numeric_limits<double>::infinity();
    double independent_min_self_distance = std::numeric_limits<double>::infinity();
    long independent_measured = 0;
    if (!scene_path.empty() && !records.empty()) {
      const cdik::core::SceneFile scene = cdik::core::loadSceneFile(scene_path);
      const cdik::core::SceneModel model = cdik::core::buildScene(scene.spec);
      // The node's joint names: URDF names, or prefixed by the chain (node_config.hpp, JointNamePrefix).
      std::vector<int> index;
      for (const auto prefix : {node::JointNamePrefix::kAuto, node::JointNamePrefix::kChain}) {
        index.clear();
        for (const std::string& joint : node::sceneJointNames(model, prefix)) {
          const auto found = std::find(names.begin(), names.end(), joint);
          if (found == names.end()) break;
          index.push_back(static_cast<int>(found - names.begin()));
        }
        if (static_cast<int>(index.size()) == model.total_dof) break;
      }
      if (static_cast<int>(index.size()) != model.total_dof) {
        throw std::runtime_error("--scene " + scene_path + ": the commands do not name the scene's joints");
      }
      cdik::reference::IndependentDistance independent(model);
      cdik::core::SceneVector q(model.total_dof);
      for (const CommandRecord& record : records) {
        if (record.position.size() != names.size()) continue;
        for (int i = 0; i < model.total_dof; ++i)
          q[i] = record.position[static_cast<std::size_t>(index[static_cast<std::size_t>(i)])];
        const cdik::reference::SceneDistance d = independent.at(q);
        for (std::size_t c = 0; c < model.chains.size(); ++c) {
          independent_min_distance = std::min(independent_min_distance, d.min_distance[c]);
          independent_min_self_distance = std::min(independent_min_self_distance, d.min_self_distance[c]);
        }
        ++independent_measured;
      }
    }

    std::lock_guard<std::mutex> lock(status.mutex);
    std::vector<double> position_errors = status.position_error_mm;
    std::vector<double> orientation_errors = status.orientation_error_deg;
    std::vector<double> cycle_times = status.cycle_time_us;
    const double error_median = apps::percentile(position_errors, 0.5);
    const double error_p95 = apps::percentile(position_errors, 0.95);
    const double error_max = position_errors.empty() ? 0.0 : position_errors.back();
    const double angle_median = apps::percentile(orientation_errors, 0.5);
    const double cycle_p50 = apps::percentile(cycle_times, 0.5);
    std::string states;
    for (const std::string& state : status.states) states += (states.empty() ? "" : " -> ") + state;
    const std::vector<std::string> rejections(status.rejections.begin(), status.rejections.end());
    std::size_t holds = 0;
    for (std::size_t i = 1; i < status.states.size(); ++i) {
      if (status.states[i] == "HOLDING" && status.states[i - 1] == "TRACKING") ++holds;
    }

    std::printf("cdik-listener summary (domain %d)\n", dds.domain_id);
    std::printf("  commands        %zu over %.2f s: %.2f Hz; gaps p50 %.2f ms, p99 %.2f ms, max %.2f ms\n",
                records.size(), span_s, rate, gap_p50, gap_p99, gap_max);
    std::printf("  deadline %.1f ms: %llu missed (Fast DDS), %zu gaps over it (measured)\n", deadline_ms,
                static_cast<unsigned long long>(commands.deadline_misses.load()), over_deadline);
    std::printf("  joints          %zu:", names.size());
    for (const std::string& name : names) std::printf(" %s", name.c_str());
    std::printf("\n  velocity        max |qd| %.4f rad/s, last command %.6f rad/s\n", max_velocity, final_velocity);
    std::printf("  node states     %s (%zu status messages)\n", states.c_str(), status.count);
    std::printf(
        "  node            %llu cycles, %llu overruns, %llu operator deadline misses, %llu command "
        "deadline misses, %llu rejected inputs, wake-up jitter p99 %.0f us (max %.0f us), cycle p50 %.0f us\n",
        static_cast<unsigned long long>(status.last.cycle_count()),
        static_cast<unsigned long long>(status.last.overrun_count()),
        static_cast<unsigned long long>(status.last.deadline_miss_count()),
        static_cast<unsigned long long>(status.last.command_deadline_miss_count()),
        static_cast<unsigned long long>(status.last.rejected_input_count()), status.last.wakeup_jitter_p99_us(),
        status.last.wakeup_jitter_max_us(), cycle_p50);
    std::printf(
        "  tracking error  position median %.2f mm, p95 %.2f mm, max %.2f mm; orientation median %.3f deg "
        "(%zu samples while tracking)\n",
        error_median, error_p95, error_max, angle_median, position_errors.size());
    std::printf("  min distance    %.2f mm to obstacles (%s), %.2f mm between links\n",
                std::isfinite(status.min_distance) ? status.min_distance * 1e3 : -1.0, status.closest_pair.c_str(),
                std::isfinite(status.min_self_distance) ? status.min_self_distance * 1e3 : -1.0);
    for (const std::string& rejection : rejections) std::printf("  rejected        %s\n", rejection.c_str());
    std::fflush(stdout);

    if (!json_path.empty()) {
      apps::JsonObject json;
      json.integer("commands", static_cast<long long>(records.size()));
      json.number("span_s", span_s);
      json.number("rate_hz", rate);
      json.number("gap_p50_ms", gap_p50);
      json.number("gap_p99_ms", gap_p99);
      json.number("gap_max_ms", gap_max);
      json.number("deadline_ms", deadline_ms);
      json.integer("dds_deadline_misses", static_cast<long long>(commands.deadline_misses.load()));
      json.integer("gaps_over_deadline", static_cast<long long>(over_deadline));
      json.texts("joint_names", names);
      json.number("max_velocity", max_velocity);
      json.number("final_velocity_max_abs", final_velocity);
      json.integer("status_count", static_cast<long long>(status.count));
      json.texts("states", status.states);
      json.integer("holds", static_cast<long long>(holds));
      json.boolean("stopped_seen", status.stopped.load());
      json.integer("cycles", static_cast<long long>(status.last.cycle_count()));
      json.integer("overruns", static_cast<long long>(status.last.overrun_count()));
      json.integer("node_pose_deadline_misses", static_cast<long long>(status.last.deadline_miss_count()));
      json.integer("node_command_deadline_misses", static_cast<long long>(status.last.command_deadline_miss_count()));
      json.integer("rejected_inputs", static_cast<long long>(status.last.rejected_input_count()));
      json.texts("rejections", rejections);
      json.number("min_distance_m", std::isfinite(status.min_distance) ? status.min_distance : -1.0);
      json.integer("independent_commands_measured", independent_measured);
      json.number("independent_min_distance_m",
                  std::isfinite(independent_min_distance) ? independent_min_distance : -1.0);
      json.number("independent_min_self_distance_m",
                  std::isfinite(independent_min_self_distance) ? independent_min_self_distance : -1.0);
      json.text("closest_pair", status.closest_pair);
      json.number("min_self_distance_m", std::isfinite(status.min_self_distance) ? status.min_self_distance : -1.0);
      json.number("tracking_error_median_mm", error_median);
      json.number("tracking_error_p95_mm", error_p95);
      json.number("tracking_error_max_mm", error_max);
      json.integer("tracking_samples", static_cast<long long>(position_errors.size()));
      json.number("wakeup_jitter_p99_us", status.last.wakeup_jitter_p99_us());
      json.number("cycle_time_p50_us", cycle_p50);
      json.integer("map_version_max", static_cast<long long>(status.map_version_max));
      json.integer("map_version_last", static_cast<long long>(status.last.map_version()));
      json.boolean("map_stale_seen", status.map_stale_seen);
      json.boolean("map_stale_last", status.last.map_stale());
      json.number("map_min_distance_m", std::isfinite(status.map_min_distance) ? status.map_min_distance : -1.0);
      json.integer("map_nearest_statuses", static_cast<long long>(status.map_nearest_count));
      std::vector<double> map_latency = status.map_write_to_use_ms;
      json.number("map_write_to_use_p50_ms", apps::percentile(map_latency, 0.5));
      json.number("map_write_to_use_max_ms", map_latency.empty() ? -1.0 : map_latency.back());
      json.texts("hold_reasons", std::vector<std::string>(status.hold_reasons.begin(), status.hold_reasons.end()));
      json.texts("tracking_conditions", std::vector<std::string>(status.conditions.begin(), status.conditions.end()));
      json.number("beyond_reach_max_m", status.beyond_reach_max);
      json.integer("condition_episodes_max", static_cast<long long>(status.condition_episodes_max));
      std::vector<std::string> last_conditions;
      for (const auto& chain : status.last.chains())
        last_conditions.push_back(chain.chain() + ": " + chain.condition());
      json.texts("last_conditions", last_conditions);
      json.save(json_path);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "cdik-listener: %s\n", error.what());
    return 1;
  }
  return 0;
}
