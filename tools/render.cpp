// The `render` tool: renders a Mitsuba scene, or the built-in Cornell box, with the CPU
// reference path tracer and writes an OpenEXR image (see `render --help`). Everything but
// argument handling lives in host/render_command.cpp so that tests run the same code.
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "host/interrupt.h"
#include "host/progress_bar.h"
#include "host/render_cli.h"
#include "host/render_command.h"

int main(int argc, char** argv) {
    const std::string programName = "render";
    pg::RenderCommandLine commandLine;
    try {
        commandLine = pg::parseRenderCommandLine(std::vector<std::string>(argv + 1, argv + argc));
    } catch (const pg::CommandLineError& error) {
        std::cerr << programName << ": " << error.what() << "\n";
        std::cerr << "usage: " << programName << " [SCENE.xml] [options]  (see --help)\n";
        return pg::kExitUsage;
    }
    if (commandLine.showHelp) {
        std::cout << pg::renderUsage(programName);
        return pg::kExitSuccess;
    }
    try {
        pg::ScopedInterruptHandler interruptHandler;
        pg::RenderCommandIo io;
        io.out = &std::cout;
        io.messages = &std::cerr;
        io.progressStream = stderr;
        io.progressInteractive = pg::ProgressBar::isTerminal(stderr);
        io.cancel = interruptHandler.cancelFlag();
        return pg::runRenderCommand(commandLine, io);
    } catch (const std::exception& error) {
        std::cerr << programName << ": error: " << error.what() << "\n";
        return pg::kExitFailure;
    }
}
