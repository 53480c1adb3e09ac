#include "quadsag/behavior/factory.hpp"

#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "quadsag/behavior/builtin_nodes.hpp"
#include "quadsag/behavior/xml.hpp"

namespace quadsag::behavior {
namespace {

class LoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SimpleCondition : public ConditionNode {
 public:
  SimpleCondition(const NodeConfig& c, std::function<NodeStatus()> fn)
      : ConditionNode(c), fn_(std::move(fn)) {}

 protected:
  NodeStatus Check() override { return fn_(); }

 private:
  std::function<NodeStatus()> fn_;
};

class SimpleAction : public ActionNode {
 public:
  SimpleAction(const NodeConfig& c, std::function<NodeStatus()> fn)
      : ActionNode(c), fn_(std::move(fn)) {}

 protected:
  NodeStatus Tick() override { return fn_(); }

 private:
  std::function<NodeStatus()> fn_;
};

// "{key}" -> key ("{=}" -> the port name); false for a literal.
bool BlackboardKey(const std::string& text, const std::string& port, std::string* key) {
  if (text.size() < 3 || text.front() != '{' || text.back() != '}') return false;
  *key = text.substr(1, text.size() - 2);
  if (*key == "=") *key = port;
  return true;
}

std::string Quote(const std::string& s) {
  return "'" + s + "'";
}

std::string EscapeXml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

bool IsExplicitForm(const std::string& element) {
  return element == "Action" || element == "Condition" || element == "Control" ||
         element == "Decorator";
}

NodeKind KindOfModelElement(const std::string& element, bool* ok) {
  *ok = true;
  if (element == "Action") return NodeKind::kAction;
  if (element == "Condition") return NodeKind::kCondition;
  if (element == "Control") return NodeKind::kControl;
  if (element == "Decorator") return NodeKind::kDecorator;
  if (element == "SubTree") return NodeKind::kSubTree;
  *ok = false;
  return NodeKind::kAction;
}

}  // namespace

// Builds one Tree from a parsed document. Throws LoadError("<source>:<line>: <what>").
class TreeBuilder {
 public:
  TreeBuilder(const NodeFactory& factory,
              const std::map<std::string, const XmlElement*, std::less<>>& trees,
              const std::string& source, Tree* tree)
      : factory_(factory), trees_(trees), source_(source), tree_(tree) {}

  void Build(const std::string& main_id) {
    tree_->id_ = main_id;
    tree_->blackboards_.push_back(std::make_unique<Blackboard>());
    // The context is sized after the nodes exist; nodes keep a pointer to it.
    tree_->context_ = std::make_unique<TickContext>(0);
    stack_.push_back(main_id);
    const XmlElement& body = *trees_.at(main_id)->children.front();
    tree_->root_ = BuildNode(body, tree_->blackboards_.front().get(), main_id, InstanceName(body));
    stack_.pop_back();
    ResolveAnyTypedPorts();
    // Per tick a node changes status a few times (Repeat/Retry loop synchronously): size
    // generously and count anything beyond.
    const std::size_t capacity = 16 * tree_->nodes_.size() + 64;
    auto context = std::make_unique<TickContext>(capacity);
    for (auto& n : tree_->nodes_) n->SetContext(context.get());
    tree_->context_ = std::move(context);
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& what) const {
    throw LoadError(source_ + ":" + std::to_string(line) + ": " + what);
  }

  std::string InstanceName(const XmlElement& el) const {
    if (const XmlAttribute* a = el.FindAttribute("name"); a && !a->value.empty()) return a->value;
    if (IsExplicitForm(el.name) || el.name == "SubTree") {
      if (const XmlAttribute* a = el.FindAttribute("ID")) return a->value;
    }
    return el.name;
  }

  TreeNode* BuildNode(const XmlElement& el, Blackboard* bb, const std::string& parent_path,
                      const std::string& instance_name) {
    const std::string path = parent_path + "/" + instance_name;
    if (el.name == "SubTree") return BuildSubTree(el, bb, path, instance_name);

    std::string id = el.name;
    if (IsExplicitForm(el.name)) {
      const XmlAttribute* a = el.FindAttribute("ID");
      if (a == nullptr) Fail(el.line, "<" + el.name + "> needs an ID attribute");
      id = a->value;
    }
    const auto it = factory_.registry_.find(id);
    if (it == factory_.registry_.end()) {
      if (trees_.count(id)) {
        Fail(el.line, "unknown node " + Quote(id) +
                          " (a BehaviorTree of that ID exists: use "
                          "<SubTree ID=\"" +
                          id + "\"/>)");
      }
      Fail(el.line, "unknown node " + Quote(id) + " (not registered)");
    }
    const NodeManifest& m = it->second.manifest;
    if (IsExplicitForm(el.name)) {
      bool ok = false;
      if (KindOfModelElement(el.name, &ok) != m.kind) {
        Fail(el.line, "node " + Quote(id) + " is a " + ToString(m.kind) + ", not a " + el.name);
      }
    }
    const std::string label =
        "node " + Quote(instance_name) + (instance_name != id ? " (" + id + ")" : std::string());

    // Attributes must be ports (or name/ID).
    for (const XmlAttribute& a : el.attributes) {
      if (a.name == "name" || (a.name == "ID" && IsExplicitForm(el.name))) continue;
      bool known = false;
      for (const PortInfo& p : m.ports) known |= (p.name == a.name);
      if (!known) {
        std::string list;
        for (const PortInfo& p : m.ports) list += (list.empty() ? "" : ", ") + p.name;
        Fail(a.line, label + ": unknown port " + Quote(a.name) +
                         (list.empty() ? " (it has no ports)" : " (ports: " + list + ")"));
      }
    }

    NodeConfig config{instance_name, id};
    std::unique_ptr<TreeNode> node = it->second.builder(config);
    if (tree_->nodes_.size() >= std::numeric_limits<uint16_t>::max()) {
      Fail(el.line, "tree has more than 65535 nodes");
    }
    const auto uid = static_cast<uint16_t>(tree_->nodes_.size());
    TreeNode* raw = node.get();
    tree_->nodes_.push_back(std::move(node));

    std::vector<PortBinding> bindings;
    bool has_any_typed = false;
    for (const PortInfo& p : m.ports) {
      PortBinding b;
      b.info = p;
      const XmlAttribute* a = el.FindAttribute(p.name);
      const int line = a ? a->line : el.line;
      std::optional<std::string> text;
      if (a)
        text = a->value;
      else if (p.default_text)
        text = p.default_text;
      if (!text) {
        if (p.direction != PortDirection::kOutput) {
          Fail(el.line,
               label + ": missing required " + ToString(p.direction) + " port " + Quote(p.name));
        }
        bindings.push_back(std::move(b));
        continue;
      }
      std::string key;
      const bool is_ref = BlackboardKey(*text, p.name, &key);
      if (!p.type) {  // any type: resolved once every typed port has created its entries
        has_any_typed = true;
        b.from_blackboard = is_ref;
        b.blackboard_key = is_ref ? key : *text;
        if (!is_ref && p.direction != PortDirection::kInput) {
          Fail(line, label + ": " + ToString(p.direction) + " port " + Quote(p.name) +
                         " needs a blackboard key like {key}, not " + Quote(*text));
        }
        bindings.push_back(std::move(b));
        continue;
      }
      if (is_ref) {
        if (key.empty()) Fail(line, label + ": port " + Quote(p.name) + ": empty blackboard key");
        std::string why;
        b.entry = bb->GetOrCreate(key, p.type, &why);
        if (b.entry == nullptr) Fail(line, label + ": port " + Quote(p.name) + ": " + why);
        b.from_blackboard = true;
        b.blackboard_key = key;
      } else {
        if (p.direction != PortDirection::kInput) {
          Fail(line, label + ": " + ToString(p.direction) + " port " + Quote(p.name) +
                         " needs a blackboard key like {key}, not " + Quote(*text));
        }
        b.constant = p.type->make_entry();
        std::string why;
        if (!p.type->parse(*text, b.constant.get(), &why)) {
          Fail(line, label + ": port " + Quote(p.name) + " expects " + p.type->name + ": " + why);
        }
        b.entry = b.constant.get();
      }
      bindings.push_back(std::move(b));
    }
    raw->Attach(tree_->context_.get(), uid, path, el.line, std::move(bindings));
    if (has_any_typed) deferred_.push_back(Deferred{raw, bb, el.line, label});

    // Children.
    const int n = static_cast<int>(el.children.size());
    if (n < m.min_children || (m.max_children >= 0 && n > m.max_children)) {
      std::string want;
      if (m.min_children == m.max_children) {
        want = "exactly " + std::to_string(m.min_children);
      } else if (m.max_children < 0) {
        want = "at least " + std::to_string(m.min_children);
      } else {
        want = std::to_string(m.min_children) + " to " + std::to_string(m.max_children);
      }
      Fail(el.line, label + " needs " + want + " child" + (m.max_children == 1 ? "" : "ren") +
                        ", has " + std::to_string(n));
    }
    std::map<std::string, int> seen;
    for (const auto& child_el : el.children) {
      std::string child_name = InstanceName(*child_el);
      if (const int k = ++seen[child_name]; k > 1) child_name += "#" + std::to_string(k);
      TreeNode* child = BuildNode(*child_el, bb, path, child_name);
      if (auto* c = dynamic_cast<ControlNode*>(raw))
        c->AddChild(child);
      else if (auto* d = dynamic_cast<DecoratorNode*>(raw))
        d->SetChild(child);
    }
    raw->Finalize();
    return raw;
  }

  TreeNode* BuildSubTree(const XmlElement& el, Blackboard* parent_bb, const std::string& path,
                         const std::string& instance_name) {
    const XmlAttribute* id_attr = el.FindAttribute("ID");
    if (id_attr == nullptr) Fail(el.line, "<SubTree> needs an ID attribute");
    const std::string& id = id_attr->value;
    const auto it = trees_.find(id);
    if (it == trees_.end()) Fail(el.line, "unknown subtree " + Quote(id));
    for (const std::string& s : stack_) {
      if (s == id) {
        std::string chain;
        for (const std::string& t : stack_) chain += t + " -> ";
        Fail(el.line, "subtree cycle: " + chain + id);
      }
    }
    if (!el.children.empty()) Fail(el.line, "<SubTree> cannot have children");

    tree_->blackboards_.push_back(std::make_unique<Blackboard>(parent_bb));
    Blackboard* bb = tree_->blackboards_.back().get();
    for (const XmlAttribute& a : el.attributes) {
      if (a.name == "ID" || a.name == "name") continue;
      if (a.name == "_autoremap") {
        bool on = false;
        std::string why;
        if (!Convert<bool>::FromString(a.value, &on, &why)) Fail(a.line, "_autoremap: " + why);
        bb->SetAutoRemap(on);
        continue;
      }
      if (!a.name.empty() && a.name[0] == '_') {
        Fail(a.line, "unsupported attribute " + Quote(a.name) + " on <SubTree>");
      }
      std::string key;
      if (BlackboardKey(a.value, a.name, &key))
        bb->AddRemap(a.name, key);
      else
        bb->AddLiteral(a.name, a.value, a.line);
    }

    auto node = std::make_unique<SubTreeNode>(NodeConfig{instance_name, "SubTree"});
    const auto uid = static_cast<uint16_t>(tree_->nodes_.size());
    SubTreeNode* raw = node.get();
    tree_->nodes_.push_back(std::move(node));
    raw->Attach(tree_->context_.get(), uid, path, el.line, {});

    stack_.push_back(id);
    const XmlElement& body = *it->second->children.front();
    try {
      raw->SetChild(BuildNode(body, bb, path, InstanceName(body)));
    } catch (const LoadError& e) {
      // Say through which <SubTree> the failing definition was reached.
      throw LoadError(std::string(e.what()) + " (in subtree " + Quote(id) + " instantiated at " +
                      source_ + ":" + std::to_string(el.line) + ")");
    }
    stack_.pop_back();
    return raw;
  }

  void ResolveAnyTypedPorts() {
    static const auto kStringType = std::make_shared<const TypeInfo>(MakeTypeInfo<std::string>());
    for (const Deferred& d : deferred_) {
      auto& ports = d.node->mutable_ports();
      // The type comes from the first port bound to an entry some typed port created.
      std::shared_ptr<const TypeInfo> type;
      for (const PortBinding& b : ports) {
        if (!b.info.type && b.from_blackboard && !type) type = d.bb->TypeOf(b.blackboard_key);
      }
      if (!type) type = kStringType;
      for (PortBinding& b : ports) {
        if (b.info.type || b.blackboard_key.empty()) continue;
        if (b.from_blackboard) {
          std::string why;
          b.entry = d.bb->GetOrCreate(b.blackboard_key, type, &why);
          if (b.entry == nullptr)
            Fail(d.line, d.label + ": port " + Quote(b.info.name) + ": " + why);
        } else {
          b.constant = type->make_entry();
          std::string why;
          if (!type->parse(b.blackboard_key, b.constant.get(), &why)) {
            Fail(d.line, d.label + ": port " + Quote(b.info.name) + " expects " + type->name +
                             " (the type of its blackboard entry): " + why);
          }
          b.entry = b.constant.get();
        }
      }
    }
  }

  struct Deferred {
    TreeNode* node;
    Blackboard* bb;
    int line;
    std::string label;
  };
  const NodeFactory& factory_;
  const std::map<std::string, const XmlElement*, std::less<>>& trees_;
  const std::string& source_;
  Tree* tree_;
  std::vector<std::string> stack_;
  std::vector<Deferred> deferred_;
};

NodeFactory::NodeFactory() {
  registering_builtins_ = true;
  Register<Sequence>("Sequence");
  Register<SequenceWithMemory>("SequenceWithMemory");
  Register<ReactiveSequence>("ReactiveSequence");
  Register<Fallback>("Fallback");
  Register<ReactiveFallback>("ReactiveFallback");
  Register<Parallel>("Parallel");
  Register<IfThenElse>("IfThenElse");
  Register<WhileDoElse>("WhileDoElse");
  Register<Inverter>("Inverter");
  Register<ForceSuccess>("ForceSuccess");
  Register<ForceFailure>("ForceFailure");
  Register<Repeat>("Repeat");
  Register<RetryUntilSuccessful>("RetryUntilSuccessful");
  Register<KeepRunningUntilFailure>("KeepRunningUntilFailure");
  Register<Timeout>("Timeout");
  Register<Delay>("Delay");
  Register<RunOnce>("RunOnce");
  Register<AlwaysSuccess>("AlwaysSuccess");
  Register<AlwaysFailure>("AlwaysFailure");
  Register<SetBlackboard>("SetBlackboard");
  registering_builtins_ = false;
}

void NodeFactory::RegisterBuilder(NodeManifest manifest, NodeBuilder builder) {
  if (manifest.id.empty() || manifest.id == "SubTree" || IsExplicitForm(manifest.id) ||
      manifest.id == "BehaviorTree" || manifest.id == "root") {
    throw std::invalid_argument("node ID '" + manifest.id + "' is reserved");
  }
  if (registry_.count(manifest.id)) {
    throw std::invalid_argument("node ID '" + manifest.id + "' is already registered");
  }
  std::string id = manifest.id;
  registry_.emplace(std::move(id),
                    Registration{std::move(manifest), std::move(builder), registering_builtins_});
}

void NodeFactory::RegisterSimpleCondition(const std::string& id, std::function<NodeStatus()> check,
                                          PortList ports) {
  NodeManifest m{id, NodeKind::kCondition, std::move(ports), 0, 0};
  RegisterBuilder(std::move(m), [check](const NodeConfig& c) -> std::unique_ptr<TreeNode> {
    return std::make_unique<SimpleCondition>(c, check);
  });
}

void NodeFactory::RegisterSimpleAction(const std::string& id, std::function<NodeStatus()> tick,
                                       PortList ports) {
  NodeManifest m{id, NodeKind::kAction, std::move(ports), 0, 0};
  RegisterBuilder(std::move(m), [tick](const NodeConfig& c) -> std::unique_ptr<TreeNode> {
    return std::make_unique<SimpleAction>(c, tick);
  });
}

const NodeManifest* NodeFactory::Find(std::string_view id) const {
  const auto it = registry_.find(id);
  return it == registry_.end() ? nullptr : &it->second.manifest;
}

namespace {

void CheckTreeNodesModel(const NodeFactory& factory, const XmlElement& model,
                         const std::map<std::string, const XmlElement*, std::less<>>& trees,
                         const std::string& source) {
  auto fail = [&](int line, const std::string& what) {
    throw LoadError(source + ":" + std::to_string(line) + ": TreeNodesModel: " + what);
  };
  for (const auto& el : model.children) {
    bool ok = false;
    const NodeKind kind = KindOfModelElement(el->name, &ok);
    if (!ok) fail(el->line, "unexpected element <" + el->name + ">");
    const XmlAttribute* id = el->FindAttribute("ID");
    if (id == nullptr) fail(el->line, "<" + el->name + "> needs an ID attribute");
    if (kind == NodeKind::kSubTree) {
      if (!trees.count(id->value)) fail(el->line, "no BehaviorTree " + Quote(id->value));
      continue;  // subtree ports are remappings, not checked against a registry
    }
    const NodeManifest* m = factory.Find(id->value);
    if (m == nullptr) fail(el->line, Quote(id->value) + " is not a registered node");
    if (m->kind != kind) {
      fail(el->line,
           Quote(id->value) + " is registered as " + ToString(m->kind) + ", not " + el->name);
    }
    for (const auto& port_el : el->children) {
      PortDirection dir = PortDirection::kInput;
      if (port_el->name == "input_port")
        dir = PortDirection::kInput;
      else if (port_el->name == "output_port")
        dir = PortDirection::kOutput;
      else if (port_el->name == "inout_port")
        dir = PortDirection::kInOut;
      else
        fail(port_el->line, "unexpected element <" + port_el->name + "> in " + id->value);
      const XmlAttribute* pname = port_el->FindAttribute("name");
      if (pname == nullptr) fail(port_el->line, "<" + port_el->name + "> needs a name");
      const PortInfo* found = nullptr;
      for (const PortInfo& p : m->ports)
        if (p.name == pname->value) found = &p;
      if (found == nullptr) {
        fail(port_el->line, "node " + Quote(id->value) + " has no port " + Quote(pname->value));
      }
      if (found->direction != dir) {
        fail(port_el->line, "port " + Quote(pname->value) + " of " + Quote(id->value) + " is an " +
                                ToString(found->direction) + " port, not " + ToString(dir));
      }
    }
  }
}

}  // namespace

bool NodeFactory::LoadFromText(std::string_view xml, const std::string& source, Tree* tree,
                               std::string* error) const {
  std::string parse_error;
  std::unique_ptr<XmlElement> doc = ParseXml(xml, source, &parse_error);
  if (!doc) {
    if (error) *error = parse_error;
    return false;
  }
  try {
    auto fail = [&](int line, const std::string& what) {
      throw LoadError(source + ":" + std::to_string(line) + ": " + what);
    };
    if (doc->name != "root")
      fail(doc->line, "root element must be <root>, not <" + doc->name + ">");
    const XmlAttribute* format = doc->FindAttribute("BTCPP_format");
    if (format == nullptr) fail(doc->line, "<root> needs BTCPP_format=\"4\"");
    if (format->value != "4") {
      fail(format->line, "unsupported BTCPP_format " + Quote(format->value) + " (only 4)");
    }
    for (const XmlAttribute& a : doc->attributes) {
      if (a.name != "BTCPP_format" && a.name != "main_tree_to_execute") {
        fail(a.line, "unknown attribute " + Quote(a.name) + " on <root>");
      }
    }
    std::map<std::string, const XmlElement*, std::less<>> trees;
    std::vector<const XmlElement*> models;
    std::string first_tree;
    for (const auto& el : doc->children) {
      if (el->name == "TreeNodesModel") {
        models.push_back(el.get());
        continue;
      }
      if (el->name != "BehaviorTree") {
        fail(el->line, "unexpected element <" + el->name +
                           "> in <root> (only BehaviorTree and "
                           "TreeNodesModel are supported)");
      }
      const XmlAttribute* id = el->FindAttribute("ID");
      if (id == nullptr || id->value.empty()) fail(el->line, "<BehaviorTree> needs an ID");
      for (const XmlAttribute& a : el->attributes) {
        if (a.name != "ID" && a.name != "_description") {
          fail(a.line, "unknown attribute " + Quote(a.name) + " on <BehaviorTree>");
        }
      }
      if (el->children.size() != 1) {
        fail(el->line, "BehaviorTree " + Quote(id->value) +
                           " must have exactly one root node, has " +
                           std::to_string(el->children.size()));
      }
      if (!trees.emplace(id->value, el.get()).second) {
        fail(el->line, "duplicate BehaviorTree ID " + Quote(id->value));
      }
      if (first_tree.empty()) first_tree = id->value;
    }
    for (const XmlElement* m : models) CheckTreeNodesModel(*this, *m, trees, source);
    std::string main_id;
    if (const XmlAttribute* main = doc->FindAttribute("main_tree_to_execute")) {
      if (!trees.count(main->value)) {
        fail(main->line, "main_tree_to_execute " + Quote(main->value) + " is not a BehaviorTree");
      }
      main_id = main->value;
    } else if (trees.size() == 1) {
      main_id = first_tree;
    } else {
      fail(doc->line, trees.empty() ? "no <BehaviorTree> in the document"
                                    : "several BehaviorTrees and no main_tree_to_execute");
    }
    Tree built;
    TreeBuilder(*this, trees, source, &built).Build(main_id);
    *tree = std::move(built);
    return true;
  } catch (const LoadError& e) {
    if (error) *error = e.what();
    return false;
  }
}

bool NodeFactory::LoadFromFile(const std::string& path, Tree* tree, std::string* error) const {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = path + ": cannot open file";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return LoadFromText(text.str(), path, tree, error);
}

std::string NodeFactory::TreeNodesModelXml() const {
  std::string out = "  <TreeNodesModel>\n";
  for (const auto& [id, r] : registry_) {
    if (r.builtin) continue;
    const char* element = ToString(r.manifest.kind);
    out += std::string("    <") + element + " ID=\"" + id + "\"";
    if (r.manifest.ports.empty()) {
      out += "/>\n";
      continue;
    }
    out += ">\n";
    for (const PortInfo& p : r.manifest.ports) {
      out += std::string("      <") + ToString(p.direction) + "_port name=\"" + p.name + "\"";
      if (p.type) out += " type=\"" + p.type->name + "\"";
      if (p.default_text) out += " default=\"" + EscapeXml(*p.default_text) + "\"";
      out += p.description.empty()
                 ? "/>\n"
                 : ">" + EscapeXml(p.description) + "</" + ToString(p.direction) + "_port>\n";
    }
    out += std::string("    </") + element + ">\n";
  }
  out += "  </TreeNodesModel>\n";
  return out;
}

}  // namespace quadsag::behavior
