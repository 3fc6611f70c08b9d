#pragma once
// DDS Security for a ROS 2-style participant, from an SROS2 keystore: the enclave's six files
// (<keystore>/enclaves/<enclave>/{identity_ca.cert.pem, cert.pem, key.pem, permissions_ca.cert.pem,
// governance.p7s, permissions.p7s}) become Fast DDS's builtin plugins' properties (PKI-DH authentication,
// Access-Permissions, AES-GCM-GMAC), as rmw_fastrtps sets them. ROS 2's variables apply as rcl reads them:
// ROS_SECURITY_ENABLE=true turns security on, ROS_SECURITY_KEYSTORE names the keystore,
// ROS_SECURITY_ENCLAVE_OVERRIDE the enclave, ROS_SECURITY_STRATEGY=Enforce|Permissive what a missing file means
// (Enforce: the participant is not created; Permissive: it runs without security and says so).
//
// Checked before Fast DDS sees them, so that start-up says which file and why rather than "participant not
// created": every file present, the identity certificate within its validity period and issued by the identity
// CA (OpenSSL), the private key matching it.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <functional>
#include <stdexcept>
#include <string>

namespace cdik::ros_dds {

struct SecurityConfig {
  bool enabled = false;
  std::string keystore;       ///< the SROS2 keystore folder
  std::string enclave = "/";  ///< e.g. "/cdik" (absolute, as ROS names enclaves)
  bool enforce = true;        ///< Enforce (true) or Permissive
};

/// A security set-up that cannot be used (a file missing, a certificate expired or from another CA).
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `configured` with ROS 2's variables applied (`getenv` for tests; nullptr result: unset).
SecurityConfig applyRosSecurityEnvironment(SecurityConfig configured,
                                           const std::function<const char*(const char*)>& getenv);

/// The enclave's folder in the keystore: <keystore>/enclaves/<enclave without its leading '/'>.
std::string enclaveFolder(const SecurityConfig& security);

/// Checks the enclave's files (SecurityError names the file and the reason) and sets the participant's
/// security properties. A disabled config leaves `qos` as it is. With Permissive and files missing: leaves it
/// as it is and returns the reason (empty when security was applied or not asked for).
std::string applySecurity(const SecurityConfig& security, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace cdik::ros_dds
