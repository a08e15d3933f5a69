// Status values shared by the firmware stages. Errors are values, never exceptions; every
// value has a stable name for logs and status frames (README "Firmware rules, enforced").
// Names never change and numbers are never reused: append new values at the end.
#pragma once

#include <cstdint>

namespace walkreach {

enum class [[nodiscard]] Status : std::uint8_t {
  ok = 0,
  invalid_argument = 1,   // a NaN, an out-of-range value, a null pointer
  capacity_exceeded = 2,  // more than a compile-time capacity allows
  not_ready = 3,          // called before init / configure
  numerical_failure = 4,  // a factorization or iteration failed
};

constexpr const char* name(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::invalid_argument: return "invalid_argument";
    case Status::capacity_exceeded: return "capacity_exceeded";
    case Status::not_ready: return "not_ready";
    case Status::numerical_failure: return "numerical_failure";
  }
  return "unknown";
}

}  // namespace walkreach
