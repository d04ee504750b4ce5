file(GLOB ARTISAN_SENSORSIM_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(artisan_sensorsim ${ARTISAN_SENSORSIM_SOURCES})
target_include_directories(artisan_sensorsim PUBLIC include)
target_link_libraries(artisan_sensorsim PUBLIC artisan_common artisan_scenes
  PRIVATE artisan_warnings TBB::tbb embree)
if(ARTISAN_SANITIZE STREQUAL "thread")
  # The ray casting's TU compiles oneTBB's header code, whose atomics pair with libtbb's
  # uninstrumented ones: TSan would see one side of each and report TBB's own task objects.
  # This TU has no atomics of its own, so none are instrumented here; its loop bodies' plain
  # accesses still are, with TBB's fork and join stated (artisan/common/thread_sanitizer.h).
  set_source_files_properties(src/scanner.cpp PROPERTIES COMPILE_OPTIONS
    "-mllvm;-tsan-instrument-atomics=false")
endif()
