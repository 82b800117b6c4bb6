#pragma once
// Deep merge of two parsed TOML documents, for a file written on top of
// another (a vehicle file on its robot type, docs/vehicle-file.md "Robot
// types"). Configuration time only.
#include <toml++/toml.h>

namespace tandem::schema {

/// Adds `base` under `doc`: a key of `base` that `doc` lacks is moved into
/// `doc`; a key both hold as tables is merged the same way, key by key; any
/// other key of `doc` wins whole (arrays and values are never combined).
/// `base`'s nodes are moved, not copied, so that each keeps its source file
/// and line (toml++ drops the source of a copied node); `base` is left with
/// emptied nodes.
void merge_under(toml::table& doc, toml::table& base);

}  // namespace tandem::schema
