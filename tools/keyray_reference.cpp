// Prints the generated reference of the kinds (all families, or the one named), the text of the marked
// blocks in docs/scene-format.md. Used by scripts/update-docs.sh; not installed.

#include <keyray/scene/reference.hpp>

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
    if (argc > 2) {
        std::cerr << "usage: keyray_reference [materials|lights]\n";
        return 64;
    }
    try {
        std::cout << (argc == 2 ? keyray::scene::parameterReference(argv[1]) : keyray::scene::parameterReference());
    } catch (const std::exception& e) {
        std::cerr << "keyray_reference: " << e.what() << "\n";
        return 64;
    }
    return std::cout.flush() ? 0 : 74;
}
