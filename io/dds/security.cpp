#include "io/dds/security.h"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>

#include <fstream>
#include <memory>
#include <sstream>

#include "io/dds/config.h"

// Where Cyclone's security plugins are (Debian ships them outside the loader's path, in
// <libdir>/libddsc0debian/); empty: let Cyclone find them by name (a Cyclone built from source).
#ifndef TRELLIS_DDS_SECURITY_PLUGIN_DIR
#define TRELLIS_DDS_SECURITY_PLUGIN_DIR ""
#endif

namespace trellis::dds {

SecurityError::SecurityError(std::string field, std::string file, const std::string& why)
    : std::runtime_error("security." + field + " '" + file + "': " + why),
      field_(std::move(field)),
      file_(std::move(file)) {}

SecurityFiles enclave_files(const std::string& dir) {
  const std::string d = dir.empty() || dir.back() == '/' ? dir : dir + "/";
  return {d + "identity_ca.cert.pem", d + "cert.pem", d + "key.pem", d + "permissions_ca.cert.pem",
          d + "governance.p7s", d + "permissions.p7s"};
}

std::string& security_field(SecurityFiles& files, std::string_view field) {
  if (field == "identity_ca") return files.identity_ca;
  if (field == "identity_certificate") return files.identity_certificate;
  if (field == "private_key") return files.private_key;
  if (field == "permissions_ca") return files.permissions_ca;
  if (field == "governance") return files.governance;
  if (field == "permissions") return files.permissions;
  throw std::invalid_argument("no security field '" + std::string(field) + "'");
}

namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
struct StoreCtxFree {
  void operator()(X509_STORE_CTX* c) const { X509_STORE_CTX_free(c); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Cert = std::unique_ptr<X509, X509Free>;

// OpenSSL's queued errors as text (and clears the queue), "" when none.
std::string openssl_errors() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out;
}

// One field: its name and path, for errors.
struct Field {
  const char* name;
  const std::string& path;
  [[noreturn]] void fail(const std::string& why) const {
    const std::string ssl = openssl_errors();
    throw SecurityError(name, path, ssl.empty() ? why : why + " (" + ssl + ")");
  }
};

// The file's bytes in a memory BIO; fails when unset, missing, not a regular file or unreadable.
Bio read_file(const Field& f) {
  if (f.path.empty()) throw SecurityError(f.name, f.path, "not set");
  struct stat st {};
  if (::stat(f.path.c_str(), &st) != 0) f.fail("cannot be read: no such file");
  if (!S_ISREG(st.st_mode)) f.fail("is not a regular file");
  std::ifstream in(f.path, std::ios::binary);
  if (!in.is_open()) f.fail("cannot be opened (no read permission?)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) f.fail("cannot be read");
  const std::string bytes = text.str();
  if (bytes.empty()) f.fail("is empty");
  Bio bio(BIO_new(BIO_s_mem()));
  if (!bio || BIO_write(bio.get(), bytes.data(), static_cast<int>(bytes.size())) != static_cast<int>(bytes.size()))
    f.fail("out of memory");
  return bio;
}

Cert read_certificate(const Field& f) {
  const Bio bio = read_file(f);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) f.fail("is not a PEM X.509 certificate");
  if (X509_cmp_current_time(X509_get0_notBefore(cert.get())) >= 0) f.fail("is not valid yet (notBefore)");
  if (X509_cmp_current_time(X509_get0_notAfter(cert.get())) <= 0) f.fail("has expired (notAfter)");
  return cert;
}

std::unique_ptr<X509_STORE, StoreFree> store_of(X509* ca, const Field& f) {
  std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) f.fail("cannot build a certificate store");
  return store;
}

void check_signed_by(X509* cert, X509* ca, const Field& f, const char* ca_field) {
  const auto store = store_of(ca, f);
  std::unique_ptr<X509_STORE_CTX, StoreCtxFree> ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1) f.fail("cannot verify");
  if (X509_verify_cert(ctx.get()) != 1)
    f.fail(std::string("is not a valid certificate of ") + ca_field + ": " +
           X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
}

void check_private_key(const Field& f, X509* cert) {
  const Bio bio = read_file(f);
  // A null passphrase callback that refuses: an encrypted key fails here instead of prompting on a terminal.
  auto no_passphrase = [](char*, int, int, void*) -> int { return -1; };
  std::unique_ptr<EVP_PKEY, KeyFree> key(PEM_read_bio_PrivateKey(bio.get(), nullptr, no_passphrase, nullptr));
  if (!key) f.fail("is not an unencrypted PEM private key");
  if (X509_check_private_key(cert, key.get()) != 1) f.fail("is not the key of identity_certificate");
}

// The same check as Cyclone's access control plugin: an S/MIME document whose signature verifies against the CA.
void check_signed_document(const Field& f, X509* ca) {
  const Bio bio = read_file(f);
  BIO* content = nullptr;
  std::unique_ptr<PKCS7, Pkcs7Free> p7(SMIME_read_PKCS7(bio.get(), &content));
  const Bio content_owner(content);
  if (!p7) f.fail("is not an S/MIME signed document (openssl smime -sign)");
  const auto store = store_of(ca, f);
  const Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    f.fail("its signature does not verify against permissions_ca");
}

std::string file_uri(const std::string& path) { return "file:" + path; }

std::string plugin(const char* name) {
  const std::string dir = TRELLIS_DDS_SECURITY_PLUGIN_DIR;
  // Cyclone adds "lib" and ".so" to a bare name, and uses a path with a '/' as it is.
  return dir.empty() ? std::string(name) : dir + "/lib" + name + ".so";
}

}  // namespace

void check_security_files(const SecurityFiles& s) {
  ERR_clear_error();
  const Field identity_ca{"identity_ca", s.identity_ca};
  const Field identity_certificate{"identity_certificate", s.identity_certificate};
  const Field private_key{"private_key", s.private_key};
  const Field permissions_ca{"permissions_ca", s.permissions_ca};
  const Field governance{"governance", s.governance};
  const Field permissions{"permissions", s.permissions};

  const Cert id_ca = read_certificate(identity_ca);
  const Cert id = read_certificate(identity_certificate);
  check_signed_by(id.get(), id_ca.get(), identity_certificate, "identity_ca");
  check_private_key(private_key, id.get());
  const Cert perm_ca = read_certificate(permissions_ca);
  check_signed_document(governance, perm_ca.get());
  check_signed_document(permissions, perm_ca.get());
}

std::string security_config_xml(const SecurityFiles& s) {
  auto library = [](const char* name, const char* init, const char* fini) {
    return std::string("<Library path=\"") + xml_escape(plugin(name)) + "\" initFunction=\"" + init +
           "\" finalizeFunction=\"" + fini + "\"/>";
  };
  auto element = [](const char* tag, const std::string& path) {
    return std::string("<") + tag + ">" + xml_escape(file_uri(path)) + "</" + tag + ">";
  };
  std::string x = "<Security><Authentication>";
  x += library("dds_security_auth", "init_authentication", "finalize_authentication");
  x += element("IdentityCA", s.identity_ca);
  x += element("IdentityCertificate", s.identity_certificate);
  x += element("PrivateKey", s.private_key);
  x += "</Authentication><AccessControl>";
  x += library("dds_security_ac", "init_access_control", "finalize_access_control");
  x += element("PermissionsCA", s.permissions_ca);
  x += element("Governance", s.governance);
  x += element("Permissions", s.permissions);
  x += "</AccessControl><Cryptographic>";
  x += library("dds_security_crypto", "init_crypto", "finalize_crypto");
  x += "</Cryptographic></Security>";
  return x;
}

dds_qos_t* security_qos(const SecurityFiles& s) {
  dds_qos_t* q = dds_create_qos();
  auto prop = [q](const char* name, const std::string& value) { dds_qset_prop(q, name, value.c_str()); };
  prop("dds.sec.auth.library.path", plugin("dds_security_auth"));
  prop("dds.sec.auth.library.init", "init_authentication");
  prop("dds.sec.auth.library.finalize", "finalize_authentication");
  prop("dds.sec.auth.identity_ca", file_uri(s.identity_ca));
  prop("dds.sec.auth.identity_certificate", file_uri(s.identity_certificate));
  prop("dds.sec.auth.private_key", file_uri(s.private_key));
  prop("dds.sec.access.library.path", plugin("dds_security_ac"));
  prop("dds.sec.access.library.init", "init_access_control");
  prop("dds.sec.access.library.finalize", "finalize_access_control");
  prop("dds.sec.access.permissions_ca", file_uri(s.permissions_ca));
  prop("dds.sec.access.governance", file_uri(s.governance));
  prop("dds.sec.access.permissions", file_uri(s.permissions));
  prop("dds.sec.crypto.library.path", plugin("dds_security_crypto"));
  prop("dds.sec.crypto.library.init", "init_crypto");
  prop("dds.sec.crypto.library.finalize", "finalize_crypto");
  return q;
}

}  // namespace trellis::dds
