mixlab_add_test(test_stats
  SOURCES
    test_distribution.cpp
    test_fit.cpp
    test_gof.cpp
    test_fit_report.cpp
    test_family_registry.cpp
  LIBS mixlab::stats)
