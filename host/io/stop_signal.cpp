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
  sigaction(SIGINT, &action, &previousInt_);
  sigaction(SIGTERM, &action, &previousTerm_);
}

StopOnSignal::~StopOnSignal() {
  sigaction(SIGINT, &previousInt_, nullptr);
  sigaction(SIGTERM, &previousTerm_, nullptr);
}

const volatile std::sig_atomic_t* StopOnSignal::flag() {
  return &gReceived;
}

const char* StopOnSignal::name() {
  if (gReceived == SIGINT) return "SIGINT";
  if (gReceived == SIGTERM) return "SIGTERM";
  return "";
}

}  // namespace io
}  // namespace lazo
