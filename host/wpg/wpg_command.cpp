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
#include "host/common/plot_script.hpp"
#include "host/common/table_file.hpp"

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

struct WpgRunOptions {
  std::string out;
  double vx = 0.3, vy = 0.0, omega = 0.0;  // [m/s], [m/s], [rad/s] reference velocity
  double duration_s = 10.0;
  double stop_at_s = -1.0;  // request a stop at this time (< 0: never)
  int stop_steps = 1;
  wpg::WpgConfig config;
  bool no_plot = false;
};

int run_wpg(const WpgRunOptions& o) {
  if (o.out.empty()) throw cli::UsageError{"--out DIR is required"};
  const std::string& dir = o.out;
  const double vx = o.vx, vy = o.vy, omega = o.omega;
  const double duration = o.duration_s;
  const double stop_at = o.stop_at_s;
  const int stop_steps = o.stop_steps;
  const wpg::WpgConfig& config = o.config;
  auto model = std::make_unique<wpg::WpgModel>();
  if (wpg::init_model(config, *model) != Status::ok) throw cli::UsageError{"invalid WPG configuration"};
  auto data = std::make_unique<wpg::WpgData>();
  if (wpg::init(*model, *data) != Status::ok) throw cli::UsageError{"WPG did not start from the configured stance"};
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
      const bool left = data->support == Foot::left;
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
  if (!o.no_plot) {
    const host::PlotResult plotted = host::run_plot_script("host/wpg/plot_wpg.py", dir, true);
    if (plotted == host::PlotResult::written) std::printf("wpg: plot %s/wpg.png\n", dir.c_str());
    else std::fprintf(stderr, "wpg: plot not written (%s)\n", host::name(plotted));
  }
  return failures == 0 ? 0 : 2;
}

// What `wpg table` and `wpg gains` are given: the file, the configuration, the model hash.
template <class Config>
struct TableOptions {
  std::string out;
  Config config;
  std::uint64_t model_hash = 0;
};

int write_wpg_parameters(const TableOptions<wpg::WpgConfig>& o) {
  const wpg::WpgConfig& c = o.config;
  if (wpg::check_config(c) != Status::ok) throw cli::UsageError{"invalid WPG configuration"};
  const std::uint64_t model_hash = o.model_hash;
  std::vector<std::uint8_t> buffer(16 * 1024);
  std::size_t size = 0;
  const tables::TableStatus ts = wpg::write_wpg_table(c, model_hash, buffer.data(), buffer.size(), size);
  if (ts != tables::TableStatus::ok) throw cli::UsageError{std::string("table: ") + tables::name(ts)};
  buffer.resize(size);
  host::write_file_atomic(o.out, buffer);
  std::printf("wpg table: %d parameters -> %s (%zu bytes)\n", wpg::kWpgParameterCount, o.out.c_str(), size);
  return registered_wpg_describer ? 0 : 1;
}

int write_preview_gains(const TableOptions<filter::PreviewConfig>& o) {
  const filter::PreviewConfig& c = o.config;
  const std::uint64_t model_hash = o.model_hash;
  auto gains = std::make_unique<filter::PreviewGains>();
  const filter::PreviewStatus st = filter::compute_preview_gains(c, *gains);
  if (st != filter::PreviewStatus::ok) throw cli::UsageError{std::string("preview gains: ") + filter::name(st)};
  std::vector<std::uint8_t> buffer(64 * 1024);
  std::size_t size = 0;
  const tables::TableStatus ts = filter::write_preview_table(*gains, model_hash, buffer.data(), buffer.size(), size);
  if (ts != tables::TableStatus::ok) throw cli::UsageError{std::string("table: ") + tables::name(ts)};
  buffer.resize(size);
  host::write_file_atomic(o.out, buffer);
  std::printf("wpg gains: %d Riccati iterations, G_i %.6g, %d preview gains -> %s (%zu bytes)\n", gains->iterations,
              gains->gi, c.preview_samples, o.out.c_str(), size);
  return registered_describer ? 0 : 1;
}

}  // namespace

WALKREACH_COMMAND(wpg_run, "wpg", "run the walking pattern generator; write DIR/wpg.csv, footsteps.csv, metrics.json, wpg.png") {
  auto o = std::make_shared<WpgRunOptions>();
  // not ->required(): "wpg" is also the group of "wpg table" and "wpg gains"
  app.add_option("--out", o->out, "the directory to write (required)");
  cli::add_number(app, "--vx", o->vx, "forward reference velocity [m/s]");
  cli::add_number(app, "--vy", o->vy, "lateral reference velocity [m/s]");
  cli::add_number(app, "--omega", o->omega, "turning reference velocity [rad/s]");
  cli::add_number(app, "--duration", o->duration_s, "simulated time [s]")->check(CLI::Range(1e-9, 600.0));
  auto* stop_at = cli::add_number(app, "--stop-at", o->stop_at_s, "request a stop at this time [s]");
  app.add_option("--stop-steps", o->stop_steps, "steps to take after the stop request")
      ->check(CLI::Range(0, 100))
      ->needs(stop_at);
  cli::add_number(app, "--com-height", o->config.com_height, "CoM height [m]");
  cli::add_number(app, "--step-height", o->config.step_height, "swing foot apex height [m]");
  app.add_flag("--no-plot", o->no_plot, "do not write wpg.png");
  return [o] { return run_wpg(*o); };
}

WALKREACH_COMMAND(wpg_table, "wpg table", "write the WPG parameters (table kind wpg)") {
  auto o = std::make_shared<TableOptions<wpg::WpgConfig>>();
  app.add_option("--out", o->out, "the table file to write")->required();
  cli::add_number(app, "--com-height", o->config.com_height, "CoM height [m]");
  cli::add_number(app, "--step-height", o->config.step_height, "swing foot apex height [m]");
  cli::add_hex(app, "--model-hash", o->model_hash, "the model hash the table is bound to");
  return [o] { return write_wpg_parameters(*o); };
}

WALKREACH_COMMAND(wpg_gains, "wpg gains", "write Kajita preview-control gains (table kind preview_gains)") {
  auto o = std::make_shared<TableOptions<filter::PreviewConfig>>();
  app.add_option("--out", o->out, "the table file to write")->required();
  cli::add_number(app, "--com-height", o->config.com_height, "CoM height z_c [m]");
  cli::add_number(app, "--dt", o->config.dt, "sampling period [s]");
  cli::add_number(app, "--r", o->config.r, "weight R of the CoM jerk");
  app.add_option("--preview-samples", o->config.preview_samples, "preview length N_L [samples]");
  cli::add_hex(app, "--model-hash", o->model_hash, "the model hash the table is bound to");
  return [o] { return write_preview_gains(*o); };
}
