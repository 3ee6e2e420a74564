// Running gnuplot, and the pieces every figure script of ours shares (terminals, style, quoting).
#pragma once

#include <filesystem>
#include <string>

namespace stigmergy {

// Runs `gnuplot SCRIPT` with DIR as its working directory (the script's paths are relative to it). A failure
// of a script we wrote, on data we wrote, is our fault: an internal error with gnuplot's message.
void run_gnuplot(const std::string& dir, const std::string& script);

// A gnuplot string literal.
std::string gp_string(const std::string& s);

// The terminals, shared by every script: one loop draws the PNG and the SVG from the same commands.
std::string terminal_loop_head(const std::string& name, int width, int height);

// The common style of every figure (CSV input, axes, grid, key).
extern const char* const kCommonStyle;

void write_script(const std::filesystem::path& path, const std::string& text);

}  // namespace stigmergy
