// One SDO server, several slot pairs (CiA 302-3 programs): the object dictionary that
// routes 0x1F50..0x1F57 by sub-index to the TableSlots whose program() it is (program 1
// the primitive table, program 2 the model table; docs/can.md "Flashing a table"). A
// domain download goes to the pair that took domain_begin until it ends or aborts. A
// sub-index no pair holds is no_subindex; 0x1000 (device type) is answered by the first pair.
#pragma once

#include <cstdint>

#include "firmware/canopen/sdo_server.hpp"
#include "firmware/canopen/table_slots.hpp"

namespace walkreach::canopen {

class ProgramDictionary final : public SdoObjectDictionary {
 public:
  static constexpr int kMaxPrograms = 2;

  // Adds a slot pair; false when full or when a pair already holds its program.
  [[nodiscard]] bool add(TableSlots* slots);
  int size() const { return count_; }
  TableSlots* program(std::uint8_t number) const;  // nullptr if none
  // true when any pair receives, verifies or persists
  bool busy() const;

  SdoAbort read(std::uint16_t index, std::uint8_t sub, std::uint8_t* data, std::uint32_t& size) override;
  SdoAbort write(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data, std::uint32_t size) override;
  bool is_domain(std::uint16_t index, std::uint8_t sub) override;
  SdoAbort domain_begin(std::uint16_t index, std::uint8_t sub, std::uint32_t size) override;
  SdoAbort domain_write(std::uint32_t offset, const std::uint8_t* data, std::uint32_t size) override;
  SdoAbort domain_end(std::uint32_t total) override;
  void domain_abort(SdoAbort reason) override;

 private:
  TableSlots* route(std::uint16_t index, std::uint8_t sub, SdoAbort& refused) const;

  TableSlots* slots_[kMaxPrograms] = {};
  int count_ = 0;
  TableSlots* domain_ = nullptr;  // the pair of the download in progress
};

}  // namespace walkreach::canopen
