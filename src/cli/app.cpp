#include <keyray/cli/app.hpp>

#include "commands.hpp"

#include <keyray/core/error.hpp>
#include <keyray/core/version.hpp>

#include <exception>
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
        case ErrorKind::Internal: return kExitSoftware;
    }
    return kExitSoftware;
}

int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
    CLI::App app{"keyray: an offline renderer for key-framed animation"};
    app.name("keyray");
    app.set_version_flag("--version", std::string("keyray ") + KEYRAY_VERSION);
    app.require_subcommand(1);

    const std::vector<Command> commands{
        addRender(app),
        addTurntable(app),
        addVideo(app),
        addCompare(app),
        addValidate(app),
        addEval(app),
        addPlot(app),
        addSplineDemo(app),
        addHelp(app),
    };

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
        err << "Run 'keyray --help' for usage.\n";
        return kExitUsage;
    }

    for (const Command& command : commands) {
        if (!command.app->parsed()) continue;
        try {
            return command.action(out, err);
        } catch (const Error& e) {
            err << e.what() << '\n';
            return exitCode(e.kind());
        } catch (const std::exception& e) {
            err << "keyray: internal error: " << e.what() << '\n';
            return kExitSoftware;
        }
    }
    return kExitUsage;
}

}  // namespace keyray::cli
