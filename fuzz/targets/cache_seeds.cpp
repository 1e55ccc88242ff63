// Writes the cache target's seed corpus: caches of a planted dataset, with and without faces
// and landmarks, recorded with kFuzzSignature. Usage: fuzz_cache_seeds OUTPUT_FOLDER
#include "../../core/io/src/dataset_cache.hpp"
#include "cache_signature.hpp"

#include "apathy/planted.hpp"

#include <cstdio>
#include <filesystem>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: fuzz_cache_seeds OUTPUT_FOLDER\n");
        return 2;
    }
    namespace fs = std::filesystem;
    apathy::PlantedSpec spec;
    spec.persons = 3;
    spec.emotions = 2;
    spec.levels = 1;
    spec.grid = 3;
    spec.person_dims = 1;
    apathy::Dataset with_faces = apathy::make_planted_dataset(spec).data;
    with_faces.landmarks["three"] = {0, 4, 8};
    apathy::Dataset points_only = with_faces;
    points_only.faces.resize(3, 0);
    points_only.landmarks.clear();
    const fs::path out = argv[1];
    int index = 0;
    for (const apathy::Dataset* data : {&with_faces, &points_only}) {
        const fs::path scratch = out / ("seed_" + std::to_string(index));
        fs::create_directories(scratch);
        apathy::write_dataset_cache(scratch.string(), *data, kFuzzSignature);
        fs::rename(apathy::cache_path(scratch.string()), out / ("cache_" + std::to_string(index) + ".npz"));
        fs::remove_all(scratch);
        ++index;
    }
    return 0;
}
