file(GLOB ARTISAN_SCENES_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(artisan_scenes ${ARTISAN_SCENES_SOURCES})
target_include_directories(artisan_scenes PUBLIC include)
target_link_libraries(artisan_scenes PUBLIC artisan_common Eigen3::Eigen
  PRIVATE artisan_warnings yaml-cpp assimp::assimp)
