// teleop-can-dbc: prints the vehicle bus's DBC, generated from the protocol table in code.
//   teleop-can-dbc                 print to standard output
//   teleop-can-dbc --output FILE   write FILE
//   teleop-can-dbc --check FILE    exit 1 (saying how to regenerate) when FILE differs
//   teleop-can-dbc --help | --version
// Exit status: 0 done (--check: FILE matches); 1 --check: FILE differs or cannot be read;
// 2 a bad command line or a FILE that cannot be created; 6 the DBC could not be written in
// full (a full disk, a closed standard output).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <string_view>

#include "teleop/can/dbc_writer.hpp"
#include "teleop/can/vehicle_protocol.hpp"
#include "teleop/core/output_file.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/core/version.hpp"

namespace {

constexpr const char* kUsage = "usage: teleop-can-dbc [--output FILE | --check FILE | --help | --version]\n";

int Usage() {
  std::cerr << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dbc = teleop::can::WriteDbc(teleop::can::VehicleMessages());
  if (argc == 1) {
    std::cout << dbc;
    try {
      teleop::CheckStandardOutput();
    } catch (const teleop::OutputError& error) {
      std::cerr << "teleop-can-dbc: " << error.what() << "\n";
      return teleop::kExitOutputFailed;
    }
    return 0;
  }
  if (argc == 2 && (std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h")) {
    std::cout << "teleop-can-dbc: the vehicle bus's DBC, generated from the protocol table\n" << kUsage;
    return 0;
  }
  if (argc == 2 && std::string_view(argv[1]) == "--version") {
    std::cout << teleop::VersionLine("teleop-can-dbc") << "\n";
    return 0;
  }
  if (argc != 3) {
    return Usage();
  }
  const std::string_view mode = argv[1];
  const std::string path = argv[2];
  if (mode == "--output") {
    try {
      teleop::OutputFile file(path, "--output");
      file.Write(dbc);
      file.Close();
    } catch (const teleop::OutputError& error) {
      std::cerr << "teleop-can-dbc: " << error.what() << "\n";
      return teleop::kExitOutputFailed;
    } catch (const teleop::SetupError& error) {
      return teleop::ReportSetupError("teleop-can-dbc", error);
    }
    return 0;
  }
  if (mode == "--check") {
    std::ifstream file(path, std::ios::binary);
    if (!file) {
      std::cerr << "teleop-can-dbc: cannot read " << path << "\n";
      return 1;
    }
    const std::string committed((std::istreambuf_iterator<char>(file)),
                                std::istreambuf_iterator<char>());
    if (committed != dbc) {
      std::cerr << "teleop-can-dbc: " << path
                << " does not match the protocol table in common/can/src/vehicle_protocol.cpp.\n"
                   "Regenerate it from the build directory with:\n"
                   "  ./common/can/teleop-can-dbc --output "
                << path << "\nand commit it with the change to the table.\n";
      return 1;
    }
    std::cout << "teleop-can-dbc: " << path << " matches the protocol table\n";
    return 0;
  }
  return Usage();
}
