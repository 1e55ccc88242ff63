// OBJ dataset files: the full reader (first file of a dataset) and the positions-only reader.
#include "../fuzz_target.hpp"

#include "apathy/error.hpp"
#include "apathy/mesh_io.hpp"

void fuzz_targets::obj(const std::string& bytes) {
    const std::string path = fuzz_file("shape.obj", bytes);
    try {
        apathy::read_obj(path);
    } catch (const apathy::Error&) {}
    apathy::read_obj_positions(path);
}
