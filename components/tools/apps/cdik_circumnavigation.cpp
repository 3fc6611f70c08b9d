// cdik-circumnavigation: writes the reference trajectory of the paper's obstacle circumnavigation.
#include <CLI/CLI.hpp>

#include <iostream>

#include "cdik/tools/circumnavigation.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cdik-circumnavigation: the paper's box circumnavigation reference as a trajectory CSV"};
  cdik::tools::CircumnavigationOptions options;
  std::string out_path;
  app.add_option("--out", out_path, "output CSV")->required();
  app.add_option("--speed", options.linear_speed, "mean speed along the faces, m/s")->check(CLI::PositiveNumber);
  app.add_option("--angular-speed", options.angular_speed, "mean rate about the edges, rad/s")
      ->check(CLI::PositiveNumber);
  app.add_option("--chain", options.chain, "chain name");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto samples = cdik::tools::makeCircumnavigation(options);
    cdik::tools::writeTrajectoryCsv(out_path, samples);
    std::cout << "cdik-circumnavigation: " << samples.size() << " samples over " << samples.back().t << " s -> "
              << out_path << "\n";
  } catch (const std::exception& error) {
    std::cerr << "cdik-circumnavigation: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
