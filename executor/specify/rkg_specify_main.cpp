// SPDX-License-Identifier: MIT
// The standalone `rkg-specify` tool (until `rkg specify` dispatches to specifyMain).
#include "executor/specify/cli.h"

int main(int argc, char** argv) { return rkg::specify::specifyMain(argc, argv); }
