#pragma once
// Occupied leaves of an octree (cubes of 1, 2, 4, ... voxels) merged into fewer, larger axis-aligned boxes that
// cover exactly the same voxels: fewer boxes make the loop's queries cheaper, and a wall that is one box has
// one face, so a link sliding along it sees one normal instead of a seam every voxel.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace cdik::obstacles {

/// A box of whole voxels in octomap key space: keys [key_min, key_max) per axis.
struct KeyBox {
  std::array<std::uint32_t, 3> key_min{};
  std::array<std::uint32_t, 3> key_max{};

  std::uint64_t voxelCount() const {
    return std::uint64_t{key_max[0] - key_min[0]} * (key_max[1] - key_min[1]) * (key_max[2] - key_min[2]);
  }
  bool operator==(const KeyBox& other) const { return key_min == other.key_min && key_max == other.key_max; }
};

/// Greedy merge of disjoint boxes: leaves are first cut into one-voxel-thick rows along x (so that leaves of
/// different sizes line up), rows are joined along x, the results along y, then along z, and the passes
/// repeat while they still join something. The union of voxels is unchanged and the boxes stay disjoint.
/// When cutting would make more than `max_rows` rows, the leaves are merged as they are (fewer joins).
std::vector<KeyBox> mergeKeyBoxes(const std::vector<KeyBox>& leaves, std::size_t max_rows = 4'000'000);

}  // namespace cdik::obstacles
