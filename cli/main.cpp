// apathy: train, inspect, synthesise and fit star-shaped tensor face models.
// Exit codes: 0 ok, 2 bad input (one line on stderr naming the file and line), 1 internal error.
#include "commands.hpp"
#include "exit_codes.hpp"

#include "apathy/error.hpp"

#include <iostream>

int main(int argc, char** argv) {
    CLI::App app{"apathy: star-shaped tensor face models (Grasshof et al., FG 2017)", "apathy"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "apathy 0.1.0");
    apathy::cli::Action run;
    apathy::cli::register_train(app, run);
    apathy::cli::register_info(app, run);
    apathy::cli::register_synth(app, run);
    apathy::cli::register_fit(app, run);
    apathy::cli::register_demo_data(app, run);
    apathy::cli::register_evaluate(app, run);
    apathy::cli::register_fit_landmarks(app, run);
    apathy::cli::register_import(app, run);
    apathy::cli::register_export_gltf(app, run);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::string message = e.what();
        for (char& c : message)
            if (c == '\n') c = ' ';
        std::cerr << "apathy: " << message << " (see apathy --help)\n";
        return 2;
    }
    try {
        return run ? run() : 2;
    } catch (const apathy::FileExistsError& e) {
        std::cerr << "apathy: " << e.what() << " (--force replaces it)\n";
        return apathy::cli::exit_code_of(e);
    } catch (const apathy::Error& e) {
        std::cerr << "apathy: " << e.what() << "\n";
        return apathy::cli::exit_code_of(e);
    } catch (const std::bad_alloc&) {
        std::cerr << "apathy: out of memory\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "apathy: internal error: " << e.what() << "\n";
        return 1;
    }
}
