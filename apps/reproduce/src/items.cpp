#include "mixlab/reproduce/items.h"

#include "chapter_items.h"

namespace mixlab::reproduce {

const std::vector<ItemSpec>& item_specs() {
  using namespace detail;
  static const std::vector<ItemSpec> specs{
      {"table_3_3", "Table 3.3: IDT strengths of the calibrated mixtures", {"cracks-"}, table_3_3},
      {"table_3_3_predicted",
       "Table 3.3 predicted: Superpave-C strengths with the aggregate swapped alone",
       {"predicted-", "cracks-hard_limestone"},
       table_3_3_predicted},
      {"table_3_4",
       "Table 3.4: maximum internal force at the three load stages",
       {"forces-"},
       table_3_4},
      {"table_3_5", "Table 3.5: mean internal forces at Case III (2 kN)", {"forces-"}, table_3_5},
      {"table_3_6",
       "Table 3.6: third quartiles of the internal forces at Case III",
       {"forces-"},
       table_3_6},
      {"table_3_7",
       "Table 3.7: aggregate ranking by normalised compression",
       {"forces-"},
       table_3_7},
      {"figure_3_10",
       "Figure 3.10: strength scatter from aggregate strength scatter",
       {"variability-"},
       figure_3_10},
      {"table_4_1",
       "Table 4.1: strength reduction by blending a soft aggregate (DEM study)",
       {"blend-4.1-"},
       table_4_1},
      {"table_4_2",
       "Table 4.2: the lab's blends of soft limestone into sandstone mixtures",
       {"blend-4.2"},
       table_4_2},
      {"table_5_2",
       "Table 5.2: the force PDF g fitted to the DEM's contact forces",
       {"verify-"},
       table_5_2},
      {"table_5_3", "Table 5.3: chi-square tests of the single-particle strengths", {}, table_5_3},
      {"table_5_5",
       "Table 5.5: the bond-strength inputs of the eight cases",
       {"verify-"},
       table_5_5},
      {"figure_5_15",
       "Figure 5.15: DEM broken-bond fraction against P(Fbar), eight cases",
       {"verify-"},
       figure_5_15},
      {"figure_5_16",
       "Figure 5.16: breakage limits by aggregate and by mixture",
       {"crush", "verify-"},
       figure_5_16},
      {"table_6_2",
       "Table 6.2: rankings of matrix cracking, interface cracking and strength",
       {"cracks-"},
       table_6_2},
      {"table_6_3", "Table 6.3: energy to the peak and its ranks", {"cracks-"}, table_6_3},
      {"crack_split",
       "Chapter VI: crack shares at the peak by contact type",
       {"cracks-"},
       crack_split},
  };
  return specs;
}

}  // namespace mixlab::reproduce
