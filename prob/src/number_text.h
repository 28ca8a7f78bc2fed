#pragma once
// Numbers in prob's messages and fit summaries: stats::number_text in its digits17 form (%.17g),
// text that reads back to the same double and writes -1000000 as "-1000000". Private to prob/src.
#include <string>

#include "mixlab/stats/number_text.h"

namespace mixlab::prob::detail {

inline std::string number_text(double value) {
  return stats::number_text(value, stats::NumberForm::digits17);
}

}  // namespace mixlab::prob::detail
