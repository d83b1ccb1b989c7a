#include "settings_store.hpp"

#include "crc16.hpp"
#include "hal/hal.hpp"

namespace lazo {
namespace core {

namespace {
uint16_t slotCrc(const EepromSlot& s) {
  return crc16(&s, sizeof s - sizeof s.crc);
}
}  // namespace

bool SettingsStore::load(Settings& out) {
  EepromSlot slot;
  uint8_t newest = 0;  // slot + 1 of the newest valid one
  uint16_t newestSequence = 0;
  uint8_t allBits = 0xFF;  // AND of every byte read: 0xFF for an erased EEPROM
  bool anyCrc = false;
  for (uint8_t i = 0; i < 2; ++i) {
    uint8_t* bytes = reinterpret_cast<uint8_t*>(&slot);
    for (uint8_t j = 0; j < sizeof slot; ++j) {
      bytes[j] = hal::eepromRead(uint16_t(i * kEepromSlotBytes + j));
      allBits &= bytes[j];
    }
    if (slotCrc(slot) != slot.crc) continue;
    anyCrc = true;
    if (checkSettings(slot.settings) != RecordProblem::kOk) continue;
    // Serial-number arithmetic: the sequence wraps.
    if (newest == 0 || int16_t(slot.sequence - newestSequence) > 0) {
      newest = uint8_t(i + 1);
      newestSequence = slot.sequence;
      out = slot.settings;
    }
  }
  slotPlusOne_ = newest;
  sequence_ = newestSequence;
  status_ = newest            ? EepromStatus::kLoaded
            : allBits == 0xFF ? EepromStatus::kBlank
            : anyCrc          ? EepromStatus::kInvalid
                              : EepromStatus::kCorrupt;
  return newest != 0;
}

bool SettingsStore::startSave(const Settings& s) {
  if (saving_) return false;
  writing_.sequence = uint16_t(sequence_ + 1);
  writing_.settings = s;
  writing_.crc = slotCrc(writing_);
  writingSlot_ = slotPlusOne_ == 1 ? 1 : 0;
  next_ = 0;
  saving_ = true;
  return true;
}

bool SettingsStore::poll() {
  if (!saving_ || hal::eepromBusy()) return false;
  const uint16_t address = uint16_t(writingSlot_ * kEepromSlotBytes + next_);
  const uint8_t value = reinterpret_cast<const uint8_t*>(&writing_)[next_];
  // Writing an unchanged byte wears the cell for nothing.
  if (hal::eepromRead(address) != value) hal::eepromWrite(address, value);
  if (++next_ < sizeof(EepromSlot)) return false;
  saving_ = false;
  slotPlusOne_ = uint8_t(writingSlot_ + 1);
  sequence_ = writing_.sequence;
  status_ = EepromStatus::kLoaded;
  return true;
}

}  // namespace core
}  // namespace lazo
