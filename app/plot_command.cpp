// dedstream plot RUN_DIR [OTHER_RUN_DIR] [--out DIR] [--quiet]
//
// Figures of a run directory (flux maps, radial profiles, caustic, contact
// map, rebound angles), drawn by the Python layer from the run's files:
// python3 -m dedstream.figures.run. This command only checks the directories
// and hands over; the Python module's exit status is passed through.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>

#include <fmt/format.h>

#include "commands.hpp"
#include "dedstream/io/case_error.hpp"

#ifndef DEDSTREAM_PYTHON_DIR
#define DEDSTREAM_PYTHON_DIR "python"
#endif

extern char** environ;

namespace dedstream::app {

namespace {

struct PlotArgs {
    std::vector<std::string> run_dirs;
    std::string out_dir;
    bool quiet = false;
};

// A directory the figures can be drawn from: it exists and holds summary.json
// (written last, so its presence means the run is complete).
void check_run_directory(const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw io::CaseError(
            fmt::format("invalid value for RUN_DIR: {} (not a directory; allowed: the --out "
                        "directory of `dedstream run`)",
                        dir));
    if (!fs::is_regular_file(fs::path(dir) / "summary.json", ec))
        throw io::CaseError(
            fmt::format("invalid value for RUN_DIR: {} (no summary.json: not a finished run; "
                        "allowed: the --out directory of `dedstream run`)",
                        dir));
}

// --out: a directory the figures can be written in, made here, so that a bad
// path is an error that names it rather than the plotting script's traceback.
void check_figure_directory(const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw io::CaseError(
            fmt::format("invalid value for --out: {} (cannot make a directory there{}; allowed: a "
                        "directory to write the figures in)",
                        dir, ec ? ": " + ec.message() : ": a file of that name exists"));
}

// The environment of the child: this one with the package directory first on PYTHONPATH.
std::vector<std::string> child_environment() {
    std::vector<std::string> env;
    std::string path = DEDSTREAM_PYTHON_DIR;
    for (char** e = environ; *e != nullptr; ++e) {
        if (std::strncmp(*e, "PYTHONPATH=", 11) == 0) {
            if ((*e)[11] != '\0') path += std::string(":") + (*e + 11);
        } else {
            env.emplace_back(*e);
        }
    }
    env.push_back("PYTHONPATH=" + path);
    return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
    std::vector<char*> out;
    for (auto& s : strings) out.push_back(s.data());
    out.push_back(nullptr);
    return out;
}

// Runs the interpreter with argv directly (no shell, so no quoting of paths);
// returns its exit status (128 + signal when it was killed).
int spawn_and_wait(std::vector<std::string> argv) {
    std::vector<std::string> env = child_environment();
    std::vector<char*> args = pointers(argv), envp = pointers(env);
    pid_t pid = 0;
    const int err = posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), envp.data());
    if (err != 0) {
        std::fprintf(stderr, "dedstream plot: cannot start %s (%s)\n", args[0], std::strerror(err));
        return 1;
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return 1;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
}

int plot(const PlotArgs& a) {
    if (a.run_dirs.empty() || a.run_dirs.size() > 2)
        throw io::CaseError(
            fmt::format("invalid value for RUN_DIR: {} directories given (allowed: one run "
                        "directory, or two to compare)",
                        a.run_dirs.size()));
    for (const auto& d : a.run_dirs) check_run_directory(d);
    if (!a.out_dir.empty()) check_figure_directory(a.out_dir);
    const char* python = std::getenv("DEDSTREAM_PYTHON");
    std::vector<std::string> argv = {python ? python : "/usr/bin/python3", "-m", "dedstream.figures.run"};
    argv.insert(argv.end(), a.run_dirs.begin(), a.run_dirs.end());
    if (!a.out_dir.empty()) argv.insert(argv.end(), {"--out", a.out_dir});
    if (a.quiet) argv.emplace_back("--quiet");
    return spawn_and_wait(argv);
}

}  // namespace

void add_plot_command(CLI::App& app, int& exit_code) {
    auto a = std::make_shared<PlotArgs>();
    CLI::App* cmd = app.add_subcommand("plot", "Figures of a run directory (flux maps, profiles, caustic, contacts)");
    cmd->add_option("run_dirs", a->run_dirs,
                    "RUN_DIR [OTHER_RUN_DIR]: a run's --out directory; a second one "
                    "is overlaid (e.g. without contacts)")
        ->required()
        ->expected(1, 2)
        ->type_name("DIR");
    cmd->add_option("--out", a->out_dir, "Write the figures here (default: into RUN_DIR)")->type_name("DIR");
    cmd->add_flag("--quiet", a->quiet, "Print errors only");
    cmd->callback([a, &exit_code] { exit_code = plot(*a); });
}

}  // namespace dedstream::app
