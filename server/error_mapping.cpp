// SPDX-License-Identifier: MIT
// Exceptions of every layer to HTTP statuses: the only code that knows both.
#include "server/error_mapping.h"

#include <stdexcept>

#include "query/error.h"
#include "server/protocol.h"
#include "storage/error.h"
#if RKG_WITH_EXECUTOR
#include "drivers/types.h"
#include "executor/error.h"
#endif

namespace rkg::server {

HttpError httpError(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const ProtocolError& e) {
    return {e.status, e.what(), e.headers};
  } catch (const query::ParseError& e) {
    return {400, e.what(), {}};
  } catch (const query::LimitExceeded& e) {
    return {400, e.what(), {}};
  } catch (const query::UpdateError& e) {
    // A refused LOAD source is 403; an update that fails as it runs (DROP or CREATE of a
    // graph that is missing or there) is an execution error, 500: the Protocol keeps 400
    // for malformed requests.
    return {e.kind == query::UpdateError::Kind::Forbidden ? 403 : 500, e.what(), {}};
  } catch (const query::NotImplemented& e) {
    return {501, e.what(), {}};
  } catch (const query::DeadlineExceeded& e) {
    return {504, e.what(), {}};
  } catch (const query::QueryCancelled& e) {
    return {503, e.what(), {}};
  } catch (const query::QueryError& e) {  // evaluation errors and the rest: execution failed
    return {500, e.what(), {}};
  } catch (const storage::SyntaxError& e) {
    return {
        400,
        "line " + std::to_string(e.line) + ", column " + std::to_string(e.column) + ": " + e.what(),
        {}};
  } catch (const storage::WriterStopped& e) {
    return {503, e.what(), {}};
  } catch (const storage::StorageError& e) {
    return {500, std::string("storage: ") + e.what(), {}};
#if RKG_WITH_EXECUTOR
  } catch (const executor::TaskError& e) {
    using Kind = executor::TaskErrorKind;
    return {e.kind() == Kind::Invalid       ? 400
            : e.kind() == Kind::NotFound    ? 404
            : e.kind() == Kind::Unavailable ? 503
                                            : 409,
            e.what(),
            {}};
  } catch (const drivers::DriverError& e) {
    return {503, std::string("robot driver: ") + e.what(), {}};
#endif
  } catch (const std::exception& e) {
    return {500, e.what(), {}};
  } catch (...) {
    return {500, "internal error", {}};
  }
}

}  // namespace rkg::server
