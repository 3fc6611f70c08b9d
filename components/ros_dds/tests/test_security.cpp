// DDS Security set-up from an SROS2 keystore: ROS 2's variables over the config, the enclave folder, and the
// start-up checks that name the file and the reason (missing files, an expired certificate, another CA's, a key
// of another certificate), with certificates made here by openssl; a good enclave gives Fast DDS's properties.
#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "cdik/ros_dds/security.hpp"

namespace cdik::ros_dds {
namespace {

namespace fs = std::filesystem;

class Enclaves : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("cdik_security_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    if (std::system("command -v openssl > /dev/null") != 0) GTEST_SKIP() << "openssl is not installed";
    makeCa("ca");
    makeCa("other_ca");
  }
  void TearDown() override { fs::remove_all(root_); }

  void run(const std::string& command) { ASSERT_EQ(std::system((command + " 2> /dev/null").c_str()), 0) << command; }

  void makeCa(const std::string& name) {
    const std::string dir = (root_ / name).string();
    run("openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 30 -subj /CN=" + name +
        " -keyout " + dir + ".key.pem -out " + dir + ".cert.pem");
  }

  /// An enclave folder signed by `ca`; `start` / `end`: openssl ca dates (YYMMDDHHMMSSZ) for an out-of-date one.
  std::string makeEnclave(const std::string& name, const std::string& ca, const std::string& start = "",
                          const std::string& end = "") {
    const fs::path folder = root_ / "keystore" / "enclaves" / name;
    fs::create_directories(folder);
    const std::string f = folder.string();
    run("openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj /CN=" + name + " -keyout " + f +
        "/key.pem -out " + f + "/req.pem");
    const std::string ca_path = (root_ / ca).string();
    if (start.empty()) {
      run("openssl x509 -req -in " + f + "/req.pem -CA " + ca_path + ".cert.pem -CAkey " + ca_path +
          ".key.pem -CAcreateserial -days 10 -out " + f + "/cert.pem");
    } else {
      // openssl ca takes explicit validity dates (x509 -req cannot backdate).
      const fs::path db = root_ / ("db_" + name);
      fs::create_directories(db);
      std::ofstream(db / "index.txt").close();
      std::ofstream(db / "serial") << "01\n";
      std::ofstream(db / "ca.cnf") << "[ca]\ndefault_ca = d\n[d]\ndatabase = " << (db / "index.txt").string()
                                   << "\nserial = " << (db / "serial").string() << "\nnew_certs_dir = " << db.string()
                                   << "\ndefault_md = sha256\npolicy = p\n[p]\ncommonName = supplied\n";
      run("openssl ca -batch -config " + (db / "ca.cnf").string() + " -cert " + ca_path + ".cert.pem -keyfile " +
          ca_path + ".key.pem -startdate " + start + " -enddate " + end + " -in " + f + "/req.pem -out " + f +
          "/cert.pem");
    }
    fs::copy_file(root_ / "ca.cert.pem", folder / "identity_ca.cert.pem");
    fs::copy_file(root_ / "ca.cert.pem", folder / "permissions_ca.cert.pem");
    std::ofstream(folder / "governance.p7s") << "signed governance\n";
    std::ofstream(folder / "permissions.p7s") << "signed permissions\n";
    return f;
  }

  SecurityConfig config(const std::string& enclave) const {
    SecurityConfig security;
    security.enabled = true;
    security.keystore = (root_ / "keystore").string();
    security.enclave = enclave;
    return security;
  }

  static std::string failure(const SecurityConfig& security) {
    eprosima::fastdds::dds::DomainParticipantQos qos;
    try {
      applySecurity(security, qos);
    } catch (const SecurityError& error) {
      return error.what();
    }
    return "";
  }

  fs::path root_;
};

TEST(SecurityEnvironment, RosVariablesApplyOverTheConfig) {
  std::map<std::string, std::string> env{{"ROS_SECURITY_ENABLE", "true"},
                                         {"ROS_SECURITY_KEYSTORE", "/keys"},
                                         {"ROS_SECURITY_ENCLAVE_OVERRIDE", "/operator"},
                                         {"ROS_SECURITY_STRATEGY", "Permissive"}};
  const auto getenv = [&env](const char* name) -> const char* {
    const auto found = env.find(name);
    return found == env.end() ? nullptr : found->second.c_str();
  };
  const SecurityConfig applied = applyRosSecurityEnvironment(SecurityConfig{}, getenv);
  EXPECT_TRUE(applied.enabled);
  EXPECT_EQ(applied.keystore, "/keys");
  EXPECT_EQ(applied.enclave, "/operator");
  EXPECT_FALSE(applied.enforce);
  EXPECT_EQ(enclaveFolder(applied), "/keys/enclaves/operator");
  // Nothing set: the config as it was (plaintext by default).
  const SecurityConfig untouched =
      applyRosSecurityEnvironment(SecurityConfig{}, [](const char*) -> const char* { return nullptr; });
  EXPECT_FALSE(untouched.enabled);
  EXPECT_TRUE(untouched.enforce);
}

TEST_F(Enclaves, AGoodEnclaveGivesFastDdsItsSecurityProperties) {
  const std::string folder = makeEnclave("cdik", "ca");
  eprosima::fastdds::dds::DomainParticipantQos qos;
  EXPECT_EQ(applySecurity(config("/cdik"), qos), "");
  const auto* identity = eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(
      qos.properties(), "dds.sec.auth.builtin.PKI-DH.identity_certificate");
  ASSERT_NE(identity, nullptr);
  EXPECT_EQ(*identity, "file://" + folder + "/cert.pem");
  for (const char* name : {"dds.sec.auth.plugin", "dds.sec.access.plugin", "dds.sec.crypto.plugin",
                           "dds.sec.access.builtin.Access-Permissions.governance",
                           "dds.sec.access.builtin.Access-Permissions.permissions"}) {
    EXPECT_NE(eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(qos.properties(), name), nullptr) << name;
  }
}

TEST_F(Enclaves, EachUnusableEnclaveSaysWhichFileAndWhy) {
  EXPECT_NE(failure(config("/nobody")).find("enclaves/nobody/cert.pem"), std::string::npos);
  makeEnclave("expired", "ca", "200101000000Z", "200102000000Z");
  EXPECT_NE(failure(config("/expired")).find("the certificate has expired"), std::string::npos)
      << failure(config("/expired"));
  makeEnclave("stranger", "other_ca");
  EXPECT_NE(failure(config("/stranger")).find("not issued by"), std::string::npos) << failure(config("/stranger"));
  const std::string swapped = makeEnclave("swapped", "ca");
  makeEnclave("donor", "ca");
  fs::copy_file(root_ / "keystore" / "enclaves" / "donor" / "key.pem", fs::path(swapped) / "key.pem",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(failure(config("/swapped")).find("not the private key of"), std::string::npos);
  SecurityConfig no_keystore = config("/cdik");
  no_keystore.keystore.clear();
  EXPECT_NE(failure(no_keystore).find("no keystore"), std::string::npos);
}

TEST_F(Enclaves, PermissiveRunsUnsecuredAndSaysWhy) {
  SecurityConfig permissive = config("/nobody");
  permissive.enforce = false;
  eprosima::fastdds::dds::DomainParticipantQos qos;
  const std::string reason = applySecurity(permissive, qos);
  EXPECT_NE(reason.find("Permissive: running unsecured"), std::string::npos) << reason;
  EXPECT_EQ(eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(qos.properties(), "dds.sec.auth.plugin"),
            nullptr);
}

}  // namespace
}  // namespace cdik::ros_dds
