# mixlab::stats: distributions, fitting (MLE, moments), goodness of fit.
# mixlab_warnings includes -Wall, so -Wswitch: an enum switch without `default:` names a missing case.
add_library(mixlab_stats
  # the families (one entry each), distributions and estimation
  src/families.cpp
  src/distribution.cpp
  src/estimation.cpp
  src/fit.cpp
  src/quantile.cpp
  # goodness of fit and the fit report
  src/gof.cpp
  src/fit_report.cpp
)
add_library(mixlab::stats ALIAS mixlab_stats)
target_include_directories(mixlab_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mixlab_stats PUBLIC Boost::boost PRIVATE GSL::gsl Eigen3::Eigen mixlab_warnings)
