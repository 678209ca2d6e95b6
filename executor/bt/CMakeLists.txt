# SPDX-License-Identifier: MIT
# rkg_bt: the behaviour-tree engine. Plain C++20: no RDF, no Eigen, no OpenCV; the
# conceptualizer and the task-graph loader sit on top of it in executor/.
add_library(rkg_bt
  blackboard.cpp
  clock.cpp
  leaves.cpp
  node.cpp
  params.cpp
  registry.cpp
  spec.cpp
  status.cpp
  trace.cpp
  tree.cpp
  detail/control.cpp
  detail/decorators.cpp
)
