// DDS Security credentials: a site made by deploy/security/teleop-pki.sh (in a temporary
// folder) gives a secured participant; every broken credential is a startup error that names
// the file and what is wrong, never an unsecured participant; "-insecure" drops security.

#include <fastrtps/config.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "dds_domain.hpp"
#include "subprocess.hpp"
#include "scratch_dir.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/messages/driver_controls.hpp"

namespace teleop::dds {
namespace {

namespace fs = std::filesystem;

// Runs `command` through bash; its exit code, or -1 if it has not ended within a minute.
int Shell(const std::string& command) {
  test::Subprocess shell{{"bash", "-c", command}};
  return shell.Wait(std::chrono::minutes{1}).value_or(-1);
}

// One site and a second, unrelated one, made once for all tests of this file.
class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = std::make_unique<test::ScratchDir>("teleop_security_test");
    root_ = scratch_->Path();
    domain_ = std::make_unique<test::DdsDomain>();
    ASSERT_EQ(Shell(Tool(site()) + " init --domain " + domain_->Arg() + " > " +
                    (root_ / "pki.log").string()),
              0);
    ASSERT_EQ(Shell(Tool(other()) + " init --domain " + domain_->Arg() + " > /dev/null"), 0);
  }
  static void TearDownTestSuite() {
    scratch_.reset();
    domain_.reset();
  }

  static std::string Tool(const fs::path& dir) {
    return std::string{TELEOP_PKI_TOOL} + " --dir " + dir.string();
  }
  static fs::path site() { return root_ / "site"; }
  static fs::path other() { return root_ / "other"; }

  // A copy of identity `name`'s folder, to break.
  static fs::path Copy(const std::string& name, const std::string& as) {
    const fs::path to = root_ / as;
    fs::remove_all(to);
    fs::copy(site() / name, to);
    return to;
  }

  static ParticipantOptions Secured(const fs::path& dir) {
    ParticipantOptions options;
    options.profile = "lan";
    options.interface_address = "127.0.0.1";
    options.initial_peers = {"127.0.0.1"};
    options.domain_id = domain_->Id();
    options.name = "teleop-master";
    options.partition = "vehicle_1";
    options.security_dir = dir;
    return options;
  }

  static std::string SetupMessage(const ParticipantOptions& options) {
    try {
      Participant participant{options};
      return "created (secured: " + std::to_string(IsSecured(participant)) + ")";
    } catch (const SetupError& error) {
      return error.what();
    }
  }

  static inline std::unique_ptr<test::ScratchDir> scratch_;
  static inline fs::path root_;
  // The sites' domain, for the whole suite (each case runs in a process of its own).
  static inline std::unique_ptr<test::DdsDomain> domain_;
};

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE((text).find(part), std::string::npos) << "expected \"" << (part) << "\" in: " << (text)

TEST_F(Security, TheSitesCredentialsMakeASecuredParticipant) {
  Participant participant{Secured(site() / "master")};
  EXPECT_TRUE(IsSecured(participant));
}

TEST_F(Security, InsecureIsExplicitAndDropsSecurity) {
  ParticipantOptions options = Secured(root_ / "no-such-folder");
  options.profile = "lan-insecure";
  Participant participant{options};
  EXPECT_FALSE(IsSecured(participant));
}

// Fast DDS 2.9's secured discovery server never matches its clients with each other: the
// secured discovery-client profile is refused with the way out, the insecure one is not.
TEST_F(Security, ASecuredDiscoveryServerIsRefusedWhereFastDdsHasNone) {
  ParticipantOptions options = Secured(site() / "master");
  options.profile = "discovery-client";
  options.initial_peers.clear();
  options.discovery_server = "127.0.0.1:11811";
  const std::string message = SetupMessage(options);
#if FASTRTPS_VERSION_MAJOR == 2 && FASTRTPS_VERSION_MINOR < 10
  EXPECT_CONTAINS(message, "discovery-client");
  EXPECT_CONTAINS(message, "Fast DDS 2.10");
  EXPECT_CONTAINS(message, "--peer");
  EXPECT_CONTAINS(message, "discovery-client-insecure");
#else
  EXPECT_CONTAINS(message, "secured: 1");
#endif
  options.profile = "discovery-client-insecure";
  EXPECT_CONTAINS(SetupMessage(options), "secured: 0");
}

TEST_F(Security, AMissingFileNamesItself) {
  const fs::path dir = Copy("master", "missing");
  fs::remove(dir / "key.pem");
  const std::string message = SetupMessage(Secured(dir));
  EXPECT_CONTAINS(message, (dir / "key.pem").string());
  EXPECT_CONTAINS(message, "No such file");
  EXPECT_CONTAINS(SetupMessage(Secured(root_ / "no-such-folder")), "no-such-folder/identity_ca.pem");
}

TEST_F(Security, AnUnreadableFileSaysSo) {
  if (geteuid() == 0) GTEST_SKIP() << "root reads every file";
  const fs::path dir = Copy("master", "unreadable");
  fs::permissions(dir / "key.pem", fs::perms::none);
  EXPECT_CONTAINS(SetupMessage(Secured(dir)), "Permission denied");
}

TEST_F(Security, AnExpiredCertificateIsAStartupError) {
  const fs::path dir = Copy("master", "expired");
  // The site's CA signs a certificate of the same subject that ended in 2020.
  const std::string ca = (site() / "ca" / "identity_ca.cnf").string();
  ASSERT_EQ(Shell("cd " + dir.string() +
                  " && openssl ecparam -name prime256v1 -genkey -noout -out key.pem"
                  " && openssl req -new -key key.pem -subj /O=teleop/CN=master -out c.csr"
                  " && openssl ca -batch -config " + ca + " -extensions identity -notext"
                  " -startdate 20200101000000Z -enddate 20200102000000Z -in c.csr"
                  " -out cert.pem 2> /dev/null"),
            0);
  const std::string message = SetupMessage(Secured(dir));
  EXPECT_CONTAINS(message, (dir / "cert.pem").string());
  EXPECT_CONTAINS(message, "expired on Jan  2 00:00:00 2020");
}

TEST_F(Security, PermissionsSignedByAnotherCaAreAStartupError) {
  const fs::path dir = Copy("master", "badsignature");
  ASSERT_EQ(Shell("openssl smime -sign -text -in " + (dir / "permissions.xml").string() +
                  " -out " + (dir / "permissions.p7s").string() + " -signer " +
                  (other() / "ca" / "identity_ca.pem").string() + " -inkey " +
                  (other() / "ca" / "identity_ca.key").string()),
            0);
  const std::string message = SetupMessage(Secured(dir));
  EXPECT_CONTAINS(message, (dir / "permissions.p7s").string());
  EXPECT_CONTAINS(message, "not signed by the permissions CA");
}

TEST_F(Security, PermissionsOfAnotherSubjectAreAStartupError) {
  const fs::path dir = Copy("master", "stolen");
  fs::copy_file(site() / "slave" / "permissions.p7s", dir / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  const std::string message = SetupMessage(Secured(dir));
  EXPECT_CONTAINS(message, (dir / "permissions.p7s").string());
  EXPECT_CONTAINS(message, "the permissions are for \"CN=slave,O=teleop\", not for this identity "
                           "\"CN=master,O=teleop\"");
}

TEST_F(Security, AKeyOfAnotherIdentityIsAStartupError) {
  const fs::path dir = Copy("master", "wrongkey");
  fs::copy_file(site() / "slave" / "key.pem", dir / "key.pem", fs::copy_options::overwrite_existing);
  EXPECT_CONTAINS(SetupMessage(Secured(dir)), "does not belong to the identity certificate");
}

TEST_F(Security, ACertificateOfAnotherCaIsAStartupError) {
  const fs::path dir = Copy("master", "otherca");
  fs::copy_file(other() / "master" / "cert.pem", dir / "cert.pem", fs::copy_options::overwrite_existing);
  fs::copy_file(other() / "master" / "key.pem", dir / "key.pem", fs::copy_options::overwrite_existing);
  EXPECT_CONTAINS(SetupMessage(Secured(dir)), "does not verify against the identity CA");
}

TEST_F(Security, AnotherDomainIsAStartupError) {
  const test::DdsDomain another;
  ParticipantOptions options = Secured(site() / "master");
  options.domain_id = another.Id();
  EXPECT_CONTAINS(SetupMessage(options), "no rule for domain " + another.Arg());
}

TEST_F(Security, ARevokedCertificateIsAStartupError) {
  ASSERT_EQ(Shell(Tool(site()) + " add sim_9 --role master --vehicle 9 > /dev/null"), 0);
  const fs::path kept = Copy("sim_9", "sim_9_kept");
  ASSERT_EQ(Shell(Tool(site()) + " revoke sim_9 > /dev/null"), 0);
  // The host still has the identity; the site's new revocation list reaches it.
  fs::copy_file(site() / "master" / "identity_crl.pem", kept / "identity_crl.pem",
                fs::copy_options::overwrite_existing);
  EXPECT_CONTAINS(SetupMessage(Secured(kept)), "certificate revoked");
  // Everyone else is untouched.
  Participant participant{Secured(site() / "master")};
  EXPECT_TRUE(IsSecured(participant));
}

TEST_F(Security, TheSpyIdentityReadsButGetsNoWriter) {
  ParticipantOptions options = Secured(site() / "spy");
  options.name = "teleop-spy";
  options.partition = "*";
  Participant spy{options};
  ASSERT_TRUE(IsSecured(spy));
  Reader<messages::DriverControls> reader{spy, ReaderOptions{}};
  try {
    Writer<messages::DriverControls> writer{spy};
    ADD_FAILURE() << "the spy's identity got a driver_controls writer";
  } catch (const SetupError& error) {
    const std::string message = error.what();
    EXPECT_CONTAINS(message, "cannot create the DDS writer of teleop/driver_controls");
    EXPECT_CONTAINS(message, "permissions of " + (site() / "spy").string());
  }
}

TEST_F(Security, ASimulatorGetsNoWriterInAnotherVehiclesPartition) {
  ParticipantOptions options = Secured(site() / "master");
  options.partition = "vehicle_2";
  Participant simulator{options};
  EXPECT_THROW(Writer<messages::DriverControls>{simulator}, SetupError);
}

}  // namespace
}  // namespace teleop::dds
