#pragma once
// The cdik-param subcommands, each a function of a connected ParameterClient that prints its result and
// returns the process exit code.

#include <chrono>
#include <iosfwd>
#include <string>
#include <vector>

#include "cdik/parameters/parameter_client.hpp"

namespace cdik::parameters::cli {

enum ExitCode : int {
  kOk = 0,
  kRejected = 1,  ///< a set was refused, or a name is not declared
  kNoServer = 2,  ///< no server matched, or it did not answer in time
  kUsage = 3,     ///< the arguments make no request (or the security set-up cannot be used)
  kRefused = 4,   ///< the services' endpoints cannot be created (DDS Security: the enclave may not use them)
};

struct CommandContext {
  ParameterClient& client;
  std::string node_fqn;
  std::chrono::milliseconds timeout;
  std::ostream& out;
  std::ostream& err;
};

int listCommand(const CommandContext& context);
int getCommand(const CommandContext& context, const std::vector<std::string>& names);
/// `arguments` = NAME VALUE NAME VALUE ...; each VALUE is read as the parameter's declared type.
int setCommand(const CommandContext& context, const std::vector<std::string>& arguments, bool atomically);
/// All parameters when `names` is empty.
int describeCommand(const CommandContext& context, const std::vector<std::string>& names);
/// YAML a scene file's `parameters:` section loads; values that are not scene parameters become comments.
int dumpCommand(const CommandContext& context);

}  // namespace cdik::parameters::cli
