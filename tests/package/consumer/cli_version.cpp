// Links keyray's whole command line (every layer, Embree, OpenImageIO, ...) from an installed package
// and runs `keyray --version` in-process, next to the installed version header's KEYRAY_VERSION.

#include <keyray/cli/app.hpp>
#include <keyray/core/version.hpp>

#include <iostream>
#include <sstream>

int main() {
    const char* argv[] = {"keyray", "--version"};
    std::ostringstream out, err;
    const int code = keyray::cli::run(2, argv, out, err);
    std::string printed = out.str();
    if (!printed.empty() && printed.back() == '\n') printed.pop_back();
    std::cout << "run: " << printed << " (exit " << code << "); header: " << KEYRAY_VERSION << '\n';
    return code;
}
