#include "cdik/ros_dds/security.hpp"

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

namespace cdik::ros_dds {

namespace {

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
struct X509Freer {
  void operator()(X509* certificate) const { X509_free(certificate); }
};
struct KeyFreer {
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
};
struct StoreFreer {
  void operator()(X509_STORE* store) const { X509_STORE_free(store); }
};
struct StoreContextFreer {
  void operator()(X509_STORE_CTX* context) const { X509_STORE_CTX_free(context); }
};

using Certificate = std::unique_ptr<X509, X509Freer>;

Certificate readCertificate(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "r"));
  if (!file) throw SecurityError(path + ": cannot be read");
  Certificate certificate(PEM_read_X509(file.get(), nullptr, nullptr, nullptr));
  if (!certificate) throw SecurityError(path + ": not a PEM certificate");
  return certificate;
}

void checkIdentity(const std::string& folder) {
  const std::string ca_path = folder + "/identity_ca.cert.pem";
  const std::string cert_path = folder + "/cert.pem";
  const std::string key_path = folder + "/key.pem";
  const Certificate ca = readCertificate(ca_path);
  const Certificate certificate = readCertificate(cert_path);
  if (X509_cmp_current_time(X509_get0_notBefore(certificate.get())) > 0) {
    throw SecurityError(cert_path + ": the certificate is not valid yet");
  }
  if (X509_cmp_current_time(X509_get0_notAfter(certificate.get())) < 0) {
    throw SecurityError(cert_path + ": the certificate has expired");
  }
  // Issued by the enclave's identity CA (the chain a peer checks it against).
  std::unique_ptr<X509_STORE, StoreFreer> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  std::unique_ptr<X509_STORE_CTX, StoreContextFreer> context(X509_STORE_CTX_new());
  X509_STORE_CTX_init(context.get(), store.get(), certificate.get(), nullptr);
  if (X509_verify_cert(context.get()) != 1) {
    const int error = X509_STORE_CTX_get_error(context.get());
    throw SecurityError(cert_path + ": not issued by " + ca_path + " (" + X509_verify_cert_error_string(error) + ")");
  }
  std::unique_ptr<std::FILE, FileCloser> key_file(std::fopen(key_path.c_str(), "r"));
  if (!key_file) throw SecurityError(key_path + ": cannot be read");
  std::unique_ptr<EVP_PKEY, KeyFreer> key(PEM_read_PrivateKey(key_file.get(), nullptr, nullptr, nullptr));
  if (!key) throw SecurityError(key_path + ": not a PEM private key");
  if (X509_check_private_key(certificate.get(), key.get()) != 1) {
    throw SecurityError(key_path + ": not the private key of " + cert_path);
  }
}

}  // namespace

SecurityConfig applyRosSecurityEnvironment(SecurityConfig configured,
                                           const std::function<const char*(const char*)>& getenv) {
  if (const char* enable = getenv("ROS_SECURITY_ENABLE"); enable != nullptr && std::string(enable) == "true") {
    configured.enabled = true;
  }
  if (const char* keystore = getenv("ROS_SECURITY_KEYSTORE"); keystore != nullptr && *keystore != '\0') {
    configured.keystore = keystore;
  }
  if (const char* enclave = getenv("ROS_SECURITY_ENCLAVE_OVERRIDE"); enclave != nullptr && *enclave != '\0') {
    configured.enclave = enclave;
  }
  if (const char* strategy = getenv("ROS_SECURITY_STRATEGY"); strategy != nullptr && *strategy != '\0') {
    configured.enforce = std::string(strategy) != "Permissive";
  }
  return configured;
}

std::string enclaveFolder(const SecurityConfig& security) {
  std::string enclave = security.enclave;
  while (!enclave.empty() && enclave.front() == '/') enclave.erase(enclave.begin());
  return (std::filesystem::path(security.keystore) / "enclaves" / enclave).lexically_normal().string();
}

std::string applySecurity(const SecurityConfig& security, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (!security.enabled) return "";
  if (security.keystore.empty()) {
    if (!security.enforce) return "security enabled without a keystore (ROS_SECURITY_KEYSTORE): running unsecured";
    throw SecurityError("security is enabled but no keystore is given (security.keystore or ROS_SECURITY_KEYSTORE)");
  }
  const std::string folder = enclaveFolder(security);
  std::vector<std::string> missing;
  for (const char* name : {"identity_ca.cert.pem", "cert.pem", "key.pem", "permissions_ca.cert.pem", "governance.p7s",
                           "permissions.p7s"}) {
    if (!std::filesystem::is_regular_file(folder + "/" + name)) missing.push_back(folder + "/" + name);
  }
  if (!missing.empty()) {
    std::string list;
    for (const std::string& path : missing) list += (list.empty() ? "" : ", ") + path;
    if (!security.enforce)
      return "enclave " + security.enclave + ": missing " + list + " (Permissive: running unsecured)";
    throw SecurityError("enclave " + security.enclave + ": missing " + list);
  }
  checkIdentity(folder);
  const std::string uri = "file://" + std::filesystem::absolute(folder).lexically_normal().string() + "/";
  auto& properties = qos.properties().properties();
  const std::vector<std::pair<std::string, std::string>> settings{
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri + "identity_ca.cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri + "cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri + "key.pem"},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri + "permissions_ca.cert.pem"},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri + "governance.p7s"},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri + "permissions.p7s"},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
  for (const auto& [name, value] : settings) properties.emplace_back(name, value);
  return "";
}

}  // namespace cdik::ros_dds
