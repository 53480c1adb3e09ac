#pragma once
// Counts C++ heap allocations of the whole test binary (every form of global operator new).
// C allocations (malloc inside LCM or ODE) are not counted: they are not ours to control.
//
//   const int64_t before = quadsag::testing::AllocationCount();
//   controller.Step(...);
//   EXPECT_EQ(quadsag::testing::AllocationCount() - before, 0);
#include <cstdint>

namespace quadsag::testing {

int64_t AllocationCount();

}  // namespace quadsag::testing
