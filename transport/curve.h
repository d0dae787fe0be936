// CURVE encryption and authentication for the roles' tcp:// sockets (ZeroMQ's CurveZMQ, with
// libsodium). A job has one server key pair, held by the roles that bind (learner,
// discriminator), and a key pair per kind of client (actor, discriminator, replay). A process
// that binds also runs a ZapAuthenticator: it admits a client only when the client's public
// key is on the allowlist and refuses every other one, counted and logged. A refused client
// gets nothing in and nothing out: libzmq drops the connection before any message.
//
// Key files (`rilo keys`, KeyFolder below) hold Z85 text: "public KEY" and, in a secret key
// file only, "secret KEY", one per line.
// Thread safety: the functions are pure or touch only their arguments; a ZapAuthenticator runs
// its own thread and may be read from any.
#ifndef RILO_TRANSPORT_CURVE_H_
#define RILO_TRANSPORT_CURVE_H_

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <zmq.hpp>

namespace rilo::transport {

struct CurveKeyPair {
  std::string public_key;  // Z85, 40 characters
  std::string secret_key;  // Z85, 40 characters; empty when only the public key is known
};

// Throws std::runtime_error when this libzmq was built without CURVE.
CurveKeyPair NewCurveKeyPair();

// Writes <path>.key (public and secret, mode 0600) and <path>.pub (public only). Refuses to
// replace either. Throws IoError / InputError.
void WriteKeyPair(const std::filesystem::path& path, const CurveKeyPair& pair);
// Writes a public key file (`path` ends in .pub) for an allowlist; refuses to replace one.
void WritePublicKey(const std::filesystem::path& path, const std::string& public_key);
// Reads a .key or .pub file; throws InputError naming the file and what is wrong (a missing
// or malformed key, a .pub where a secret is needed when `need_secret`).
CurveKeyPair ReadKeyFile(const std::filesystem::path& path, bool need_secret);

// What one process uses: as a server (binding) and as a client (connecting). A field left
// empty means that side is not secured; a socket of a secured side refuses plain peers.
struct CurveSecurity {
  CurveKeyPair server;            // to bind: the server's pair with its secret
  CurveKeyPair client;            // to connect: this client's pair with its secret
  std::string server_public_key;  // to connect: whom the client trusts
  bool serves() const { return !server.secret_key.empty(); }
  bool connects() const { return !client.secret_key.empty(); }
};

// Sets a socket's CURVE options before it binds (server) or connects (client); a null
// `security`, or one without that side, leaves it plain.
void SecureServer(zmq::socket_t& socket, const CurveSecurity* security);
void SecureClient(zmq::socket_t& socket, const CurveSecurity* security);

// The ZAP handler of one process (context): answers libzmq's authentication requests on
// inproc://zeromq.zap.01, admitting CURVE clients whose public key is in `allowed` (Z85) and
// refusing everything else: other mechanisms, unknown keys, malformed requests. Construct it
// before any secured socket binds, and keep it alive while they are open.
class ZapAuthenticator {
 public:
  ZapAuthenticator(zmq::context_t& context, const std::vector<std::string>& allowed);
  ~ZapAuthenticator();
  ZapAuthenticator(const ZapAuthenticator&) = delete;
  ZapAuthenticator& operator=(const ZapAuthenticator&) = delete;

  uint64_t admitted() const { return admitted_.load(); }
  uint64_t refused() const { return refused_.load(); }
  const std::atomic<uint64_t>& refused_counter() const { return refused_; }

 private:
  void Serve(zmq::socket_t& socket);

  std::set<std::string> allowed_;  // 32-byte binary keys
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> admitted_{0};
  std::atomic<uint64_t> refused_{0};
  std::unique_ptr<zmq::socket_t> socket_;  // bound by the constructor, used by the thread
  std::thread thread_;
};

// A job's key folder as `rilo keys DIR` makes it:
//   DIR/server.key, DIR/server.pub          the server pair
//   DIR/clients/NAME.key, NAME.pub          one pair per kind of client
//   DIR/allowed/NAME.pub                    the public keys the servers admit
// A host needs only its part: servers server.key and allowed/, clients server.pub and their
// own clients/NAME.key.
struct KeyFolder {
  std::filesystem::path dir;
  std::filesystem::path server_key() const { return dir / "server.key"; }
  std::filesystem::path server_public() const { return dir / "server.pub"; }
  std::filesystem::path client_key(const std::string& name) const {
    return dir / "clients" / (name + ".key");
  }
  std::filesystem::path allowed() const { return dir / "allowed"; }
  // The Z85 public keys of every allowed/*.pub; throws InputError for a malformed file or an
  // empty list (a server that admits nobody is a mistake, said at its start).
  std::vector<std::string> AllowedKeys() const;
};

}  // namespace rilo::transport

#endif  // RILO_TRANSPORT_CURVE_H_
