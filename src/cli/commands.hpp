#pragma once
// Registration of the subcommands; each command file adds one subcommand to the app.

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>

namespace keyray::cli {

/// What a subcommand does when it is chosen; returns the exit code.
using Action = std::function<int(std::ostream& out, std::ostream& err)>;

/// A registered subcommand and what it does when chosen.
struct Command {
    CLI::App* app;
    Action action;
};

/// Adds `keyray compare`.
Command addCompare(CLI::App& app);
/// Adds `keyray render`.
Command addRender(CLI::App& app);
/// Adds `keyray spline-demo`.
Command addSplineDemo(CLI::App& app);
/// Adds `keyray validate`.
Command addValidate(CLI::App& app);
/// Adds `keyray eval`.
Command addEval(CLI::App& app);
/// Adds `keyray plot`.
Command addPlot(CLI::App& app);

}  // namespace keyray::cli
