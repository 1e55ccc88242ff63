// Atomic writes (core/io/src/atomic_file.cpp): no half-written file, no replaced file unasked.
#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "temp_folder.hpp"

#include <doctest/doctest.h>

#include <sys/stat.h>
#include <filesystem>

using namespace apathy;
using apathy::testing::TempFolder;
namespace fs = std::filesystem;

TEST_CASE("atomic writes leave no temporary file, never replace a file unless asked, and report unwritable folders") {
    TempFolder t("atomic");
    const std::string path = (t.path / "out.txt").string();
    write_file_atomically(path, "first");
    CHECK_THROWS_WITH_AS(write_file_atomically(path, "second"), doctest::Contains("out.txt: already exists, not replaced"),
                         FileExistsError);
    CHECK(read_file(path) == "first");
    write_file_atomically(path, "second", Existing::replace);
    CHECK(read_file(path) == "second");
    // Several outputs: one existing file stops them all before anything is written.
    CHECK_THROWS_AS(refuse_existing({(t.path / "new.txt").string(), path}, Existing::keep), FileExistsError);
    refuse_existing({path}, Existing::replace);
    int files = 0;
    for (const auto& entry : fs::directory_iterator(t.path)) files += entry.is_regular_file();
    CHECK(files == 1);
    CHECK_THROWS_AS(write_file_atomically("/nonexistent-folder/x.txt", "x"), InputError);
    CHECK_THROWS_AS(write_file_atomically(t.str(), "x"), InputError);  // a folder is not replaced
    // A device is written in place, never replaced by a regular file.
    write_file_atomically("/dev/null", "discarded");
    struct stat info {};
    REQUIRE(::stat("/dev/null", &info) == 0);
    CHECK(S_ISCHR(info.st_mode));
}
