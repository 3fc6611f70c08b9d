// The loop's cycle allocates nothing: malloc and friends are interposed for this test executable and count
// the calls made by the thread under test while it runs cycles along the circumnavigation (constraints active).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdio>

#include <chrono>
#include <thread>

#include "cdik/node/octomap_pipeline.hpp"
#include "loop_test_support.hpp"
#include "map_sample_support.hpp"
#include "support/octomap_fixtures.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {

__attribute__((tls_model("initial-exec"))) thread_local bool g_counting = false;
std::atomic<long> g_allocations{0};

}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
}

namespace cdik::node {
namespace {

using testing::LoopFixture;
using testing::ur10eBox;

class CountAllocations {
 public:
  CountAllocations() : start_(g_allocations.load()) { g_counting = true; }
  ~CountAllocations() { g_counting = false; }
  long count() const { return g_allocations.load() - start_; }

 private:
  long start_;
};

TEST(ControlLoopAllocation, TheCounterSeesAllocations) {
  CountAllocations counter;
  auto* leak_check = new std::vector<int>(100);
  delete leak_check;
  EXPECT_GE(counter.count(), 2);
}

TEST(ControlLoopAllocation, CyclesAllocateNothing) {
  LoopFixture f;
  const auto& path = ur10eBox().path;
  std::int64_t now = 1'000'000'000'000LL;
  // Warm-up cycles outside the count (first-use paths).
  for (int k = 0; k < 20; ++k, now += 8'000'000) {
    f.poseArrives(path[static_cast<std::size_t>(k)].X_ST, now);
    f.loop.runCycle(now, CycleTrigger::kTimer, now);
  }
  long step_only = 0;
  {
    // What the motion core allocates on its own (for the diagnosis if the next count is not 0).
    core::Workspace workspace(ur10eBox().model);
    core::StepInput input;
    core::StepOutput output;
    input.q = ur10eBox().q_start;
    input.qd = core::SceneVector::Zero(ur10eBox().model.total_dof);
    CountAllocations counter;
    for (int k = 20; k < 600; ++k) {
      input.targets[0] = {path[static_cast<std::size_t>(k)].X_ST, true};
      core::step(ur10eBox().model, ur10eBox().scene.config, workspace, input, output);
      input.q = output.q_command;
      input.qd = output.qd_command;
    }
    step_only = counter.count();
  }
  long visual_contacts = 0;
  CountAllocations counter;
  for (int k = 20; k < 600; ++k, now += 8'000'000) {
    f.poseArrives(path[static_cast<std::size_t>(k)].X_ST, now);  // the producer side, same thread here
    if (k == 300) {
      // A runtime parameter change (the parameter server's thread in the node; not counted): the cycle that
      // adopts it allocates nothing either.
      g_counting = false;
      core::ControllerConfig wider = f.mailbox.accepted();
      wider.clearance = 0.02;
      EXPECT_EQ(f.mailbox.request(wider), "");
      g_counting = true;
    }
    // The visual thread's request (visual_publisher.hpp), every 4th cycle as at 30 Hz: the loop's copy of the
    // visual snapshot is counted with the cycle.
    if (k % 4 == 0) f.loop.requestVisualSnapshot();
    f.loop.runCycle(now, CycleTrigger::kTimer, now);
    if (k % 4 == 0) {
      EXPECT_TRUE(f.loop.visualSnapshots().update()) << "no visual snapshot at cycle " << k;
      visual_contacts += f.loop.visualSnapshots().front().contact_count;
    }
  }
  EXPECT_GT(visual_contacts, 0) << "the visual snapshots carried no contact";
  EXPECT_EQ(f.snapshot().config_change.change, 1u) << "the change was not adopted";
  // A missed deadline and the hold take the same path without a target.
  for (int k = 0; k < 50; ++k, now += 8'000'000) f.loop.runCycle(now, CycleTrigger::kWatchdog, now);
  f.loop.publishFinalCommand();
  const long cycles = counter.count();
  EXPECT_EQ(cycles, 0) << "580 tracking + 50 holding cycles allocated " << cycles
                       << " times; the motion core's step() alone allocated " << step_only << " times";
}

TEST(ControlLoopAllocation, CyclesWithALiveOctomapAllocateNothing) {
  // The real pipeline (ObstacleIngestor behind the seam) with a map the tool works next to, and a new map
  // every 25 cycles: the loop's acquire() swaps snapshots and queries them; decoding, building and freeing
  // happen on the ingestor's worker (the submit is the map intake thread's work and is not counted).
  struct Reporter final : RejectionReporter {
    void reportRejection(const std::string&, const std::string&) override { ++count; }
    std::atomic<int> count{0};
  } reporter;
  OctomapPipeline pipeline(ObstaclePipelineContext{&ur10eBox().scene, &ur10eBox().model, &reporter}, {});
  octomap::OcTree tree(0.02);
  obstacles::testing::fillBox(tree, Eigen::Vector3d(0.06, -0.68, -0.10), Eigen::Vector3d(0.24, -0.64, 0.02));
  const obstacles::OctomapMessage message = obstacles::testing::binaryMessage(tree, "world");
  auto submit = [&](std::int64_t at_ns) {
    pipeline.submit(testing::mapSampleOf(message, at_ns, at_ns));
    ASSERT_TRUE(pipeline.ingestor().waitUntilIdle(std::chrono::seconds(10)));
  };
  LoopFixture f({}, &pipeline);
  const auto& path = ur10eBox().path;
  std::int64_t now = 1'000'000'000'000LL;
  submit(now);
  for (int k = 0; k < 20; ++k, now += 8'000'000) {
    f.poseArrives(path[static_cast<std::size_t>(k)].X_ST, now);
    f.loop.runCycle(now, CycleTrigger::kTimer, now);
  }
  long allocations = 0;
  int contact_cycles = 0;
  {
    CountAllocations counter;
    for (int k = 20; k < 700; ++k, now += 8'000'000) {
      if (k % 25 == 0) {
        g_counting = false;  // the map intake thread's part
        submit(now);
        std::this_thread::sleep_for(std::chrono::milliseconds(3));  // the worker frees the retired snapshot
        g_counting = true;
      }
      f.poseArrives(path[static_cast<std::size_t>(k)].X_ST, now);
      f.loop.requestVisualSnapshot();  // every cycle here: the visual copy beside a live map
      f.loop.runCycle(now, CycleTrigger::kTimer, now);
      f.loop.visualSnapshots().update();
      f.loop.snapshots().update();
      const core::ChainReport& report = f.loop.snapshots().front().chains[0].report;
      if (report.closest_pair < 0 && report.closest_body_a >= 0 && report.min_distance < 0.03) {
        ++contact_cycles;
      }
    }
    allocations = counter.count();
  }
  EXPECT_GE(f.snapshot().map_version, 25u) << "the maps were not swapped in during the count";
  EXPECT_GT(contact_cycles, 50) << "the tool never worked next to the map";
  EXPECT_EQ(reporter.count.load(), 0);
  EXPECT_EQ(allocations, 0) << "680 cycles with a live map (27 swaps) allocated " << allocations << " times";
}

}  // namespace
}  // namespace cdik::node

// What Fast DDS's write() of the loop's preallocated JointState does on the heap, after warm-up, with a reader
// in another participant of this process (samples go through the transports, not intra-process delivery).
#include "cdik/node/command_relay.hpp"
#include "cdik/node/command_writer.hpp"
#include "cdik/node/dds_support.hpp"
#include "cdik/node/joint_naming.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace cdik::node {
namespace {

struct CommandPath {
  const char* participant_profile;
  const char* writer_profile;
  const char* reader_profile;
  bool relay;  // through the cdik-cmd-write thread (command.writer_thread), as the node does by default
};

std::ostream& operator<<(std::ostream& out, const CommandPath& path) {
  return out << path.participant_profile << " " << path.writer_profile << " -> " << path.reader_profile
             << (path.relay ? " (relayed)" : " (on the loop)");
}

class DdsCommandWrite : public ::testing::TestWithParam<CommandPath> {};

// The loop's side of the command: what publishCommand() costs the loop thread (the counter is per thread).
TEST_P(DdsCommandWrite, AllocatesNothingOnTheLoopAfterWarmUp) {
  namespace fdds = eprosima::fastdds::dds;
  const CommandPath path = GetParam();
  dds::loadQosFile(std::string(CDIK_SOURCE_DIR) + "/qos/cdik_qos.xml");
  // 120..129: the node tests' range (the process tests use 10..119).
  const int domain = 120 + static_cast<int>(getpid() % 10);
  fdds::DomainParticipant* writer_side = dds::createParticipant(domain, path.participant_profile, "alloc_writer");
  fdds::DomainParticipant* reader_side = dds::createParticipant(domain, path.participant_profile, "alloc_reader");
  fdds::TypeSupport type_w(new sensor_msgs::msg::dds_::JointState_PubSubType());
  fdds::TypeSupport type_r(new sensor_msgs::msg::dds_::JointState_PubSubType());
  fdds::Publisher* publisher = dds::createPublisher(writer_side);
  fdds::Subscriber* subscriber = dds::createSubscriber(reader_side);
  fdds::DataWriter* writer =
      dds::createWriter(publisher, dds::createRosTopic(writer_side, "/alloc/joint_command", type_w),
                        dds::writerQos(publisher, path.writer_profile, 0.012), path.writer_profile);
  dds::createReader(subscriber, dds::createRosTopic(reader_side, "/alloc/joint_command", type_r),
                    dds::readerQos(subscriber, path.reader_profile, 0.012), path.reader_profile);
  fdds::PublicationMatchedStatus matched;
  for (int i = 0; i < 10000; ++i) {  // wait for the match (up to 10 s)
    writer->get_publication_matched_status(matched);
    if (matched.current_count > 0) break;
    usleep(1000);
  }
  ASSERT_GT(matched.current_count, 0) << "the reader did not match";
  const auto names = sceneJointNames(ur10eBox().model, JointNamePrefix::kAuto);
  CommandWriter direct(writer, nullptr, names, ControllerInterface::kPosition);
  CommandRelay relay(direct, static_cast<Eigen::Index>(names.size()));
  if (path.relay) relay.start(defaultNodeConfig().loop);
  CommandSink& sink = path.relay ? static_cast<CommandSink&>(relay) : direct;
  const core::SceneVector q = ur10eBox().q_start;
  const core::SceneVector qd = core::SceneVector::Zero(q.size());
  // Relayed: paced, so that the relay thread writes (nearly) every command rather than only the newest.
  const int pause_us = path.relay ? 200 : 0;
  for (int i = 0; i < 200; ++i) {
    sink.publishCommand(q, qd, i);
    if (pause_us > 0) usleep(pause_us);
  }
  long allocations = 0;
  {
    CountAllocations counter;
    for (int i = 0; i < 500; ++i) {
      sink.publishCommand(q, qd, i);
      if (pause_us == 0) continue;
      g_counting = false;  // not the sleep between cycles
      usleep(pause_us);
      g_counting = true;
    }
    allocations = counter.count();
  }
  relay.stop();
  if (path.relay) {
    EXPECT_GT(relay.written(), 400u) << "the relay wrote the commands";
  }
  EXPECT_EQ(relay.failedWrites(), 0u);
  dds::deleteParticipant(writer_side);
  dds::deleteParticipant(reader_side);
  EXPECT_EQ(allocations, 0) << path << ": 500 commands allocated " << allocations << " times on the loop";
}

INSTANTIATE_TEST_SUITE_P(
    Transports, DdsCommandWrite,
    ::testing::Values(CommandPath{"cdik_participant", "cdik_command_reliable_writer", "cdik_command_reliable_reader",
                                  true},
                      CommandPath{"cdik_participant_shm", "cdik_command_reliable_writer", "cdik_command_reader", true},
                      CommandPath{"cdik_participant", "cdik_command_writer", "cdik_command_reader", false},
                      CommandPath{"cdik_participant_shm", "cdik_command_writer", "cdik_command_reader", false},
                      CommandPath{"cdik_participant_shm_udp", "cdik_command_writer", "cdik_command_reader", false}));

TEST(DdsCommandWriteDefaults, TheNodeRelaysItsReliableDefault) {
  EXPECT_EQ(defaultNodeConfig().qos.command_writer, "cdik_command_reliable_writer");
  EXPECT_TRUE(defaultNodeConfig().command.writer_thread);
}

}  // namespace
}  // namespace cdik::node
