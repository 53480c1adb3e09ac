// A set of LCM struct types, resolved against each other, with lcm-gen's fingerprints.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "quadsag/lcmreflect/types.hpp"

namespace quadsag::lcmreflect {

class TypeRegistry {
 public:
  // Parses and adds the structs of one .lcm text (throws ParseError). Call Finalize() after the
  // last Add*().
  void AddText(std::string_view text, const std::string& source);
  // Reads one .lcm file (throws ParseError, also for a file that cannot be read).
  void AddFile(const std::filesystem::path& path);
  // Reads every *.lcm file of a folder, sorted by name (not recursive). Returns the file count.
  int AddDirectory(const std::filesystem::path& dir);

  // Resolves nested type names and computes every fingerprint. Throws ParseError for an unknown
  // nested type or a duplicate struct name.
  void Finalize();

  // Lookups (valid after Finalize()); nullptr when absent.
  const StructDef* FindByName(std::string_view full_name) const;
  const StructDef* FindByFingerprint(uint64_t fingerprint) const;
  // The fingerprint that starts every encoded message of `type`, as getHash() returns it.
  uint64_t Fingerprint(const StructDef& type) const;

  // All types, sorted by full name.
  std::vector<const StructDef*> Types() const;
  bool empty() const { return structs_.empty(); }

 private:
  uint64_t ComputeFingerprint(const StructDef& type, std::vector<const StructDef*>& parents) const;

  std::vector<std::unique_ptr<StructDef>> structs_;
  std::map<std::string, const StructDef*, std::less<>> by_name_;
  std::map<uint64_t, const StructDef*> by_fingerprint_;
  std::map<const StructDef*, uint64_t> fingerprints_;
  std::map<const StructDef*, uint64_t> base_hashes_;
  bool finalized_ = false;
};

// lcm-gen's per-struct hash of member names, primitive type names and dimensions, before the
// nested types are folded in. Exposed for tests.
uint64_t BaseHash(const StructDef& type);

}  // namespace quadsag::lcmreflect
