file(GLOB ARTISAN_PLANNING_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(artisan_planning ${ARTISAN_PLANNING_SOURCES})
target_include_directories(artisan_planning PUBLIC include)
target_link_libraries(artisan_planning PUBLIC artisan_twin artisan_scenes Eigen3::Eigen
  PRIVATE artisan_warnings artisan_ompl fcl artisan_urdfdom artisan_kdl nlohmann_json::nlohmann_json)
