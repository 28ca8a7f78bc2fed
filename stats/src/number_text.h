#pragma once
// The name the stats sources use for number_text (mixlab/stats/number_text.h).
#include "mixlab/stats/number_text.h"

namespace mixlab::stats::detail {

using mixlab::stats::number_text;

}  // namespace mixlab::stats::detail
