// The streaming decoder equals octomap's readers leaf for leaf, and rejects what they would misread.
#include <gtest/gtest.h>

#include <random>

#include "cdik/obstacles/octomap_decoder.hpp"
#include "support/decoder_reference.hpp"
#include "support/octomap_fixtures.hpp"

namespace cdik::obstacles {
namespace {

using testing::binaryMessage;
using testing::decoderLeaves;
using testing::fullMessage;
using testing::octomapLeaves;

const std::uint8_t* bytesOf(const OctomapMessage& message) {
  return reinterpret_cast<const std::uint8_t*>(message.data.data());
}

/// Decodes `message` both ways and expects the same leaves, every byte read.
void expectEqualToOctomap(const OctomapMessage& message, OctreeType type) {
  WalkOutcome outcome;
  const auto mine = decoderLeaves(bytesOf(message), message.data.size(), message.binary, type, outcome);
  ASSERT_EQ(outcome.error, DecodeError::kNone) << toString(outcome.error) << " at " << outcome.error_offset;
  std::size_t consumed = 0;
  bool failed = false;
  const auto theirs =
      octomapLeaves(bytesOf(message), message.data.size(), message.binary, type, message.resolution, consumed, failed);
  EXPECT_FALSE(failed);
  EXPECT_EQ(consumed, message.data.size());
  ASSERT_EQ(mine.size(), theirs.size());
  EXPECT_TRUE(mine == theirs);
  EXPECT_EQ(outcome.leaves, mine.size());
}

/// Random hits and misses along rays, as a sensor would make: free, occupied and mixed leaves, some pruned.
octomap::OcTree clutterTree(double resolution, unsigned seed, int rays) {
  octomap::OcTree tree(resolution);
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> coordinate(-1.5f, 1.5f);
  for (int i = 0; i < rays; ++i) {
    const octomap::point3d origin(0.0f, 0.0f, 0.5f);
    const octomap::point3d end(coordinate(random), coordinate(random), coordinate(random));
    tree.insertRay(origin, end);
  }
  return tree;
}

TEST(OctomapDecoder, SingleVoxelBinaryAndFull) {
  octomap::OcTree tree(0.05);
  tree.updateNode(octomap::point3d(0.12f, -0.3f, 0.7f), true);
  expectEqualToOctomap(binaryMessage(tree), OctreeType::kOcTree);
  expectEqualToOctomap(fullMessage(tree), OctreeType::kOcTree);
}

TEST(OctomapDecoder, VoxelsAtTheKeySpaceCorners) {
  octomap::OcTree tree(0.1);
  tree.updateNode(octomap::OcTreeKey(0, 0, 0), true);
  tree.updateNode(octomap::OcTreeKey(65535, 65535, 65535), true);
  tree.updateNode(octomap::OcTreeKey(0, 65535, 32768), false);
  expectEqualToOctomap(binaryMessage(tree), OctreeType::kOcTree);
  expectEqualToOctomap(fullMessage(tree), OctreeType::kOcTree);
  WalkOutcome outcome;
  const auto leaves =
      decoderLeaves(bytesOf(binaryMessage(tree)), binaryMessage(tree).data.size(), true, OctreeType::kOcTree, outcome);
  ASSERT_EQ(leaves.size(), 3u);
  EXPECT_EQ(leaves.front().key_min, (std::array<std::uint32_t, 3>{0, 0, 0}));
}

TEST(OctomapDecoder, PrunedWallAndSolidBlock) {
  octomap::OcTree tree(0.02);
  testing::fillBox(tree, {-0.5, 0.2, -0.3}, {0.5, 0.24, 0.6});      // a wall two voxels thick
  testing::fillBox(tree, {0.0, -0.64, -0.32}, {0.32, -0.32, 0.0});  // a block that prunes into large cubes
  int pruned = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) pruned += it.getDepth() < 16 ? 1 : 0;
  EXPECT_GT(pruned, 0) << "the block should hold pruned leaves";
  expectEqualToOctomap(binaryMessage(tree), OctreeType::kOcTree);
  expectEqualToOctomap(fullMessage(tree), OctreeType::kOcTree);
}

TEST(OctomapDecoder, RandomClutterWithFreeSpace) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const octomap::OcTree tree = clutterTree(seed % 2 ? 0.05 : 0.1, seed, 300);
    expectEqualToOctomap(binaryMessage(tree), OctreeType::kOcTree);
    expectEqualToOctomap(fullMessage(tree), OctreeType::kOcTree);
  }
}

TEST(OctomapDecoder, ColorOcTreeFull) {
  octomap::ColorOcTree tree(0.05);
  std::mt19937 random(7);
  std::uniform_real_distribution<float> coordinate(-1.0f, 1.0f);
  for (int i = 0; i < 500; ++i) {
    const octomap::point3d p(coordinate(random), coordinate(random), coordinate(random));
    tree.updateNode(p, i % 3 != 0);
    tree.setNodeColor(tree.coordToKey(p), static_cast<std::uint8_t>(i), 20, 200);
  }
  expectEqualToOctomap(fullMessage(tree), OctreeType::kColorOcTree);
}

TEST(OctomapDecoder, Geb079BinaryAndFull) {
  const auto path = testing::geb079Path();
  if (!path) GTEST_SKIP() << "../shared/data/octomap/geb079.bt not found (set CDIK_SHARED_DIR)";
  octomap::OcTree tree(path->string());
  const OctomapMessage binary = binaryMessage(tree);
  EXPECT_EQ(binary.data.size(), 208844u);
  expectEqualToOctomap(binary, OctreeType::kOcTree);
  expectEqualToOctomap(fullMessage(tree), OctreeType::kOcTree);
  WalkOutcome outcome;
  const auto leaves = decoderLeaves(bytesOf(binary), binary.data.size(), true, OctreeType::kOcTree, outcome);
  const float occupied = defaultBinaryLeafLogOdds().occupied;
  const auto occupied_count = std::count_if(leaves.begin(), leaves.end(), [&](const testing::Leaf& l) {
    return l.log_odds_bits == testing::floatBits(occupied);
  });
  EXPECT_EQ(occupied_count, 143729);
  EXPECT_EQ(outcome.inner_nodes + outcome.leaves, 532566u);
}

TEST(OctomapDecoder, EmptyPayloadIsAnEmptyTree) {
  octomap::OcTree tree(0.1);
  const OctomapMessage message = binaryMessage(tree);
  ASSERT_TRUE(message.data.empty());  // octomap writes nothing for an empty tree
  WalkOutcome outcome;
  EXPECT_TRUE(decoderLeaves(nullptr, 0, true, OctreeType::kOcTree, outcome).empty());
  EXPECT_EQ(outcome.error, DecodeError::kNone);
  EXPECT_TRUE(outcome.empty);
}

TEST(OctomapDecoder, EveryTruncationIsRejected) {
  const octomap::OcTree tree = clutterTree(0.1, 3, 60);
  for (const bool binary : {true, false}) {
    const OctomapMessage message = binary ? binaryMessage(tree) : fullMessage(tree);
    for (std::size_t length = 1; length < message.data.size(); ++length) {
      WalkOutcome outcome;
      decoderLeaves(bytesOf(message), length, binary, OctreeType::kOcTree, outcome);
      ASSERT_EQ(outcome.error, DecodeError::kTruncated) << "binary " << binary << ", " << length << " bytes";
      ASSERT_EQ(outcome.error_offset, length);
    }
  }
}

TEST(OctomapDecoder, TrailingBytesAreRejected) {
  const octomap::OcTree tree = clutterTree(0.1, 5, 40);
  for (const bool binary : {true, false}) {
    OctomapMessage message = binary ? binaryMessage(tree) : fullMessage(tree);
    const std::size_t end = message.data.size();
    message.data.push_back(0);
    WalkOutcome outcome;
    decoderLeaves(bytesOf(message), message.data.size(), binary, OctreeType::kOcTree, outcome);
    EXPECT_EQ(outcome.error, DecodeError::kTrailingBytes);
    EXPECT_EQ(outcome.error_offset, end);
    // octomap itself silently ignores the tail: that is why the decoder checks.
    std::size_t consumed = 0;
    bool failed = false;
    octomapLeaves(bytesOf(message), message.data.size(), binary, OctreeType::kOcTree, 0.1, consumed, failed);
    EXPECT_FALSE(failed);
    EXPECT_EQ(consumed, end);
  }
}

TEST(OctomapDecoder, TreesDeeperThanSixteenLevelsAreRejected) {
  // Binary: child 0 is an inner node ("11" in its two bits) at every level; 16 levels of children is legal.
  for (const int levels : {16, 17, 40}) {
    std::vector<std::uint8_t> binary;
    for (int level = 0; level < levels; ++level) {
      binary.push_back(level + 1 < levels ? 0x03 : 0x02);  // inner child 0; the last level: occupied leaf
      binary.push_back(0x00);
    }
    WalkOutcome outcome;
    decoderLeaves(binary.data(), binary.size(), true, OctreeType::kOcTree, outcome);
    if (levels <= 16) {
      EXPECT_EQ(outcome.error, DecodeError::kNone) << levels;
    } else {
      EXPECT_EQ(outcome.error, DecodeError::kTooDeep) << levels;
    }
  }
  // Full: a chain of nodes with only child 0 below the finest depth.
  for (const int nodes : {17, 18}) {
    std::vector<std::uint8_t> full;
    for (int n = 0; n < nodes; ++n) {
      const float value = 1.0f;
      const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
      full.insert(full.end(), bytes, bytes + 4);
      full.push_back(n + 1 < nodes ? 0x01 : 0x00);
    }
    WalkOutcome outcome;
    decoderLeaves(full.data(), full.size(), false, OctreeType::kOcTree, outcome);
    EXPECT_EQ(outcome.error, nodes <= 17 ? DecodeError::kNone : DecodeError::kTooDeep) << nodes;
  }
}

TEST(OctomapDecoder, BinaryRootWithoutChildrenIsRejected) {
  const std::uint8_t root[2] = {0, 0};
  WalkOutcome outcome;
  decoderLeaves(root, 2, true, OctreeType::kOcTree, outcome);
  EXPECT_EQ(outcome.error, DecodeError::kRootWithoutChildren);
}

TEST(OctomapDecoder, InnerNodeWithoutChildrenIsAFreeLeafAsInOctomap) {
  // Root: child 3 is an inner node, whose two bytes say "no children"; child 5 occupied.
  const std::uint8_t payload[4] = {0xC0, 0x08, 0x00, 0x00};
  WalkOutcome outcome;
  const auto mine = decoderLeaves(payload, 4, true, OctreeType::kOcTree, outcome);
  ASSERT_EQ(outcome.error, DecodeError::kNone);
  std::size_t consumed = 0;
  bool failed = false;
  EXPECT_TRUE(mine == octomapLeaves(payload, 4, true, OctreeType::kOcTree, 0.1, consumed, failed));
  ASSERT_EQ(mine.size(), 2u);
}

TEST(OctomapDecoder, RandomBytesNeverCrash) {
  std::mt19937 random(11);
  std::uniform_int_distribution<int> byte(0, 255);
  int accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<std::uint8_t> data(static_cast<std::size_t>(1 + trial % 257));
    for (auto& b : data) b = static_cast<std::uint8_t>(byte(random));
    for (const bool binary : {true, false}) {
      WalkOutcome outcome;
      const auto leaves = decoderLeaves(data.data(), data.size(), binary, OctreeType::kOcTree, outcome);
      if (outcome.error != DecodeError::kNone) continue;
      ++accepted;
      std::size_t consumed = 0;
      bool failed = false;
      ASSERT_TRUE(leaves ==
                  octomapLeaves(data.data(), data.size(), binary, OctreeType::kOcTree, 0.1, consumed, failed));
    }
  }
  RecordProperty("accepted_random_payloads", accepted);
}

TEST(OctomapFields, AcceptedAndRejectedIds) {
  OctreeType type = OctreeType::kColorOcTree;
  EXPECT_EQ(checkOctomapFields(true, "OcTree", 0.05, 10, 100, type), "");
  EXPECT_EQ(type, OctreeType::kOcTree);
  EXPECT_EQ(checkOctomapFields(false, "ColorOcTree", 0.05, 10, 100, type), "");
  EXPECT_EQ(type, OctreeType::kColorOcTree);
  EXPECT_EQ(checkOctomapFields(false, "OcTree", 0.05, 10, 100, type), "");
  EXPECT_NE(checkOctomapFields(true, "ColorOcTree", 0.05, 10, 100, type).find("only 'OcTree'"), std::string::npos);
  EXPECT_NE(checkOctomapFields(false, "OcTreeStamped", 0.05, 10, 100, type).find("OcTreeStamped"), std::string::npos);
  EXPECT_NE(checkOctomapFields(true, "", 0.05, 10, 100, type), "");
}

TEST(OctomapFields, ResolutionAndSize) {
  OctreeType type;
  for (const double bad :
       {0.0, -0.05, std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    EXPECT_NE(checkOctomapFields(true, "OcTree", bad, 10, 100, type).find("resolution"), std::string::npos) << bad;
  }
  EXPECT_NE(checkOctomapFields(true, "OcTree", 0.05, 101, 100, type).find("over the limit"), std::string::npos);
  EXPECT_EQ(checkOctomapFields(true, "OcTree", 0.05, 100, 100, type), "");
}

}  // namespace
}  // namespace cdik::obstacles
