#include "transport/curve.h"

#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "common/error.h"
#include "common/file_util.h"
#include "common/logging.h"
#include "common/thread_name.h"

namespace rilo::transport {
namespace fs = std::filesystem;
namespace {

constexpr size_t kZ85KeyLength = 40;

bool IsZ85Key(const std::string& key) {
  if (key.size() != kZ85KeyLength) return false;
  uint8_t binary[32];
  return zmq_z85_decode(binary, key.c_str()) != nullptr;
}

std::string Binary(const std::string& z85) {
  uint8_t binary[32];
  if (zmq_z85_decode(binary, z85.c_str()) == nullptr) return "";
  return std::string(reinterpret_cast<const char*>(binary), sizeof binary);
}

std::string Z85(const std::string& binary) {
  if (binary.size() != 32) return "(not a 32-byte key)";
  char text[kZ85KeyLength + 1];
  zmq_z85_encode(text, reinterpret_cast<const uint8_t*>(binary.data()), binary.size());
  return text;
}

// Creates `path` with `text`, readable by its owner only when `secret`; never replaces one.
void CreateKeyFile(const fs::path& path, const std::string& text, bool secret) {
  if (fs::exists(path)) throw InputError(path.string() + " exists; a key is never replaced");
  WriteStringToFile(path.string(), text);
  std::error_code error;
  fs::permissions(path,
                  secret ? fs::perms::owner_read | fs::perms::owner_write
                         : fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                               fs::perms::others_read,
                  error);
  if (error) throw IoError("cannot set the mode of " + path.string() + ": " + error.message());
}

}  // namespace

CurveKeyPair NewCurveKeyPair() {
  char public_key[kZ85KeyLength + 1];
  char secret_key[kZ85KeyLength + 1];
  if (zmq_curve_keypair(public_key, secret_key) != 0) {
    throw std::runtime_error("this libzmq has no CURVE support (zmq_curve_keypair: " +
                             std::string(zmq_strerror(zmq_errno())) + ")");
  }
  return {public_key, secret_key};
}

void WriteKeyPair(const fs::path& path, const CurveKeyPair& pair) {
  const fs::path key = path.string() + ".key";
  const fs::path pub = path.string() + ".pub";
  if (fs::exists(key) || fs::exists(pub)) {
    throw InputError((fs::exists(key) ? key : pub).string() + " exists; a key is never replaced");
  }
  std::error_code error;
  fs::create_directories(path.parent_path(), error);
  if (error) throw IoError("cannot create " + path.parent_path().string() + ": " + error.message());
  CreateKeyFile(key, "public " + pair.public_key + "\nsecret " + pair.secret_key + "\n", true);
  CreateKeyFile(pub, "public " + pair.public_key + "\n", false);
}

void WritePublicKey(const fs::path& path, const std::string& public_key) {
  std::error_code error;
  fs::create_directories(path.parent_path(), error);
  if (error) throw IoError("cannot create " + path.parent_path().string() + ": " + error.message());
  CreateKeyFile(path, "public " + public_key + "\n", false);
}

CurveKeyPair ReadKeyFile(const fs::path& path, bool need_secret) {
  std::string text;
  try {
    text = ReadFileToString(path.string());
  } catch (const IoError& e) {
    throw InputError(std::string("CURVE key: ") + e.what());
  }
  CurveKeyPair pair;
  std::istringstream lines(text);
  std::string word, key;
  while (lines >> word >> key) {
    if (!IsZ85Key(key)) {
      throw InputError(path.string() + ": \"" + word + "\" is not a 40-character Z85 key");
    }
    if (word == "public") {
      pair.public_key = key;
    } else if (word == "secret") {
      pair.secret_key = key;
    } else {
      throw InputError(path.string() + ": unknown line \"" + word + "\"; accepted: public, secret");
    }
  }
  if (pair.public_key.empty()) throw InputError(path.string() + " holds no public key");
  if (need_secret && pair.secret_key.empty()) {
    throw InputError(path.string() + " holds no secret key (a .pub file? the .key is needed)");
  }
  return pair;
}

void SecureServer(zmq::socket_t& socket, const CurveSecurity* security) {
  if (security == nullptr || !security->serves()) return;
  socket.set(zmq::sockopt::curve_server, 1);
  socket.set(zmq::sockopt::curve_secretkey, security->server.secret_key);
  socket.set(zmq::sockopt::zap_domain, "rilo");
}

void SecureClient(zmq::socket_t& socket, const CurveSecurity* security) {
  if (security == nullptr || !security->connects()) return;
  socket.set(zmq::sockopt::curve_serverkey, security->server_public_key);
  socket.set(zmq::sockopt::curve_publickey, security->client.public_key);
  socket.set(zmq::sockopt::curve_secretkey, security->client.secret_key);
}

ZapAuthenticator::ZapAuthenticator(zmq::context_t& context,
                                   const std::vector<std::string>& allowed) {
  for (const std::string& key : allowed) {
    const std::string binary = Binary(key);
    if (binary.empty()) throw InputError("\"" + key + "\" is not a Z85 CURVE key");
    allowed_.insert(binary);
  }
  socket_ = std::make_unique<zmq::socket_t>(context, zmq::socket_type::rep);
  socket_->set(zmq::sockopt::linger, 0);
  socket_->bind("inproc://zeromq.zap.01");  // before any secured socket can ask
  thread_ = std::thread([this] {
    NameThisThread("rilo-zap");
    Serve(*socket_);
  });
}

ZapAuthenticator::~ZapAuthenticator() {
  stop_.store(true);
  thread_.join();
}

void ZapAuthenticator::Serve(zmq::socket_t& socket) {
  RateLimitedLog refusals(RoleLogger("auth"));
  std::vector<zmq::message_t> frames;
  while (!stop_.load()) {
    zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
    try {
      if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) <= 0) continue;
      frames.clear();
      zmq::message_t frame;
      do {
        if (!socket.recv(frame, zmq::recv_flags::dontwait)) break;
        frames.emplace_back(std::move(frame));
      } while (frames.back().more());
    } catch (const zmq::error_t& e) {
      if (e.num() == ETERM) return;
      continue;
    }
    // version, request id, domain, address, routing id, mechanism, credentials...
    const auto text = [&](size_t i) { return i < frames.size() ? frames[i].to_string() : ""; };
    const std::string mechanism = text(5);
    const std::string key = text(6);
    const bool admit =
        frames.size() == 7 && text(0) == "1.0" && mechanism == "CURVE" && allowed_.count(key) > 0;
    if (admit) {
      ++admitted_;
    } else {
      ++refused_;
      refusals.Warn(
          "refused a client",
          "from " + text(3) + ", mechanism " + (mechanism.empty() ? "?" : mechanism) +
              (mechanism == "CURVE" ? ", public key " + Z85(key) + " is not allowed" : ""));
    }
    const std::string reply[] = {
        "1.0", text(1), admit ? "200" : "400", admit ? "OK" : "not allowed", "", ""};
    try {
      for (size_t i = 0; i < 6; ++i) {
        socket.send(zmq::buffer(reply[i]),
                    i + 1 < 6 ? zmq::send_flags::sndmore : zmq::send_flags::none);
      }
    } catch (const zmq::error_t& e) {
      if (e.num() == ETERM) return;
    }
  }
}

std::vector<std::string> KeyFolder::AllowedKeys() const {
  std::vector<std::string> keys;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(allowed(), error)) {
    if (entry.path().extension() != ".pub") continue;
    keys.push_back(ReadKeyFile(entry.path(), false).public_key);
  }
  if (error) throw InputError("cannot list " + allowed().string() + ": " + error.message());
  if (keys.empty()) {
    throw InputError(allowed().string() + " holds no .pub key: the server would admit nobody");
  }
  return keys;
}

}  // namespace rilo::transport
