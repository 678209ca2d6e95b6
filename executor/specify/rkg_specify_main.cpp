// SPDX-License-Identifier: MIT
// The standalone `rkg_specify` tool (`rkg specify` runs the same specifyMain).
#include "executor/specify/cli.h"

int main(int argc, char** argv) { return rkg::executor::specify::specifyMain(argc, argv); }
