#pragma once
// The body of walkOctomapPayload (octomap_decoder.hpp): a template, so the sink's calls inline.
// Recursion is bounded: a node below depth 16 is an error before it is entered, so at most 17 frames.

#include <cstring>

namespace cdik::obstacles::detail {

inline OctreeCube childCube(const OctreeCube& parent, unsigned child) {
  const std::uint32_t half = parent.keySize() >> 1;
  OctreeCube cube;
  cube.depth = parent.depth + 1;
  cube.key_min = {parent.key_min[0] + ((child & 1u) ? half : 0u), parent.key_min[1] + ((child & 2u) ? half : 0u),
                  parent.key_min[2] + ((child & 4u) ? half : 0u)};
  return cube;
}

template <class Sink>
class BinaryWalk {
 public:
  BinaryWalk(const std::uint8_t* data, std::size_t size, Sink& sink, WalkOutcome& outcome)
      : data_(data), size_(size), values_(defaultBinaryLeafLogOdds()), sink_(sink), outcome_(outcome) {}

  /// The inner node `cube`, whose two bytes start at pos_. Returns its number of children, or -1 on error.
  int inner(const OctreeCube& cube, bool wanted) {
    if (!wanted) return skip(cube.depth);
    if (size_ - pos_ < 2) return fail(DecodeError::kTruncated, size_);
    // Child i has bits 2i (low) and 2i + 1 (high) of the 16-bit little-endian pair: 01 free leaf, 10 occupied
    // leaf, 11 inner node, 00 unknown (in octomap's comments the low bit is written first: "10" is free).
    const unsigned codes = static_cast<unsigned>(data_[pos_]) | (static_cast<unsigned>(data_[pos_ + 1]) << 8);
    const std::size_t node_offset = pos_;
    pos_ += 2;
    ++outcome_.inner_nodes;
    int children = 0;
    for (unsigned i = 0; i < 8; ++i) {
      const unsigned code = (codes >> (2 * i)) & 3u;
      if (code == 0) continue;
      ++children;
      if (code == 3) continue;
      ++outcome_.leaves;
      if (wanted) sink_.leaf(childCube(cube, i), code == 1 ? values_.free : values_.occupied);
    }
    // octomap creates all eight children first, then reads the inner ones in child order.
    for (unsigned i = 0; i < 8; ++i) {
      if (((codes >> (2 * i)) & 3u) != 3u) continue;
      if (cube.depth + 1 >= kOctreeMaxDepth) return fail(DecodeError::kTooDeep, node_offset);
      const OctreeCube child = childCube(cube, i);
      const bool child_wanted = wanted && sink_.wantsSubtree(child);
      const int grandchildren = inner(child, child_wanted);
      if (grandchildren < 0) return -1;
      if (grandchildren == 0) {
        // All unknown: octomap keeps it as a leaf with the maximum log-odds of no children.
        --outcome_.inner_nodes;  // inner() counted it
        ++outcome_.leaves;
        if (child_wanted) sink_.leaf(child, values_.childless);
      }
    }
    return children;
  }

  std::size_t position() const { return pos_; }

 private:
  /// A subtree nobody wants (outside the crop, mostly): only checked and counted, with bit tricks instead of
  /// a loop over the children, since most of a large map's bytes are skipped.
  int skip(int depth) {
    if (size_ - pos_ < 2) return fail(DecodeError::kTruncated, size_);
    const unsigned codes = static_cast<unsigned>(data_[pos_]) | (static_cast<unsigned>(data_[pos_ + 1]) << 8);
    const std::size_t node_offset = pos_;
    pos_ += 2;
    ++outcome_.inner_nodes;
    const unsigned present = (codes | (codes >> 1)) & 0x5555u;  // low bit of each pair: child exists
    unsigned inner_children = codes & (codes >> 1) & 0x5555u;   // ... and is an inner node
    const int children = __builtin_popcount(present);
    outcome_.leaves += static_cast<std::size_t>(children - __builtin_popcount(inner_children));
    if (inner_children != 0 && depth + 1 >= kOctreeMaxDepth) return fail(DecodeError::kTooDeep, node_offset);
    while (inner_children != 0) {
      inner_children &= inner_children - 1;
      const int grandchildren = skip(depth + 1);
      if (grandchildren < 0) return -1;
      if (grandchildren == 0) {
        --outcome_.inner_nodes;
        ++outcome_.leaves;
      }
    }
    return children;
  }

  int fail(DecodeError error, std::size_t offset) {
    if (outcome_.error == DecodeError::kNone) {
      outcome_.error = error;
      outcome_.error_offset = offset;
    }
    return -1;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  BinaryLeafLogOdds values_;
  Sink& sink_;
  WalkOutcome& outcome_;
};

template <class Sink>
class FullWalk {
 public:
  FullWalk(const std::uint8_t* data, std::size_t size, OctreeType type, Sink& sink, WalkOutcome& outcome)
      : data_(data),
        size_(size),
        value_bytes_(type == OctreeType::kColorOcTree ? 7u : 4u),
        sink_(sink),
        outcome_(outcome) {}

  /// The node `cube` (its value, colour and child byte start at pos_). Returns false on error.
  bool node(const OctreeCube& cube, bool wanted) {
    if (size_ - pos_ < value_bytes_ + 1) return fail(DecodeError::kTruncated, size_);
    float log_odds = 0.0f;
    std::memcpy(&log_odds, data_ + pos_, sizeof(float));  // octomap writes the float in host byte order
    const unsigned children = data_[pos_ + value_bytes_];
    const std::size_t node_offset = pos_;
    pos_ += value_bytes_ + 1;
    if (children == 0) {
      ++outcome_.leaves;
      if (wanted) sink_.leaf(cube, log_odds);
      return true;
    }
    if (cube.depth >= kOctreeMaxDepth) return fail(DecodeError::kTooDeep, node_offset);
    ++outcome_.inner_nodes;
    const bool children_wanted = wanted && sink_.wantsSubtree(cube);
    for (unsigned i = 0; i < 8; ++i) {
      if (((children >> i) & 1u) == 0) continue;
      if (!node(childCube(cube, i), children_wanted)) return false;
    }
    return true;
  }

  std::size_t position() const { return pos_; }

 private:
  bool fail(DecodeError error, std::size_t offset) {
    if (outcome_.error == DecodeError::kNone) {
      outcome_.error = error;
      outcome_.error_offset = offset;
    }
    return false;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::size_t value_bytes_;
  Sink& sink_;
  WalkOutcome& outcome_;
};

}  // namespace cdik::obstacles::detail

namespace cdik::obstacles {

template <class Sink>
WalkOutcome walkOctomapPayload(const std::uint8_t* data, std::size_t size, OctomapEncoding encoding, OctreeType type,
                               Sink& sink) {
  WalkOutcome outcome;
  if (size == 0) {
    outcome.empty = true;
    return outcome;
  }
  const OctreeCube root;
  std::size_t end = 0;
  if (encoding == OctomapEncoding::kBinary) {
    detail::BinaryWalk<Sink> walk(data, size, sink, outcome);
    const int children = walk.inner(root, sink.wantsSubtree(root));
    if (children < 0) return outcome;
    if (children == 0) {
      outcome.error = DecodeError::kRootWithoutChildren;
      outcome.error_offset = 0;
      return outcome;
    }
    end = walk.position();
  } else {
    detail::FullWalk<Sink> walk(data, size, type, sink, outcome);
    if (!walk.node(root, true)) return outcome;
    end = walk.position();
  }
  if (end != size) {
    outcome.error = DecodeError::kTrailingBytes;
    outcome.error_offset = end;
  }
  return outcome;
}

}  // namespace cdik::obstacles
