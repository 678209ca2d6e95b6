# SPDX-License-Identifier: MIT
# rkg_query_opt: algebra-to-algebra optimizer passes (depends on the algebra and, for constant
# folding, on the expression library).
add_library(rkg_query_opt
  optimizer.cpp
  merge_bgps.cpp
  constant_folding.cpp
  filter_pushdown.cpp
  join_order.cpp
  limit_pushdown.cpp
)
target_link_libraries(rkg_query_opt PUBLIC rkg_query_algebra rkg_query_expr)
