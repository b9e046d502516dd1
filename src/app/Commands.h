#pragma once
// Each subcommand registers its options on the CLI and, when chosen, stores its exit status.

#include <CLI/CLI.hpp>

namespace nebula {

void addRenderCommand(CLI::App& app, int& exitCode);
void addInfoCommand(CLI::App& app, int& exitCode);
void addBenchCommand(CLI::App& app, int& exitCode);
void addGenCommand(CLI::App& app, int& exitCode);
void addTableCommand(CLI::App& app, int& exitCode);
void addPrepCommand(CLI::App& app, int& exitCode);
void addFlightCommand(CLI::App& app, int& exitCode);
void addViewCommand(CLI::App& app, int& exitCode);
void addReconstructCommand(CLI::App& app, int& exitCode);
void addStarsCommand(CLI::App& app, int& exitCode);

}  // namespace nebula
