// walkreach demos generate --out DIR [--seed N] [--trials N] [--urdf FILE]
#include <cstdio>
#include <sys/stat.h>

#include "host/cli/command.hpp"
#include "host/demos/generator.hpp"

WALKREACH_COMMAND(demos_generate, "demos generate",
                  "--out DIR [--seed N] [--trials N] [--urdf FILE]  write seeded drawer-task demonstrations (CSV)") {
  using namespace walkreach;
  cli::Options o(args);
  o.only({"out", "seed", "trials", "urdf"});
  demos::GeneratorOptions g;
  const std::string out = o.get("out");
  g.seed = static_cast<std::uint64_t>(o.number("seed", 6));
  g.trials = static_cast<int>(o.number("trials", 10));
  g.urdf = o.get("urdf", g.urdf);
  ::mkdir(out.c_str(), 0755);
  demos::GeneratorReport rep;
  const auto trials = demos::generate_demonstrations(g, &rep);
  for (std::size_t i = 0; i < trials.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "/trial%02zu.csv", i);
    demos::write_trial_csv(out + name, trials[i]);
    std::fprintf(stderr, "  %s  D=%s m  d=%s m  steps %s  reach %s m\n", name + 1,
                 trials[i].meta.at("start_distance_m").c_str(), trials[i].meta.at("object_depth_m").c_str(),
                 trials[i].meta.at("step_lengths_m").c_str(), trials[i].meta.at("reach_distance_m").c_str());
  }
  std::printf("wrote %zu trials to %s; max hand error left %.2f mm, right %.2f mm; max limit violation %.4f rad\n",
              trials.size(), out.c_str(), 1e3 * rep.max_left_hand_error_m, 1e3 * rep.max_right_hand_error_m,
              rep.max_limit_violation_rad);
  return 0;
}
