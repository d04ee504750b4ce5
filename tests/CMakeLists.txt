include(GoogleTest)
# One test executable per module: tests/<module>/*_test.cpp -> artisan_<module>_tests.
function(artisan_module_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(artisan_${module}_tests ${sources})
  target_link_libraries(artisan_${module}_tests PRIVATE artisan_warnings ${ARGN}
    GTest::gtest GTest::gtest_main)
  target_compile_definitions(artisan_${module}_tests PRIVATE
    ARTISAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ARTISAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(artisan_${module}_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${module})
endfunction()

artisan_module_tests(common artisan_common)
artisan_module_tests(scenes artisan_scenes)
artisan_module_tests(sensorsim artisan_sensorsim artisan_scenes)
artisan_module_tests(modeling artisan_modeling)
artisan_module_tests(twin artisan_twin assimp::assimp)
artisan_module_tests(planning artisan_planning)
artisan_module_tests(store artisan_store SQLite::SQLite3 nlohmann_json::nlohmann_json)
if(TARGET artisan_store_tests)
  target_compile_definitions(artisan_store_tests PRIVATE ARTISAN_CLI="$<TARGET_FILE:artisan>")
  add_dependencies(artisan_store_tests artisan)
endif()
# End-to-end tests: the whole chain against ground truth.
artisan_module_tests(e2e artisan_sensorsim artisan_modeling artisan_twin artisan_planning)
if(TARGET artisan_e2e_tests)
  target_compile_definitions(artisan_e2e_tests PRIVATE ARTISAN_CLI="$<TARGET_FILE:artisan>")
  add_dependencies(artisan_e2e_tests artisan)
  target_link_libraries(artisan_e2e_tests PRIVATE nlohmann_json::nlohmann_json)
endif()
# Hostile inputs through the public APIs and the `artisan` binary (issue 7, docs/inputs.md).
artisan_module_tests(reliability artisan_modeling artisan_twin artisan_planning artisan_scenes)
if(TARGET artisan_reliability_tests)
  target_compile_definitions(artisan_reliability_tests PRIVATE ARTISAN_CLI="$<TARGET_FILE:artisan>")
  add_dependencies(artisan_reliability_tests artisan)
endif()
# ThreadSanitizer canary: scripts/ci-sanitizers runs it (a clean and a racy parallel_for).
if(ARTISAN_SANITIZE STREQUAL "thread")
  add_executable(tsan_canary sanitizers/tsan_canary.cpp)
  target_link_libraries(tsan_canary PRIVATE artisan_warnings artisan_common TBB::tbb)
  # As for the ray casting (sensorsim/CMakeLists.txt): oneTBB's atomics left uninstrumented.
  set_source_files_properties(sanitizers/tsan_canary.cpp PROPERTIES COMPILE_OPTIONS
    "-mllvm;-tsan-instrument-atomics=false")
endif()
