# libFuzzer targets for every parser of outside input (docs/inputs.md). Built only with
# -DARTISAN_BUILD_FUZZERS=ON and clang; scripts/run-fuzzers configures build-fuzz and runs them.
# Each target feeds arbitrary bytes to one parser: only artisan::Error may come out of it, any
# other exception, crash, leak or sanitizer report is a bug.

# The world JSON reader is compiled here from its source file (and the pipe joints it stores), so that the fuzz build needs
# neither FCL, Bullet nor OSMesa (artisan_twin links them all) and is not broken by edits to the
# rest of twin/.
add_library(artisan_fuzz_world_model STATIC ${PROJECT_SOURCE_DIR}/twin/src/world_model.cpp
  ${PROJECT_SOURCE_DIR}/modeling/src/connectivity.cpp)
target_include_directories(artisan_fuzz_world_model PUBLIC ${PROJECT_SOURCE_DIR}/twin/include
  ${PROJECT_SOURCE_DIR}/modeling/include)
target_link_libraries(artisan_fuzz_world_model PUBLIC artisan_common Eigen3::Eigen
  PRIVATE artisan_warnings nlohmann_json::nlohmann_json)

function(artisan_fuzzer name)
  add_executable(fuzz_${name} ${name}_fuzzer.cpp)
  target_link_libraries(fuzz_${name} PRIVATE artisan_warnings ${ARGN})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

artisan_fuzzer(pcd artisan_common)
artisan_fuzzer(pgm artisan_common)
artisan_fuzzer(ply artisan_common)
artisan_fuzzer(scene artisan_scenes)
artisan_fuzzer(world artisan_fuzz_world_model)
