// walkreach flash: signs a table with the host's Ed25519 secret key (libsodium) and
// downloads it by SDO block transfer into the controller's inactive A/B slot of the
// table's program (0x1F50:p; p = 1 for a primitive table, 2 for a model table:
// canopen::program_of), then asks for verification and activation (0x1F51:p = 1) and waits
// for the FLASH frame of that program with the verdict (docs/can.md "Flashing a table").
#include <sodium.h>

#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "firmware/canopen/cob_id.hpp"
#include "firmware/canopen/node_frames.hpp"
#include "firmware/canopen/sdo_client.hpp"
#include "firmware/canopen/table_slots.hpp"
#include "host/can/can_tools.hpp"
#include "host/cli/command.hpp"
#include "host/common/table_file.hpp"

using namespace walkreach;

namespace {

bool final_status(std::uint8_t s) {
  using F = canopen::FlashStatus;
  const auto f = static_cast<F>(s);
  return f != F::idle && f != F::receiving && f != F::received && f != F::verifying && f != F::persisting;
}

void progress(std::uint32_t done, std::uint32_t total, double started) {
  const int width = 30;
  const int filled = total ? static_cast<int>(static_cast<double>(done) / total * width) : width;
  std::fprintf(stderr, "\rflash: [%.*s%.*s] %3.0f %%  %u / %u bytes  %.1f s", filled,
               "##############################", width - filled, "------------------------------",
               total ? 100.0 * done / total : 100.0, done, total, host::now_s() - started);
}

struct FlashOptions {
  std::string bus, key, file;
  long cut_after = -1;  // fault injection for tests: stop sending after this many frames
  long flip_byte = -1;  // fault injection for tests: corrupt this byte of the image after signing
  double timeout_s = 2.0;
  double verdict_timeout_s = 30.0;
  bool no_progress = false;
};

int flash(const FlashOptions& o) {
  const std::string& path = o.file;
  std::vector<std::uint8_t> table = host::read_table_file(path);
  tables::TableView view;
  const tables::TableStatus ts = view.parse(table.data(), table.size());
  if (ts != tables::TableStatus::ok)
    throw host::CanToolError(path + ": not a valid table: " + tables::name(ts) + ": " + tables::describe(ts));
  table.resize(view.header().total_size);
  const tables::TableKind kind = view.header().kind;
  const std::uint8_t program = canopen::program_of(kind);
  if (program == 0)
    throw host::CanToolError(path + ": a table of kind " + tables::name(kind) +
                             " is not flashed (the controller's programs: 1 primitives, 2 model)");

  if (sodium_init() < 0) throw host::CanToolError("libsodium failed to initialise");
  std::vector<std::uint8_t> secret = host::read_hex_file(o.key, crypto_sign_SECRETKEYBYTES);
  std::uint8_t signature[crypto_sign_BYTES];
  crypto_sign_detached(signature, nullptr, table.data(), table.size(), secret.data());
  sodium_memzero(secret.data(), secret.size());
  std::vector<std::uint8_t> image = table;
  image.insert(image.end(), signature, signature + sizeof signature);
  if (o.flip_byte >= 0) {
    const auto at = static_cast<std::size_t>(o.flip_byte);
    if (at >= image.size()) throw cli::UsageError{"--flip-byte beyond the image"};
    image[at] ^= 0x01;
  }
  const long cut_after = o.cut_after;
  const double timeout = o.timeout_s;
  const bool show = !o.no_progress;

  host::HostBus bus(o.bus);
  const double started = host::now_s();
  canopen::SdoBlockDownload client;
  canopen::CanFrame first;
  client.start(canopen::kControllerNodeId, canopen::x1f50_program_data, program, image.data(),
               static_cast<std::uint32_t>(image.size()), first);
  std::vector<canopen::CanFrame> pending = {first};
  long frames_sent = 0;
  while (client.state() != canopen::SdoBlockDownload::State::done) {
    if (cut_after >= 0 && frames_sent + static_cast<long>(pending.size()) > cut_after) {
      bus.send_many(pending.data(), static_cast<int>(cut_after - frames_sent));
      if (show) std::fprintf(stderr, "\n");
      std::printf("flash: transfer cut after %ld frames on purpose (--cut-after)\n", cut_after);
      return 3;
    }
    bus.send_many(pending.data(), static_cast<int>(pending.size()));
    frames_sent += static_cast<long>(pending.size());
    pending.clear();
    canopen::CanFrame r;
    bool answered = false;
    const double until = host::now_s() + timeout;
    while (!answered && bus.receive_until(r, until)) {
      if (r.id != canopen::kControllerSdoTx) continue;
      answered = true;
      canopen::CanFrame out[128];
      const int n = client.on_response(r, out, 128);
      pending.assign(out, out + n);
    }
    if (!answered) {
      bus.send(client.abort(canopen::SdoAbort::timeout));
      throw host::CanToolError("no SDO answer from the controller within " + std::to_string(timeout) + " s");
    }
    if (client.state() == canopen::SdoBlockDownload::State::aborted) {
      if (show) std::fprintf(stderr, "\n");
      std::printf("flash: download aborted by the controller: %s (0x%08x)\n", canopen::name(client.abort_code()),
                  static_cast<unsigned>(client.abort_code()));
      return 1;
    }
    if (show) progress(client.acknowledged(), client.size(), started);
  }
  const double transferred = host::now_s();
  if (show) std::fprintf(stderr, "\n");

  bus.send(canopen::sdo_expedited_write(canopen::kControllerNodeId, canopen::x1f51_program_control, program, 1, 1));
  canopen::CanFrame r;
  const double verdict_timeout = o.verdict_timeout_s;
  const double until = host::now_s() + verdict_timeout;
  bool confirmed = false;
  while (bus.receive_until(r, until)) {
    if (r.id == canopen::kControllerSdoTx && !confirmed) {
      std::uint32_t v;
      canopen::SdoAbort abort;
      if (!canopen::sdo_decode_response(r, v, abort)) {
        std::printf("flash: activation refused: %s\n", canopen::name(abort));
        return 1;
      }
      confirmed = true;
      continue;
    }
    canopen::FlashReport report;
    if (confirmed && canopen::decode_flash(r, report) == canopen::FrameStatus::ok && report.program == program &&
        final_status(report.status)) {
      const auto status = static_cast<canopen::FlashStatus>(report.status);
      if (status != canopen::FlashStatus::activated) {
        std::printf("flash: refused by the controller: %s (table status %s); the previous table stays active\n",
                    canopen::name(status), tables::name(static_cast<tables::TableStatus>(report.detail)));
        return 1;
      }
      std::printf("flash: %s table activated in slot %c (program %u), generation %u, crc32 %08x; image %zu bytes "
                  "(table %zu + signature 64), transfer %.0f ms, total %.0f ms\n",
                  tables::name(kind), report.active_slot == 0 ? 'A' : 'B', program, report.generation, report.active_crc, image.size(),
                  table.size(), (transferred - started) * 1e3, (host::now_s() - started) * 1e3);
      return 0;
    }
  }
  std::printf("flash: no verdict from the controller within %.0f s\n", verdict_timeout);
  return 1;
}

int keygen(const std::string& prefix) {
  if (sodium_init() < 0) throw host::CanToolError("libsodium failed to initialise");
  std::uint8_t pk[crypto_sign_PUBLICKEYBYTES], sk[crypto_sign_SECRETKEYBYTES];
  crypto_sign_keypair(pk, sk);
  const std::string pub = host::to_hex(pk, sizeof pk) + "\n";
  const std::string key = host::to_hex(sk, sizeof sk) + "\n";
  host::write_file_atomic(prefix + ".pub", std::vector<std::uint8_t>(pub.begin(), pub.end()));
  host::write_file_atomic(prefix + ".key", std::vector<std::uint8_t>(key.begin(), key.end()));
  sodium_memzero(sk, sizeof sk);
  std::printf("public key %s.pub (give it to the controller: --public-key)\nsecret key %s.key (keep it on the host; "
              "never commit it)\n",
              prefix.c_str(), prefix.c_str());
  return 0;
}

struct TestTableOptions {
  std::uint64_t model_hash = 0;
  std::string out, label = "can test table";
  std::size_t bytes = 20000;
  std::string kind = "primitives";
};

int test_table(const TestTableOptions& o) {
  std::vector<double> values(o.bytes / 8);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.001 * static_cast<double>(i);
  host::TableBuilder b;
  b.add_f64(0xCA00, values);  // filler: flashing tests only
  const tables::TableKind kind = o.kind == "model" ? tables::TableKind::model : tables::TableKind::primitives;
  host::write_file_atomic(o.out, b.finish(kind, 0, o.model_hash, o.label));
  return 0;
}

}  // namespace

WALKREACH_COMMAND(can_flash, "flash", "sign a table and flash it over CAN into the controller's inactive A/B slot") {
  auto o = std::make_shared<FlashOptions>();
  app.add_option("FILE", o->file, "the table to flash")->required();
  app.add_option("--bus", o->bus, "CAN interface, e.g. vcan0")->required();
  app.add_option("--key", o->key, "the Ed25519 secret key file (walkreach keygen)")->required();
  app.add_option("--cut-after", o->cut_after, "tests: stop the transfer after N frames")->check(CLI::Range(0L, 1000000L));
  app.add_option("--flip-byte", o->flip_byte, "tests: corrupt byte N of the image after signing")
      ->check(CLI::Range(0L, static_cast<long>(capacity::kMaxFlashImageBytes)));
  cli::add_number(app, "--timeout", o->timeout_s, "wait this long for each SDO answer [s]")->check(CLI::Range(1e-3, 3600.0));
  cli::add_number(app, "--verdict-timeout", o->verdict_timeout_s, "wait this long for the activation verdict [s]")
      ->check(CLI::Range(1e-3, 3600.0));
  app.add_flag("--no-progress", o->no_progress, "no progress bar on stderr");
  return [o] { return flash(*o); };
}

WALKREACH_COMMAND(can_keygen, "keygen", "make an Ed25519 key pair for table signing (PREFIX.pub, PREFIX.key)") {
  auto prefix = std::make_shared<std::string>();
  app.add_option("--out", *prefix, "PREFIX of the two files")->required();
  return [prefix] { return keygen(*prefix); };
}

WALKREACH_COMMAND(can_test_table, "can test-table", "write a filler table for flashing tests") {
  auto o = std::make_shared<TestTableOptions>();
  cli::add_hex(app, "--model-hash", o->model_hash, "the model hash the table claims")->required();
  app.add_option("--out", o->out, "the table file to write")->required();
  app.add_option("--bytes", o->bytes, "payload size")->check(CLI::Range(std::size_t{8}, capacity::kMaxTableBytes));
  app.add_option("--label", o->label, "the table's label");
  app.add_option("--kind", o->kind, "the kind the table claims (a filler model table is refused by the model loader)")
      ->check(CLI::IsMember({"primitives", "model"}));
  return [o] { return test_table(*o); };
}
