// SPDX-License-Identifier: MIT
// The registry of IRI-named functions, with the XSD casts as its first entries.
#include "query/expr/extension.h"

#include <mutex>
#include <stdexcept>

namespace rkg::query::expr {
namespace {

void addCasts(FunctionRegistry& registry) {
  for (std::string_view type :
       {"string", "boolean", "integer", "decimal", "float", "double", "dateTime", "date", "time"}) {
    std::string iri = std::string(storage::vocab::kXsd) + std::string(type);
    const CastTarget target = *lookupCast(iri);
    ExtensionFunction f;
    f.iri = std::move(iri);
    f.arity = {1, 1};
    f.onValues = [target](std::span<const storage::TermView> args, FunctionContext&) {
      return castTo(target, args[0]);
    };
    registry.add(std::move(f));
  }
}

}  // namespace

FunctionRegistry& FunctionRegistry::global() {
  static FunctionRegistry* registry = [] {
    auto* r = new FunctionRegistry();
    addCasts(*r);
    return r;
  }();
  return *registry;
}

void FunctionRegistry::add(ExtensionFunction f) {
  if (!f.onValues && !f.onIds)
    throw std::invalid_argument("extension function <" + f.iri + "> has no evaluation");
  if (f.arity.min > f.arity.max)
    throw std::invalid_argument("extension function <" + f.iri + "> has an empty arity");
  std::unique_lock lock(mutex_);
  std::string iri = f.iri;
  auto [it, added] = functions_.try_emplace(
      std::move(iri), std::make_unique<const ExtensionFunction>(std::move(f)));
  if (!added)
    throw std::invalid_argument("extension function <" + it->first + "> is already registered");
}

const ExtensionFunction* FunctionRegistry::find(std::string_view iri) const {
  std::shared_lock lock(mutex_);
  auto it = functions_.find(std::string(iri));
  return it == functions_.end() ? nullptr : it->second.get();
}

std::optional<storage::Term> callExtension(const ExtensionFunction& f,
                                           std::span<const storage::TermView> args,
                                           FunctionContext& ctx) {
  if (args.size() < f.arity.min || (f.arity.max != kVariadic && args.size() > f.arity.max))
    return std::nullopt;
  if (!f.onValues) return std::nullopt;
  return f.onValues(args, ctx);
}

}  // namespace rkg::query::expr
