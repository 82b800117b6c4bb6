#pragma once
// The robot-type file a vehicle file names with `robot_type = "..."`
// (docs/vehicle-file.md "Robot types"): everything that is the same for
// every vehicle of one robot type, written once. The vehicle file is read
// on top of it, key by key, so it carries only what differs per vehicle.
#include <memory>

#include <toml++/toml.h>

#include "schema/schema.hpp"

namespace tandem::vehicle {

/// Parses the vehicle file `ctx.file` and, if it names a robot type, merges
/// that file under it (schema::merge_under: the vehicle's keys win). Every
/// node keeps the file and line it was read from. The type file is resolved
/// relative to the vehicle file's folder; it may not hold `name` (per
/// vehicle) or `robot_type` (no chains), reported at its own lines.
/// @returns null after an issue that leaves nothing to check (a syntax error
/// in either file, a type file that cannot be read); other issues are added
/// to `ctx.issues` and the merged document is returned.
[[nodiscard]] std::shared_ptr<toml::table> load_vehicle_document(const schema::Context& ctx);

}  // namespace tandem::vehicle
