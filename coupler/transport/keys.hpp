#pragma once
// CURVE key pairs of a run (docs/protocol.md, "Security"): one for the coupler and one for each
// participant role, in a key folder as NAME.public and NAME.secret (Z85 text, 40 characters),
// the secrets readable by their owner only. The coupler needs its own pair and the participants'
// public keys; a participant needs its own pair and the coupler's public key.
#include <string>

namespace mpsfem::transport {

struct KeyPair {
  std::string public_key;  // Z85
  std::string secret_key;  // Z85
};

// The key holder of each part of a run: "coupler", "fluid", "structure".
inline constexpr const char* kKeyHolders[] = {"coupler", "fluid", "structure"};

// Makes DIR (mode 0700) and a fresh pair for each holder that has none there; keeps those that
// exist, so that a folder copied to the other machines stays valid.
void make_keys(const std::string& dir);
// DIR/NAME.public; UserError naming the file when it is missing or not a Z85 key.
std::string read_public_key(const std::string& dir, const std::string& name);
// DIR/NAME.public and DIR/NAME.secret; a secret that others can read is refused, as ssh does.
KeyPair read_key_pair(const std::string& dir, const std::string& name);

}  // namespace mpsfem::transport
