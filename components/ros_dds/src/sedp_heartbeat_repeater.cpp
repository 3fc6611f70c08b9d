#include "sedp_heartbeat_repeater.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

namespace cdik::ros_dds::detail {

namespace {

constexpr std::size_t kHeaderSize = 20;  // "RTPS", version, vendor id, GUID prefix
constexpr std::uint8_t kInfoDst = 0x0e;
constexpr std::uint8_t kHeartbeat = 0x07;
constexpr std::uint8_t kData = 0x15;
constexpr std::uint32_t kSpdpWriter = 0x000100c2;
constexpr std::uint32_t kSedpPublicationsWriter = 0x000003c2;
constexpr std::uint32_t kSedpSubscriptionsWriter = 0x000004c2;

std::uint32_t bigEndian32(const std::uint8_t* bytes) {
  return (std::uint32_t{bytes[0]} << 24) | (std::uint32_t{bytes[1]} << 16) | (std::uint32_t{bytes[2]} << 8) |
         std::uint32_t{bytes[3]};
}

}  // namespace

bool scanDatagram(const std::uint8_t* data, std::size_t size, DatagramContent& content) {
  content = DatagramContent{};
  if (data == nullptr || size < kHeaderSize || std::memcmp(data, "RTPS", 4) != 0) return false;
  std::array<std::uint8_t, 12> destination{};
  bool has_destination = false;
  std::size_t offset = kHeaderSize;
  while (offset + 4 <= size) {
    const std::uint8_t id = data[offset];
    const bool little_endian = (data[offset + 1] & 0x01) != 0;
    const std::size_t length = little_endian ? (std::size_t{data[offset + 2]} | (std::size_t{data[offset + 3]} << 8))
                                             : ((std::size_t{data[offset + 2]} << 8) | std::size_t{data[offset + 3]});
    const std::uint8_t* body = data + offset + 4;
    // A length of 0 means "to the end of the message" (RTPS 9.4.5.1.3): the last submessage.
    const std::size_t available = size - offset - 4;
    const std::size_t body_size = length == 0 ? available : length;
    if (body_size > available) return false;  // cut short: nothing to repeat
    // Entity ids are byte arrays, whatever the submessage's endianness.
    if (id == kInfoDst && body_size >= 12) {
      std::copy(body, body + 12, destination.begin());
      has_destination = std::any_of(destination.begin(), destination.end(), [](std::uint8_t b) { return b != 0; });
    } else if (id == kData && body_size >= 12 && bigEndian32(body + 8) == kSpdpWriter) {
      content.announcement = true;  // extraFlags (2), octetsToInlineQos (2), readerId (4), writerId (4)
    } else if (id == kHeartbeat && body_size >= 28 && has_destination && !content.sedp_heartbeat) {
      const std::uint32_t writer = bigEndian32(body + 4);  // readerId (4), writerId (4)
      if (writer == kSedpPublicationsWriter || writer == kSedpSubscriptionsWriter) {
        content.sedp_heartbeat = true;
        content.peer_prefix = destination;
        content.writer_entity = writer;
      }
    }
    if (length == 0) break;
    offset += 4 + body_size;
  }
  return true;
}

SedpHeartbeatRepeater::SedpHeartbeatRepeater() {
  socket_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  // Without a socket the repeater does nothing: discovery then works as Fast DDS alone does, only slower.
  worker_ = std::thread([this] { run(); });
  pthread_setname_np(worker_.native_handle(), "cdik-sedp-hb");
}

SedpHeartbeatRepeater::~SedpHeartbeatRepeater() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
  if (socket_ >= 0) ::close(socket_);
}

bool SedpHeartbeatRepeater::observe(const std::uint8_t* data, std::size_t size) {
  DatagramContent content;
  if (socket_ < 0 || !scanDatagram(data, size, content)) return false;
  if (content.announcement) {
    std::lock_guard<std::mutex> lock(mutex_);
    announcement_.assign(data, data + size);
  }
  if (!content.sedp_heartbeat) return false;
  const Clock::time_point now = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = seen_.begin(); it != seen_.end();) {
    it = now - it->second > kRememberFor ? seen_.erase(it) : std::next(it);
  }
  return seen_.emplace(PairKey{content.peer_prefix, content.writer_entity}, now).second;
}

void SedpHeartbeatRepeater::schedule(const std::uint8_t* data, std::size_t size,
                                     const std::vector<Locator>& destinations) {
  const Clock::time_point now = Clock::now();
  std::vector<std::pair<std::uint32_t, std::uint16_t>> unicast;
  for (const Locator& locator : destinations) {
    if (locator.kind != LOCATOR_KIND_UDPv4 || locator.port == 0 || locator.port > 0xffff) continue;
    const std::uint32_t address = bigEndian32(locator.address + 12);
    if ((address >> 28) == 0xe) continue;  // multicast: a heartbeat to one peer never goes there
    unicast.emplace_back(address, static_cast<std::uint16_t>(locator.port));
  }
  if (unicast.empty()) return;
  DatagramContent content;
  scanDatagram(data, size, content);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool with_announcement = content.writer_entity == kSedpPublicationsWriter && !announcement_.empty();
    for (const auto delay : kRepeatDelays) {
      // The announcement first: the peer must know the participant before the heartbeat is of use to it.
      if (with_announcement) pending_.push_back(Pending{now + delay, announcement_, unicast});
      pending_.push_back(Pending{now + delay, std::vector<std::uint8_t>(data, data + size), unicast});
    }
  }
  wake_.notify_all();
}

std::uint64_t SedpHeartbeatRepeater::repeatsSent() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return repeats_sent_;
}

void SedpHeartbeatRepeater::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    if (pending_.empty()) {
      wake_.wait(lock);
      continue;
    }
    const auto earliest = std::min_element(pending_.begin(), pending_.end(),
                                           [](const Pending& a, const Pending& b) { return a.due < b.due; });
    if (Clock::now() < earliest->due) {
      wake_.wait_until(lock, earliest->due);
      continue;
    }
    Pending due = std::move(*earliest);
    pending_.erase(earliest);
    lock.unlock();
    std::uint64_t sent = 0;
    for (const auto& [address, port] : due.destinations) {
      sockaddr_in to{};
      to.sin_family = AF_INET;
      to.sin_addr.s_addr = htonl(address);
      to.sin_port = htons(port);
      if (::sendto(socket_, due.datagram.data(), due.datagram.size(), MSG_DONTWAIT,
                   reinterpret_cast<const sockaddr*>(&to), sizeof(to)) >= 0) {
        ++sent;
      }
    }
    lock.lock();
    repeats_sent_ += sent;
  }
}

}  // namespace cdik::ros_dds::detail
