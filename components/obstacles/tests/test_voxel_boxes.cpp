// Merging keeps exactly the voxels of the leaves, disjoint, and makes few boxes of simple shapes.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>

#include "cdik/obstacles/voxel_boxes.hpp"

namespace cdik::obstacles {
namespace {

using Voxel = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>;

std::multiset<Voxel> voxelsOf(const std::vector<KeyBox>& boxes) {
  std::multiset<Voxel> voxels;
  for (const KeyBox& b : boxes) {
    for (auto x = b.key_min[0]; x < b.key_max[0]; ++x) {
      for (auto y = b.key_min[1]; y < b.key_max[1]; ++y) {
        for (auto z = b.key_min[2]; z < b.key_max[2]; ++z) voxels.insert({x, y, z});
      }
    }
  }
  return voxels;
}

KeyBox cube(std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint32_t size = 1) {
  return KeyBox{{x, y, z}, {x + size, y + size, z + size}};
}

TEST(VoxelBoxes, SolidBlockOfMixedLeafSizesIsOneBox) {
  // A 6 x 4 x 8 block: 2-cubes where aligned, single voxels elsewhere.
  std::vector<KeyBox> leaves;
  for (std::uint32_t x = 100; x < 106; x += 2) {
    for (std::uint32_t y = 200; y < 204; y += 2) {
      for (std::uint32_t z = 300; z < 308; z += 2) {
        if ((x + y + z) % 4 == 0) {
          leaves.push_back(cube(x, y, z, 2));
        } else {
          for (unsigned c = 0; c < 8; ++c) leaves.push_back(cube(x + (c & 1), y + ((c >> 1) & 1), z + (c >> 2)));
        }
      }
    }
  }
  const auto merged = mergeKeyBoxes(leaves);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0], (KeyBox{{100, 200, 300}, {106, 204, 308}}));
}

TEST(VoxelBoxes, RandomSetsKeepTheirVoxels) {
  std::mt19937 random(3);
  for (int trial = 0; trial < 30; ++trial) {
    std::set<Voxel> occupied;
    std::uniform_int_distribution<std::uint32_t> coordinate(0, 11);
    const int count = 20 + trial * 15;
    for (int i = 0; i < count; ++i) occupied.insert({coordinate(random), coordinate(random), coordinate(random)});
    std::vector<KeyBox> leaves;
    for (const auto& [x, y, z] : occupied) leaves.push_back(cube(x, y, z));
    const auto merged = mergeKeyBoxes(leaves);
    const auto voxels = voxelsOf(merged);
    EXPECT_EQ(voxels.size(), occupied.size()) << "boxes overlap or lose voxels";
    EXPECT_EQ(std::set<Voxel>(voxels.begin(), voxels.end()), occupied);
    EXPECT_LE(merged.size(), leaves.size());
    // Without cutting into rows (the fallback), still exact.
    const auto fallback = mergeKeyBoxes(leaves, 0);
    EXPECT_EQ(voxelsOf(fallback), voxels);
  }
}

TEST(VoxelBoxes, WallWithRaggedBackHasOneFrontFaceBox) {
  // A wall x in [0, 20), y in [0, 1), z in [0, 20) plus bumps behind it at y = 1.
  std::vector<KeyBox> leaves;
  for (std::uint32_t x = 0; x < 20; ++x) {
    for (std::uint32_t z = 0; z < 20; ++z) {
      leaves.push_back(cube(x, 0, z));
      if ((x * 7 + z * 3) % 5 == 0) leaves.push_back(cube(x, 1, z));
    }
  }
  const auto merged = mergeKeyBoxes(leaves);
  EXPECT_EQ(voxelsOf(merged).size(), leaves.size());
  // The front layer y = 0 merges across the wall along x, in rows of z runs where the back differs: far fewer
  // boxes than voxels.
  EXPECT_LT(merged.size(), leaves.size() / 4);
}

}  // namespace
}  // namespace cdik::obstacles
