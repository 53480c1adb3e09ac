#pragma once
// The SAG supervisor as a pure step function: outputs = Step(inputs, t), with the behavior tree
// as its explicit state. The process only decodes, calls Step and encodes.
#include <memory>
#include <string>
#include <string_view>

#include "quadsag/behavior/factory.hpp"
#include "quadsag/behavior/sag/sag_nodes.hpp"
#include "quadsag/behavior/sag/sag_types.hpp"

namespace quadsag::behavior::sag {

class SagSupervisor {
 public:
  // Loads the SAG tree with the SAG nodes registered and the options written to the blackboard
  // entries the tree uses (target_class, grasp_class, lost_timeout_msec, ...). Null on error.
  static std::unique_ptr<SagSupervisor> CreateFromFile(const SagOptions& options,
                                                       const std::string& path, std::string* error);
  static std::unique_ptr<SagSupervisor> CreateFromText(const SagOptions& options,
                                                       std::string_view xml,
                                                       const std::string& source,
                                                       std::string* error);
  SagSupervisor(const SagSupervisor&) = delete;
  SagSupervisor& operator=(const SagSupervisor&) = delete;

  // One supervisor tick at robot time utime (us). No allocation, no system call. Once the tree
  // has finished (done or failed) the tree is no longer ticked and the command holds the robot
  // (done holding an object up: in that grasp pose and stance, the gripper closed).
  const SagOutputs& Step(const SagInputs& inputs, int64_t utime);

  const Tree& tree() const { return tree_; }
  const SagContext& context() const { return context_; }
  bool finished() const { return finished_; }

 private:
  SagSupervisor() = default;
  bool Init(const SagOptions& options, std::string_view xml, const std::string& source,
            std::string* error);
  void Absorb(const SagInputs& inputs);
  void BeginCommand(int64_t utime);

  SagContext context_;
  NodeFactory factory_;
  Tree tree_;
  SagOutputs out_;
  bool finished_ = false;
  int64_t sequence_ = 0;
  sag_command_t last_command_{};  // of the latest tick before the tree finished
  bool holding_pose_ = false;     // done with an object held up: last_command_'s pose is kept
};

}  // namespace quadsag::behavior::sag
