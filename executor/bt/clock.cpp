// SPDX-License-Identifier: MIT
// The process-wide steady clock.
#include "executor/bt/clock.h"

namespace rkg::executor::bt {

const SteadyClock& SteadyClock::instance() {
  static const SteadyClock clock;
  return clock;
}

}  // namespace rkg::executor::bt
