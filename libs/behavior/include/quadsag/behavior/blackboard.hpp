#pragma once
// Typed key-value storage shared by the nodes of one tree (or one subtree instance).
//
// Entries are created while a tree is loaded, with the type of the first port bound to them;
// a later port of another type is a load error. A subtree instance has its own blackboard whose
// keys can be remapped to keys of the parent (port remapping, or _autoremap="true" for every key
// not starting with '_'), or preset from a literal on the <SubTree> element.
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "quadsag/behavior/basic_types.hpp"

namespace quadsag::behavior {

class Blackboard {
 public:
  explicit Blackboard(Blackboard* parent = nullptr) : parent_(parent) {}
  Blackboard(const Blackboard&) = delete;
  Blackboard& operator=(const Blackboard&) = delete;

  // --- Set-up (load time) ---
  void AddRemap(std::string key, std::string parent_key);
  void AddLiteral(std::string key, std::string text, int line);
  void SetAutoRemap(bool on) { autoremap_ = on; }

  // Finds or creates the entry behind key (following remaps) with the given type. On a type
  // clash or a literal that does not convert, returns null and sets *error.
  EntryBase* GetOrCreate(std::string_view key, const std::shared_ptr<const TypeInfo>& type,
                         std::string* error);
  // Finds an existing entry (following remaps), or null.
  EntryBase* Find(std::string_view key);
  const EntryBase* Find(std::string_view key) const;
  // The type of an existing entry, or null.
  std::shared_ptr<const TypeInfo> TypeOf(std::string_view key) const;

  // --- Typed access (no allocation; usable every tick) ---
  template <class T>
  const T* Get(std::string_view key) const {
    const EntryBase* e = Find(key);
    if (e == nullptr || e->type() != TypeIdOf<T>() || !e->written()) return nullptr;
    return &static_cast<const Entry<T>*>(e)->value();
  }
  // False when the key does not exist, has another type, or a string is too long.
  template <class T>
  bool Set(std::string_view key, const T& value) {
    EntryBase* e = Find(key);
    if (e == nullptr || e->type() != TypeIdOf<T>()) return false;
    return static_cast<Entry<T>*>(e)->Set(value);
  }
  bool SetString(std::string_view key, std::string_view value) {
    EntryBase* e = Find(key);
    if (e == nullptr || e->type() != TypeIdOf<std::string>()) return false;
    return static_cast<Entry<std::string>*>(e)->SetString(value);
  }

  // "key (type) = value" for each local entry, in creation order, for dumps.
  std::vector<std::string> DescribeEntries() const;

 private:
  struct Local {
    std::string key;
    std::shared_ptr<const TypeInfo> type;
    std::unique_ptr<EntryBase> entry;
  };
  struct Literal {
    std::string key;
    std::string text;
    int line;
  };
  // Where key lives: (blackboard, key there).
  std::pair<const Blackboard*, std::string_view> Resolve(std::string_view key) const;
  const Local* FindLocal(std::string_view key) const;

  Blackboard* parent_;
  bool autoremap_ = false;
  std::vector<std::pair<std::string, std::string>> remaps_;
  std::vector<Literal> literals_;
  std::vector<Local> entries_;
};

}  // namespace quadsag::behavior
