// A dataset folder's manifest.csv, beside two small OBJ files it may name (a.obj, b.obj), read
// the whole way: rows, labels, the tensor's completeness, the OBJ files, validation.
#include "../fuzz_target.hpp"

#include "apathy/dataset.hpp"
#include "apathy/dataset_io.hpp"

void fuzz_targets::manifest(const std::string& bytes) {
    static const bool shapes_written = [] {
        fuzz_file("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        fuzz_file("b.obj", "v 0 0 0.5\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        return true;
    }();
    (void)shapes_written;
    fuzz_file("manifest.csv", bytes);
    apathy::read_dataset(fuzz_folder(), apathy::DatasetReadOptions{/*use_cache=*/false, /*impute=*/false});
}
