# SPDX-License-Identifier: MIT
# rkg_query_update: SPARQL 1.1 Update executed in a write transaction; WHERE clauses go through
# the optimizer, planner and operators (engine_evaluator), hence the link to eval.
add_library(rkg_query_update update.cpp engine_evaluator.cpp)
target_link_libraries(rkg_query_update PUBLIC rkg_query_parse rkg_storage PRIVATE rkg_query_eval)
