// SPDX-License-Identifier: MIT
// `rkg specify`: specifies a task from the knowledge base and prints constraints and explanation.
#pragma once

namespace rkg::executor::specify {

/// `specify --db PATH "grasp the lemon" [--image FILE] [--method M] [--load-kb DIR]
/// [--scenes DIR] [--json]`; argv[0] is "specify" (or the program). Returns the exit code.
int specifyMain(int argc, char** argv);

}  // namespace rkg::executor::specify
