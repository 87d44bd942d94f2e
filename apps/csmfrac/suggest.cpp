// "Did you mean" for a mistyped command or option: the closest name the
// command line could have meant, by edit distance, or one the typed word
// starts or ends (`--output` for `--out`).
#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "commands.hpp"

namespace csmfrac::cli {

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string withoutDashes(const std::string& word) {
  const std::size_t start = word.find_first_not_of('-');
  return start == std::string::npos ? "" : word.substr(start);
}

// The name among `names` closest to `typed`, or "" when none is close: the
// only name that the word starts or ends (3 letters in common at least,
// dashes not counted), else the nearest by edit distance, at most a third
// of the word's letters off (at least 1).
std::string closest(const std::string& typed, const std::vector<std::string>& names) {
  const std::string word = withoutDashes(typed);
  std::vector<std::string> prefixes;
  for (const std::string& name : names) {
    const std::string bare = withoutDashes(name);
    const std::size_t shorter = std::min(bare.size(), word.size());
    if (shorter >= 3 && bare.compare(0, shorter, word, 0, shorter) == 0) prefixes.push_back(name);
  }
  if (prefixes.size() == 1) return prefixes[0];
  if (prefixes.size() > 1) return "";  // ambiguous: better no guess than a wrong one
  std::string best;
  std::size_t bestDistance = std::max<std::size_t>(1, word.size() / 3) + 1;
  for (const std::string& name : names) {
    const std::size_t d = editDistance(word, withoutDashes(name));
    if (d < bestDistance) {
      bestDistance = d;
      best = name;
    }
  }
  return best;
}

std::vector<std::string> longOptionNames(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options())
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  return names;
}


std::vector<std::string> commandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  return list;
}

// What is wrong with the command word `typed` among `app`'s commands ("" if
// it is one); `where` is "" at the top level, else "mesh ".
std::string unknownCommand(const CLI::App& app, const std::string& typed, const std::string& where) {
  const std::vector<std::string> commands = commandNames(app);
  if (std::find(commands.begin(), commands.end(), typed) != commands.end()) return "";
  if (typed.empty() || typed[0] == '-')
    return where.empty() ? "a command is required (" + joined(commands) + ")"
                         : "'" + where.substr(0, where.size() - 1) + "' needs a command (" + joined(commands) + ")";
  const std::string guess = closest(typed, commands);
  if (!guess.empty()) return "unknown command '" + where + typed + "': did you mean '" + where + guess + "'?";
  return "unknown command '" + where + typed + "' (the commands are " + joined(commands) + ")";
}

}  // namespace

std::string didYouMean(const CLI::App& app, int argc, char** argv) {
  const std::string first = argc > 1 ? argv[1] : "";
  // An empty word, a short option or the `--` separator before the
  // command: CLI11's own message says it better.
  if (argc > 1 && (first.empty() || first == "--" || (first[0] == '-' && first.rfind("--", 0) != 0))) return "";
  if (first.rfind("--", 0) == 0) {  // csmfrac's own options (--help, --version)
    const std::string word = first.substr(0, first.find('='));
    const std::vector<std::string> names = longOptionNames(app);
    if (std::find(names.begin(), names.end(), word) == names.end()) {
      const std::string guess = closest(word, names);
      return guess.empty() ? "unknown option '" + word + "'"
                           : "unknown option '" + word + "': did you mean '" + guess + "'?";
    }
  }
  if (std::string problem = unknownCommand(app, first, ""); !problem.empty()) return problem;
  // Within a command (and one level of sub-command, as in `mesh info`):
  // the first long option it does not have.
  const CLI::App* command = app.get_subcommand(first);
  int i = 2;
  if (!commandNames(*command).empty()) {
    const std::string second = argc > 2 ? argv[2] : "";
    if (second.rfind("-", 0) != 0 || argc == 2) {  // an option there is checked below, against `first`'s
      if (std::string problem = unknownCommand(*command, second, first + " "); !problem.empty()) return problem;
      command = command->get_subcommand(second);
      i = 3;
    }
  }
  const std::vector<std::string> names = longOptionNames(*command);
  for (; i < argc; ++i) {
    std::string word = argv[i];
    if (word == "--") break;  // positionals from here on
    if (word.rfind("--", 0) != 0 || word.size() < 3) continue;
    word = word.substr(0, word.find('='));
    if (std::find(names.begin(), names.end(), word) != names.end()) continue;
    const std::string guess = closest(word, names);
    if (!guess.empty()) return "unknown option '" + word + "': did you mean '" + guess + "'?";
  }
  return "";
}

}  // namespace csmfrac::cli
