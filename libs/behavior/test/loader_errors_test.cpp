// XML loading errors: exact messages with line numbers.
#include <gtest/gtest.h>

#include "test_nodes.hpp"

namespace quadsag::behavior::testing {
namespace {

class LoaderErrorTest : public BtTest {};

TEST_F(LoaderErrorTest, UnknownNode) {
  EXPECT_EQ(LoadError(WrapTree("<Sequence>\n  <Foo/>\n</Sequence>")),
            "t.xml:4: unknown node 'Foo' (not registered)");
}

TEST_F(LoaderErrorTest, MissingRequiredPort) {
  EXPECT_EQ(LoadError(WrapTree("<Repeat>\n<AlwaysSuccess/></Repeat>")),
            "t.xml:3: node 'Repeat': missing required input port 'num_cycles'");
}

TEST_F(LoaderErrorTest, UnknownPort) {
  EXPECT_EQ(LoadError(WrapTree("<Repeat name=\"r\"\n num_cycle=\"2\"><AlwaysSuccess/></Repeat>")),
            "t.xml:4: node 'r' (Repeat): unknown port 'num_cycle' (ports: num_cycles)");
  EXPECT_EQ(LoadError(WrapTree("<AlwaysSuccess foo=\"1\"/>")),
            "t.xml:3: node 'AlwaysSuccess': unknown port 'foo' (it has no ports)");
}

TEST_F(LoaderErrorTest, ValueDoesNotConvert) {
  EXPECT_EQ(LoadError(WrapTree("<Repeat num_cycles=\"three\"><AlwaysSuccess/></Repeat>")),
            "t.xml:3: node 'Repeat': port 'num_cycles' expects int: 'three' is not an integer");
  EXPECT_EQ(LoadError(WrapTree("<RunOnce then_skip=\"yes\"><AlwaysSuccess/></RunOnce>")),
            "t.xml:3: node 'RunOnce': port 'then_skip' expects bool: 'yes' is not a bool "
            "(true/false)");
  EXPECT_EQ(LoadError(WrapTree("<Timeout msec=\"99999999999\"><AlwaysSuccess/></Timeout>")),
            "t.xml:3: node 'Timeout': port 'msec' expects int: '99999999999' is not an integer "
            "in range");
}

TEST_F(LoaderErrorTest, OutputPortNeedsBlackboardKey) {
  EXPECT_EQ(
      LoadError(WrapTree("<CopyInt value=\"1\" out=\"5\"/>")),
      "t.xml:3: node 'CopyInt': output port 'out' needs a blackboard key like {key}, not '5'");
}

TEST_F(LoaderErrorTest, WrongNumberOfChildren) {
  EXPECT_EQ(LoadError(WrapTree("<Inverter><AlwaysSuccess/><AlwaysSuccess/></Inverter>")),
            "t.xml:3: node 'Inverter' needs exactly 1 child, has 2");
  EXPECT_EQ(LoadError(WrapTree("<Sequence/>")),
            "t.xml:3: node 'Sequence' needs at least 1 children, has 0");
  EXPECT_EQ(LoadError(WrapTree("<AlwaysSuccess><AlwaysSuccess/></AlwaysSuccess>")),
            "t.xml:3: node 'AlwaysSuccess' needs exactly 0 children, has 1");
  EXPECT_EQ(LoadError(WrapTree("<IfThenElse><AlwaysSuccess/></IfThenElse>")),
            "t.xml:3: node 'IfThenElse' needs 2 to 3 children, has 1");
}

TEST_F(LoaderErrorTest, SubTreeCycleAndMissingSubTree) {
  const std::string cycle =
      "<root BTCPP_format=\"4\" main_tree_to_execute=\"A\">\n"
      "<BehaviorTree ID=\"A\"><SubTree ID=\"B\"/></BehaviorTree>\n"
      "<BehaviorTree ID=\"B\">\n<Sequence><SubTree ID=\"A\"/></Sequence></BehaviorTree>\n"
      "</root>";
  EXPECT_EQ(LoadError(cycle),
            "t.xml:4: subtree cycle: A -> B -> A (in subtree 'B' instantiated at t.xml:2)");
  EXPECT_EQ(LoadError(WrapTree("<SubTree ID=\"Nope\"/>")), "t.xml:3: unknown subtree 'Nope'");
  EXPECT_EQ(
      LoadError(WrapTree("<Sub/>", "<BehaviorTree ID=\"Sub\"><AlwaysSuccess/></BehaviorTree>")),
      "t.xml:3: unknown node 'Sub' (a BehaviorTree of that ID exists: use <SubTree "
      "ID=\"Sub\"/>)");
}

TEST_F(LoaderErrorTest, RootAndTreeStructure) {
  EXPECT_EQ(LoadError("<root><BehaviorTree ID=\"T\"><AlwaysSuccess/></BehaviorTree></root>"),
            "t.xml:1: <root> needs BTCPP_format=\"4\"");
  EXPECT_EQ(LoadError("<root BTCPP_format=\"3\"/>"),
            "t.xml:1: unsupported BTCPP_format '3' (only 4)");
  EXPECT_EQ(LoadError("<tree/>"), "t.xml:1: root element must be <root>, not <tree>");
  EXPECT_EQ(LoadError("<root BTCPP_format=\"4\" main_tree_to_execute=\"X\">"
                      "<BehaviorTree ID=\"T\"><AlwaysSuccess/></BehaviorTree></root>"),
            "t.xml:1: main_tree_to_execute 'X' is not a BehaviorTree");
  EXPECT_EQ(LoadError("<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"T\"/>\n</root>"),
            "t.xml:2: BehaviorTree 'T' must have exactly one root node, has 0");
  EXPECT_EQ(LoadError("<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"T\"><AlwaysSuccess/>"
                      "</BehaviorTree>\n<BehaviorTree ID=\"T\"><AlwaysSuccess/></BehaviorTree>"
                      "</root>"),
            "t.xml:3: duplicate BehaviorTree ID 'T'");
  EXPECT_EQ(LoadError("<root BTCPP_format=\"4\">\n<include path=\"x.xml\"/></root>"),
            "t.xml:2: unexpected element <include> in <root> (only BehaviorTree and "
            "TreeNodesModel are supported)");
}

TEST_F(LoaderErrorTest, TreeNodesModelIsCheckedAgainstTheRegistry) {
  const std::string body = "<Act name=\"a\"/>";
  Tree ok = Load(body,
                 "<TreeNodesModel>\n<Action ID=\"CopyInt\"><input_port name=\"value\" "
                 "type=\"int\">what</input_port><output_port name=\"out\"/></Action>\n"
                 "<Condition ID=\"Cond\"/>\n</TreeNodesModel>\n");
  EXPECT_TRUE(ok.loaded());
  EXPECT_EQ(LoadError(WrapTree(body,
                               "<TreeNodesModel>\n<Action ID=\"Missing\"/>\n"
                               "</TreeNodesModel>\n")),
            "t.xml:6: TreeNodesModel: 'Missing' is not a registered node");
  EXPECT_EQ(LoadError(WrapTree(body,
                               "<TreeNodesModel>\n<Action ID=\"Cond\"/>\n"
                               "</TreeNodesModel>\n")),
            "t.xml:6: TreeNodesModel: 'Cond' is registered as Condition, not Action");
  EXPECT_EQ(LoadError(WrapTree(body,
                               "<TreeNodesModel>\n<Action ID=\"CopyInt\">\n"
                               "<input_port name=\"out\"/></Action>\n</TreeNodesModel>\n")),
            "t.xml:7: TreeNodesModel: port 'out' of 'CopyInt' is an output port, not input");
  EXPECT_EQ(LoadError(WrapTree(body,
                               "<TreeNodesModel>\n<Action ID=\"CopyInt\">\n"
                               "<input_port name=\"x\"/></Action>\n</TreeNodesModel>\n")),
            "t.xml:7: TreeNodesModel: node 'CopyInt' has no port 'x'");
}

TEST_F(LoaderErrorTest, ExplicitFormIsAccepted) {
  Tree tree = Load(
      "<Control ID=\"Sequence\" name=\"s\"><Action ID=\"CopyInt\" value=\"2\" out=\"{v}\"/>"
      "<Condition ID=\"CheckInt\" value=\"{v}\" expected=\"2\"/></Control>");
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(LoadError(WrapTree("<Condition ID=\"Act\"/>")),
            "t.xml:3: node 'Act' is a Action, not a Condition");
}

TEST_F(LoaderErrorTest, XmlSyntaxErrorsCarryLines) {
  EXPECT_EQ(LoadError("<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"T\">\n<Sequence>\n"
                      "</BehaviorTree></root>"),
            "t.xml:4: closing tag </BehaviorTree> does not match <Sequence> opened on line 3");
}

TEST_F(LoaderErrorTest, FileErrors) {
  Tree tree;
  std::string error;
  EXPECT_FALSE(factory.LoadFromFile("/nonexistent/tree.xml", &tree, &error));
  EXPECT_EQ(error, "/nonexistent/tree.xml: cannot open file");
}

}  // namespace
}  // namespace quadsag::behavior::testing
