// The one argument parser of every subcommand: options with or without a value (`--out DIR`,
// `--out=DIR`), short aliases, positionals, `--help` / `-h` from the same table that parses,
// and usage errors that name the offending option.
#pragma once
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace shearlab {

// A usage problem: the command prints it with its usage line and exits 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ArgParser {
 public:
  // `synopsis`: the usage lines after "usage: "; `summary`: one line on what the command does.
  ArgParser(std::string command, std::string synopsis, std::string summary);

  // An option without a value.
  ArgParser& flag(const std::string& name, const std::string& help, std::function<void()> set,
                  const std::string& alias = "");
  ArgParser& flag(const std::string& name, const std::string& help, bool* target,
                  const std::string& alias = "");
  // An option with a value; `set` may throw UsageError (or any error naming the option).
  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help,
                    std::function<void(const std::string&)> set, const std::string& alias = "");
  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help,
                    std::string* target, const std::string& alias = "");
  // Positionals in order; an optional one may be left out.
  ArgParser& positional(const std::string& metavar, const std::string& help, std::string* target,
                        bool required = true);
  // Runs after the arguments are read (not after help): cross-option checks and defaults;
  // throw UsageError for a conflict.
  ArgParser& check(std::function<void()> f);
  // Free text after the option list (examples, modes).
  ArgParser& epilog(const std::string& text);

  // False when --help or -h was given (the help is printed to stdout and nothing else is
  // checked); throws UsageError for an unknown option, a missing value or a missing positional.
  bool parse(const std::vector<std::string>& args) const;
  std::string help() const;
  std::string usage() const { return "usage: " + synopsis_; }
  const std::string& command() const { return command_; }

 private:
  struct Option {
    std::string name, alias, metavar, help;
    std::function<void(const std::string&)> set;  // metavar empty: called with ""
  };
  struct Positional {
    std::string metavar, help;
    std::string* target;
    bool required;
  };
  const Option* find(const std::string& name) const;
  std::string command_, synopsis_, summary_, epilog_;
  std::function<void()> check_;
  std::vector<Option> options_;
  std::vector<Positional> positionals_;
};

// Runs `body` with the usual exit codes: 0 after help, 2 with the message and usage line on a
// UsageError (printed as "shearlab COMMAND: message").
int runParsed(const ArgParser& parser, const std::vector<std::string>& args,
              const std::function<int()>& body);

// Number parsing for option callbacks: the whole text must be a number, else UsageError
// "OPTION must be ..., got 'TEXT'".
double parseNumber(const std::string& option, const std::string& text, double lo, double hi,
                   const std::string& what);
int parseInteger(const std::string& option, const std::string& text, int lo, int hi);

}  // namespace shearlab
