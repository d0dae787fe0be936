// rilo keys DIR [--client NAME]...: a job's CURVE key folder (transport/curve.h KeyFolder): the
// server pair, one pair per kind of client, and the allowlist of their public keys.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "common/error.h"
#include "transport/curve.h"

namespace rilo::cli {
namespace {

namespace fs = std::filesystem;

struct KeysFlags {
  std::string dir;
  std::vector<std::string> clients;
};

void CheckName(const std::string& name) {
  bool ok = !name.empty() && name.size() <= 64;
  for (char c : name)
    ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_');
  if (!ok) {
    throw InputError("--client \"" + name +
                     "\" is invalid; accepted: 1-64 letters, digits, '-' or '_'");
  }
}

void MakeKeys(const KeysFlags& f) {
  const transport::KeyFolder keys{f.dir};
  std::vector<std::string> clients = f.clients;
  const bool fresh = !fs::exists(keys.server_key());
  if (fresh) {
    transport::WriteKeyPair(keys.dir / "server", transport::NewCurveKeyPair());
    std::printf("server pair:  %s (secret: the learner's and discriminator's hosts only), %s\n",
                keys.server_key().c_str(), keys.server_public().c_str());
    if (clients.empty()) clients = {"actor", "discriminator", "scorer", "replay"};
  } else if (clients.empty()) {
    throw InputError(f.dir + " holds a server pair already; add clients with --client NAME");
  }
  for (const std::string& name : clients) {
    CheckName(name);
    if (fs::exists(keys.client_key(name))) {
      throw InputError(keys.client_key(name).string() + " exists; a key is never replaced");
    }
  }
  for (const std::string& name : clients) {
    const transport::CurveKeyPair pair = transport::NewCurveKeyPair();
    transport::WriteKeyPair(keys.dir / "clients" / name, pair);
    transport::WritePublicKey(keys.allowed() / (name + ".pub"), pair.public_key);
    std::printf("client %-15s %s, allowed in %s\n", (name + ":").c_str(),
                keys.client_key(name).c_str(), (keys.allowed() / (name + ".pub")).c_str());
  }
  std::printf(
      "set deployment { curve_keys: \"%s\" } in the job's config. Each host needs only its "
      "part: the learner's and discriminator's server.key and allowed/; a client host "
      "server.pub and its clients/NAME.key.\n",
      fs::absolute(keys.dir).c_str());
}

}  // namespace

void AddKeysCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "keys", "make a job's CURVE keys: the server pair, client pairs, the allowlist");
  auto f = std::make_shared<KeysFlags>();
  cmd->add_option("dir", f->dir, "the key folder (made if missing)")->required();
  cmd->add_option("--client", f->clients,
                  "a kind of client to add (default for a new folder: actor, discriminator, "
                  "scorer, replay)");
  cmd->footer(
      "Roles connect as clients/actor, clients/discriminator (to the learner), "
      "clients/scorer (to the discriminator and the learner) and clients/replay (rilo replay). "
      "A folder made before scorers existed takes one with --client scorer. Remove a client's "
      "allowed/NAME.pub and restart the servers "
      "to shut it out. A key is never replaced.");
  cmd->callback([f] { MakeKeys(*f); });
}

}  // namespace rilo::cli
