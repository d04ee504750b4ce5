file(GLOB ARTISAN_SENSORSIM_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(artisan_sensorsim ${ARTISAN_SENSORSIM_SOURCES})
target_include_directories(artisan_sensorsim PUBLIC include)
target_link_libraries(artisan_sensorsim PUBLIC artisan_common artisan_scenes
  PRIVATE artisan_warnings TBB::tbb embree)
