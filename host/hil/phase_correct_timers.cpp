#include "host/hil/phase_correct_timers.hpp"

#include <cstring>

extern "C" {
#include <sim_regbit.h>
}

namespace lazo {
namespace hil {

namespace {

// TOP of a phase-correct mode with a fixed TOP (WGM 1 on the 8-bit timers; 1, 2, 3 on Timer1);
// 0 for any other mode, which simavr 1.6 handles or which is left as it is.
uint32_t phaseCorrectTop(avr_t* avr, avr_timer_t* timer) {
  const uint8_t mode = avr_regbit_get_array(avr, timer->wgm, 4);
  if (timer->r_tcnth == 0) return mode == 1 ? 0xff : 0;
  switch (mode) {
    case 1:
      return 0xff;
    case 2:
      return 0x1ff;
    case 3:
      return 0x3ff;
    default:
      return 0;
  }
}

}  // namespace

void PhaseCorrectTimers::attach(avr_t* avr) {
  count_ = 0;
  for (avr_io_t* io = avr->io_port; io && count_ < 4; io = io->next) {
    if (std::strcmp(io->kind, "timer") == 0) timers_[count_++] = reinterpret_cast<avr_timer_t*>(io);
  }
}

int PhaseCorrectTimers::repair(avr_t* avr) {
  int repaired = 0;
  for (int i = 0; i < count_; ++i) {
    avr_timer_t* timer = timers_[i];
    if (timer->wgm_op_mode_kind != avr_timer_wgm_none || timer->cs_div_value == 0 ||
        timer->tov_cycles != timer->cs_div_value) {
      continue;  // a mode simavr has, stopped, or repaired already
    }
    const uint32_t top = phaseCorrectTop(avr, timer);
    if (top == 0) continue;
    // The overflow's cycle timer (with TOP = 0 no compare unit has one): same callback, new
    // period, counted from now.
    avr_cycle_timer_t overflow = nullptr;
    for (auto* slot = avr->cycle_timers.timer; slot; slot = slot->next) {
      if (slot->param == timer) overflow = slot->timer;
    }
    if (!overflow) continue;
    timer->tov_top = uint16_t(top);
    timer->tov_cycles = uint64_t(2) * top * timer->cs_div_value;
    timer->tov_base = avr->cycle;
    avr_cycle_timer_register(avr, timer->tov_cycles, overflow, timer);
    ++repaired;
  }
  return repaired;
}

}  // namespace hil
}  // namespace lazo
