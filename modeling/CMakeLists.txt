# The modeling core depends on Eigen, nanoflann (registration's k-d tree) and artisan_common's
# scan type only: never on scenes/ or sensorsim/, so it runs on real scans without the simulator.
file(GLOB ARTISAN_MODELING_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(artisan_modeling ${ARTISAN_MODELING_SOURCES})
target_include_directories(artisan_modeling PUBLIC include)
find_package(nanoflann REQUIRED)
target_link_libraries(artisan_modeling PUBLIC artisan_common Eigen3::Eigen PRIVATE artisan_warnings nanoflann::nanoflann)
