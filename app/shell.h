// `motive shell`: the command table in a session with a current context
// (open DEMO, seg N, frame N), session parameters for `reason`, and `next`
// over the last `find`. On a terminal it reads lines with GNU readline
// (history across sessions, tab completion); otherwise it reads a script from
// standard input and prints results without prompts.
#pragma once

#include "app/cli.h"

#include <istream>
#include <string>
#include <vector>

namespace motive {

/// Splits a command line like a POSIX shell does, without running anything:
/// blanks separate words, '...' quotes literally, "..." quotes with \" and
/// \\ escapes, a backslash escapes one character, and # at the start of a
/// word begins a comment. Throws CommandError on an unterminated quote.
std::vector<std::string> SplitCommandLine(const std::string& line);

/// Runs a script line by line against the project file `db` (blank lines and
/// # comments skipped; an error is reported as "line N: ..." on env.err and
/// the script goes on). With `echo` each command line is printed after the
/// prompt before its output, as on a terminal. Returns 0 when every command
/// succeeded, else 1.
int RunShellScript(std::istream& in, const std::string& db, CommandEnv& env, bool echo = false);

/// The interactive session on the terminal. Returns 0.
int RunInteractiveShell(const std::string& db, CommandEnv& env);

/// The words that may complete the last word of `line_before_cursor` (all
/// candidates that start with it): command, subcommand and option names,
/// demo ids, segment indices, object and parameter names, find keys.
std::vector<std::string> CompleteLine(const std::string& line_before_cursor, const std::string& db,
                                      const CommandEnv& env);

/// The history file: $MOTIVE_HISTORY, else $HOME/.motive_history; empty when neither is set.
std::string HistoryPath();

}  // namespace motive
