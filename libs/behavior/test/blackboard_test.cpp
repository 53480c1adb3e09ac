// Typed blackboard, port conversion, user types, remapping through subtrees, _autoremap.
#include <gtest/gtest.h>

#include "test_nodes.hpp"

namespace quadsag::behavior {

enum class Color { kRed, kGreen };
inline constexpr EnumName<Color> kColorNames[] = {{"red", Color::kRed}, {"green", Color::kGreen}};
template <>
struct Convert<Color> {
  static constexpr const char* kName = "Color";
  static bool FromString(std::string_view t, Color* out, std::string* e) {
    return EnumFromString(kColorNames, kName, t, out, e);
  }
  static std::string ToString(Color c) { return EnumToString(kColorNames, c); }
};

namespace testing {
namespace {

class IsGreen : public ConditionNode {
 public:
  using ConditionNode::ConditionNode;
  static PortList ProvidedPorts() { return {InputPort<Color>("color", Color::kRed, "")}; }

 protected:
  NodeStatus Check() override {
    Color c = Color::kRed;
    if (!GetInput("color", &c)) return NodeStatus::kFailure;
    return c == Color::kGreen ? NodeStatus::kSuccess : NodeStatus::kFailure;
  }
};

class BlackboardTest : public BtTest {
 protected:
  BlackboardTest() { factory.Register<IsGreen>("IsGreen"); }
  std::string Doc(const std::string& main, const std::string& sub) {
    return "<root BTCPP_format=\"4\" main_tree_to_execute=\"Main\">\n"
           "<BehaviorTree ID=\"Main\">\n" +
           main +
           "\n</BehaviorTree>\n"
           "<BehaviorTree ID=\"Sub\">\n" +
           sub + "\n</BehaviorTree>\n</root>\n";
  }
  Tree LoadDoc(const std::string& doc) {
    Tree tree;
    std::string error;
    EXPECT_TRUE(factory.LoadFromText(doc, "t.xml", &tree, &error)) << error;
    return tree;
  }
};

TEST_F(BlackboardTest, EntriesAreTypedAndCreatedAtLoad) {
  Tree tree = Load("<CopyInt value=\"7\" out=\"{n}\"/>");
  ASSERT_NE(tree.blackboard().Find("n"), nullptr) << "created at load time";
  EXPECT_EQ(tree.blackboard().Get<int>("n"), nullptr) << "not written yet";
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(*tree.blackboard().Get<int>("n"), 7);
  EXPECT_EQ(tree.blackboard().Get<double>("n"), nullptr) << "wrong type";
  EXPECT_FALSE(tree.blackboard().Set<double>("n", 1.0));
  EXPECT_TRUE(tree.blackboard().Set<int>("n", 9));
  EXPECT_EQ(*tree.blackboard().Get<int>("n"), 9);
}

TEST_F(BlackboardTest, ReadingAnUnwrittenEntryFails) {
  Tree tree = Load("<CheckInt value=\"{never}\" expected=\"0\"/>");
  EXPECT_EQ(tree.Tick(0), F);
  EXPECT_EQ(tree.tick_errors(), 0) << "an unwritten entry is not a logic error";
}

TEST_F(BlackboardTest, TypeClashBetweenPortsIsALoadError) {
  EXPECT_EQ(LoadError(WrapTree("<Sequence>\n<CopyInt value=\"1\" out=\"{k}\"/>\n"
                               "<IsGreen color=\"{k}\"/>\n</Sequence>")),
            "t.xml:5: node 'IsGreen': port 'color': blackboard entry 'k' has type int, not Color");
}

TEST_F(BlackboardTest, UserEnumTypeConvertsAndReportsChoices) {
  Tree tree = Load("<IsGreen color=\"green\"/>");
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(LoadError(WrapTree("<IsGreen color=\"blue\"/>")),
            "t.xml:3: node 'IsGreen': port 'color' expects Color: 'blue' is not a Color (one of "
            "red green)");
}

TEST_F(BlackboardTest, SubTreeIsIsolatedUnlessRemapped) {
  Tree tree =
      LoadDoc(Doc("<Sequence><CopyInt value=\"1\" out=\"{hidden}\"/>"
                  "<SubTree ID=\"Sub\" result=\"{outer}\"/></Sequence>",
                  "<Sequence><CopyInt value=\"5\" out=\"{result}\"/>"
                  "<CopyInt value=\"2\" out=\"{hidden}\"/></Sequence>"));
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(*tree.blackboard().Get<int>("outer"), 5) << "remapped result -> outer";
  EXPECT_EQ(*tree.blackboard().Get<int>("hidden"), 1) << "the subtree's 'hidden' is its own";
  EXPECT_EQ(tree.blackboard().Find("result"), nullptr);
}

TEST_F(BlackboardTest, SubTreeLiteralRemapIsConvertedToThePortType) {
  Tree tree = LoadDoc(Doc("<SubTree ID=\"Sub\" want=\"3\" got=\"{x}\"/>",
                          "<CopyInt value=\"{want}\" out=\"{got}\"/>"));
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(*tree.blackboard().Get<int>("x"), 3);
  Tree t;
  std::string error;
  EXPECT_FALSE(factory.LoadFromText(Doc("<SubTree ID=\"Sub\" want=\"three\" got=\"{x}\"/>",
                                        "<CopyInt value=\"{want}\" out=\"{got}\"/>"),
                                    "t.xml", &t, &error));
  EXPECT_EQ(error,
            "t.xml:6: node 'CopyInt': port 'value': line 3: value 'three' for 'want' does not "
            "convert to int: 'three' is not an integer (in subtree 'Sub' instantiated at t.xml:3)");
}

TEST_F(BlackboardTest, AutoremapSharesEveryKeyButPrivateOnes) {
  Tree tree =
      LoadDoc(Doc("<Sequence><CopyInt value=\"4\" out=\"{in}\"/>"
                  "<SubTree ID=\"Sub\" _autoremap=\"true\"/></Sequence>",
                  "<Sequence><CopyInt value=\"{in}\" out=\"{out}\"/>"
                  "<CopyInt value=\"8\" out=\"{_private}\"/></Sequence>"));
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(*tree.blackboard().Get<int>("out"), 4);
  EXPECT_EQ(tree.blackboard().Find("_private"), nullptr);
}

TEST_F(BlackboardTest, NestedRemapsFollowTheChain) {
  std::string doc =
      "<root BTCPP_format=\"4\" main_tree_to_execute=\"Main\">"
      "<BehaviorTree ID=\"Main\"><SubTree ID=\"Mid\" a=\"{top}\"/></BehaviorTree>"
      "<BehaviorTree ID=\"Mid\"><SubTree ID=\"Leaf\" b=\"{a}\"/></BehaviorTree>"
      "<BehaviorTree ID=\"Leaf\"><CopyInt value=\"6\" out=\"{b}\"/></BehaviorTree></root>";
  Tree tree = LoadDoc(doc);
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(*tree.blackboard().Get<int>("top"), 6);
  EXPECT_EQ(tree.node(2).path(), "Main/Mid/Leaf/CopyInt");
}

TEST_F(BlackboardTest, StringsBeyondCapacityAreRefused) {
  Tree tree = Load("<SetBlackboard value=\"abc\" output_key=\"{s}\"/>");
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(*tree.blackboard().Get<std::string>("s"), "abc");
  EXPECT_FALSE(tree.blackboard().SetString("s", std::string(kBlackboardStringCapacity + 1, 'x')));
  EXPECT_TRUE(tree.blackboard().SetString("s", std::string(kBlackboardStringCapacity, 'x')));
}

TEST_F(BlackboardTest, SetBlackboardTakesTheEntryType) {
  Tree tree = Load(
      "<Sequence><SetBlackboard value=\"green\" output_key=\"{c}\"/>"
      "<IsGreen color=\"{c}\"/><SetBlackboard value=\"{c}\" output_key=\"{d}\"/></Sequence>");
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(*tree.blackboard().Get<Color>("d"), Color::kGreen);
  EXPECT_EQ(LoadError(WrapTree("<Sequence><SetBlackboard value=\"blue\" output_key=\"{c}\"/>"
                               "<IsGreen color=\"{c}\"/></Sequence>")),
            "t.xml:3: node 'SetBlackboard': port 'value' expects Color (the type of its blackboard "
            "entry): 'blue' is not a Color (one of red green)");
}

}  // namespace
}  // namespace testing
}  // namespace quadsag::behavior
