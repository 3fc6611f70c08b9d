#include "cdik/obstacles/voxel_boxes.hpp"

#include <algorithm>
#include <tuple>

namespace cdik::obstacles {
namespace {

/// Joins boxes that touch along `axis` and have the same extent on the other two axes. Returns the joins made.
std::size_t joinAlong(std::vector<KeyBox>& boxes, int axis) {
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  auto key = [&](const KeyBox& b) {
    return std::make_tuple(b.key_min[v], b.key_max[v], b.key_min[u], b.key_max[u], b.key_min[axis]);
  };
  std::sort(boxes.begin(), boxes.end(), [&](const KeyBox& a, const KeyBox& b) { return key(a) < key(b); });
  std::size_t kept = 0;
  std::size_t joins = 0;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    if (kept > 0) {
      KeyBox& last = boxes[kept - 1];
      const KeyBox& next = boxes[i];
      if (last.key_min[u] == next.key_min[u] && last.key_max[u] == next.key_max[u] &&
          last.key_min[v] == next.key_min[v] && last.key_max[v] == next.key_max[v] &&
          last.key_max[axis] == next.key_min[axis]) {
        last.key_max[axis] = next.key_max[axis];
        ++joins;
        continue;
      }
    }
    boxes[kept++] = boxes[i];
  }
  boxes.resize(kept);
  return joins;
}

}  // namespace

std::vector<KeyBox> mergeKeyBoxes(const std::vector<KeyBox>& leaves, std::size_t max_rows) {
  std::size_t rows = 0;
  for (const KeyBox& leaf : leaves) {
    rows += std::size_t{leaf.key_max[1] - leaf.key_min[1]} * (leaf.key_max[2] - leaf.key_min[2]);
  }
  std::vector<KeyBox> boxes;
  if (rows <= max_rows) {
    boxes.reserve(rows);
    for (const KeyBox& leaf : leaves) {
      for (std::uint32_t z = leaf.key_min[2]; z < leaf.key_max[2]; ++z) {
        for (std::uint32_t y = leaf.key_min[1]; y < leaf.key_max[1]; ++y) {
          boxes.push_back(KeyBox{{leaf.key_min[0], y, z}, {leaf.key_max[0], y + 1, z + 1}});
        }
      }
    }
  } else {
    boxes = leaves;
  }
  // x first (rows into runs), then y (runs into slabs), then z; repeated while anything joins, a few rounds at
  // most in practice.
  for (int round = 0; round < 8; ++round) {
    std::size_t joins = 0;
    for (int axis = 0; axis < 3; ++axis) joins += joinAlong(boxes, axis);
    if (joins == 0) break;
  }
  return boxes;
}

}  // namespace cdik::obstacles
