#include "actor/evaluated_paths.h"

#include <fstream>
#include <sstream>

#include "common/error.h"
#include "env/environment.h"

namespace rilo::actor {

std::string FormatPaths(const std::string& policy, const std::vector<EvaluatedEpisode>& episodes) {
  if (policy.find_first_of("\t\n") != std::string::npos) {
    throw InputError("policy label '" + policy + "' holds a tab or a newline");
  }
  std::string out;
  for (size_t k = 0; k < episodes.size(); ++k) {
    const EvaluatedEpisode& e = episodes[k];
    std::string cells = env::EncodeCells(e.map);
    for (char& c : cells) c = static_cast<char>('0' + c);
    std::string positions;
    for (size_t i = 0; i < e.positions.size(); ++i) {
      positions += (i ? "," : "") + std::to_string(e.positions[i]);
    }
    out += policy + "\t" + std::to_string(k) + "\t" + env::OutcomeName(e.outcome) + "\t" +
           std::to_string(e.steps) + "\t" + std::to_string(e.map.width) + "\t" +
           std::to_string(e.map.height) + "\t" + cells + "\t" + positions + "\n";
  }
  return out;
}

std::vector<env::GridMap> ReadPathsMaps(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path);
  std::vector<env::GridMap> maps;
  std::string line, first_policy;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    const auto bad = [&](const std::string& why) {
      return InputError(path + ":" + std::to_string(number) + ": " + why +
                        "; accepted: the lines rilo eval --paths-out writes");
    };
    std::vector<std::string> fields;
    std::stringstream split(line);
    for (std::string field; std::getline(split, field, '\t');) fields.push_back(field);
    if (fields.size() != 8) {
      throw bad(std::to_string(fields.size()) + " fields instead of 8");
    }
    if (first_policy.empty()) first_policy = fields[0];
    if (fields[0] != first_policy) continue;
    int width = 0, height = 0;
    try {
      width = std::stoi(fields[4]);
      height = std::stoi(fields[5]);
    } catch (const std::exception&) {
      throw bad("width '" + fields[4] + "' or height '" + fields[5] + "' is not a number");
    }
    std::string cells = fields[6];
    for (char& c : cells) {
      if (c < '0' || c > '2') throw bad("a cell '" + std::string(1, c) + "' other than 0, 1, 2");
      c = static_cast<char>(c - '0');
    }
    env::GridMap map;
    try {
      map = env::DecodeCells(width, height, cells);
      const std::string& positions = fields[7];
      map.start = std::stoi(positions.substr(0, positions.find(',')));
    } catch (const InputError& e) {
      throw bad(e.what());
    } catch (const std::exception&) {
      throw bad("no start position in '" + fields[7] + "'");
    }
    maps.push_back(std::move(map));
  }
  if (maps.empty()) throw InputError(path + " holds no episodes");
  return maps;
}

}  // namespace rilo::actor
