#include "types_dir.hpp"

#include <stdexcept>
#include <system_error>

#include "quadsag/lcmreflect/parser.hpp"

namespace quadsag::logtools {

std::filesystem::path FindTypesDir(const std::string& override_dir) {
  std::error_code error;
  if (!override_dir.empty()) {
    if (!std::filesystem::is_directory(override_dir, error)) {
      throw std::runtime_error("--types " + override_dir + ": no such folder");
    }
    return override_dir;
  }
  std::string tried;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const auto installed = exe.parent_path().parent_path() / "share" / "quadsag" / "lcmtypes";
    if (std::filesystem::is_directory(installed, error)) return installed;
    tried += " " + installed.string();
  }
  const std::filesystem::path source = QUADSAG_LCMTYPES_SOURCE_DIR;
  if (std::filesystem::is_directory(source, error)) return source;
  tried += " " + source.string();
  throw std::runtime_error("no lcmtypes folder found (tried" + tried + "); pass --types DIR");
}

lcmreflect::TypeRegistry LoadTypes(const std::string& override_dir, std::string* loaded_from) {
  const std::filesystem::path dir = FindTypesDir(override_dir);
  if (loaded_from != nullptr) *loaded_from = dir.string();
  lcmreflect::TypeRegistry registry;
  try {
    if (registry.AddDirectory(dir) == 0) {
      throw std::runtime_error("no .lcm files in " + dir.string());
    }
    registry.Finalize();
  } catch (const lcmreflect::ParseError& error) {
    throw std::runtime_error(std::string("bad type definition: ") + error.what());
  }
  return registry;
}

}  // namespace quadsag::logtools
