#include "cli_args.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace shearlab {

ArgParser::ArgParser(std::string command, std::string synopsis, std::string summary)
    : command_(std::move(command)), synopsis_(std::move(synopsis)), summary_(std::move(summary)) {}

ArgParser& ArgParser::flag(const std::string& name, const std::string& help,
                           std::function<void()> set, const std::string& alias) {
  options_.push_back({name, alias, "", help, [set](const std::string&) { set(); }});
  return *this;
}

ArgParser& ArgParser::flag(const std::string& name, const std::string& help, bool* target,
                           const std::string& alias) {
  return flag(
      name, help, [target] { *target = true; }, alias);
}

ArgParser& ArgParser::option(const std::string& name, const std::string& metavar,
                             const std::string& help, std::function<void(const std::string&)> set,
                             const std::string& alias) {
  options_.push_back({name, alias, metavar, help, std::move(set)});
  return *this;
}

ArgParser& ArgParser::option(const std::string& name, const std::string& metavar,
                             const std::string& help, std::string* target,
                             const std::string& alias) {
  return option(
      name, metavar, help, [target](const std::string& v) { *target = v; }, alias);
}

ArgParser& ArgParser::positional(const std::string& metavar, const std::string& help,
                                 std::string* target, bool required) {
  positionals_.push_back({metavar, help, target, required});
  return *this;
}

ArgParser& ArgParser::check(std::function<void()> f) {
  check_ = std::move(f);
  return *this;
}

ArgParser& ArgParser::epilog(const std::string& text) {
  epilog_ = text;
  return *this;
}

const ArgParser::Option* ArgParser::find(const std::string& name) const {
  for (const auto& o : options_)
    if (o.name == name || (!o.alias.empty() && o.alias == name)) return &o;
  return nullptr;
}

bool ArgParser::parse(const std::vector<std::string>& args) const {
  // Help wins wherever it stands, so `run PRESET --bogus --help` still explains itself.
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << help();
      return false;
    }
  size_t nextPositional = 0;
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a.size() > 1 && a[0] == '-') {
      const size_t eq = a.find('=');
      const std::string name = a.substr(0, eq);
      const Option* o = find(name);
      if (!o) throw UsageError("unknown option " + name);
      if (o->metavar.empty()) {
        if (eq != std::string::npos) throw UsageError(name + " takes no value");
        o->set("");
      } else if (eq != std::string::npos) {
        o->set(a.substr(eq + 1));
      } else {
        if (k + 1 >= args.size()) throw UsageError(name + " needs a value " + o->metavar);
        o->set(args[++k]);
      }
    } else if (nextPositional < positionals_.size()) {
      *positionals_[nextPositional++].target = a;
    } else {
      throw UsageError("unexpected argument " + a);
    }
  }
  for (size_t k = nextPositional; k < positionals_.size(); ++k)
    if (positionals_[k].required) throw UsageError("missing " + positionals_[k].metavar);
  if (check_) check_();
  return true;
}

std::string ArgParser::help() const {
  std::ostringstream m;
  m << usage() << "\n\n" << summary_ << "\n";
  auto row = [&](const std::string& left, const std::string& text) {
    m << "  " << left;
    if (left.size() < 24)
      m << std::string(24 - left.size(), ' ');
    else
      m << "\n" << std::string(26, ' ');
    for (const char c : text) {
      m << c;
      if (c == '\n') m << std::string(26, ' ');
    }
    m << "\n";
  };
  if (!positionals_.empty()) {
    m << "\narguments:\n";
    for (const auto& p : positionals_) row(p.metavar, p.help);
  }
  m << "\noptions:\n";
  for (const auto& o : options_) {
    std::string left = o.name + (o.metavar.empty() ? "" : " " + o.metavar);
    if (!o.alias.empty()) left = o.alias + ", " + left;
    row(left, o.help);
  }
  row("-h, --help", "show this help and exit");
  if (!epilog_.empty()) m << "\n" << epilog_;
  return m.str();
}

int runParsed(const ArgParser& parser, const std::vector<std::string>& args,
              const std::function<int()>& body) {
  try {
    if (!parser.parse(args)) return 0;
  } catch (const UsageError& e) {
    std::cerr << "shearlab " << parser.command() << ": " << e.what() << "\n"
              << parser.usage() << "\n"
              << "(shearlab " << parser.command() << " --help for every option)\n";
    return 2;
  }
  return body();
}

double parseNumber(const std::string& option, const std::string& text, double lo, double hi,
                   const std::string& what) {
  double v = NAN;
  try {
    size_t used = 0;
    v = std::stod(text, &used);
    if (used != text.size()) v = NAN;
  } catch (...) {
  }
  if (!std::isfinite(v) || v < lo || v > hi)
    throw UsageError(option + " must be " + what + ", got '" + text + "'");
  return v;
}

int parseInteger(const std::string& option, const std::string& text, int lo, int hi) {
  long v = lo - 1L;
  try {
    size_t used = 0;
    v = std::stol(text, &used);
    if (used != text.size()) v = lo - 1L;
  } catch (...) {
  }
  if (v < lo || v > hi)
    throw UsageError(option + " must be an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + text + "'");
  return static_cast<int>(v);
}

}  // namespace shearlab
