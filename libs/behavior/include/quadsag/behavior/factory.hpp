#pragma once
// Node registry and the XML loader (BehaviorTree.CPP v4 format).
//
//   NodeFactory factory;                       // has all builtin nodes
//   factory.Register<MyAction>("MyAction");    // MyAction(const NodeConfig&, extra args...)
//   Tree tree;
//   if (!factory.LoadFromFile("tree.xml", &tree, &error)) ...   // error: "file:line: what"
//
// A node class provides `static PortList ProvidedPorts()` and derives from one of the bases in
// tree_node.hpp (which fixes its kind and allowed number of children).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "quadsag/behavior/tree.hpp"

namespace quadsag::behavior {

struct NodeManifest {
  std::string id;
  NodeKind kind = NodeKind::kAction;
  PortList ports;
  int min_children = 0;
  int max_children = 0;  // -1: unbounded
};

using NodeBuilder = std::function<std::unique_ptr<TreeNode>(const NodeConfig&)>;

class NodeFactory {
 public:
  NodeFactory();  // registers the builtin nodes

  // Registers T under id; T is constructed as T(config, args...). Throws std::invalid_argument
  // on a duplicate id (a programming error).
  template <class T, class... Args>
  void Register(const std::string& id, Args... args) {
    NodeManifest m;
    m.id = id;
    m.kind = T::kKind;
    m.ports = T::ProvidedPorts();
    m.min_children = T::kMinChildren;
    m.max_children = T::kMaxChildren;
    RegisterBuilder(std::move(m), [args...](const NodeConfig& c) -> std::unique_ptr<TreeNode> {
      return std::make_unique<T>(c, args...);
    });
  }
  void RegisterBuilder(NodeManifest manifest, NodeBuilder builder);

  // Leaves from a function (called with the node, for port access through the helpers below).
  void RegisterSimpleCondition(const std::string& id, std::function<NodeStatus()> check,
                               PortList ports = {});
  void RegisterSimpleAction(const std::string& id, std::function<NodeStatus()> tick,
                            PortList ports = {});

  const NodeManifest* Find(std::string_view id) const;

  bool LoadFromText(std::string_view xml, const std::string& source, Tree* tree,
                    std::string* error) const;
  bool LoadFromFile(const std::string& path, Tree* tree, std::string* error) const;

  // <TreeNodesModel> of every non-builtin node, for Groot2's palette.
  std::string TreeNodesModelXml() const;

 private:
  friend class TreeBuilder;
  struct Registration {
    NodeManifest manifest;
    NodeBuilder builder;
    bool builtin = false;
  };
  std::map<std::string, Registration, std::less<>> registry_;
  bool registering_builtins_ = false;
};

}  // namespace quadsag::behavior
