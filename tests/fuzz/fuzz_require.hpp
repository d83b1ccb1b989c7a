#pragma once
// The harnesses' property check: a violated property aborts, which libFuzzer reports as a crash
// with the input that caused it.
#include <cstdlib>

namespace lazo {
namespace fuzz {

inline void require(bool ok) {
  if (!ok) std::abort();
}

}  // namespace fuzz
}  // namespace lazo
