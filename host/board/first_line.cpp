#include "host/board/first_line.hpp"

#include "firmware/core/reply_tags.hpp"

namespace lazo {
namespace board {

namespace {

const std::string kBoot = "#" LAZO_TAG_BOOT " ";

bool isLineEnd(char c) {
  return c == '\n' || c == '\r';
}

}  // namespace

FirstLineGate::FirstLineGate(const std::string& stale) : dropped_(stale.size()) {
  // After a line end the next byte starts a line; otherwise (nothing waiting, or a partial
  // line) the first line is not known to be whole.
  state_ = stale.empty() || !isLineEnd(stale.back()) ? State::kUnknownStart : State::kPassing;
  if (!stale.empty() && stale.back() == '\r') state_ = State::kSwallowLf;
}

std::string FirstLineGate::pass(const std::string& bytes) {
  std::string out;
  for (char c : bytes) {
    if (state_ == State::kSwallowLf) {
      state_ = State::kPassing;
      if (c == '\n') {
        ++dropped_;
        continue;
      }
    }
    if (state_ == State::kUnknownStart) {
      held_ += c;
      if (kBoot.compare(0, held_.size(), held_) == 0) {
        if (held_.size() < kBoot.size()) continue;
        // The board's boot line: it has just started, so this line is whole.
        out += held_;
        held_.clear();
        lineHasText_ = true;
        state_ = State::kPassing;
        continue;
      }
      dropped_ += held_.size() - 1;
      held_.clear();
      state_ = State::kDropping;
    }
    if (state_ == State::kDropping) {
      ++dropped_;
      if (isLineEnd(c)) state_ = c == '\r' ? State::kSwallowLf : State::kPassing;
      continue;
    }
    out += c;
    if (!isLineEnd(c)) {
      lineHasText_ = true;
    } else {
      talked_ = talked_ || lineHasText_;
      lineHasText_ = false;
    }
  }
  return out;
}

}  // namespace board
}  // namespace lazo
