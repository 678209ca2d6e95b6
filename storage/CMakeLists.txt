# SPDX-License-Identifier: MIT
# rkg_storage: RDF terms, dictionary, the SQLite quad store, bulk load, RDF syntaxes.
add_library(rkg_storage
  term.cpp
  rdf_syntax.cpp
  rdf_writer.cpp
  isomorphism.cpp
  iri.cpp
  term_id.cpp
  clock.cpp
  quad_store.cpp
  transaction.cpp
  commit_observer.cpp
  backup.cpp
  outbox.cpp
  detail/scan.cpp
  detail/connection.cpp
  detail/hot_cache.cpp
  detail/checkpointer.cpp
  detail/connection_pool.cpp
  detail/background_error.cpp
  bulk_loader.cpp
  detail/sqlite.cpp
  detail/wal_vfs.cpp
  writer_queue.cpp
)
target_link_libraries(rkg_storage PUBLIC SQLite::SQLite3 Threads::Threads PRIVATE PkgConfig::SERD PkgConfig::XXHASH)
