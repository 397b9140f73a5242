// Subcommand registration: each command file adds its subcommands to the CLI app.
#pragma once
#include <CLI/CLI.hpp>

namespace gearval::cli {

// Thrown by a command to end with a specific exit code after it has printed its own verdict
// (e.g. 1 = gate failed, 3 = campaign jobs failed).
struct CommandExit {
  int code;
};

void add_analytic_commands(CLI::App& app);  // check, tvms, schema (cmd_analytic.cpp)
void add_wear_commands(CLI::App& app);      // wear (cmd_wear.cpp)
void add_campaign_commands(CLI::App& app);  // campaign, campaign-task (cmd_campaign.cpp)
void add_cache_commands(CLI::App& app);     // cache du | gc | verify (cmd_cache.cpp)
void add_report_commands(CLI::App& app);    // compare, report, gate (cmd_report.cpp)
void add_fem_commands(CLI::App& app);       // fem (cmd_fem.cpp)
void add_mesh_commands(CLI::App& app);      // mesh (cmd_mesh.cpp)

}  // namespace gearval::cli
