#include "quadsag/lcmreflect/type_registry.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "quadsag/lcmreflect/parser.hpp"

namespace quadsag::lcmreflect {

namespace {

// lcm-gen's hash step: rotate-ish shift (arithmetic right shift of a signed 64-bit value) and add
// a signed char. Done on unsigned values so that the wrap-around is well defined.
uint64_t HashUpdate(uint64_t v, int8_t c) {
  const uint64_t shifted_right = static_cast<uint64_t>(static_cast<int64_t>(v) >> 55);
  return ((v << 8) ^ shifted_right) + static_cast<uint64_t>(static_cast<int64_t>(c));
}

uint64_t HashString(uint64_t v, const std::string& s) {
  v = HashUpdate(v, static_cast<int8_t>(s.size()));
  for (char c : s) v = HashUpdate(v, static_cast<int8_t>(c));
  return v;
}

}  // namespace

uint64_t BaseHash(const StructDef& type) {
  // The struct's own name is deliberately not hashed (renaming keeps compatibility); nested
  // struct members contribute their name and dimensions here and their contents recursively.
  uint64_t v = 0x12345678;
  for (const Member& member : type.members) {
    v = HashString(v, member.name);
    if (member.type.kind != ScalarKind::kStruct) {
      v = HashString(v, ScalarKindName(member.type.kind));
    }
    v = HashUpdate(v, static_cast<int8_t>(member.dimensions.size()));
    for (const Dimension& dim : member.dimensions) {
      v = HashUpdate(v, dim.is_variable ? 1 : 0);
      v = HashString(v, dim.size_text);
    }
  }
  return v;
}

void TypeRegistry::AddText(std::string_view text, const std::string& source) {
  for (StructDef& def : ParseLcm(text, source)) {
    structs_.push_back(std::make_unique<StructDef>(std::move(def)));
  }
  finalized_ = false;
}

void TypeRegistry::AddFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path.string(), 0, "cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ParseError(path.string(), 0, "error while reading the file");
  AddText(text.str(), path.string());
}

int TypeRegistry::AddDirectory(const std::filesystem::path& dir) {
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) {
    throw ParseError(dir.string(), 0, "not a folder of .lcm files");
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (entry.path().extension() == ".lcm") files.push_back(entry.path());
  }
  if (error) throw ParseError(dir.string(), 0, "cannot list the folder: " + error.message());
  std::sort(files.begin(), files.end());
  for (const auto& file : files) AddFile(file);
  return static_cast<int>(files.size());
}

void TypeRegistry::Finalize() {
  by_name_.clear();
  by_fingerprint_.clear();
  fingerprints_.clear();
  base_hashes_.clear();
  for (const auto& def : structs_) {
    const auto [it, inserted] = by_name_.emplace(def->full_name, def.get());
    if (!inserted) {
      throw ParseError(def->source, def->line,
                       "struct '" + def->full_name + "' is also defined at " + it->second->source +
                           ":" + std::to_string(it->second->line));
    }
  }
  for (const auto& def : structs_) {
    for (const Member& member : def->members) {
      if (member.type.kind == ScalarKind::kStruct && !by_name_.count(member.type.struct_name)) {
        throw ParseError(
            def->source, member.line,
            "unknown type '" + member.type.struct_name + "' of member '" + member.name + "'");
      }
    }
    base_hashes_[def.get()] = BaseHash(*def);
  }
  for (const auto& [name, def] : by_name_) {
    std::vector<const StructDef*> parents;
    const uint64_t fingerprint = ComputeFingerprint(*def, parents);
    fingerprints_[def] = fingerprint;
    by_fingerprint_.emplace(fingerprint, def);  // first by name wins for identical layouts
  }
  finalized_ = true;
}

uint64_t TypeRegistry::ComputeFingerprint(const StructDef& type,
                                          std::vector<const StructDef*>& parents) const {
  // As lcm-gen's generated _computeHash: a type already on the path contributes 0 (recursive
  // types), every struct member adds its type's hash, then rotate left by one.
  if (std::find(parents.begin(), parents.end(), &type) != parents.end()) return 0;
  parents.push_back(&type);
  uint64_t hash = base_hashes_.at(&type);
  for (const Member& member : type.members) {
    if (member.type.kind == ScalarKind::kStruct) {
      hash += ComputeFingerprint(*by_name_.find(member.type.struct_name)->second, parents);
    }
  }
  parents.pop_back();
  return (hash << 1) + ((hash >> 63) & 1);
}

const StructDef* TypeRegistry::FindByName(std::string_view full_name) const {
  const auto it = by_name_.find(full_name);
  return it == by_name_.end() ? nullptr : it->second;
}

const StructDef* TypeRegistry::FindByFingerprint(uint64_t fingerprint) const {
  const auto it = by_fingerprint_.find(fingerprint);
  return it == by_fingerprint_.end() ? nullptr : it->second;
}

uint64_t TypeRegistry::Fingerprint(const StructDef& type) const {
  const auto it = fingerprints_.find(&type);
  return it == fingerprints_.end() ? 0 : it->second;
}

std::vector<const StructDef*> TypeRegistry::Types() const {
  std::vector<const StructDef*> types;
  for (const auto& [name, def] : by_name_) types.push_back(def);
  return types;
}

}  // namespace quadsag::lcmreflect
