#include "coupler/transport/keys.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "common/error.hpp"

namespace mpsfem::transport {

namespace {

constexpr std::size_t kZ85KeyLength = 40;  // 32 bytes in Z85

std::string key_file(const std::string& dir, const std::string& name, const char* kind) {
  return dir + "/" + name + "." + kind;
}

// Written whole or not at all: a temporary beside it, renamed into place.
void write_key(const std::string& path, const std::string& key, mode_t mode) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  const std::string line = key + "\n";
  const bool ok =
      fd >= 0 && ::write(fd, line.data(), line.size()) == ssize_t(line.size()) && ::fsync(fd) == 0;
  const int error = errno;
  if (fd >= 0) ::close(fd);
  if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw UserError(path + ": cannot write the key: " + std::strerror(ok ? errno : error));
  }
}

std::string read_key(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UserError(path + ": cannot read the key: " + std::strerror(errno));
  std::string key;
  std::getline(in, key);
  std::uint8_t bytes[32];
  if (key.size() != kZ85KeyLength || zmq_z85_decode(bytes, key.c_str()) == nullptr)
    throw UserError(path + ": not a CURVE key (40 characters of Z85 text expected)");
  return key;
}

}  // namespace

void make_keys(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
    throw UserError(dir + ": cannot make the key folder: " + std::strerror(errno));
  // The three parts of a run may start at once on one folder: one makes the keys, the others
  // wait and find them, so that no holder ends with the public key of one pair and the secret
  // of another.
  const std::string lock_path = dir + "/.lock";
  const int lock = ::open(lock_path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0600);
  if (lock < 0 || ::flock(lock, LOCK_EX) != 0)
    throw UserError(lock_path + ": cannot lock the key folder: " + std::strerror(errno));
  struct Unlock {
    int fd;
    ~Unlock() { ::close(fd); }
  } unlock{lock};
  for (const char* name : kKeyHolders) {
    const std::string secret = key_file(dir, name, "secret");
    if (::access(secret.c_str(), F_OK) == 0) continue;
    char public_key[kZ85KeyLength + 1], secret_key[kZ85KeyLength + 1];
    if (zmq_curve_keypair(public_key, secret_key) != 0)
      throw UserError("cannot make CURVE keys: " + std::string(zmq_strerror(zmq_errno())));
    write_key(key_file(dir, name, "public"), public_key, 0644);
    write_key(secret, secret_key, 0600);
  }
}

std::string read_public_key(const std::string& dir, const std::string& name) {
  return read_key(key_file(dir, name, "public"));
}

KeyPair read_key_pair(const std::string& dir, const std::string& name) {
  const std::string secret = key_file(dir, name, "secret");
  struct stat st {};
  if (::stat(secret.c_str(), &st) != 0)
    throw UserError(secret + ": cannot read the key: " + std::strerror(errno));
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%03o", static_cast<unsigned>(st.st_mode & 0777));
    throw UserError(secret + ": other users can read this secret key (mode " + mode +
                    "); chmod 600 it");
  }
  return {read_public_key(dir, name), read_key(secret)};
}

}  // namespace mpsfem::transport
