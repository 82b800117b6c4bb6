#pragma once
// Shared by the host tests: the captured trees and a finder for one item.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "host/host_facts.hpp"
#include "host/verdicts.hpp"

namespace tandem::host::test {

inline std::filesystem::path data_dir() {
  return TANDEM_HOST_DATA;
}

/// The facts of one captured tree (data/<name>) for control core `core`.
inline HostFacts facts_of(const std::string& name, int core, std::vector<std::string> can = {}) {
  HostQuery q;
  q.root = data_dir() / name;
  q.core = core;
  q.can_ifaces = std::move(can);
  return read_host_facts(q);
}

inline const Item& item(const std::vector<Item>& items, const std::string& id) {
  const auto it = std::find_if(items.begin(), items.end(), [&](const Item& i) { return i.id == id; });
  if (it == items.end()) {
    static const Item missing{"<missing>", Verdict::kFail, "no item " + id, ""};
    ADD_FAILURE() << "no item " << id;
    return missing;
  }
  return *it;
}

}  // namespace tandem::host::test
