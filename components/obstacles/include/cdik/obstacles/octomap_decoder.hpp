#pragma once
// A streaming decoder of OctoMap payloads, the `data` of an octomap_msgs/Octomap message (no file header):
//   binary (binary = true):  OccupancyOcTreeBase::writeBinaryData, 2 bits per child (00 unknown, 10 free leaf,
//                            01 occupied leaf, 11 inner node), 2 bytes per inner node, depth first;
//   full   (binary = false): OcTreeBaseImpl::writeData, per node its value (float log-odds; ColorOcTree: plus
//                            3 colour bytes) then one byte of child-exists bits, depth first.
// It reads the bytes once, in place, without building a tree, and reports every leaf (or only the leaves of
// the subtrees a sink wants) with its key cube and log-odds, exactly as octomap's own readers would leave them
// in an OcTree (tests and the fuzzer check it voxel for voxel). Unlike those readers it validates: it rejects
// data that ends before the tree is complete, bytes left over after it, a node below depth 16 (octomap's
// readers would recurse without bound) and a binary root without children (octomap would read that as one
// occupied cube of the whole key space).
//
// Keys: octomap's, 16 bits per axis; voxel i of an axis (coordinate range [i res, (i + 1) res)) has key
// i + 32768. A node at depth d (root 0, finest 16) covers 2^(16 - d) keys per axis from its key_min.
// Child index bits: 1 -> +x half, 2 -> +y half, 4 -> +z half (octomap's computeChildKey).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace cdik::obstacles {

inline constexpr int kOctreeMaxDepth = 16;               ///< octomap's tree_depth
inline constexpr std::int32_t kOctreeKeyOrigin = 32768;  ///< octomap's tree_max_val: the key of voxel 0

/// The tree types cdik reads, by octomap_msgs id.
enum class OctreeType : std::uint8_t { kOcTree, kColorOcTree };

/// Which of octomap's two serialisations a payload is.
enum class OctomapEncoding : std::uint8_t { kBinary, kFull };

/// The cube of one node in key space.
struct OctreeCube {
  std::array<std::uint32_t, 3> key_min{};  ///< smallest key covered per axis
  int depth = 0;                           ///< 0 (root) .. 16 (finest voxel)
  std::uint32_t keySize() const { return 1u << static_cast<unsigned>(kOctreeMaxDepth - depth); }
};

enum class DecodeError : std::uint8_t {
  kNone = 0,
  kTruncated,            ///< the data ends before the tree is complete
  kTrailingBytes,        ///< bytes are left over after the tree ends
  kTooDeep,              ///< a node has children at depth 16 (deeper than octomap's 16 levels)
  kRootWithoutChildren,  ///< binary: the root has no children (ambiguous in octomap's format)
};

const char* toString(DecodeError error);

/// The log-odds octomap's binary reader gives leaves: its default clamping thresholds (octomap_msgs creates
/// trees with the defaults), and -FLT_MAX for an inner node whose children turn out to be all unknown.
struct BinaryLeafLogOdds {
  float free;       ///< logodds(0.1192) = -2
  float occupied;   ///< logodds(0.971) = 3.5
  float childless;  ///< -FLT_MAX (OcTreeNode::getMaxChildLogOdds of no children)
};
BinaryLeafLogOdds defaultBinaryLeafLogOdds();

/// What the walk found. `error_offset` is the byte where it went wrong.
struct WalkOutcome {
  DecodeError error = DecodeError::kNone;
  std::size_t error_offset = 0;
  std::size_t inner_nodes = 0;
  std::size_t leaves = 0;  ///< all leaves, wanted or not
  bool empty = false;      ///< zero bytes: an empty tree (octomap writes nothing for one)
};

/// Reads `size` bytes at `data` as one tree and calls the sink:
///   bool sink.wantsSubtree(const OctreeCube& inner)  (for every inner node, the root included, whose
///                                                    ancestors were all wanted; false: no calls for anything
///                                                    under it, its bytes are still checked, faster)
///   void sink.leaf(const OctreeCube& leaf, float log_odds)  (leaves of wanted subtrees; the sink filters them)
/// Children are visited in octomap's order. Never throws, never reads outside [data, data + size); the
/// recursion is at most 17 deep.
template <class Sink>
WalkOutcome walkOctomapPayload(const std::uint8_t* data, std::size_t size, OctomapEncoding encoding, OctreeType type,
                               Sink& sink);

/// Checks the fields of a message before its data is read. Empty when acceptable; otherwise the reason.
/// `type` receives the tree type of an accepted id. Accepted: binary "OcTree"; full "OcTree", "ColorOcTree".
std::string checkOctomapFields(bool binary, std::string_view id, double resolution, std::size_t payload_bytes,
                               std::size_t max_payload_bytes, OctreeType& type);

}  // namespace cdik::obstacles

#include "cdik/obstacles/octomap_walk_impl.hpp"
