#include "quadsag/behavior/blackboard.hpp"

namespace quadsag::behavior {

void Blackboard::AddRemap(std::string key, std::string parent_key) {
  remaps_.emplace_back(std::move(key), std::move(parent_key));
}

void Blackboard::AddLiteral(std::string key, std::string text, int line) {
  literals_.push_back(Literal{std::move(key), std::move(text), line});
}

std::pair<const Blackboard*, std::string_view> Blackboard::Resolve(std::string_view key) const {
  const Blackboard* bb = this;
  for (;;) {
    const Blackboard* next = nullptr;
    std::string_view next_key = key;
    for (const auto& [local, parent_key] : bb->remaps_) {
      if (local == key) {
        next = bb->parent_;
        next_key = parent_key;
        break;
      }
    }
    if (next == nullptr && bb->autoremap_ && bb->parent_ != nullptr && !key.empty() &&
        key[0] != '_') {
      bool literal = false;
      for (const auto& l : bb->literals_) literal |= (l.key == key);
      if (!literal) next = bb->parent_;
    }
    if (next == nullptr) return {bb, key};
    bb = next;
    key = next_key;
  }
}

const Blackboard::Local* Blackboard::FindLocal(std::string_view key) const {
  for (const auto& l : entries_)
    if (l.key == key) return &l;
  return nullptr;
}

EntryBase* Blackboard::GetOrCreate(std::string_view key,
                                   const std::shared_ptr<const TypeInfo>& type_ptr,
                                   std::string* error) {
  const TypeInfo& type = *type_ptr;
  auto [const_owner, owner_key] = Resolve(key);
  auto* owner = const_cast<Blackboard*>(const_owner);
  if (const Local* l = owner->FindLocal(owner_key)) {
    if (l->entry->type() != type.id) {
      if (error) {
        *error = "blackboard entry '" + std::string(owner_key) + "' has type " + l->type->name +
                 ", not " + type.name;
      }
      return nullptr;
    }
    return l->entry.get();
  }
  Local local{std::string(owner_key), type_ptr, type.make_entry()};
  for (const auto& lit : owner->literals_) {
    if (lit.key != owner_key) continue;
    std::string why;
    if (!type.parse(lit.text, local.entry.get(), &why)) {
      if (error) {
        *error = "line " + std::to_string(lit.line) + ": value '" + lit.text + "' for '" + lit.key +
                 "' does not convert to " + type.name + ": " + why;
      }
      return nullptr;
    }
  }
  EntryBase* result = local.entry.get();
  owner->entries_.push_back(std::move(local));
  return result;
}

EntryBase* Blackboard::Find(std::string_view key) {
  return const_cast<EntryBase*>(static_cast<const Blackboard*>(this)->Find(key));
}

const EntryBase* Blackboard::Find(std::string_view key) const {
  auto [owner, owner_key] = Resolve(key);
  const Local* l = owner->FindLocal(owner_key);
  return l ? l->entry.get() : nullptr;
}

std::shared_ptr<const TypeInfo> Blackboard::TypeOf(std::string_view key) const {
  auto [owner, owner_key] = Resolve(key);
  const Local* l = owner->FindLocal(owner_key);
  return l ? l->type : nullptr;
}

std::vector<std::string> Blackboard::DescribeEntries() const {
  std::vector<std::string> lines;
  for (const auto& l : entries_)
    lines.push_back(l.key + " (" + l.type->name + ") = " + l.entry->Format());
  return lines;
}

}  // namespace quadsag::behavior
