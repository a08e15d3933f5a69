// walkreach wpg: runs the firmware walking pattern generator on the host and writes what
// a person needs to look at it: DIR/wpg.csv (one row per 5 ms tick), DIR/footsteps.csv
// (landing points), DIR/metrics.json, and DIR/wpg.png (plot_wpg.py, python3-matplotlib).
// walkreach wpg gains: computes the Kajita preview-control gains and writes a table of
// kind preview_gains; `walkreach table check` describes such tables.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "firmware/filter/preview_control.hpp"
#include "firmware/wpg/wpg.hpp"
#include "firmware/wpg/wpg_table.hpp"
#include "host/cli/command.hpp"
#include "host/common/csv_writer.hpp"
#include "host/common/json_file.hpp"
#include "host/common/table_file.hpp"

#ifndef WALKREACH_SOURCE_DIR
#define WALKREACH_SOURCE_DIR "."
#endif

namespace {

using namespace walkreach;

void make_dir(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0755) != 0) {
    struct stat st;
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw cli::UsageError{"cannot create directory " + dir};
  }
}

bool describe_preview_gains(const tables::TableView& view, std::string& error) {
  auto gains = std::make_unique<filter::PreviewGains>();
  tables::TableStatus ts;
  if (filter::load_preview_table(view, *gains, ts) != filter::PreviewStatus::ok) {
    error = std::string("preview gains refused: ") + tables::name(ts);
    return false;
  }
  const filter::PreviewConfig& c = gains->config;
  std::printf("  preview gains: dt %.4f s, z_c %.4f m, g %.4f m/s^2, Q_e %g, R %g, N_L %d (%.2f s)\n", c.dt,
              c.com_height, c.gravity, c.qe, c.r, c.preview_samples, c.preview_samples * c.dt);
  std::printf("  G_i %.6g  G_x %.6g %.6g %.6g  G_p(1) %.6g  G_p(N_L) %.6g\n", gains->gi, gains->gx[0], gains->gx[1],
              gains->gx[2], gains->gp[0], gains->gp[c.preview_samples - 1]);
  return true;
}
const bool registered_describer = host::register_table_describer(tables::TableKind::preview_gains, describe_preview_gains);

bool describe_wpg(const tables::TableView& view, std::string& error) {
  wpg::WpgConfig c;
  const tables::TableStatus ts = wpg::load_wpg_config(view, c);
  if (ts != tables::TableStatus::ok) {
    error = std::string("wpg parameters refused: ") + tables::name(ts);
    return false;
  }
  double p[wpg::kWpgParameterCount];
  wpg::config_to_parameters(c, p);
  for (int i = 0; i < wpg::kWpgParameterCount; ++i) std::printf("  %-32s %.9g\n", wpg::kWpgParameterNames[i], p[i]);
  return true;
}
const bool registered_wpg_describer = host::register_table_describer(tables::TableKind::wpg, describe_wpg);

}  // namespace

WALKREACH_COMMAND(wpg_run, "wpg",
                  "[--vx V] [--vy V] [--omega W] [--duration S] [--stop-at T --stop-steps K] [--com-height H] "
                  "[--step-height H] --out DIR  run the walking pattern generator, write CSV + plot") {
  cli::Options o(args, {"no-plot"});
  o.only({"vx", "vy", "omega", "duration", "stop-at", "stop-steps", "com-height", "step-height", "out", "no-plot"});
  const std::string dir = o.get("out");
  const double vx = o.number("vx", 0.3), vy = o.number("vy", 0.0), omega = o.number("omega", 0.0);
  const double duration = o.number("duration", 10.0);
  const double stop_at = o.number("stop-at", -1.0);
  const int stop_steps = static_cast<int>(o.number("stop-steps", 1.0));
  if (!(duration > 0.0 && duration <= 600.0)) throw cli::UsageError{"--duration must be in (0, 600] s"};
  wpg::WpgConfig config;
  config.com_height = o.number("com-height", config.com_height);
  config.step_height = o.number("step-height", config.step_height);
  auto model = std::make_unique<wpg::WpgModel>();
  if (wpg::init_model(config, *model) != Status::ok) throw cli::UsageError{"invalid WPG configuration"};
  auto data = std::make_unique<wpg::WpgData>();
  wpg::init(*model, *data);
  wpg::request_start(*data);
  make_dir(dir);
  host::CsvWriter csv(dir + "/wpg.csv",
                     {"time_s", "com_x_m", "com_y_m", "com_z_m", "com_vx_mps", "com_vy_mps", "com_ax_mps2", "com_ay_mps2",
                      "zmp_x_m", "zmp_y_m", "left_x_m", "left_y_m", "left_z_m", "left_yaw_rad", "right_x_m", "right_y_m",
                      "right_z_m", "right_yaw_rad", "phase", "step", "trunk_yaw_rad", "status", "qp_status",
                      "qp_iterations", "zmp_margin_m"});
  host::CsvWriter steps(dir + "/footsteps.csv", {"step", "foot", "x_m", "y_m", "yaw_rad", "time_s"});
  wpg::WpgOutput out;
  int failures = 0, prev_step = 0, max_iterations = 0;
  double min_margin = 1e9;
  const int ticks = static_cast<int>(std::lround(duration / config.control_period));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * config.control_period;
    if (stop_at >= 0.0 && std::fabs(t - stop_at) < 0.5 * config.control_period) wpg::request_stop(*data, stop_steps);
    const wpg::WpgStatus st = wpg::tick(*model, *data, {vx, vy, omega}, out);
    if (st != wpg::WpgStatus::ok) ++failures;
    const double margin = wpg::current_support_polygon(*model, *data).margin(out.zmp[0], out.zmp[1]);
    min_margin = std::min(min_margin, margin);
    max_iterations = std::max(max_iterations, out.qp_iterations);
    csv.cells({out.time, out.com_pos[0], out.com_pos[1], out.com_pos[2], out.com_vel[0], out.com_vel[1], out.com_acc[0],
               out.com_acc[1], out.zmp[0], out.zmp[1], out.left.x, out.left.y, out.left.z, out.left.yaw, out.right.x,
               out.right.y, out.right.z, out.right.yaw});
    csv.cell(wpg::name(out.phase)).cell(out.step_index).cell(out.trunk_yaw).cell(wpg::name(st));
    csv.cell(qp::name(out.qp_status)).cell(out.qp_iterations).cell(margin).end_row();
    if (out.step_index != prev_step) {
      const bool left = data->support == wpg::Foot::left;
      const wpg::FootPose& f = left ? out.left : out.right;
      steps.cell(out.step_index).cell(left ? "left" : "right").cells({f.x, f.y, f.yaw, out.time}).end_row();
      prev_step = out.step_index;
    }
  }
  csv.close();
  steps.close();
  host::write_json(dir + "/metrics.json", host::Json{{"duration_s", duration},
                                                      {"steps", out.step_index},
                                                      {"non_ok_ticks", failures},
                                                      {"zmp_min_margin_m", min_margin},
                                                      {"qp_iterations_max", max_iterations},
                                                      {"final_com_x_m", out.com_pos[0]},
                                                      {"final_com_y_m", out.com_pos[1]}});
  std::printf("wpg: %d ticks, %d steps, %d non-ok ticks, min ZMP margin %.1f mm -> %s/wpg.csv\n", ticks,
              out.step_index, failures, 1e3 * min_margin, dir.c_str());
  if (!o.has("no-plot")) {
    // Debian's python3 has python3-matplotlib; a python3 earlier on PATH may not.
    const std::string script = WALKREACH_SOURCE_DIR "/host/wpg/plot_wpg.py " + dir + " > /dev/null 2>&1";
    if (std::system(("/usr/bin/python3 " + script).c_str()) == 0 || std::system(("python3 " + script).c_str()) == 0) {
      std::printf("wpg: plot %s/wpg.png\n", dir.c_str());
    } else {
      std::fprintf(stderr, "wpg: plot skipped (python3 with matplotlib not available)\n");
    }
  }
  return failures == 0 ? 0 : 2;
}

WALKREACH_COMMAND(wpg_table, "wpg table",
                  "--out FILE [--com-height H] [--step-height H] [--model-hash HEX]  write the WPG parameters "
                  "(table kind wpg)") {
  cli::Options o(args);
  o.only({"out", "com-height", "step-height", "model-hash"});
  wpg::WpgConfig c;
  c.com_height = o.number("com-height", c.com_height);
  c.step_height = o.number("step-height", c.step_height);
  if (wpg::check_config(c) != Status::ok) throw cli::UsageError{"invalid WPG configuration"};
  const std::uint64_t model_hash = std::strtoull(o.get("model-hash", "0").c_str(), nullptr, 16);
  std::vector<std::uint8_t> buffer(16 * 1024);
  std::size_t size = 0;
  const tables::TableStatus ts = wpg::write_wpg_table(c, model_hash, buffer.data(), buffer.size(), size);
  if (ts != tables::TableStatus::ok) throw cli::UsageError{std::string("table: ") + tables::name(ts)};
  buffer.resize(size);
  host::write_file_atomic(o.get("out"), buffer);
  std::printf("wpg table: %d parameters -> %s (%zu bytes)\n", wpg::kWpgParameterCount, o.get("out").c_str(), size);
  return registered_wpg_describer ? 0 : 1;
}

WALKREACH_COMMAND(wpg_gains, "wpg gains",
                  "--out FILE [--com-height H] [--dt DT] [--r R] [--preview-samples N] [--model-hash HEX]  "
                  "write Kajita preview-control gains (table kind preview_gains)") {
  cli::Options o(args);
  o.only({"out", "com-height", "dt", "r", "preview-samples", "model-hash"});
  filter::PreviewConfig c;
  c.com_height = o.number("com-height", c.com_height);
  c.dt = o.number("dt", c.dt);
  c.r = o.number("r", c.r);
  c.preview_samples = static_cast<int>(o.number("preview-samples", c.preview_samples));
  const std::uint64_t model_hash = std::strtoull(o.get("model-hash", "0").c_str(), nullptr, 16);
  auto gains = std::make_unique<filter::PreviewGains>();
  const filter::PreviewStatus st = filter::compute_preview_gains(c, *gains);
  if (st != filter::PreviewStatus::ok) throw cli::UsageError{std::string("preview gains: ") + filter::name(st)};
  std::vector<std::uint8_t> buffer(64 * 1024);
  std::size_t size = 0;
  const tables::TableStatus ts = filter::write_preview_table(*gains, model_hash, buffer.data(), buffer.size(), size);
  if (ts != tables::TableStatus::ok) throw cli::UsageError{std::string("table: ") + tables::name(ts)};
  buffer.resize(size);
  host::write_file_atomic(o.get("out"), buffer);
  std::printf("wpg gains: %d Riccati iterations, G_i %.6g, %d preview gains -> %s (%zu bytes)\n", gains->iterations,
              gains->gi, c.preview_samples, o.get("out").c_str(), size);
  return registered_describer ? 0 : 1;
}
