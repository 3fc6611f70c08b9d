// cdik-latency-bench: the node's added latency against the transport's floor, in one run on one transport
// configuration.
//
//   floor: a plain Fast DDS ping-pong of geometry_msgs/PoseStamped with an echo process (round trip);
//   node:  operator-pose write -> joint-command receipt through cdik_node with loop.trigger: pose (also two
//          hops: bench -> node -> bench; the node stamps each command with its target's stamp to pair them).
//
// Both streams run for the whole measurement at 125 Hz, half a period apart (pings at phase 0, poses at
// phase 4 ms), so that both see the same host load, the same background traffic and the same bursts; each
// is measured in the gap the other leaves. Acceptance (issue 5): node p50 <= floor p50 + 150 us and node
// p99 <= floor p99 + 150 us. Also reported: the node's CPU share of one core (from /proc) and UDP datagrams
// sent per sample by the host (from /proc/net/snmp: shows whether samples also travel over UDP).
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include "app_support.hpp"
#include "cdik/node/clock.hpp"
#include "cdik/tools/circumnavigation.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace {

using namespace cdik;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

const char* const kPingTopic = "/cdik_bench/ping";
const char* const kPongTopic = "/cdik_bench/pong";
const char* const kPoseProfileWriter = "cdik_pose_writer";
const char* const kPoseProfileReader = "cdik_pose_reader";

/// The echo process: every ping back as a pong, from the listener callback (the plainest path).
class Echo final : public fdds::DataReaderListener {
 public:
  void setPong(fdds::DataWriter* pong) { pong_.store(pong); }
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      fdds::DataWriter* pong = pong_.load();
      if (info.valid_data && pong != nullptr) pong->write(&sample_);
    }
  }

 private:
  std::atomic<fdds::DataWriter*> pong_{nullptr};
  geometry_msgs::msg::dds_::PoseStamped_ sample_;
};

int runEcho(const apps::DdsOptions& dds) {
  const std::atomic<bool>& stop = apps::installStopSignals();
  Echo echo;  // listeners outlive the participant (declared first, destroyed last)
  apps::AppParticipant participant(dds, "cdik_bench_echo");
  fdds::TypeSupport type(new geometry_msgs::msg::dds_::PoseStamped_PubSubType());
  fdds::DataWriter* pong = node::dds::createWriter(
      participant.publisher, node::dds::createRosTopic(participant.participant, kPongTopic, type),
      node::dds::writerQos(participant.publisher, kPoseProfileWriter, dds.deadline()), kPoseProfileWriter);
  echo.setPong(pong);
  node::dds::createReader(participant.subscriber, node::dds::createRosTopic(participant.participant, kPingTopic, type),
                          node::dds::readerQos(participant.subscriber, kPoseProfileReader, dds.deadline()),
                          kPoseProfileReader, &echo, fdds::StatusMask::data_available());
  while (!stop.load()) {
    timespec pause{0, 20'000'000};
    nanosleep(&pause, nullptr);
  }
  return 0;
}

/// Pairs writes with receipts by a key (ping sequence or pose stamp); first receipt counts.
class LatencyRecorder {
 public:
  void sent(std::int64_t key, std::int64_t at_ns, bool measure) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_[key] = measure ? at_ns : -at_ns;
  }
  void received(std::int64_t key, std::int64_t at_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = pending_.find(key);
    if (found == pending_.end()) return;
    if (found->second > 0) latencies_us_.push_back(node::nsToMicros(at_ns - found->second));
    pending_.erase(found);
  }
  std::vector<double> latencies() {
    std::lock_guard<std::mutex> lock(mutex_);
    return latencies_us_;
  }
  std::size_t lost() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t count = 0;
    for (const auto& entry : pending_) count += entry.second > 0 ? 1 : 0;
    return count;
  }
  std::atomic<std::uint64_t> receipts{0};

 private:
  std::mutex mutex_;
  std::unordered_map<std::int64_t, std::int64_t> pending_;
  std::vector<double> latencies_us_;
};

class PongListener final : public fdds::DataReaderListener {
 public:
  explicit PongListener(LatencyRecorder& recorder) : recorder_(recorder) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t now = node::monotonicNs();
      recorder_.received(static_cast<std::int64_t>(sample_.pose().position().x()), now);
      recorder_.receipts.fetch_add(1);
    }
  }

 private:
  LatencyRecorder& recorder_;
  geometry_msgs::msg::dds_::PoseStamped_ sample_;
};

class CommandListener final : public fdds::DataReaderListener {
 public:
  explicit CommandListener(LatencyRecorder& recorder) : recorder_(recorder) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t now = node::monotonicNs();
      recorder_.received(node::rosTimeToNs(sample_.header().stamp().sec(), sample_.header().stamp().nanosec()), now);
      recorder_.receipts.fetch_add(1);
    }
  }

 private:
  LatencyRecorder& recorder_;
  sensor_msgs::msg::dds_::JointState_ sample_;
};

pid_t spawn(const std::vector<std::string>& arguments) {
  std::vector<char*> argv;
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // The child goes when the benchmark goes, however it ends.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    execv(argv[0], argv.data());
    std::fprintf(stderr, "cdik-latency-bench: cannot start %s\n", argv[0]);
    _exit(127);
  }
  if (pid < 0) throw std::runtime_error("fork failed");
  return pid;
}

int stopChild(pid_t pid) {
  if (pid <= 0) return 0;
  kill(pid, SIGTERM);
  int status = 0;
  for (int i = 0; i < 500; ++i) {  // up to 5 s
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    timespec pause{0, 10'000'000};
    nanosleep(&pause, nullptr);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

/// Stops (SIGTERM, then SIGKILL after 5 s) the child it holds when it goes out of scope.
struct ChildGuard {
  pid_t pid = 0;
  ~ChildGuard() { stopChild(pid); }
  int stop() {
    const int code = stopChild(pid);
    pid = 0;
    return code;
  }
};

double processCpuSeconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const std::size_t close = line.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(line.substr(close + 2));
  std::string value;
  double utime = 0.0;
  double stime = 0.0;
  for (int field = 3; fields >> value; ++field) {
    if (field == 14) utime = std::stod(value);
    if (field == 15) {
      stime = std::stod(value);
      break;
    }
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

long long udpOutDatagrams() {
  std::ifstream snmp("/proc/net/snmp");
  std::string header;
  std::string values;
  while (std::getline(snmp, header) && std::getline(snmp, values)) {
    if (header.rfind("Udp:", 0) != 0) continue;
    std::istringstream names(header);
    std::istringstream numbers(values);
    std::string name;
    std::string number;
    while (names >> name && numbers >> number) {
      if (name == "OutDatagrams") return std::stoll(number);
    }
  }
  return -1;
}

struct Figures {
  double p50 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};

Figures figuresOf(std::vector<double> values) {
  Figures figures;
  figures.count = values.size();
  figures.p50 = apps::percentile(values, 0.5);
  figures.p99 = apps::percentile(values, 0.99);
  figures.max = values.empty() ? 0.0 : values.back();
  return figures;
}

void fillPose(geometry_msgs::msg::dds_::PoseStamped_& message, const Eigen::Isometry3d& X_ST, std::int64_t stamp_ns) {
  message.header().frame_id("world");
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

/// The operator's path. "free": a 5 cm circle at 0.2 Hz around a tool pose 35 cm above and 25 cm in front of
/// the circumnavigation's start, clear of the box and the pedestal (the constraints stay inactive, so the
/// figure is the node's overhead rather than the constrained solve). "circumnavigation": the paper's path.
std::vector<tools::PoseSample> makePath(const std::string& kind, double rate) {
  tools::CircumnavigationOptions options;
  options.sample_rate = rate;
  std::vector<tools::PoseSample> path = tools::makeCircumnavigation(options);
  if (kind == "circumnavigation") return path;
  const Eigen::Isometry3d X_S_start = path.front().X_ST;
  std::vector<tools::PoseSample> free_path;
  const int samples = static_cast<int>(rate * 20.0);
  for (int k = 0; k < samples; ++k) {
    const double t = k / rate;
    const double phase = 2.0 * M_PI * 0.2 * t;
    tools::PoseSample sample;
    sample.t = t;
    sample.chain = "arm";
    sample.X_ST = X_S_start;
    sample.X_ST.translation() += Eigen::Vector3d(0.05 * std::sin(phase), 0.25 + 0.05 * (1.0 - std::cos(phase)), 0.35);
    free_path.push_back(sample);
  }
  return free_path;
}

/// The cdik_node beside this executable (the build folder's or an install's, any prefix), else the one it was built
/// with.
std::string defaultNodeExecutable() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path beside = self.parent_path() / "cdik_node";
    if (access(beside.c_str(), X_OK) == 0) return beside.string();
  }
  return CDIK_NODE_EXE;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdik-latency-bench: node latency (trigger: pose) against a plain Fast DDS ping-pong floor"};
  apps::DdsOptions dds;
  dds.domain_id = 90;
  apps::addDdsOptions(app, dds);
  std::string role = "bench";
  std::string node_exe = defaultNodeExecutable();
  double seconds = 20.0;
  double rate = 125.0;
  std::string json_path;
  bool check = false;
  std::string node_timing_csv;
  std::string path_kind = "free";
  bool node_realtime = false;
  double node_busy_wait = 0.0;
  int node_loop_cpu = -1;
  app.add_option("--role", role, "internal: 'echo' runs the ping-pong echo")->check(CLI::IsMember({"bench", "echo"}));
  app.add_option("--node-exe", node_exe, "the cdik_node executable");
  app.add_option("--seconds", seconds, "measured seconds (both streams)")->check(CLI::Range(1.0, 3600.0));
  app.add_option("--rate", rate, "samples per second of each stream")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--summary-json", json_path, "machine-readable figures");
  app.add_option("--path", path_kind,
                 "operator path: free (a 5 cm circle in free space: few or no active constraints) or "
                 "circumnavigation (the paper's box path: the tool on the box surface, constraints active)")
      ->check(CLI::IsMember({"free", "circumnavigation"}));
  app.add_flag("--node-realtime", node_realtime,
               "run the node's loop SCHED_FIFO 80 and its DDS threads SCHED_FIFO 70, with mlockall");
  app.add_option("--node-busy-wait", node_busy_wait,
                 "the node's loop.busy_wait, s: busy-poll this long around each pose's due time instead of sleeping")
      ->check(CLI::Range(0.0, 0.002));
  app.add_option("--node-loop-cpu", node_loop_cpu, "the node's loop.cpu (pin the loop thread; -1: no pinning)")
      ->check(CLI::Range(-1, 1023));
  app.add_option("--node-timing-csv", node_timing_csv, "the node's per-cycle timing log (logging.timing_csv)");
  std::string node_yaml;
  app.add_option("--node-yaml", node_yaml, "more node config YAML (top-level sections, e.g. 'status: {rate: 5}')");
  std::string node_enclave = "/cdik";
  app.add_option("--node-enclave", node_enclave,
                 "with --keystore (DDS Security on): the node's enclave; the bench and its echo use --enclave, whose "
                 "permissions must allow the ping-pong topics and target poses (cdik-keystore.sh's bench role)")
      ->capture_default_str();
  app.add_flag("--check", check, "exit 1 when the acceptance bound (floor + 150 us at p50 and p99) is not met");
  CLI11_PARSE(app, argc, argv);

  try {
    if (role == "echo") return runEcho(dds);
    const std::atomic<bool>& stop = apps::installStopSignals();
    const std::string qos_file = node::dds::resolveQosFile(dds.qos_file);

    // The node, pose-triggered, stamping each command with its target's stamp.
    char config_path[] = "/tmp/cdik-latency-bench-XXXXXX.yaml";
    const int config_fd = mkstemps(config_path, 5);
    if (config_fd < 0) throw std::runtime_error("cannot create a temporary config file");
    {
      std::ostringstream yaml;
      yaml << "scene: ur10e_box\n"
           << "dds: {domain_id: " << dds.domain_id << ", participant_profile: " << dds.participant_profile
           << ", qos_file: " << qos_file << "}\n"
           << "loop: {trigger: pose"
           << (node_realtime ? ", sched_fifo: true, sched_priority: 80, dds_priority: 70, mlockall: true" : "")
           << ", busy_wait: " << node_busy_wait << ", cpu: " << node_loop_cpu << "}\n"
           << "command: {stamp: target}\n"
           << "logging: {level: warn, timing_csv: '" << node_timing_csv << "'}\n"
           << node_yaml << "\n";
      if (!dds.security.keystore.empty()) {
        yaml << "security: {enabled: true, keystore: '" << dds.security.keystore << "', enclave: " << node_enclave
             << ", strategy: " << (dds.security.enforce ? "enforce" : "permissive") << "}\n";
      }
      const std::string text = yaml.str();
      if (write(config_fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
        throw std::runtime_error("cannot write the temporary config file");
      }
      close(config_fd);
    }
    char self[4096] = {};
    const ssize_t self_length = readlink("/proc/self/exe", self, sizeof(self) - 1);
    if (self_length <= 0) throw std::runtime_error("cannot find this executable");
    ChildGuard echo_child;
    ChildGuard node_child;
    std::vector<std::string> echo_arguments{self,
                                            "--role",
                                            "echo",
                                            "--domain",
                                            std::to_string(dds.domain_id),
                                            "--participant-profile",
                                            dds.participant_profile,
                                            "--qos-file",
                                            qos_file};
    if (!dds.security.keystore.empty()) {
      // The floor pays what the node's path pays: the same authentication, access control and encryption.
      echo_arguments.insert(echo_arguments.end(),
                            {"--keystore", dds.security.keystore, "--enclave", dds.security.enclave,
                             "--security-strategy", dds.security.enforce ? "Enforce" : "Permissive"});
    }
    echo_child.pid = spawn(echo_arguments);
    node_child.pid = spawn({node_exe, "--config", config_path});
    const pid_t node_pid = node_child.pid;

    int exit_code = 0;
    {
      // Listeners outlive the participant (declared first, destroyed last).
      LatencyRecorder floor;
      LatencyRecorder through_node;
      PongListener pong_listener(floor);
      CommandListener command_listener(through_node);
      apps::AppParticipant participant(dds, "cdik_latency_bench");
      fdds::TypeSupport pose_type(new geometry_msgs::msg::dds_::PoseStamped_PubSubType());
      fdds::TypeSupport joint_type(new sensor_msgs::msg::dds_::JointState_PubSubType());
      const auto writer_qos = node::dds::writerQos(participant.publisher, kPoseProfileWriter, dds.deadline());
      const auto reader_qos = node::dds::readerQos(participant.subscriber, kPoseProfileReader, dds.deadline());
      fdds::DataWriter* ping = node::dds::createWriter(
          participant.publisher, node::dds::createRosTopic(participant.participant, kPingTopic, pose_type), writer_qos,
          kPoseProfileWriter);
      fdds::DataWriter* target = node::dds::createWriter(
          participant.publisher, node::dds::createRosTopic(participant.participant, "/arm/target_pose", pose_type),
          writer_qos, kPoseProfileWriter);
      node::dds::createReader(participant.subscriber,
                              node::dds::createRosTopic(participant.participant, kPongTopic, pose_type), reader_qos,
                              kPoseProfileReader, &pong_listener, fdds::StatusMask::data_available());
      node::dds::createReader(participant.subscriber,
                              node::dds::createRosTopic(participant.participant, "/cdik/joint_command", joint_type),
                              node::dds::readerQos(participant.subscriber, "cdik_command_reader", dds.deadline()),
                              "cdik_command_reader", &command_listener, fdds::StatusMask::data_available());

      auto matched = [](fdds::DataWriter* writer) {
        fdds::PublicationMatchedStatus status;
        writer->get_publication_matched_status(status);
        return status.current_count > 0;
      };
      if (!apps::waitUntil([&] { return matched(ping) && matched(target); }, 30.0)) {
        throw std::runtime_error("the echo or the node did not match within 30 s");
      }

      const std::vector<tools::PoseSample> path = makePath(path_kind, rate);
      geometry_msgs::msg::dds_::PoseStamped_ message;
      const std::int64_t period = node::secondsToNs(1.0 / rate);
      std::int64_t tick = node::monotonicNs();
      auto sleepUntil = [](std::int64_t at_ns) {
        const timespec at = node::toTimespec(at_ns);
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {
        }
      };
      std::size_t pose_index = 0;
      std::int64_t ping_sequence = 0;
      auto oneTick = [&](bool measure) {
        sleepUntil(tick);
        ++ping_sequence;
        fillPose(message, path.front().X_ST, node::realtimeNs());
        message.pose().position().x(static_cast<double>(ping_sequence));
        floor.sent(ping_sequence, node::monotonicNs(), measure);
        ping->write(&message);
        sleepUntil(tick + period / 2);
        const std::int64_t stamp = node::realtimeNs();
        fillPose(message, path[std::min(pose_index, path.size() - 1)].X_ST, stamp);
        through_node.sent(stamp, node::monotonicNs(), measure);
        target->write(&message);
        if (through_node.receipts.load() > 0) pose_index = (pose_index + 1) % path.size();
        tick += period;
      };

      // Warm-up: until the node answers (its start-up IK of the first pose), then 2 s more.
      const std::int64_t give_up = node::monotonicNs() + node::secondsToNs(60.0);
      while (through_node.receipts.load() == 0 && !stop.load()) {
        if (node::monotonicNs() > give_up) throw std::runtime_error("the node sent no command within 60 s");
        oneTick(false);
      }
      for (int i = 0; i < static_cast<int>(2.0 * rate) && !stop.load(); ++i) oneTick(false);

      const double cpu_start = processCpuSeconds(node_pid);
      const long long udp_start = udpOutDatagrams();
      const std::int64_t measure_start = node::monotonicNs();
      const auto ticks = static_cast<long>(seconds * rate);
      for (long i = 0; i < ticks && !stop.load(); ++i) oneTick(true);
      sleepUntil(tick + period);  // the last receipts
      const double wall = node::nsToSeconds(node::monotonicNs() - measure_start);
      const double node_cpu = (processCpuSeconds(node_pid) - cpu_start) / wall * 100.0;
      const long long udp_sent = udpOutDatagrams() - udp_start;

      const Figures floor_figures = figuresOf(floor.latencies());
      const Figures node_figures = figuresOf(through_node.latencies());
      const bool p50_ok = node_figures.p50 <= floor_figures.p50 + 150.0;
      const bool p99_ok = node_figures.p99 <= floor_figures.p99 + 150.0;
      std::printf(
          "cdik-latency-bench: %ld samples per stream at %.0f Hz, path %s, participant profile %s (%s)%s, node "
          "loop.busy_wait %.0f us, loop.cpu %d, %s\n",
          ticks, rate, path_kind.c_str(), dds.participant_profile.c_str(), qos_file.c_str(),
          node_realtime ? ", node loop SCHED_FIFO" : "", node_busy_wait * 1e6, node_loop_cpu,
          dds.security.keystore.empty() ? "plaintext"
                                        : ("DDS Security (bench " + dds.security.enclave + ", node " + node_enclave +
                                           ", keystore " + dds.security.keystore + ")")
                                              .c_str());
      std::printf("  floor  ping-pong round trip      p50 %7.1f us  p99 %7.1f us  max %8.1f us  (%zu, %zu lost)\n",
                  floor_figures.p50, floor_figures.p99, floor_figures.max, floor_figures.count, floor.lost());
      std::printf("  node   pose -> joint command     p50 %7.1f us  p99 %7.1f us  max %8.1f us  (%zu, %zu lost)\n",
                  node_figures.p50, node_figures.p99, node_figures.max, node_figures.count, through_node.lost());
      std::printf("  added by the node                p50 %+7.1f us  p99 %+7.1f us  (bound +150 us: %s, %s)\n",
                  node_figures.p50 - floor_figures.p50, node_figures.p99 - floor_figures.p99,
                  p50_ok ? "p50 ok" : "p50 OVER", p99_ok ? "p99 ok" : "p99 OVER");
      std::printf("  node CPU %.1f %% of one core; host UDP datagrams sent: %lld (%.2f per sample written)\n", node_cpu,
                  udp_sent, static_cast<double>(udp_sent) / static_cast<double>(std::max<long>(1, 4 * ticks)));
      std::fflush(stdout);
      if (!json_path.empty()) {
        apps::JsonObject json;
        json.text("participant_profile", dds.participant_profile);
        json.text("path", path_kind);
        json.boolean("secured", !dds.security.keystore.empty());
        json.boolean("node_realtime", node_realtime);
        json.number("node_busy_wait_s", node_busy_wait);
        json.integer("node_loop_cpu", node_loop_cpu);
        json.integer("samples", ticks);
        json.number("floor_p50_us", floor_figures.p50);
        json.number("floor_p99_us", floor_figures.p99);
        json.number("floor_max_us", floor_figures.max);
        json.integer("floor_count", static_cast<long long>(floor_figures.count));
        json.integer("floor_lost", static_cast<long long>(floor.lost()));
        json.number("node_p50_us", node_figures.p50);
        json.number("node_p99_us", node_figures.p99);
        json.number("node_max_us", node_figures.max);
        json.integer("node_count", static_cast<long long>(node_figures.count));
        json.integer("node_lost", static_cast<long long>(through_node.lost()));
        json.number("node_cpu_percent", node_cpu);
        json.integer("udp_datagrams", udp_sent);
        json.boolean("p50_ok", p50_ok);
        json.boolean("p99_ok", p99_ok);
        json.save(json_path);
      }
      if (check && !(p50_ok && p99_ok)) exit_code = 1;
    }
    const int node_exit = node_child.stop();
    echo_child.stop();
    unlink(config_path);
    if (node_exit != 0) {
      std::fprintf(stderr, "cdik-latency-bench: the node exited with %d\n", node_exit);
      return 1;
    }
    return exit_code;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "cdik-latency-bench: %s\n", error.what());
    return 1;
  }
}
