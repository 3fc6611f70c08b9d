// detail::SedpHeartbeatRepeater: which datagrams it recognises as a new peer's first SEDP heartbeat, and that it
// sends such a datagram again, unchanged, to the unicast destinations (a UDP socket on loopback receives them).
#include <arpa/inet.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <vector>

#include "../src/sedp_heartbeat_repeater.hpp"

namespace {

using cdik::ros_dds::detail::DatagramContent;
using cdik::ros_dds::detail::scanDatagram;
using cdik::ros_dds::detail::SedpHeartbeatRepeater;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using Bytes = std::vector<std::uint8_t>;

constexpr std::uint32_t kPublicationsWriter = 0x000003c2;
constexpr std::uint32_t kUserWriter = 0x00001603;

/// An RTPS header from a Fast DDS participant (vendor 01.0f).
Bytes header() {
  Bytes bytes = {'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f};
  for (int i = 0; i < 12; ++i) bytes.push_back(static_cast<std::uint8_t>(0x10 + i));
  return bytes;
}

void submessage(Bytes& bytes, std::uint8_t id, const Bytes& body, bool little_endian = true) {
  bytes.push_back(id);
  bytes.push_back(little_endian ? 0x01 : 0x00);
  const auto length = static_cast<std::uint16_t>(body.size());
  if (little_endian) {
    bytes.push_back(static_cast<std::uint8_t>(length & 0xff));
    bytes.push_back(static_cast<std::uint8_t>(length >> 8));
  } else {
    bytes.push_back(static_cast<std::uint8_t>(length >> 8));
    bytes.push_back(static_cast<std::uint8_t>(length & 0xff));
  }
  bytes.insert(bytes.end(), body.begin(), body.end());
}

Bytes infoDst(std::uint8_t peer) {
  Bytes prefix = {0x01, 0x10};  // a Cyclone DDS participant
  for (int i = 0; i < 10; ++i) prefix.push_back(peer);
  return prefix;
}

/// HEARTBEAT body: readerId, writerId (byte arrays), firstSN 1, lastSN 11, count 1 (little-endian numbers).
Bytes heartbeat(std::uint32_t writer) {
  Bytes body = {0, 0, static_cast<std::uint8_t>((writer >> 8) & 0xff), 0xc7};  // the matching reader
  for (int shift = 24; shift >= 0; shift -= 8) body.push_back(static_cast<std::uint8_t>((writer >> shift) & 0xff));
  const Bytes numbers = {0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 11, 0, 0, 0, 1, 0, 0, 0};
  body.insert(body.end(), numbers.begin(), numbers.end());
  return body;
}

Bytes sedpHeartbeatTo(std::uint8_t peer, std::uint32_t writer = kPublicationsWriter) {
  Bytes bytes = header();
  submessage(bytes, 0x0e, infoDst(peer));
  submessage(bytes, 0x07, heartbeat(writer));
  return bytes;
}

/// An SPDP announcement: INFO_TS, then DATA of the SPDP writer (a short stand-in payload).
Bytes announcement() {
  Bytes bytes = header();
  submessage(bytes, 0x09, Bytes(8, 1));
  Bytes data = {0, 0, 16, 0, 0, 1, 0, 0xc7, 0, 1, 0, 0xc2, 0, 0, 0, 0, 1, 0, 0, 0};
  for (int i = 0; i < 40; ++i) data.push_back(static_cast<std::uint8_t>(i));
  submessage(bytes, 0x15, data);
  return bytes;
}

TEST(SedpHeartbeat, AnnouncementRecognised) {
  const Bytes bytes = announcement();
  DatagramContent content;
  ASSERT_TRUE(scanDatagram(bytes.data(), bytes.size(), content));
  EXPECT_TRUE(content.announcement);
  EXPECT_FALSE(content.sedp_heartbeat);
  const Bytes heartbeat_only = sedpHeartbeatTo(7);
  ASSERT_TRUE(scanDatagram(heartbeat_only.data(), heartbeat_only.size(), content));
  EXPECT_FALSE(content.announcement);
}

TEST(SedpHeartbeat, FoundAfterInfoDstForBothSedpWriters) {
  for (const std::uint32_t writer : {kPublicationsWriter, std::uint32_t{0x000004c2}}) {
    const Bytes bytes = sedpHeartbeatTo(7, writer);
    DatagramContent target;
    ASSERT_TRUE(scanDatagram(bytes.data(), bytes.size(), target));
    ASSERT_TRUE(target.sedp_heartbeat) << std::hex << writer;
    EXPECT_FALSE(target.announcement);
    EXPECT_EQ(target.writer_entity, writer);
    EXPECT_EQ(target.peer_prefix[0], 0x01);
    EXPECT_EQ(target.peer_prefix[11], 7);
  }
}

TEST(SedpHeartbeat, BigEndianSubmessagesToo) {
  Bytes bytes = header();
  submessage(bytes, 0x0e, infoDst(3), false);
  submessage(bytes, 0x07, heartbeat(kPublicationsWriter), false);
  DatagramContent target;
  EXPECT_TRUE(scanDatagram(bytes.data(), bytes.size(), target) && target.sedp_heartbeat);
}

TEST(SedpHeartbeat, NotForOtherWritersBroadcastsOrOtherMessages) {
  DatagramContent target;
  const Bytes user = sedpHeartbeatTo(7, kUserWriter);
  EXPECT_FALSE(scanDatagram(user.data(), user.size(), target) && target.sedp_heartbeat) << "a user topic's heartbeat";
  Bytes no_destination = header();
  submessage(no_destination, 0x07, heartbeat(kPublicationsWriter));
  EXPECT_FALSE(scanDatagram(no_destination.data(), no_destination.size(), target) && target.sedp_heartbeat)
      << "to every reader";
  Bytes unknown_destination = header();
  submessage(unknown_destination, 0x0e, Bytes(12, 0));
  submessage(unknown_destination, 0x07, heartbeat(kPublicationsWriter));
  EXPECT_FALSE(scanDatagram(unknown_destination.data(), unknown_destination.size(), target) && target.sedp_heartbeat)
      << "INFO_DST of the unknown prefix";
  Bytes not_rtps = sedpHeartbeatTo(7);
  not_rtps[0] = 'X';
  EXPECT_FALSE(scanDatagram(not_rtps.data(), not_rtps.size(), target));
}

TEST(SedpHeartbeat, TruncatedOrShortDatagramsAreSafe) {
  const Bytes bytes = sedpHeartbeatTo(7);
  DatagramContent target;
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    EXPECT_FALSE(scanDatagram(bytes.data(), size, target) && target.sedp_heartbeat)
        << size << " of " << bytes.size() << " bytes";
  }
  EXPECT_FALSE(scanDatagram(nullptr, 100, target));
  Bytes lying = sedpHeartbeatTo(7);
  lying[lying.size() - 30] = 0xff;  // the heartbeat's length: past the end of the datagram
  lying[lying.size() - 29] = 0xff;
  EXPECT_FALSE(scanDatagram(lying.data(), lying.size(), target));
}

/// A UDP socket on 127.0.0.1 (ephemeral port) to receive the repeats.
class Receiver {
 public:
  Receiver() {
    socket_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(socket_, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
    socklen_t length = sizeof(address);
    ::getsockname(socket_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
  }
  ~Receiver() { ::close(socket_); }

  Locator_t locator() const {
    Locator_t locator;
    IPLocator::setIPv4(locator, 127, 0, 0, 1);
    locator.port = port_;
    return locator;
  }

  /// Datagrams received within `window`.
  std::vector<Bytes> receive(std::chrono::milliseconds window) {
    std::vector<Bytes> received;
    const auto end = std::chrono::steady_clock::now() + window;
    while (std::chrono::steady_clock::now() < end) {
      pollfd ready{socket_, POLLIN, 0};
      if (::poll(&ready, 1, 10) <= 0) continue;
      Bytes buffer(2048);
      const ssize_t size = ::recv(socket_, buffer.data(), buffer.size(), 0);
      if (size > 0) received.emplace_back(buffer.begin(), buffer.begin() + size);
    }
    return received;
  }

 private:
  int socket_ = -1;
  std::uint16_t port_ = 0;
};

TEST(SedpHeartbeatRepeater, FirstHeartbeatPerPeerAndWriterOnly) {
  SedpHeartbeatRepeater repeater;
  const Bytes to_seven = sedpHeartbeatTo(7);
  EXPECT_TRUE(repeater.observe(to_seven.data(), to_seven.size()));
  EXPECT_FALSE(repeater.observe(to_seven.data(), to_seven.size())) << "the same peer and writer again";
  const Bytes subscriptions = sedpHeartbeatTo(7, 0x000004c2);
  EXPECT_TRUE(repeater.observe(subscriptions.data(), subscriptions.size()));
  const Bytes to_eight = sedpHeartbeatTo(8);
  EXPECT_TRUE(repeater.observe(to_eight.data(), to_eight.size()));
  const Bytes user = sedpHeartbeatTo(9, kUserWriter);
  EXPECT_FALSE(repeater.observe(user.data(), user.size()));
  const Bytes spdp = announcement();
  EXPECT_FALSE(repeater.observe(spdp.data(), spdp.size())) << "an announcement is kept, not scheduled";
}

TEST(SedpHeartbeatRepeater, SendsTheDatagramAgainAtEachDelayToUnicastDestinationsOnly) {
  Receiver receiver;
  SedpHeartbeatRepeater repeater;
  Locator_t multicast;
  IPLocator::setIPv4(multicast, 239, 255, 0, 1);
  multicast.port = receiver.locator().port;
  const Bytes datagram = sedpHeartbeatTo(7);
  const auto scheduled = std::chrono::steady_clock::now();
  repeater.schedule(datagram.data(), datagram.size(), {receiver.locator(), multicast});
  const std::vector<Bytes> received = receiver.receive(std::chrono::milliseconds(600));
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - scheduled).count();
  ASSERT_EQ(received.size(), SedpHeartbeatRepeater::kRepeatDelays.size()) << "in " << elapsed_s << " s";
  for (const Bytes& copy : received) EXPECT_EQ(copy, datagram);
  EXPECT_EQ(repeater.repeatsSent(), SedpHeartbeatRepeater::kRepeatDelays.size());
}

TEST(SedpHeartbeatRepeater, PublicationsHeartbeatGoesAfterTheLastAnnouncement) {
  Receiver receiver;
  SedpHeartbeatRepeater repeater;
  const Bytes spdp = announcement();
  repeater.observe(spdp.data(), spdp.size());
  const Bytes publications = sedpHeartbeatTo(7);
  const Bytes subscriptions = sedpHeartbeatTo(7, 0x000004c2);
  repeater.schedule(publications.data(), publications.size(), {receiver.locator()});
  repeater.schedule(subscriptions.data(), subscriptions.size(), {receiver.locator()});
  const std::vector<Bytes> received = receiver.receive(std::chrono::milliseconds(600));
  const std::size_t repeats = SedpHeartbeatRepeater::kRepeatDelays.size();
  ASSERT_EQ(received.size(), 3 * repeats) << "announcement + two heartbeats at each delay";
  for (std::size_t i = 0; i < repeats; ++i) {
    EXPECT_EQ(received[3 * i], spdp) << "delay " << i << ": the announcement first";
    EXPECT_EQ(received[3 * i + 1], publications);
    EXPECT_EQ(received[3 * i + 2], subscriptions);
  }
}

}  // namespace
