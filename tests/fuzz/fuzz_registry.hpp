#pragma once
// The component types the graph fuzzers build against: the in-process test types, registered once.
#include "graph/graph.hpp"
#include "support/test_components.hpp"

inline const wbc::TypeRegistry& fuzz_registry() {
  static const wbc::TypeRegistry registry = [] {
    wbc::TypeRegistry r;
    wbc::test::register_test_types(r);
    return r;
  }();
  return registry;
}
