#include "host/io/stop_signal.hpp"

namespace lazo {
namespace io {

namespace {

volatile std::sig_atomic_t gReceived = 0;

extern "C" void onStop(int signal) {
  gReceived = signal;
}

}  // namespace

StopOnSignal::StopOnSignal() {
  gReceived = 0;
  struct sigaction action = {};
  action.sa_handler = onStop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking poll() or read() returns EINTR at once
  for (size_t i = 0; i < kStopSignals.size(); ++i)
    sigaction(kStopSignals[i], &action, &previous_[i]);
}

StopOnSignal::~StopOnSignal() {
  for (size_t i = 0; i < kStopSignals.size(); ++i)
    sigaction(kStopSignals[i], &previous_[i], nullptr);
}

const volatile std::sig_atomic_t* StopOnSignal::flag() {
  return &gReceived;
}

const char* StopOnSignal::name() {
  if (gReceived == SIGINT) return "SIGINT";
  if (gReceived == SIGTERM) return "SIGTERM";
  if (gReceived == SIGHUP) return "SIGHUP";
  return "";
}

}  // namespace io
}  // namespace lazo
