#pragma once
// The decoder against octomap's own readers, leaf for leaf (tests and the fuzzer). octomap's readers are only
// ever given payloads the decoder accepted: on others they recurse without bound or read uninitialised bytes.

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "cdik/obstacles/octomap_decoder.hpp"

namespace cdik::obstacles::testing {

struct Leaf {
  std::array<std::uint32_t, 3> key_min{};
  int depth = 0;
  std::uint32_t log_odds_bits = 0;  ///< the float's bits: equal means identical, NaN included

  bool operator<(const Leaf& o) const {
    return std::tie(key_min, depth, log_odds_bits) < std::tie(o.key_min, o.depth, o.log_odds_bits);
  }
  bool operator==(const Leaf& o) const {
    return key_min == o.key_min && depth == o.depth && log_odds_bits == o.log_odds_bits;
  }
};

inline std::uint32_t floatBits(float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof(bits));
  return bits;
}

struct AllLeavesSink {
  std::vector<Leaf> leaves;
  bool wantsSubtree(const OctreeCube&) const { return true; }
  void leaf(const OctreeCube& cube, float log_odds) {
    leaves.push_back({cube.key_min, cube.depth, floatBits(log_odds)});
  }
};

/// Every leaf the decoder reports, sorted; `outcome` receives the walk's outcome.
inline std::vector<Leaf> decoderLeaves(const std::uint8_t* data, std::size_t size, bool binary, OctreeType type,
                                       WalkOutcome& outcome) {
  AllLeavesSink sink;
  outcome = walkOctomapPayload(data, size, binary ? OctomapEncoding::kBinary : OctomapEncoding::kFull, type, sink);
  std::sort(sink.leaves.begin(), sink.leaves.end());
  return sink.leaves;
}

template <class Tree>
std::vector<Leaf> treeLeaves(const Tree& tree) {
  std::vector<Leaf> leaves;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const std::uint32_t size = 1u << (16 - it.getDepth());
    const octomap::OcTreeKey key = it.getKey();
    Leaf leaf;
    for (int a = 0; a < 3; ++a)
      leaf.key_min[static_cast<std::size_t>(a)] = key[static_cast<unsigned>(a)] & ~(size - 1u);
    leaf.depth = static_cast<int>(it.getDepth());
    leaf.log_odds_bits = floatBits(it->getLogOdds());
    leaves.push_back(leaf);
  }
  std::sort(leaves.begin(), leaves.end());
  return leaves;
}

/// Every leaf octomap's reader leaves in the tree it reads from the payload, sorted; `consumed` receives how
/// many bytes it read, `failed` whether the stream failed.
inline std::vector<Leaf> octomapLeaves(const std::uint8_t* data, std::size_t size, bool binary, OctreeType type,
                                       double resolution, std::size_t& consumed, bool& failed) {
  std::istringstream stream(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<Leaf> leaves;
  if (type == OctreeType::kColorOcTree) {
    octomap::ColorOcTree tree(resolution);
    tree.readData(stream);
    failed = stream.fail();
    leaves = treeLeaves(tree);
  } else {
    octomap::OcTree tree(resolution);
    if (binary) {
      tree.readBinaryData(stream);
    } else {
      tree.readData(stream);
    }
    failed = stream.fail();
    leaves = treeLeaves(tree);
  }
  stream.clear();
  const auto position = stream.tellg();
  consumed = position < 0 ? size : static_cast<std::size_t>(position);
  return leaves;
}

}  // namespace cdik::obstacles::testing
