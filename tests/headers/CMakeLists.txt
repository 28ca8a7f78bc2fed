# Every public header compiles on its own: one generated source per header that includes it first,
# so a header that leans on an include of its user fails the build (the target is part of the
# default build with tests, so ./run-tests and CI check it).
file(GLOB_RECURSE mixlab_public_headers CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/stats/include/*.h
  ${PROJECT_SOURCE_DIR}/prob/include/*.h
  ${PROJECT_SOURCE_DIR}/dem/include/*.h
  ${PROJECT_SOURCE_DIR}/apps/analyses/include/*.h
  ${PROJECT_SOURCE_DIR}/apps/sweep/include/*.h
  ${PROJECT_SOURCE_DIR}/apps/workflows/include/*.h
  ${PROJECT_SOURCE_DIR}/apps/reproduce/include/*.h
  ${PROJECT_SOURCE_DIR}/apps/appkit/*.h)
set(mixlab_header_sources)
foreach(header ${mixlab_public_headers})
  file(RELATIVE_PATH relative ${PROJECT_SOURCE_DIR} ${header})
  string(MAKE_C_IDENTIFIER "${relative}" stem)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/${stem}.cpp)
  file(GENERATE OUTPUT ${source} CONTENT "#include \"${header}\"\n")
  list(APPEND mixlab_header_sources ${source})
endforeach()
add_library(mixlab_header_check OBJECT ${mixlab_header_sources})
# The check is whether each header stands alone, not the code: no optimisation.
target_compile_options(mixlab_header_check PRIVATE -O0)
target_link_libraries(mixlab_header_check PRIVATE
  mixlab::stats mixlab::prob mixlab::dem mixlab_analyses mixlab::sweep mixlab_workflows
  mixlab_reproduce mixlab_appkit mixlab_warnings)
