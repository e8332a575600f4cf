add_library(craterlab_db STATIC database.cpp schema.cpp study_store.cpp)
target_include_directories(craterlab_db PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(craterlab_db PUBLIC SQLite::SQLite3 nlohmann_json::nlohmann_json)
