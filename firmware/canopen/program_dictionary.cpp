#include "firmware/canopen/program_dictionary.hpp"

namespace walkreach::canopen {
bool ProgramDictionary::add(TableSlots* slots) {
  if (slots == nullptr || count_ == kMaxPrograms || slots->program() == 0 || program(slots->program()) != nullptr)
    return false;
  slots_[count_++] = slots;
  return true;
}

TableSlots* ProgramDictionary::program(std::uint8_t number) const {
  for (int i = 0; i < count_; ++i)
    if (slots_[i]->program() == number) return slots_[i];
  return nullptr;
}

bool ProgramDictionary::busy() const {
  for (int i = 0; i < count_; ++i)
    if (slots_[i]->busy()) return true;
  return false;
}

TableSlots* ProgramDictionary::route(std::uint16_t index, std::uint8_t sub, SdoAbort& refused) const {
  refused = SdoAbort::none;
  if (index == 0x1000 && count_ > 0) return slots_[0];
  if (!is_program_object(index)) {
    refused = SdoAbort::no_object;
    return nullptr;
  }
  TableSlots* s = program(sub);
  if (s == nullptr) refused = SdoAbort::no_subindex;
  return s;
}

SdoAbort ProgramDictionary::read(std::uint16_t index, std::uint8_t sub, std::uint8_t* data, std::uint32_t& size) {
  SdoAbort refused;
  TableSlots* s = route(index, sub, refused);
  return s != nullptr ? s->read(index, sub, data, size) : refused;
}

SdoAbort ProgramDictionary::write(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data, std::uint32_t size) {
  SdoAbort refused;
  TableSlots* s = route(index, sub, refused);
  return s != nullptr ? s->write(index, sub, data, size) : refused;
}

bool ProgramDictionary::is_domain(std::uint16_t index, std::uint8_t sub) {
  SdoAbort refused;
  TableSlots* s = route(index, sub, refused);
  return s != nullptr && s->is_domain(index, sub);
}

SdoAbort ProgramDictionary::domain_begin(std::uint16_t index, std::uint8_t sub, std::uint32_t size) {
  SdoAbort refused;
  TableSlots* s = route(index, sub, refused);
  if (s == nullptr) return refused;
  const SdoAbort a = s->domain_begin(index, sub, size);
  domain_ = a == SdoAbort::none ? s : nullptr;
  return a;
}

SdoAbort ProgramDictionary::domain_write(std::uint32_t offset, const std::uint8_t* data, std::uint32_t size) {
  return domain_ != nullptr ? domain_->domain_write(offset, data, size) : SdoAbort::device_state;
}

SdoAbort ProgramDictionary::domain_end(std::uint32_t total) {
  TableSlots* s = domain_;
  domain_ = nullptr;
  return s != nullptr ? s->domain_end(total) : SdoAbort::device_state;
}

void ProgramDictionary::domain_abort(SdoAbort reason) {
  if (domain_ != nullptr) domain_->domain_abort(reason);
  domain_ = nullptr;
}

}  // namespace walkreach::canopen
