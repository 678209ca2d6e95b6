// SPDX-License-Identifier: MIT
// Names of driver faults.
#include "drivers/types.h"

namespace rkg::drivers {

const char* faultName(Fault f) {
  switch (f) {
    case Fault::None:
      return "none";
    case Fault::EmergencyStop:
      return "emergency-stop";
    case Fault::JointLimit:
      return "joint-limit";
    case Fault::Collision:
      return "collision";
    case Fault::Unreachable:
      return "unreachable";
    case Fault::Timeout:
      return "timeout";
    case Fault::Communication:
      return "communication";
    case Fault::InvalidCommand:
      return "invalid-command";
  }
  return "unknown";
}

}  // namespace rkg::drivers
