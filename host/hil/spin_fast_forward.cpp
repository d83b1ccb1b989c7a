#include "host/hil/spin_fast_forward.hpp"

#include <algorithm>
#include <cstring>

extern "C" {
#include <sim_interrupts.h>
}

namespace lazo {
namespace hil {

namespace {

// The next cycle at which a simavr cycle timer fires (the list is short: a few per peripheral).
uint64_t nextCycleTimer(const avr_t* avr, uint64_t limit) {
  for (auto* slot = avr->cycle_timers.timer; slot; slot = slot->next) {
    limit = std::min<uint64_t>(limit, slot->when);
  }
  return limit;
}

size_t dataBytes(const avr_t* avr) {
  return size_t(avr->ramend) + 1;
}

}  // namespace

void SpinFastForward::giveUp() {  // a loop that does work, or none through here: look later
  backoff_ = std::min(2 * backoff_, kMaxBackoff);
  watching_ = false;
  untilWatch_ = backoff_;
}

void SpinFastForward::watch(const avr_t* avr) {
  watching_ = true;
  head_ = avr->pc;
  recorded_ = 0;
  instructions_ = 0;
  misses_ = 0;
}

void SpinFastForward::record(const avr_t* avr, uint64_t activity) {
  Visit& v = visits_[recorded_++ % kVisits];
  const size_t bytes = dataBytes(avr);
  v.state.resize(bytes + 8);
  std::memcpy(v.state.data(), avr->data, bytes);
  std::memcpy(v.state.data() + bytes, avr->sreg, 8);
  v.cycle = avr->cycle;
  v.period = 0;
  v.activity = activity;
}

const SpinFastForward::Visit* SpinFastForward::matching(const avr_t* avr, uint64_t activity) const {
  const size_t bytes = dataBytes(avr);
  const size_t n = std::min(recorded_, kVisits);
  for (size_t k = 1; k <= n; ++k) {  // the latest first: most loops pass the head once
    const Visit& v = visits_[(recorded_ - k) % kVisits];
    if (v.activity == activity && std::memcmp(v.state.data(), avr->data, bytes) == 0 &&
        std::memcmp(v.state.data() + bytes, avr->sreg, 8) == 0) {
      return &v;
    }
  }
  return nullptr;
}

bool SpinFastForward::steady(avr_t* avr, uint64_t activity) {
  // Not running, or with something simavr does instead of the next instruction (a watchdog
  // reset is one: the timer's callback swaps avr->run for a reset).
  if (avr->state != cpu_Running || avr->run != avr_callback_run_raw) {
    watching_ = false;
    return false;
  }
  if (!watching_) {
    if (untilWatch_ > 0) {
      --untilWatch_;
      return false;
    }
    watch(avr);
  } else if (avr->pc != head_) {
    if (++instructions_ > kMaxPassInstructions) giveUp();
    return false;
  }
  instructions_ = 0;
  const uint64_t now = avr->cycle;
  Visit* same = const_cast<Visit*>(matching(avr, activity));
  if (!same) {
    if (++misses_ > kMaxMisses) {
      giveUp();
    } else {
      record(avr, activity);
    }
    return false;
  }
  // A pass that changed nothing: back at a state seen before, having read no timer's count and
  // written nothing the harness sees. Run from the same state, the next pass is the same.
  misses_ = 0;
  same->period = now - same->cycle;
  same->cycle = now;
  if (avr_has_pending_interrupts(avr)) return false;
  steady_ = same;
  return true;
}

uint64_t SpinFastForward::skip(avr_t* avr, uint64_t limit) {
  const uint64_t now = avr->cycle;
  const uint64_t pass = steady_->period;
  const uint64_t end = nextCycleTimer(avr, limit);
  if (end <= now + pass) return 0;
  const uint64_t cycles = (end - now - 1) / pass * pass;
  avr->cycle += cycles;
  // simavr runs instructions in batches up to the next cycle timer (run_cycle_count, set when
  // timers are processed): the batch after the skip ends at that timer, as it would have.
  avr->run_cycle_count =
      std::min<uint64_t>(nextCycleTimer(avr, UINT64_MAX) - avr->cycle, avr->run_cycle_limit);
  for (Visit& v : visits_) v.cycle += cycles;
  skipped_ += cycles;
  backoff_ = kMinBackoff;
  return cycles;
}

}  // namespace hil
}  // namespace lazo
