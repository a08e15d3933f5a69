// A DBC file read for decoding (docs/walkreach.dbc, docs/walkreach_drives.dbc): messages
// (BO_), their little-endian signals (SG_ ... @1+/-) and value tables (VAL_). Enough of the
// format for the project's own files; a line it cannot read is an error with its number.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "firmware/canopen/can_frame.hpp"

namespace walkreach::host {

struct DbcSignal {
  std::string name, unit;
  int start = 0, length = 0;
  bool is_signed = false;
  double factor = 1.0, offset = 0.0;
  std::map<long long, std::string> values;  // VAL_: raw value -> name
};

struct DbcMessage {
  std::string name;
  int dlc = 0;
  std::vector<DbcSignal> signals;
};

struct Dbc {
  std::map<std::uint32_t, DbcMessage> messages;
};

// Throws std::runtime_error ("FILE:LINE: what") on a file it cannot read.
Dbc read_dbc(const std::string& path);

// One signal of a frame: its raw value, the physical value (raw x factor + offset) and, when
// a value table names the raw value, that name (for example "not_available").
struct DecodedSignal {
  const DbcSignal* signal = nullptr;
  long long raw = 0;
  double value = 0.0;
  const std::string* label = nullptr;  // nullptr: no VAL_ name for this raw value
};

// The message of a frame and its signals; nullptr when the id is unknown or the DLC is not
// the message's (decode_frame says which).
const DbcMessage* decode_signals(const Dbc& dbc, const canopen::CanFrame& frame, std::vector<DecodedSignal>& out);

// One frame as text: "NAME sig=value unit ..." (VAL_ names for raw values that have one),
// or "unknown id" / "NAME: dlc N, expected M".
std::string decode_frame(const Dbc& dbc, const canopen::CanFrame& frame);

}  // namespace walkreach::host
