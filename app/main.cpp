// dedstream: DEM of a DED nozzle's powder stream (Mede & Godec 2024).
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "dedstream/core/huge_page_heap.hpp"
#include "dedstream/core/input_error.hpp"
#include "dedstream/core/plugin.hpp"
#include "dedstream/gas/vtk_field.hpp"
#include "dedstream/io/key_schema.hpp"
#include "dedstream/version.hpp"
#include "huge_page_restart.hpp"

namespace {

std::string command_names(const CLI::App& app) {
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
        names += (names.empty() ? "" : ", ") + sub->get_name();
    return names;
}

// "dedstream frobnicate" said "A subcommand is required": name the word and the commands.
bool is_unknown_command(const CLI::App& app, int argc, char** argv) {
    if (argc < 2 || argv[1][0] == '-') return false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
        if (sub->get_name() == argv[1]) return false;
    return true;
}

// An option's description may quote a key's allowed values as "<allowed:KEY>" (commands.hpp): they are filled in
// from the key schema only when a help text is printed, as building the schema is a third of the instructions of a
// call that prints none (`dedstream --version`, a run).
class AllowedValuesFormatter : public CLI::Formatter {
public:
    std::string make_option_desc(const CLI::Option* option) const override {
        std::string text = CLI::Formatter::make_option_desc(option);
        for (std::size_t at = text.find(kAllowed); at != std::string::npos; at = text.find(kAllowed, at)) {
            const std::size_t end = text.find('>', at);
            if (end == std::string::npos) break;
            const std::string key = text.substr(at + kAllowed.size(), end - at - kAllowed.size());
            const dedstream::io::KeyDecl* decl = dedstream::io::find_key(key);
            const std::string allowed = decl ? decl->allowed : "see dedstream keys " + key;
            text.replace(at, end + 1 - at, allowed);
            at += allowed.size();
        }
        return text;
    }

private:
    static constexpr std::string_view kAllowed = "<allowed:";
};

// dedstream help [COMMAND]: the same text as --help.
void add_help_command(CLI::App& app, int& exit_code) {
    auto topic = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("help", "Show the help of dedstream or of one command");
    cmd->add_option("command", *topic, "A command, e.g. run");
    cmd->callback([&app, topic, &exit_code] {
        if (topic->empty()) {
            // (app.help() would describe the running subcommand, help itself)
            std::fputs(app.get_formatter()->make_help(&app, "dedstream", CLI::AppFormatMode::Normal).c_str(), stdout);
        } else {
            const CLI::App* sub = nullptr;
            try {
                sub = app.get_subcommand(*topic);
            } catch (const CLI::OptionNotFound&) {}
            if (!sub || *topic == "help")
                throw dedstream::InputError("unknown command '" + *topic + "' (commands: " + command_names(app) + ")");
            std::fputs(sub->help("dedstream").c_str(), stdout);
        }
        exit_code = 0;
    });
}

// dedstream --version: the version, the gas field formats (a line scripts/check-deb.sh and users read), and
// where this build's plugins are (core/plugin.hpp; found, not loaded).
std::string version_text() {
    std::string text = std::string("dedstream ") + dedstream::version + "\n" + dedstream::gas::field_formats() + "\n";
    std::vector<std::string> names;
#ifdef DEDSTREAM_HAVE_VTK
    names.emplace_back("vtk");
#endif
#ifdef DEDSTREAM_HAVE_MPI
    names.emplace_back("mpi");
#endif
    if (names.empty()) return text + "plugins: none (built without VTK and MPI)";
    std::string list;
    bool missing = false;
    for (const std::string& name : names) {
        const auto path = dedstream::plugins::find(name);
        if (!list.empty()) list += ", ";
        list += name + " " + (path ? path->string() : "not found");
        missing = missing || !path;
    }
    if (missing) list += " (looked in " + dedstream::plugins::search_dirs_text() + ")";
    return text + "plugins: " + list;
}

}  // namespace

int main(int argc, char** argv) {
    // Before anything large is allocated: a small run's ~1000 fresh 4 KiB pages had cost it 8 ms in page faults
    // (core/huge_page_heap.hpp); a few system calls, no memory touched.
    dedstream::memory::put_heap_on_huge_pages(std::size_t{28} << 20);
    dedstream::app::remember_command_line(argc, argv);  // a large run starts again with its arguments
    CLI::App app{
        "dedstream: the powder stream of a coaxial DED nozzle (discrete outlets or an annular gap), grain by grain"};
    app.formatter(std::make_shared<AllowedValuesFormatter>());  // before the commands, which inherit it
    app.set_version_flag("--version", version_text);
    app.require_subcommand(1);
    int exit_code = 0;
    dedstream::app::add_run_command(app, exit_code);
    dedstream::app::add_collide_command(app, exit_code);
    dedstream::app::add_keys_command(app, exit_code);
    dedstream::app::add_measures_command(app, exit_code);
    dedstream::app::add_sweep_command(app, exit_code);
    dedstream::app::add_reproduce_command(app, exit_code);
    dedstream::app::add_plot_command(app, exit_code);
    dedstream::app::add_calibrate_command(app, exit_code);
    add_help_command(app, exit_code);
    if (is_unknown_command(app, argc, argv)) {
        std::fprintf(stderr, "dedstream: error: unknown command '%s' (commands: %s; dedstream --help explains them)\n",
                     argv[1], command_names(app).c_str());
        return 2;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    } catch (const dedstream::InputError& e) {
        std::fprintf(stderr, "dedstream: error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "dedstream: error: %s\n", e.what());
        return 1;
    }
    return exit_code;
}
