#pragma once
// What the viewer state's test files share: a small planted model and a fresh scratch folder.
#include "apathy/model.hpp"
#include "apathy/planted.hpp"

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

namespace apathy::viewer::testing {

/// A model trained on a planted star of `persons` persons (8 x 8 grid, a little noise).
inline std::shared_ptr<const Model> planted_model(int persons) {
    PlantedSpec spec;
    spec.persons = persons;
    spec.grid = 8;
    spec.noise = 0.01;
    return std::make_shared<const Model>(train_model(make_planted_dataset(spec).data));
}

/// An empty folder of this name under the temporary folder, this process's own.
inline std::filesystem::path fresh_folder(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("apathy_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace apathy::viewer::testing
