file(GLOB ARTISAN_TWIN_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(artisan_twin ${ARTISAN_TWIN_SOURCES})
target_include_directories(artisan_twin PUBLIC include)
target_link_libraries(artisan_twin PUBLIC artisan_common artisan_modeling artisan_scenes
  Eigen3::Eigen fcl
  PRIVATE artisan_warnings nlohmann_json::nlohmann_json assimp::assimp PkgConfig::OSMESA
  artisan_bullet)
