// Runs the decoder's libFuzzer target for a bounded time (20 s) from a seed corpus of real payloads, when the
// build made it (-DCDIK_FUZZ=ON with clang available); skipped otherwise.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "support/octomap_fixtures.hpp"

namespace cdik::obstacles {
namespace {

void writeSeed(const std::filesystem::path& file, std::uint8_t selector, const OctomapMessage& message) {
  std::ofstream out(file, std::ios::binary);
  out.put(static_cast<char>(selector));
  out.write(reinterpret_cast<const char*>(message.data.data()), static_cast<std::streamsize>(message.data.size()));
}

TEST(DecoderFuzzing, RunsForTwentySecondsWithoutAFinding) {
  const std::string fuzzer = CDIK_OBSTACLES_FUZZER;
  if (fuzzer.empty() || !std::filesystem::exists(fuzzer)) {
    GTEST_SKIP() << "the fuzzer is not built (configure with -DCDIK_FUZZ=ON; needs clang and libclang-rt-14-dev)";
  }
  const auto dir = std::filesystem::temp_directory_path() / ("cdik_fuzz_" + std::to_string(::getpid()));
  const auto corpus = dir / "corpus";
  std::filesystem::create_directories(corpus);
  octomap::OcTree tree(0.05);
  testing::fillBox(tree, {0.0, 0.0, 0.0}, {0.2, 0.1, 0.15});
  tree.updateNode(octomap::point3d(1.0f, -1.0f, 0.5f), true);
  tree.insertRay(octomap::point3d(0.0f, 0.0f, 0.0f), octomap::point3d(0.6f, 0.4f, 0.2f));
  writeSeed(corpus / "binary", 0, testing::binaryMessage(tree));
  writeSeed(corpus / "full", 1, testing::fullMessage(tree));
  octomap::ColorOcTree color(0.1);
  color.updateNode(octomap::point3d(0.3f, 0.2f, 0.1f), true);
  color.updateNode(octomap::point3d(-0.3f, 0.2f, 0.1f), false);
  writeSeed(corpus / "color", 3, testing::fullMessage(color));
  const std::string command = fuzzer + " -max_total_time=20 -max_len=4096 -rss_limit_mb=2048 -print_final_stats=1 " +
                              "-artifact_prefix=" + (dir / "").string() + " " + corpus.string() + " > " +
                              (dir / "log.txt").string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream log(dir / "log.txt");
  std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_EQ(status, 0) << text.substr(text.size() > 4000 ? text.size() - 4000 : 0);
  const auto runs = text.find("stat::number_of_executed_units:");
  if (runs != std::string::npos) RecordProperty("fuzz_runs", text.substr(runs + 32, text.find('\n', runs) - runs - 32));
  if (status == 0) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cdik::obstacles
