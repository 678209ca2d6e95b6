// SPDX-License-Identifier: MIT
// The asset table of an rkgd built without the console (RKG_WITH_CONSOLE=OFF).
#include "server/console/assets.h"

namespace rkg::server::console {

std::span<const Asset> assets() { return {}; }

}  // namespace rkg::server::console
