#pragma once
// The section builders, one per seed table or figure (items.cpp lists them in report order).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common.h"

namespace mixlab::reproduce::detail {

Item table_3_3(const StepOutputs& steps);
Item table_3_3_predicted(const StepOutputs& steps);
Item table_3_4(const StepOutputs& steps);
Item table_3_5(const StepOutputs& steps);
Item table_3_6(const StepOutputs& steps);
Item table_3_7(const StepOutputs& steps);
Item figure_3_10(const StepOutputs& steps);
Item table_4_1(const StepOutputs& steps);
Item table_4_2(const StepOutputs& steps);
Item table_5_2(const StepOutputs& steps);
Item table_5_3(const StepOutputs& steps);
Item table_5_5(const StepOutputs& steps);
Item figure_5_15(const StepOutputs& steps);
Item figure_5_16(const StepOutputs& steps);
Item table_6_2(const StepOutputs& steps);
Item table_6_3(const StepOutputs& steps);
Item crack_split(const StepOutputs& steps);

}  // namespace mixlab::reproduce::detail
