file(GLOB ARTISAN_BENCH_SOURCES CONFIGURE_DEPENDS *_bench.cpp)
foreach(source ${ARTISAN_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE artisan_warnings artisan_sensorsim artisan_modeling
    artisan_twin artisan_planning benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE ARTISAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ARTISAN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endforeach()
