#include <keyray/cli/app.hpp>

#include <iostream>

int main(int argc, char** argv) { return keyray::cli::run(argc, argv, std::cout, std::cerr); }
