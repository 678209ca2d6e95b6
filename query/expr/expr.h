// SPDX-License-Identifier: MIT
// Umbrella header of rkg_query_expr (see query/expr/README.md).
#pragma once

#include "query/expr/aggregate.h"
#include "query/expr/datetime.h"
#include "query/expr/decimal.h"
#include "query/expr/functions.h"
#include "query/expr/iri.h"
#include "query/expr/operators.h"
#include "query/expr/order.h"
#include "query/expr/regex.h"
#include "query/expr/unicode.h"
#include "query/expr/value.h"
