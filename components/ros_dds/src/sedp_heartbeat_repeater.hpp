#pragma once
// Repeats the first discovery (SEDP) heartbeats a participant sends to each new peer, with its announcement (SPDP),
// a few milliseconds later.
// Private to cdik_ros_dds; detail::UnicastUdpv4Transport feeds it every datagram it sends.
//
// Why (measured with tcpdump beside ROS 2 Humble's rmw_cyclonedds_cpp; README.md, "ROS 2 command line"):
// when a Cyclone DDS participant appears, Fast DDS 2.9.1 answers with its participant announcement and, 0.1 ms
// later, one heartbeat per SEDP writer. Cyclone handles the announcement on a separate thread and has not made
// the proxy writers yet, so it drops those heartbeats. Its next request (ACKNACK base 1, no bits) is not one
// Fast DDS 2.9 answers (it only restarts the 1 s heartbeat period, a constant of that version), so the peer
// learns cdik's endpoints up to a second later: `ros2 param get /cdik ...` with ROS 2's default 0.5 s spin said
// "Node not found" in 4 of 15 runs. The repeat is the same datagram (same writer, same count) sent again from a
// socket of its own; a peer that already has it ignores it (RTPS readers drop a heartbeat count they have seen).
// The announcement goes with it because a new ROS 2 Jazzy rmw_fastrtps_cpp process (Fast DDS 2.14) sometimes
// ignores the one Fast DDS 2.9 sends it on discovery (captured: it never answered and said "Node not found", 2 of
// 72 runs); a repeated announcement is only a refresh to a peer that already knows cdik.

#include <fastdds/rtps/common/Locator.h>

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace cdik::ros_dds::detail {

/// What a datagram holds for the repeater.
struct DatagramContent {
  bool announcement = false;  ///< a DATA of the SPDP writer (the participant's announcement)
  bool sedp_heartbeat = false;
  std::array<std::uint8_t, 12> peer_prefix{};  ///< the heartbeat's INFO_DST GUID prefix
  std::uint32_t writer_entity = 0;             ///< 0x000003c2 (publications) or 0x000004c2 (subscriptions)
};

/// Scans an RTPS datagram (bounds-checked, never reads past `size`): is it an SPDP announcement, does it carry a
/// HEARTBEAT of an SEDP writer after an INFO_DST naming one participant. False for a datagram that is not RTPS
/// or is cut short. Allocation-free.
bool scanDatagram(const std::uint8_t* data, std::size_t size, DatagramContent& content);

class SedpHeartbeatRepeater {
 public:
  using Clock = std::chrono::steady_clock;
  using Locator = eprosima::fastrtps::rtps::Locator_t;

  /// Delays after the original send at which the datagram goes out again.
  static constexpr std::array<std::chrono::milliseconds, 3> kRepeatDelays{
      std::chrono::milliseconds(10), std::chrono::milliseconds(50), std::chrono::milliseconds(200)};
  /// How long a (peer, writer) pair is remembered: a peer seen again within it gets no second set of repeats.
  static constexpr std::chrono::seconds kRememberFor{60};

  SedpHeartbeatRepeater();
  ~SedpHeartbeatRepeater();
  SedpHeartbeatRepeater(const SedpHeartbeatRepeater&) = delete;
  SedpHeartbeatRepeater& operator=(const SedpHeartbeatRepeater&) = delete;

  /// Looks at a datagram the participant sends. An announcement is kept (the last one is what gets repeated).
  /// True when `data` is the first SEDP heartbeat for its (peer, writer) since kRememberFor: the caller then
  /// hands it with its destinations to schedule(). Every other datagram costs a scan and no lock.
  bool observe(const std::uint8_t* data, std::size_t size);

  /// Queues the datagram for the kRepeatDelays to the UDPv4 unicast destinations among `destinations`, and with a
  /// publications heartbeat the last announcement too.
  void schedule(const std::uint8_t* data, std::size_t size, const std::vector<Locator>& destinations);

  /// Datagrams sent again so far (for tests and the log).
  std::uint64_t repeatsSent() const;

 private:
  struct Pending {
    Clock::time_point due;
    std::vector<std::uint8_t> datagram;
    std::vector<std::pair<std::uint32_t, std::uint16_t>> destinations;  ///< IPv4 address (host order), port
  };
  using PairKey = std::pair<std::array<std::uint8_t, 12>, std::uint32_t>;

  void run();

  int socket_ = -1;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<PairKey, Clock::time_point> seen_;
  std::vector<Pending> pending_;
  std::vector<std::uint8_t> announcement_;  ///< the last SPDP datagram sent (capacity reused)
  std::uint64_t repeats_sent_ = 0;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace cdik::ros_dds::detail
