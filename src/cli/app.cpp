#include <keyray/cli/app.hpp>

#include "commands.hpp"

#include <keyray/core/error.hpp>
#include <keyray/core/limits.hpp>
#include <keyray/core/paths.hpp>
#include <keyray/core/signals.hpp>
#include <keyray/core/text.hpp>
#include <keyray/core/version.hpp>

#include <cmath>
#include <cstdlib>
#include <csignal>
#include <exception>
#include <filesystem>
#include <ostream>
#include <vector>

namespace keyray::cli {

int exitCode(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::Usage: return kExitUsage;
        case ErrorKind::Data: return kExitDataError;
        case ErrorKind::MissingInput: return kExitNoInput;
        case ErrorKind::CannotCreate: return kExitCannotCreate;
        case ErrorKind::Io: return kExitIoError;
        case ErrorKind::Unavailable: return kExitUnavailable;
        case ErrorKind::NotPermitted: return kExitNoPermission;
        case ErrorKind::Internal: return kExitSoftware;
    }
    return kExitSoftware;
}

namespace {

/// --confine: every read and write inside the folder from now on (none without it: run() may be called
/// again in one process), except the folder of the command's own -o, which the user chose
void confineTo(const std::string& folder, const CLI::App& command) {
    setConfinement(folder);
    if (folder.empty()) return;
    const CLI::Option* output = command.get_option_no_throw("--output");
    if (output && output->count() > 0) {
        const std::filesystem::path parent = std::filesystem::path(output->as<std::string>()).parent_path();
        allowWrites(parent.empty() ? "." : parent.string());
    }
}

}  // namespace

int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
    // First thing, before the scene is read: a SIGINT, SIGTERM or SIGUSR1 that comes while a large
    // scene or model loads is recorded (the render stops before its first frame, 130/143/75) instead
    // of killing keyray by the signal
    const StopOnSignals signalGuard;
    setResourceLimits({});
    CLI::App app{"keyray: an offline renderer for key-framed animation"};
    app.name("keyray");
    app.set_version_flag("--version", std::string("keyray ") + KEYRAY_VERSION);
    app.require_subcommand(1);
    std::string confine;
    app.add_option("--confine", confine,
                   "Keep every file read and written inside DIR (checked on the resolved path); for scenes from others "
                   "(docs/SECURITY.md). The command line's own -o may point elsewhere")
        ->option_text("DIR")
        ->envname("KEYRAY_CONFINE");
    ResourceLimits limits;
    app.add_option("--max-resolution", limits.maxResolution,
                   "Refuse a frame or image with more pixels than this on a side, before it is allocated (default 32768)")
        ->option_text("PIXELS")
        ->check(CLI::Range(1, 1 << 20));
    app.add_option("--max-depth", limits.maxNesting, "Refuse a scene file nested deeper than this many levels (default 128)")
        ->option_text("LEVELS")
        ->check(CLI::Range(1, 400));

    const std::vector<Command> commands{
        addRender(app),
        addTurntable(app),
        addVideo(app),
        addCompare(app),
        addValidate(app),
        addEval(app),
        addPlot(app),
        addSplineDemo(app),
        addDenoise(app),
        addHelp(app),
    };

    // CLI11's range checks let NaN through (every comparison with it is false: `--scale nan` wrote a
    // 1x1 frame): every number option of every command must be finite
    const CLI::Validator finite(
        [](std::string& text) {
            char* end = nullptr;
            const double value = std::strtod(text.c_str(), &end);
            return end != text.c_str() && !std::isfinite(value) ? "expected a finite number, got " + text : std::string();
        },
        "");
    for (const Command& command : commands)
        for (CLI::Option* option : command.app->get_options())
            if (option->get_type_name().rfind("FLOAT", 0) == 0) option->check(finite);

    // CLI11 reports an unknown subcommand only as "a subcommand is required": name it instead
    const auto isCommand = [&](const char* name) {
        for (const Command& command : commands)
            if (command.app->get_name() == name) return true;
        return false;
    };
    if (argc > 1 && argv[1][0] != '-' && !isCommand(argv[1])) {
        err << "keyray: unknown command '" << argv[1] << "'\n";
        err << "Run 'keyray --help' for usage.\n";
        return kExitUsage;
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        out << app.help();
        return kExitOk;
    } catch (const CLI::CallForAllHelp&) {
        out << app.help("", CLI::AppFormatMode::All);
        return kExitOk;
    } catch (const CLI::CallForVersion& e) {
        out << e.what() << '\n';
        return kExitOk;
    } catch (const CLI::ParseError& e) {
        err << "keyray: " << e.what() << '\n';
        if (e.get_exit_code() == 0) return kExitOk;
        // A command's own mistakes are explained by that command's help
        err << "Run 'keyray " << (argc > 1 && isCommand(argv[1]) ? std::string(argv[1]) + " " : std::string()) << "--help' for usage.\n";
        return kExitUsage;
    }

    setResourceLimits(limits);
    for (const Command& command : commands) {
        if (!command.app->parsed()) continue;
        try {
            confineTo(confine, *command.app);
            const int code = command.action(out, err);
            // A command that does not stop on signals itself (validate, eval, ...) ends as the signal's
            // default action would have ended it, once it is done
            if (const int signal = stopSignal(); signal != 0 && code != 128 + signal) {
                err << "keyray: stopped by " << (signal == SIGINT ? "SIGINT" : "SIGTERM") << "\n";
                return 128 + signal;
            }
            return code;
        } catch (const Error& e) {
            // Escaped: names and values from a file never reach the terminal as raw bytes or escape sequences
            err << escapeControl(e.what(), true) << '\n';
            // An error because a signal stopped the work (a model's importer stopped while it parsed)
            if (const int signal = stopSignal(); signal != 0) return 128 + signal;
            return exitCode(e.kind());
        } catch (const std::exception& e) {
            err << "keyray: internal error: " << escapeControl(e.what(), true) << '\n';
            return kExitSoftware;
        }
    }
    return kExitUsage;
}

}  // namespace keyray::cli
