// Where the log tools find the .lcm type definitions, shared by quadsag_log and quadsag_top.
#pragma once

#include <filesystem>
#include <string>

#include "quadsag/lcmreflect/type_registry.hpp"

namespace quadsag::logtools {

// The folder to read: `override_dir` when not empty; else the installed share/quadsag/lcmtypes
// next to the running executable; else the source tree's lcmtypes/ compiled in at build time.
// Throws std::runtime_error naming every place tried when none exists.
std::filesystem::path FindTypesDir(const std::string& override_dir);

// Loads and finalizes every .lcm file of FindTypesDir(override_dir). Throws std::runtime_error
// (the message says which file and line is wrong).
lcmreflect::TypeRegistry LoadTypes(const std::string& override_dir, std::string* loaded_from);

}  // namespace quadsag::logtools
