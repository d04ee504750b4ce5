file(GLOB ARTISAN_STORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(artisan_store ${ARTISAN_STORE_SOURCES})
target_include_directories(artisan_store PUBLIC include)
target_link_libraries(artisan_store PUBLIC artisan_twin
  PRIVATE artisan_warnings artisan_common nlohmann_json::nlohmann_json SQLite::SQLite3)
