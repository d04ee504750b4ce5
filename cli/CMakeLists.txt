file(GLOB ARTISAN_CLI_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(artisan ${ARTISAN_CLI_SOURCES})
target_link_libraries(artisan PRIVATE artisan_warnings artisan_common artisan_scenes
  artisan_sensorsim artisan_modeling artisan_twin artisan_store artisan_planning
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt TBB::tbb)
target_compile_definitions(artisan PRIVATE ARTISAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
