file(GLOB ARTISAN_COMMON_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(artisan_common ${ARTISAN_COMMON_SOURCES})
target_include_directories(artisan_common PUBLIC include)
target_link_libraries(artisan_common PUBLIC Eigen3::Eigen PRIVATE artisan_warnings PNG::PNG)
