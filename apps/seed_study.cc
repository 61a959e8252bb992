#include "seed_study.h"

#include <cstdio>
#include <filesystem>

#include "exit_codes.h"
#include "sim/io/errors.h"
#include "sim/io/file_names.h"
#include "sim/run/comparison.h"
#include "sim/run/seed_study.h"

namespace armsim::apps {

int RunSeedStudy(const SeedStudyOptions& o) {
  sim::Scenario sc = sim::LoadScenario(o.scenario, o.overrides);
  if (o.compare && sc.compare.empty()) sc.compare = sim::DefaultComparison(sc.tracker);
  sim::SeedStudyOptions so;
  so.out_dir =
      o.out_dir.empty()
          ? (std::filesystem::path("out") / sim::SafeFolderName(sc.name + "_seeds")).string()
          : o.out_dir;
  so.first_seed = o.first_seed;
  so.count = o.count;
  if (!o.quiet) {
    so.progress = [&](std::uint64_t seed, int k, int n) {
      std::fprintf(stderr, "armsim: %s seed %llu (%d/%d) ...\n", sc.name.c_str(),
                   static_cast<unsigned long long>(seed), k + 1, n);
    };
  }
  sim::SeedStudy study;
  try {
    study = sim::RunSeedStudy(sc, so);
  } catch (const sim::OutputError& e) {
    std::fprintf(stderr, "armsim run: error: %s\n", e.what());
    return kOutputFailed;
  }
  std::fputs(study.markdown.c_str(), stdout);
  for (const auto& f : study.failures) std::printf("expectation missed: %s\n", f.c_str());
  std::printf("results in %s/ (seeds.json, seeds.md, seeds/seed_<k>.json)\n", so.out_dir.c_str());
  return study.failures.empty() ? kOk : kExpectFailed;
}

}  // namespace armsim::apps
