// libFuzzer target of the streaming OctoMap decoder. Input: one selector byte (bit 0: full instead of binary,
// bit 1: ColorOcTree for full), then the payload. Every payload must decode without a crash or an out-of-bounds
// read; every accepted one must equal octomap's own reader leaf for leaf (octomap only ever sees accepted
// payloads: on the others it recurses without bound or reads uninitialised bytes).
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "support/decoder_reference.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cdik::obstacles;
  if (size == 0) return 0;
  const bool binary = (data[0] & 1u) == 0;
  const OctreeType type = (!binary && (data[0] & 2u) != 0) ? OctreeType::kColorOcTree : OctreeType::kOcTree;
  const std::uint8_t* payload = data + 1;
  const std::size_t payload_size = size - 1;
  WalkOutcome outcome;
  const auto mine = testing::decoderLeaves(payload, payload_size, binary, type, outcome);
  if (outcome.error != DecodeError::kNone) {
    if (outcome.error_offset > payload_size) std::abort();
    return 0;
  }
  if (outcome.empty) return 0;
  std::size_t consumed = 0;
  bool failed = false;
  const auto theirs = testing::octomapLeaves(payload, payload_size, binary, type, 0.1, consumed, failed);
  if (failed || consumed != payload_size || !(mine == theirs)) {
    std::fprintf(stderr, "decoder and octomap differ: %zu vs %zu leaves, octomap %s, read %zu of %zu bytes\n",
                 mine.size(), theirs.size(), failed ? "failed" : "ok", consumed, payload_size);
    std::abort();
  }
  return 0;
}
