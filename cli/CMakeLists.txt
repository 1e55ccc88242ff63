add_executable(apathy main.cpp command_demo.cpp command_evaluate.cpp command_export.cpp command_import.cpp command_model.cpp command_photo.cpp command_shape.cpp summary.cpp)
target_link_libraries(apathy PRIVATE apathy_core CLI11::CLI11 nlohmann_json::nlohmann_json)
