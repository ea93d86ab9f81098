// DDS Security (OMG DDS Security 1.1 with Cyclone's builtin plugins: PKI-DH authentication, permissions access
// control, AES-GCM-GMAC cryptography) for a trellis participant. docs/security.md.
//
// A participant is secured by six files, made by scripts/make-security.sh (or taken from an SROS2 enclave):
// the identity CA's certificate, this participant's certificate and private key, the permissions CA's
// certificate, and the governance and permissions documents signed (S/MIME) by the permissions CA.
// check_security_files() verifies them with OpenSSL before any DDS entity exists, so that a wrong file is
// reported by the field that names it rather than as a participant that Cyclone refuses to create.
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace trellis::dds {

struct SecurityFiles {
  std::string identity_ca;           // PEM certificate of the CA that signs identities
  std::string identity_certificate;  // PEM certificate of this participant, signed by identity_ca
  std::string private_key;           // PEM private key of identity_certificate (unencrypted)
  std::string permissions_ca;        // PEM certificate of the CA that signs governance and permissions
  std::string governance;            // S/MIME-signed governance document (.p7s)
  std::string permissions;           // S/MIME-signed permissions document of this participant (.p7s)
  bool operator==(const SecurityFiles&) const = default;
};

// The field names as they appear in configuration files (`security:` sections), in declaration order.
inline constexpr const char* kSecurityFields[] = {"identity_ca", "identity_certificate", "private_key",
                                                  "permissions_ca", "governance", "permissions"};

// A problem with one of the files: field() is its name in kSecurityFields, file() the path.
class SecurityError : public std::runtime_error {
 public:
  SecurityError(std::string field, std::string file, const std::string& why);
  const std::string& field() const noexcept { return field_; }
  const std::string& file() const noexcept { return file_; }

 private:
  std::string field_;
  std::string file_;
};

// The files of an SROS2 enclave folder (as scripts/make-security.sh writes them too): identity_ca.cert.pem,
// cert.pem, key.pem, permissions_ca.cert.pem, governance.p7s, permissions.p7s.
SecurityFiles enclave_files(const std::string& dir);

// The path of `field` (one of kSecurityFields) in files; throws std::invalid_argument for another name.
std::string& security_field(SecurityFiles& files, std::string_view field);

// Verifies every file: each set and readable; the certificates parse and are valid now; identity_certificate is
// signed by identity_ca and private_key is its key; governance and permissions are signed by permissions_ca.
// Throws SecurityError for the first problem (in kSecurityFields order).
void check_security_files(const SecurityFiles& files);

// The <Security> element of a Cyclone configuration (inside <Domain>) that loads the builtin plugins with these
// files. Paths are used as given (make them absolute: Cyclone resolves relative ones against its working
// directory).
std::string security_config_xml(const SecurityFiles& files);

// The same as participant QoS properties (dds.sec.*), for a participant that is secured on its own in a domain
// configured without security. The caller owns the result (dds_delete_qos).
dds_qos_t* security_qos(const SecurityFiles& files);

}  // namespace trellis::dds
