#include "cdik/obstacles/octomap_decoder.hpp"

#include <octomap/octomap_utils.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace cdik::obstacles {

const char* toString(DecodeError error) {
  switch (error) {
    case DecodeError::kNone:
      return "ok";
    case DecodeError::kTruncated:
      return "the data ends before the tree is complete";
    case DecodeError::kTrailingBytes:
      return "bytes are left over after the tree ends";
    case DecodeError::kTooDeep:
      return "the tree is deeper than octomap's 16 levels";
    case DecodeError::kRootWithoutChildren:
      return "the binary tree's root has no children (octomap would read one occupied cube of the whole key space)";
  }
  return "unknown decode error";
}

BinaryLeafLogOdds defaultBinaryLeafLogOdds() {
  // The values of AbstractOccupancyOcTree's constructor, through octomap's own logodds() so the floats match.
  return {octomap::logodds(0.1192), octomap::logodds(0.971), -std::numeric_limits<float>::max()};
}

std::string checkOctomapFields(bool binary, std::string_view id, double resolution, std::size_t payload_bytes,
                               std::size_t max_payload_bytes, OctreeType& type) {
  std::ostringstream why;
  if (binary) {
    if (id != "OcTree") {
      why << "binary map of tree type '" << id << "': only 'OcTree' is read in binary form";
      return why.str();
    }
    type = OctreeType::kOcTree;
  } else if (id == "OcTree") {
    type = OctreeType::kOcTree;
  } else if (id == "ColorOcTree") {
    type = OctreeType::kColorOcTree;
  } else {
    why << "full map of tree type '" << id << "': only 'OcTree' and 'ColorOcTree' are read";
    return why.str();
  }
  if (!std::isfinite(resolution) || !(resolution > 0.0)) {
    why << "resolution " << resolution << " m is not a positive finite number";
    return why.str();
  }
  if (payload_bytes > max_payload_bytes) {
    why << "payload of " << payload_bytes << " bytes is over the limit of " << max_payload_bytes << " bytes";
    return why.str();
  }
  return {};
}

}  // namespace cdik::obstacles
