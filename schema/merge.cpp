#include "schema/merge.hpp"

#include <utility>

namespace tandem::schema {

void merge_under(toml::table& doc, toml::table& base) {
  for (auto&& [key, node] : base) {
    toml::node* mine = doc.get(key.str());
    if (mine == nullptr) {
      doc.insert(key, std::move(node));
    } else if (mine->is_table() && node.is_table()) {
      merge_under(*mine->as_table(), *node.as_table());
    }
  }
}

}  // namespace tandem::schema
