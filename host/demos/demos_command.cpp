// walkreach demos generate: seeded synthetic demonstrations of the drawer task (docs/primitives.md).
#include <cstdio>
#include <memory>
#include <string>
#include <sys/stat.h>

#include "host/cli/command.hpp"
#include "host/demos/generator.hpp"

namespace {

int generate(const std::string& out, const walkreach::demos::GeneratorOptions& g) {
  using namespace walkreach;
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

}  // namespace

WALKREACH_COMMAND(demos_generate, "demos generate", "write seeded drawer-task demonstrations (CSV, one per trial)") {
  struct Options {
    std::string out;
    walkreach::demos::GeneratorOptions generator;
  };
  auto o = std::make_shared<Options>();
  app.add_option("--out", o->out, "the directory to write")->required();
  app.add_option("--seed", o->generator.seed, "random seed");
  app.add_option("--trials", o->generator.trials, "number of trials")->check(CLI::Range(1, 1000));
  app.add_option("--urdf", o->generator.urdf, "the robot's URDF");
  return [o] { return generate(o->out, o->generator); };
}
