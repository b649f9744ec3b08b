// bench/check_campaign: parses, validates and expands a campaign exactly as `talus run` does
// (study/campaign/campaign_file.cpp), and prints its runs, without running anything or touching a store.
//   check_campaign campaigns/X.yaml      (exit 0 valid, 2 bad input, with talus's message)
// Built with the project: build/bench/check_campaign (bench/CMakeLists.txt).
#include <cstdio>
#include <map>
#include <string>

#include "study/campaign/campaign_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: check_campaign CAMPAIGN.yaml\n");
    return 2;
  }
  try {
    const talus::CampaignSpec c = talus::load_campaign(argv[1]);
    std::printf("%s: campaign '%s', %zu runs, store %s, jobs %d, threads %d\n", argv[1], c.name.c_str(), c.runs.size(),
                c.store.c_str(), c.jobs, c.threads);
    std::printf("varied:");
    for (const auto& v : c.varied) std::printf(" %s", v.c_str());
    std::printf("\n");
    return 0;
  } catch (const talus::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
