# The layer order of docs/design/architecture.md is enforced by the build: a module sees only
# the headers of the modules it declares. Two files compiled as part of winglbm_parallel would
# be (targets outside `all`, built by the tests): one that includes a module below (grid)
# compiles, one that includes a module above (io) fails to, for want of the header.
foreach(kind downward upward)
  add_library(layers_${kind} OBJECT EXCLUDE_FROM_ALL ${kind}_include.cpp)
  target_link_libraries(layers_${kind} PRIVATE winglbm_parallel winglbm_flags)
  add_test(NAME layers_${kind}_include
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layers_${kind})
  set_tests_properties(layers_${kind}_include PROPERTIES LABELS unit RESOURCE_LOCK build_tree)
endforeach()
set_tests_properties(layers_upward_include PROPERTIES
                     PASS_REGULAR_EXPRESSION "winglbm/io/config.hpp: No such file")
